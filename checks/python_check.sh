#!/usr/bin/env bash
# The Python package (python/), as a user installs it.
#   python_check.sh install VENV SOURCE_DIR LIBRARY   a fresh VENV (--system-site-packages, Debian's
#       python3), pip install --no-build-isolation --no-index of python/ against LIBRARY (this
#       build's libopencv_mlsd, bundled into the package), then mlsd imported beside cv2
#   python_check.sh pytest VENV SOURCE_DIR             python/tests in VENV (needs the models and data)
set -eu
mode=$1; venv=$2; src=$3
. "$(dirname "$0")/lib.sh"
case $mode in
  install)
    lib=$4
    rm -rf "$venv"
    /usr/bin/python3 -m venv --system-site-packages "$venv"
    work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
    # setuptools' build folder in a fresh temporary one: nothing left from an earlier build is reused.
    (cd "$src" && MLSD_LIBRARY="$lib" MLSD_PYTHON_BUILD_DIR="$work/build" \
       "$venv/bin/pip" install -q --no-build-isolation --no-index ./python)
    cd "$work"
    "$venv/bin/python" -c 'import cv2, mlsd
cores = {l.split()[-1] for l in open("/proc/self/maps") if "libopencv_core" in l}
assert len(cores) == 1, cores
print("PASS: mlsd", mlsd.__file__, "imports beside cv2", cv2.__version__, "on", cores.pop())'
    ;;
  pytest)
    models=${MLSD_MODELS_DIR:-$src/models}; data=${MLSD_TEST_DATA_PATH:-$src/../shared/testdata}
    require_data "$models/mlsd_320x320_tiny.onnx" "$models/mlsd_512x512_large.onnx" "$data/images"
    [ -x "$venv/bin/python" ] || { echo "FAIL: no venv at $venv (run the install check first)"; exit 1; }
    cd "$src/python/tests"
    exec "$venv/bin/python" -m pytest -q -p no:cacheprovider .
    ;;
  *) echo "usage: python_check.sh install|pytest VENV SOURCE_DIR [LIBRARY]"; exit 2 ;;
esac
