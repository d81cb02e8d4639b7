"""Paths of the Python suite, found as the C++ suite finds them: MLSD_MODELS_DIR (default models/),
MLSD_TEST_DATA_PATH (default ../shared/testdata beside the repository), and the C++ tools it
compares against, MLSD_DETECT and MLSD_LINES_REFERENCE (default: build/ of this checkout). A missing
one skips the tests that need it, or fails them where OPENCV_TEST_REQUIRE_DATA=1."""
import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
MODELS = Path(os.environ.get("MLSD_MODELS_DIR") or REPO / "models")
DATA = Path(os.environ.get("MLSD_TEST_DATA_PATH") or REPO.parent / "shared" / "testdata")
MLSD_DETECT = Path(os.environ.get("MLSD_DETECT") or REPO / "build" / "apps" / "mlsd_detect")
LINES_REFERENCE = Path(os.environ.get("MLSD_LINES_REFERENCE") or REPO / "build" / "checks" / "lines_reference")
IMAGES = ["board.jpg", "box_in_scene.png", "building.jpg", "home.jpg", "sudoku.png"]


def require(path):
    """path, or skip (fail where OPENCV_TEST_REQUIRE_DATA=1) when it is missing."""
    path = Path(path)
    if not path.exists():
        message = "missing test data %s (set MLSD_TEST_DATA_PATH / MLSD_MODELS_DIR)" % path
        if os.environ.get("OPENCV_TEST_REQUIRE_DATA", "0") not in ("0", "OFF", "off", "false", ""):
            pytest.fail(message)
        pytest.skip(message)
    return path


def model(name):
    return str(require(MODELS / ("mlsd_%s.onnx" % name)))


def image_path(name):
    return str(require(DATA / "images" / name))


@pytest.fixture(scope="session")
def building():
    import cv2
    return cv2.imread(image_path("building.jpg"))


@pytest.fixture(scope="session")
def tiny():
    import mlsd
    return mlsd.createLineSegmentDetector(model("320x320_tiny"))
