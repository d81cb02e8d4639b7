"""Bad input raises TypeError, ValueError or cv2.error, never crashes; layouts that cv::Mat cannot
take as they are (strided, reversed, transposed views) are copied and give the same lines."""
import os
import tempfile

import cv2
import numpy as np
import pytest

import mlsd
from conftest import model

GOOD = np.zeros((32, 32, 3), np.uint8)


@pytest.mark.parametrize("image,error", [
    (None, TypeError),
    ([[0, 1], [2, 3]], TypeError),
    ("building.jpg", TypeError),
    (GOOD.astype(np.int8), TypeError),
    (GOOD.astype(np.int32), TypeError),
    (GOOD.astype(bool), TypeError),
    (GOOD.astype(np.complex64), TypeError),
    (GOOD.astype(object), TypeError),
    (GOOD.astype(np.float16), TypeError),
    (np.zeros((0, 32, 3), np.uint8), ValueError),
    (np.zeros((32, 0), np.uint8), ValueError),
    (np.zeros((0,), np.uint8), ValueError),
    (np.zeros(32, np.uint8), ValueError),
    (np.zeros((2, 32, 32, 3), np.uint8), ValueError),
    (np.zeros((32, 32, 2), np.uint8), ValueError),
    (np.zeros((32, 32, 5), np.uint8), ValueError),
    (np.full((32, 32, 3), np.nan, np.float32), cv2.error),
    (np.full((32, 32), np.inf, np.float64), cv2.error),
], ids=lambda v: getattr(v, "dtype", type(v).__name__).__str__() + str(getattr(v, "shape", "")))
def test_bad_images_raise(tiny, image, error):
    for call in (tiny.detect, tiny.detectWithScores, tiny.detectSquares):
        with pytest.raises(error):
            call(image)


def test_views_give_the_lines_of_their_copy(tiny, building):
    for view in (building[::-1], building[:, ::2], building[50:400, 100:700], building.transpose(1, 0, 2),
                 np.asfortranarray(building), building[..., ::-1]):
        assert not view.flags.c_contiguous or view.base is not None
        assert np.array_equal(tiny.detect(view)[0], tiny.detect(np.ascontiguousarray(view))[0])
    readonly = building.copy()
    readonly.flags.writeable = False
    assert np.array_equal(tiny.detect(readonly)[0], tiny.detect(building)[0])
    out = tiny.drawSegments(readonly, tiny.detect(building)[0])
    assert out is not readonly and np.array_equal(readonly, building)


def test_float_and_16_bit_images_are_scaled_as_the_cpp_contract_says(tiny, building):
    # 16-bit 0..65535 and float 0..1 are converted to 8 bits first (mlsd.hpp, detect()).
    expected = tiny.detect(building)[0]
    assert np.array_equal(tiny.detect(building.astype(np.uint16) * 257)[0], expected)
    assert len(tiny.detect(building.astype(np.float32) / 255)[0]) == len(expected)


def test_bad_arguments_raise(tiny):
    with pytest.raises(TypeError):
        mlsd.createLineSegmentDetector(None)
    with pytest.raises(TypeError):
        mlsd.createLineSegmentDetector(model("320x320_tiny"), params="official")
    with tempfile.NamedTemporaryFile(suffix=".onnx") as f:
        f.write(b"not a model")
        f.flush()
        with pytest.raises(cv2.error):
            mlsd.createLineSegmentDetector(f.name)
    with pytest.raises(cv2.error):
        mlsd.createLineSegmentDetector(os.path.dirname(model("320x320_tiny")))
    p = mlsd.LineSegmentDetector.Params()
    with pytest.raises(TypeError):
        p.topK = "many"
    with pytest.raises(TypeError):
        p.inputSize = (1, 2, 3)
    p.topK = 0
    with pytest.raises(cv2.error, match="topK"):
        mlsd.createLineSegmentDetector(model("320x320_tiny"), p)
    p = mlsd.LineSegmentDetector.Params()
    p.fastConvolutionKernel = "no-such-kernel"
    with pytest.raises(cv2.error):
        mlsd.createLineSegmentDetector(model("320x320_tiny"), p)


def test_bad_lines_and_sizes_raise(tiny):
    with pytest.raises(TypeError):
        mlsd.drawLineMap((10, 10), None)
    with pytest.raises(ValueError):
        mlsd.drawLineMap((10, 10), np.zeros((3, 3), np.float32))
    with pytest.raises(TypeError):
        mlsd.drawLineMap((10, 10), [[1, 2, "x", 4]])
    with pytest.raises(TypeError):
        mlsd.drawLineMap("10x10", np.zeros((1, 4)))
    with pytest.raises(cv2.error):
        mlsd.drawLineMap((0, 10), np.zeros((1, 4)))
    with pytest.raises(cv2.error):
        mlsd.drawLineMap((10, 10), np.zeros((1, 4)), thickness=0)
    with pytest.raises(cv2.error):
        mlsd.controlNetInputSize((0, 10))
    with pytest.raises(ValueError):
        tiny.compareSegments((0, 0), np.zeros((1, 4)), np.zeros((1, 4)))
    with pytest.raises(TypeError):
        mlsd.decodeSegments(None, (320, 320), (320, 320), mlsd.LineSegmentDetector.Params())
    with pytest.raises(ValueError):
        mlsd.decodeSegments(np.zeros((16, 8, 8), np.float32), (16, 16), (16, 16), mlsd.LineSegmentDetector.Params())
    with pytest.raises(cv2.error):
        mlsd.decodeSegments(np.zeros((1, 4, 8, 8), np.float32), (16, 16), (16, 16), mlsd.LineSegmentDetector.Params())
    # Huge or non-finite segments draw nothing rather than wrap around.
    assert not mlsd.drawLineMap((10, 10), [[np.nan, 0, 1e30, 5]]).any()
