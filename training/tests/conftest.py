import os

import pytest
import torch

torch.set_num_threads(2)  # ctest runs this suite alone (RUN_SERIAL): beside other tests, two threads oversubscribe the cores
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _path(env, default):
    return os.environ.get(env) or default


@pytest.fixture(scope="session")
def models_dir():
    d = _path("MLSD_MODELS_DIR", os.path.join(REPO, "models"))
    if not os.path.exists(os.path.join(d, "mlsd_320x320_tiny.onnx")):
        pytest.fail("models missing in %s: run scripts/fetch_models.sh or set MLSD_MODELS_DIR" % d)
    return d


@pytest.fixture(scope="session")
def data_dir():
    d = _path("MLSD_TEST_DATA_PATH", os.path.join(REPO, "..", "shared", "testdata"))
    if not os.path.isdir(os.path.join(d, "images")):
        pytest.fail("test data missing in %s: set MLSD_TEST_DATA_PATH" % d)
    return d
