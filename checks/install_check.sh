#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs a downstream
# project against it with find_package(mlsd), and checks the pkg-config file.
#   install_check.sh BUILD_DIR SOURCE_DIR MODELS_DIR
set -eu
build=$1; src=$2; models=${MLSD_MODELS_DIR:-$3}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
[ -f "$tmp/prefix/include/opencv4/opencv2/mlsd.hpp" ] || { echo "FAIL: header not installed"; exit 1; }
cmake -S "$src/checks/downstream" -B "$tmp/ds" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/ds" >/dev/null
# As a user runs it: no LD_LIBRARY_PATH, and one OpenCV loaded (the one mlsd was built against).
env -u LD_LIBRARY_PATH "$tmp/ds/downstream" "$models/mlsd_320x320_tiny.onnx"
opencvCores() {  # the libopencv_core files a program loads, as real paths (ld may name one file twice)
  env -u LD_LIBRARY_PATH ldd "$1" | grep -o '/[^ ]*libopencv_core\.so[^ ]*' | xargs -r -n1 readlink -f | sort -u
}
cores=$(opencvCores "$tmp/ds/downstream")
[ "$(echo "$cores" | grep -c .)" -eq 1 ] || { echo "FAIL: the downstream program loads $(echo "$cores" | grep -c .) OpenCV cores: $cores"; exit 1; }
built=$(grep -o '^OpenCV_DIR:PATH=.*' "$build/CMakeCache.txt" | cut -d= -f2)
echo "downstream loads $cores (mlsd was built with OpenCV_DIR=$built)"
# The pkg-config file names the same OpenCV: a program built from it alone runs, loading one OpenCV.
pcdir=$(dirname "$(find "$tmp/prefix" -name mlsd.pc | head -1)")
# shellcheck disable=SC2046
c++ -std=c++11 -o "$tmp/pc_downstream" "$src/checks/downstream/main.cpp" $(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs mlsd)
env -u LD_LIBRARY_PATH "$tmp/pc_downstream" "$models/mlsd_320x320_tiny.onnx" >/dev/null ||
  { echo "FAIL: the program built from pkg-config mlsd does not run"; exit 1; }
[ "$(opencvCores "$tmp/pc_downstream")" = "$cores" ] ||
  { echo "FAIL: pkg-config mlsd links another OpenCV than find_package(mlsd)"; exit 1; }
# A project that already uses another OpenCV is refused with a message naming both (simulated:
# the variables find_package(OpenCV) would have set for a 4.99).
if cmake -S "$src/checks/downstream" -B "$tmp/ds_other" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
     -DOpenCV_FOUND=ON -DOpenCV_VERSION=4.99.0 -DOpenCV_DIR=/elsewhere >"$tmp/other.log" 2>&1; then
  echo "FAIL: find_package(mlsd) accepted a project that uses OpenCV 4.99"; exit 1
fi
tr '\n' ' ' <"$tmp/other.log" | tr -s ' ' | grep -q "mlsd was built against OpenCV .* but this project already found OpenCV 4.99.0" ||
  { echo "FAIL: no clear message for another OpenCV: $(grep -i opencv "$tmp/other.log" | head -3)"; exit 1; }
pc=$(find "$tmp/prefix" -name mlsd.pc | head -1)
PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs mlsd | grep -q -- "-lopencv_mlsd" ||
  { echo "FAIL: pkg-config mlsd does not give -lopencv_mlsd"; exit 1; }
for s in mlsd_detect mlsd_eval compare_lsd; do [ -x "$tmp/prefix/bin/$s" ] || { echo "FAIL: $s not installed"; exit 1; }; done
echo "PASS: installed, found with find_package(mlsd) and pkg-config, downstream ran"
