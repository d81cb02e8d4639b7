"""ControlNetAnnotator: the annotator's call, sizes and values."""
import cv2
import numpy as np
import pytest

import mlsd
from conftest import image_path, model


@pytest.fixture(scope="module")
def annotator():
    return mlsd.ControlNetAnnotator(model("512x512_large"))


@pytest.fixture(scope="module")
def rgb():
    return cv2.imread(image_path("building.jpg"))[..., ::-1]


def test_map_size_and_values(annotator, rgb):
    h, w = rgb.shape[:2]
    m = annotator(rgb)
    assert m.dtype == np.uint8 and m.shape == (512, 768)  # 868 x 600: short side 512, sides x64
    assert set(np.unique(m).tolist()) == {0, 255}
    small = annotator(rgb, detect_resolution=256, image_resolution=768)
    assert small.shape[::-1] == mlsd.controlNetInputSize((w, h), 768)
    assert set(np.unique(small).tolist()) == {0, 255}


def test_thresholds(annotator, rgb):
    base = np.count_nonzero(annotator(rgb))
    assert np.count_nonzero(annotator(rgb, thr_v=0.5)) < base
    assert np.count_nonzero(annotator(rgb, thr_d=20)) < base
    # Beyond the scores' range (the annotator's slider goes to 2): nothing is kept.
    assert not annotator(rgb, thr_v=2.0).any()
    # The detector's own settings are restored to each call's, whatever the call before set.
    assert np.count_nonzero(annotator(rgb)) == base


def test_gray_and_rgba_inputs(annotator, rgb):
    gray = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2GRAY)
    as_rgb = annotator(np.dstack([gray] * 3))
    assert np.array_equal(annotator(gray), as_rgb)
    assert np.array_equal(annotator(gray[:, :, None]), as_rgb)
    rgba = np.dstack([rgb, np.full(rgb.shape[:2], 255, np.uint8)])
    assert np.array_equal(annotator(rgba), annotator(rgb))


def test_bad_input(annotator, rgb):
    with pytest.raises(TypeError):
        annotator(None)
    with pytest.raises(TypeError):
        annotator(rgb.astype(np.float32))
    with pytest.raises(ValueError):
        annotator(np.zeros((0, 10, 3), np.uint8))
    with pytest.raises(cv2.error):
        annotator(rgb, detect_resolution=8)
