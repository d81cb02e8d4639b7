#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs a downstream
# project against it with find_package(mlsd), and checks the pkg-config file.
#   install_check.sh BUILD_DIR SOURCE_DIR MODELS_DIR
set -eu
build=$1; src=$2; models=${MLSD_MODELS_DIR:-$3}
. "$(dirname "$0")/require_data.sh"; require_data "$models/mlsd_320x320_tiny.onnx"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
[ -f "$tmp/prefix/include/opencv4/opencv2/mlsd.hpp" ] || { echo "FAIL: header not installed"; exit 1; }
cmake -S "$src/modules/mlsd/test/downstream" -B "$tmp/ds" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/ds" >/dev/null
LD_LIBRARY_PATH="$tmp/prefix/lib:$tmp/prefix/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
  "$tmp/ds/downstream" "$models/mlsd_320x320_tiny.onnx"
pc=$(find "$tmp/prefix" -name mlsd.pc | head -1)
PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs mlsd | grep -q -- "-lopencv_mlsd" ||
  { echo "FAIL: pkg-config mlsd does not give -lopencv_mlsd"; exit 1; }
for s in mlsd_detect mlsd_eval compare_lsd; do [ -x "$tmp/prefix/bin/$s" ] || { echo "FAIL: $s not installed"; exit 1; }; done
echo "PASS: installed, found with find_package(mlsd) and pkg-config, downstream ran"
