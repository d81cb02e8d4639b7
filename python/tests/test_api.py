"""The cv2.mlsd API: names, Params fields, shapes and dtypes of every result."""
import re

import cv2
import numpy as np
import pytest

import mlsd
from conftest import REPO, model


def header_fields(struct):
    """The CV_PROP_RW fields of a C++ struct in the public headers, in order."""
    text = "".join(p.read_text() for p in sorted((REPO / "modules/mlsd/include").rglob("*.hpp")))
    body = re.search(r"struct CV_EXPORTS_W_SIMPLE %s\b(.*?)\n(?:    )?};" % struct, text, re.S).group(1)
    return re.findall(r"CV_PROP_RW [\w:]+ (\w+);", body)


@pytest.mark.parametrize("struct,cls", [("Params", mlsd.LineSegmentDetector.Params), ("SquareParams", mlsd.SquareParams)])
def test_params_have_the_cpp_fields(struct, cls):
    fields = header_fields(struct)
    assert len(fields) > 5
    p = cls()
    public = {n for n in dir(p) if not n.startswith("_") and not callable(getattr(p, n))}
    assert public == set(fields)


def test_params_defaults_and_presets():
    p = mlsd.LineSegmentDetector.Params()
    assert (p.scoreThreshold, p.lengthThreshold, p.topK) == (pytest.approx(0.1), 20, 200)
    assert p.validateSegments and p.clipToImage and p.inputSize == (0, 0) and p.fastConvolutionKernel == "auto"
    o = mlsd.LineSegmentDetector.Params.official()
    assert (o.lengthThreshold, o.validateSegments, o.mergeDistance, o.clipToImage) == (40, False, 0, False)
    c = mlsd.LineSegmentDetector.Params.forControlNet()
    assert c.inputSize == (512, 512) and c.lengthThreshold == pytest.approx(0.2)
    assert mlsd.LineSegmentDetector.Params.forEvaluation().topK == 1000
    p.inputSize = [640, 480]
    assert p.inputSize == (640, 480)
    # cv2's spellings of the nested names.
    assert mlsd.LineSegmentDetector_Params is mlsd.LineSegmentDetector.Params
    assert mlsd.LineSegmentDetector_PRECISION_INT16 == mlsd.LineSegmentDetector.PRECISION_INT16 == 1
    assert mlsd.LineSegmentDetector_PRECISION_BF16 == mlsd.LineSegmentDetector.PRECISION_BF16 == 2
    assert mlsd.LineSegmentDetector_PRECISION_INT8 == mlsd.LineSegmentDetector.PRECISION_INT8 == 3


def test_error_is_cv2_error():
    assert mlsd.error is cv2.error
    with pytest.raises(cv2.error) as e:
        mlsd.createLineSegmentDetector("/nonexistent.onnx")
    assert e.value.code == cv2.Error.StsObjectNotFound or e.value.code < 0
    assert "nonexistent" in str(e.value) and e.value.func


def test_detect_shapes_and_dtypes(tiny, building):
    assert repr(tiny) == "<mlsd.LineSegmentDetector tiny 320x320>"
    assert tiny.getInputSize() == (320, 320) and tiny.getModelVariant() == "tiny"
    lines, width, prec, nfa = tiny.detect(building)
    n = len(lines)
    assert n > 20 and lines.shape == (n, 1, 4) and lines.dtype == np.float32
    for v in (width, prec, nfa):
        assert v.shape == (n, 1) and v.dtype == np.float64
    assert np.allclose(prec, 0.25) and (nfa > 0).all() and (width >= 1).all()
    lines2, scores = tiny.detectWithScores(building)
    assert np.array_equal(lines, lines2)
    assert scores.shape == (n,) and scores.dtype == np.float32 and (np.diff(scores) <= 0).all()
    # The same layout as cv2's own LSD, outputs read as code written for it reads them.
    lsd = cv2.createLineSegmentDetector(cv2.LSD_REFINE_ADV)  # the refinement that also gives nfa
    lsd_lines, lsd_width, lsd_prec, lsd_nfa = lsd.detect(cv2.cvtColor(building, cv2.COLOR_BGR2GRAY))
    assert lsd_lines.shape[1:] == lines.shape[1:] and lsd_lines.dtype == lines.dtype
    for ours, theirs in ((width, lsd_width), (prec, lsd_prec), (nfa, lsd_nfa)):
        assert ours.shape[1:] == theirs.shape[1:] and ours.dtype == theirs.dtype
    assert float(prec[0][0]) == 0.25 and 1 <= float(width[0][0]) < 40


def test_gray_and_bgra_give_the_bgr_lines(tiny, building):
    gray = cv2.cvtColor(building, cv2.COLOR_BGR2GRAY)
    expected = tiny.detect(cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR))[0]
    assert np.array_equal(tiny.detect(gray)[0], expected)
    assert np.array_equal(tiny.detect(gray[:, :, None])[0], expected)
    assert np.array_equal(tiny.detect(cv2.cvtColor(building, cv2.COLOR_BGR2BGRA))[0], tiny.detect(building)[0])


def test_no_segments_is_an_empty_array(tiny):
    lines, width, prec, nfa = tiny.detect(np.full((240, 320, 3), 128, np.uint8))
    assert lines.shape == (0, 1, 4) and width.shape == (0, 1) and prec.shape == (0, 1) and nfa.shape == (0, 1)
    lines, scores = tiny.detectWithScores(np.zeros((64, 64), np.uint8))
    assert lines.shape == (0, 1, 4) and scores.shape == (0,)


@pytest.mark.parametrize("image", [np.full((480, 640, 3), 128, np.uint8), np.zeros((480, 640), np.uint8),
                                   np.full((1, 1, 3), 200, np.uint8)], ids=["flat", "black", "1x1"])
def test_no_segments_goes_through_every_function(tiny, image):
    lines, width, prec, nfa = tiny.detect(image)
    assert lines.shape == (0, 1, 4)
    drawn = tiny.drawSegments(image.copy(), lines)
    assert drawn.shape[:2] == image.shape[:2] and drawn.ndim == 3
    count, compared = tiny.compareSegments((64, 48), lines, lines)
    assert count == 0 and compared.shape == (48, 64, 3)
    count, _ = tiny.compareSegments((64, 48), lines, np.array([[[2, 3, 40, 30]]], np.float32))
    assert count > 0
    squares, square_scores, square_lines, corners = tiny.detectSquares(image)
    assert len(squares) == 0 and len(square_scores) == 0
    tiny.drawSegments(image.copy(), square_lines)
    assert mlsd.drawLineMap((image.shape[1], image.shape[0]), lines).max() == 0


def test_squares_shapes(building):
    lsd = mlsd.createLineSegmentDetector(model("512x512_large"))
    squares, scores, lines, corners = lsd.detectSquares(building)
    assert squares.ndim == 3 and squares.shape[1:] == (4, 2) and squares.dtype == np.int32 and len(squares) > 0
    assert scores.shape == (len(squares),) and scores.dtype == np.float32
    assert lines.shape[1:] == (1, 4) and corners.shape[1:] == (2,) and corners.dtype == np.int32
    sp = mlsd.SquareParams()
    sp.topK = 1
    assert len(lsd.detectSquares(building, sp)[0]) <= len(squares)
    # The squares feed cv2's drawing functions as they are.
    cv2.polylines(building.copy(), list(squares[:3]), True, (0, 0, 255))


def test_draw_segments_in_place_and_compare(tiny, building):
    lines = tiny.detect(building)[0]
    canvas = building.copy()
    out = tiny.drawSegments(canvas, lines)
    assert out is canvas and not np.array_equal(canvas, building)
    gray = tiny.drawSegments(cv2.cvtColor(building, cv2.COLOR_BGR2GRAY), lines)
    assert gray.shape == building.shape
    count, image = tiny.compareSegments((building.shape[1], building.shape[0]), lines, lines[:5])
    assert count > 0 and image.shape == building.shape


def test_set_params_and_get_params(building):
    lsd = mlsd.createLineSegmentDetector(model("320x320_tiny"), mlsd.LineSegmentDetector.Params.official())
    official = lsd.detect(building)[0]
    p = lsd.getParams()
    p.topK = 10
    lsd.setParams(p)
    assert lsd.getParams().topK == 10 and len(lsd.detect(building)[0]) <= 10 < len(official)
    p.scoreThreshold = 2.0
    with pytest.raises(cv2.error, match="scoreThreshold"):
        lsd.setParams(p)
    assert lsd.getParams().topK == 10 and lsd.getParams().scoreThreshold == pytest.approx(0.1)


def test_decode_segments_on_hand_made_maps():
    # One centre at map cell (x 10, y 20) of a 64 x 64 map (128 x 128 input), displacements
    # (-5, 0) and (+5, 0): a horizontal segment from input (10, 40) to (30, 40), image 256 x 128.
    maps = np.zeros((1, 16, 64, 64), np.float32)
    maps[0, 7] = -10
    maps[0, 7, 20, 10] = 5
    maps[0, 8, 20, 10], maps[0, 10, 20, 10] = -5, 5
    p = mlsd.LineSegmentDetector.Params.official()
    p.lengthThreshold = 0
    lines, scores = mlsd.decodeSegments(maps, (128, 128), (256, 128), p)
    assert lines.shape == (1, 1, 4) and scores.shape == (1,)
    assert np.allclose(lines[0, 0], [20, 40, 60, 40]) and scores[0] == pytest.approx(1 / (1 + np.exp(-5)))
    squares, sq_scores, merged, corners = mlsd.decodeSquares(maps, (128, 128), (256, 128))
    assert squares.shape == (0, 4, 2) and corners.shape[1:] == (2,)


def test_line_map_values_and_size(tiny, building):
    lines = tiny.detect(building)[0]
    m = mlsd.drawLineMap((building.shape[1], building.shape[0]), lines)
    assert m.shape == building.shape[:2] and m.dtype == np.uint8
    assert set(np.unique(m).tolist()) == {0, 255}
    assert mlsd.drawLineMap((40, 30), lines.reshape(-1, 4)).shape == (30, 40)
    assert not mlsd.drawLineMap((40, 30), np.zeros((0, 1, 4), np.float32)).any()
    assert mlsd.controlNetInputSize((868, 600)) == (768, 512)
    assert mlsd.getFastConvolutionKernels()[-1] == "scalar"
