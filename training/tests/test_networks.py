"""The networks as the paper and the released models describe them."""
import os

import numpy as np
import pytest
import torch

from training.model import MLSD, folded_weight_count, parameter_count
from training.verify_official import main as verify_main


@pytest.mark.parametrize("variant,weights", [("tiny", 614224), ("large", 1522800)])
def test_weight_counts_match_the_released_models(variant, weights):
    # The official ONNX files hold 614,275 and 1,522,851 values; 51 of them are not weights.
    model = MLSD(variant)
    assert folded_weight_count(model) == weights
    print("%s: %d parameters with BN, %d folded" % (variant, parameter_count(model), folded_weight_count(model)))


@pytest.mark.parametrize("variant", ["tiny", "large"])
@pytest.mark.parametrize("size", [320, 512])
def test_output_is_16_maps_at_half_size(variant, size):
    with torch.no_grad():
        y = MLSD(variant).eval()(torch.zeros(1, 4, size, size))
    assert tuple(y.shape) == (1, 16, size // 2, size // 2)


def test_three_channel_input():
    with torch.no_grad():
        y = MLSD("tiny", in_channels=3).eval()(torch.zeros(1, 3, 320, 320))
    assert tuple(y.shape) == (1, 16, 160, 160)


@pytest.mark.parametrize("key", ["320x320_tiny", "512x512_large"])
def test_official_weights_reproduce_the_official_onnx(key, models_dir, data_dir, capsys):
    rc = verify_main(["--onnx", os.path.join(models_dir, "mlsd_%s.onnx" % key),
                      "--image", os.path.join(data_dir, "images", "building.jpg")])
    last = capsys.readouterr().out.strip().splitlines()[-1]
    print(key, last)
    assert rc == 0
    fields = last.split()
    assert fields[0] == "max_abs_diff:" and fields[2] == "lines_identical:"
    assert float(fields[1]) < 1e-2, last
    assert fields[3] == "true", last
