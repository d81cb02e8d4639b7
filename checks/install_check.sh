#!/usr/bin/env bash
# Installs the build into a temporary prefix (outside the build tree), then configures, builds and
# runs a downstream project against it with find_package(mlsd), the README's own program (its
# main.cpp and CMakeLists.txt blocks, as written) and the installed tools as a user starts them,
# and checks the pkg-config file.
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
# Every installed program starts from the prefix alone (its RUNPATH, not LD_LIBRARY_PATH).
for s in "$tmp"/prefix/bin/*; do
  env -u LD_LIBRARY_PATH "$s" --help >/dev/null 2>"$tmp/start.err" ||
    { echo "FAIL: installed $(basename "$s") does not start: $(head -1 "$tmp/start.err")"; exit 1; }
done
# The README's program, block for block (the fenced block after each "downstream" marker).
readmeBlock() { awk -v m="<!-- downstream $1:" 'index($0, m) == 1 { on = 1; next } on && /^```/ { if (inside) exit; inside = 1; next } inside { print }' "$src/README.md"; }
mkdir -p "$tmp/readme"
readmeBlock main.cpp >"$tmp/readme/main.cpp"
readmeBlock CMakeLists.txt >"$tmp/readme/CMakeLists.txt"
[ -s "$tmp/readme/main.cpp" ] && [ -s "$tmp/readme/CMakeLists.txt" ] || { echo "FAIL: README has no downstream main.cpp / CMakeLists.txt block"; exit 1; }
cmake -S "$tmp/readme" -B "$tmp/readme/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" >"$tmp/readme.log" 2>&1 &&
  cmake --build "$tmp/readme/build" >>"$tmp/readme.log" 2>&1 || { echo "FAIL: the README's program does not build:"; tail -20 "$tmp/readme.log"; exit 1; }
require_data /usr/share/doc/opencv-doc/examples/data/home.jpg "$models/mlsd_512x512_large.onnx"
mkdir -p "$tmp/run" && ln -s "$(cd "$models" && pwd)" "$tmp/run/models"
(cd "$tmp/run" && env -u LD_LIBRARY_PATH "$tmp/readme/build/home_lines") || { echo "FAIL: the README's program exits $?"; exit 1; }
[ -s "$tmp/run/home_lines.jpg" ] || { echo "FAIL: the README's program wrote no home_lines.jpg"; exit 1; }
# The README's pkg-config line builds the same program.
# shellcheck disable=SC2046
c++ -o "$tmp/readme/pc_home_lines" "$tmp/readme/main.cpp" $(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs mlsd) ||
  { echo "FAIL: the README's program does not build from pkg-config mlsd"; exit 1; }
echo "PASS: installed, found with find_package(mlsd) and pkg-config, downstream ran"
