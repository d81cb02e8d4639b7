"""The binding gives the C++ library's segments bit for bit: against lines_reference (the same
detectWithScores() in a C++ program, every float printed exactly) on the shared images, and its
line maps against mlsd_detect --line-map."""
import subprocess

import cv2
import numpy as np
import pytest

import mlsd
from conftest import IMAGES, LINES_REFERENCE, MLSD_DETECT, image_path, model, require

PRESETS = {
    "default": mlsd.LineSegmentDetector.Params,
    "official": mlsd.LineSegmentDetector.Params.official,
    "controlnet": mlsd.LineSegmentDetector.Params.forControlNet,
}


def cpp_lines(model_path, image, preset):
    out = subprocess.run([str(require(LINES_REFERENCE)), model_path, image, preset],
                         check=True, capture_output=True, text=True).stdout
    values = np.array([[float.fromhex(v) for v in row.split()] for row in out.splitlines()], np.float32)
    return values.reshape(-1, 5)


@pytest.mark.parametrize("name,preset", [(i, p) for i in IMAGES for p in ("default", "official")] +
                         [("building.jpg", "controlnet"), ("home.jpg", "controlnet")])
def test_lines_are_the_cpp_lines(name, preset):
    key = "512x512_large" if preset == "controlnet" else "320x320_tiny"
    path = image_path(name)
    expected = cpp_lines(model(key), path, preset)
    image = cv2.imread(path)
    params = PRESETS[preset]()
    if preset == "controlnet":
        params.inputSize = mlsd.controlNetInputSize((image.shape[1], image.shape[0]))
    lines, scores = mlsd.createLineSegmentDetector(model(key), params).detectWithScores(image)
    print("%s %s: %d segments, C++ %d" % (name, preset, len(lines), len(expected)))
    assert len(expected) > 0
    assert np.array_equal(lines.reshape(-1, 4), expected[:, :4])
    assert np.array_equal(scores, expected[:, 4])


def cli_line_map(tmp_path, image_path_):
    out = tmp_path / "cli_map.png"
    subprocess.run([str(require(MLSD_DETECT)), "--model", model("512x512_large"), "--input", image_path_,
                    "--preset", "controlnet", "--aspect", "--line-map", str(out)], check=True, capture_output=True)
    return cv2.imread(str(out), cv2.IMREAD_UNCHANGED)


def test_annotator_map_is_the_cli_map(tmp_path):
    # An image already at the annotator's size (short side 512, sides multiples of 64): its resize
    # is then the identity, and the map is the CLI's, pixel for pixel.
    image = cv2.resize(cv2.imread(image_path("building.jpg")), (768, 512), interpolation=cv2.INTER_AREA)
    path = str(tmp_path / "building_768x512.png")
    cv2.imwrite(path, image)
    expected = cli_line_map(tmp_path, path)
    annotator = mlsd.ControlNetAnnotator(model("512x512_large"))
    got = annotator(image[..., ::-1])
    assert got.shape == expected.shape == (512, 768) and got.dtype == np.uint8
    assert np.count_nonzero(got) > 1000
    assert np.array_equal(got, expected)
    # The same through the C++ API's own calls.
    p = mlsd.LineSegmentDetector.Params.forControlNet()
    p.inputSize = mlsd.controlNetInputSize((768, 512))
    lines = mlsd.createLineSegmentDetector(model("512x512_large"), p).detect(image)[0]
    assert np.array_equal(mlsd.drawLineMap((768, 512), lines), expected)
