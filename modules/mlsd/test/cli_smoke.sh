#!/usr/bin/env bash
# CLI smoke test: mlsd_detect writes a decodable PNG and a JSON of the documented form on a
# shared image, and refuses bad input with a non-zero exit and a one-line message.
set -u
cli=$1; models=${MLSD_MODELS_DIR:-$2}; data=${MLSD_TEST_DATA_PATH:-$3}
. "$(dirname "$0")/require_data.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$data/images/building.jpg"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$data/images/building.jpg" \
       --output "$out/lines.png" --json "$out/lines.json" || fail "mlsd_detect exited $?"
[ -s "$out/lines.png" ] || fail "no PNG written"
head -c 8 "$out/lines.png" | od -An -c | grep -q "P   N   G" || fail "output is not a PNG"
grep -q '"width": 868, "height": 600' "$out/lines.json" || fail "JSON lacks the image size"
n=$(grep -o '\[[-0-9.]*, [-0-9.]*, [-0-9.]*, [-0-9.]*, [0-9.]*\]' "$out/lines.json" | wc -l)
[ "$n" -gt 10 ] || fail "JSON holds only $n segments"

check_refused() {  # args: description, then the command
  local what=$1; shift
  "$@" >/dev/null 2>"$out/err" && fail "$what: exit 0"
  [ "$(wc -l <"$out/err")" -eq 1 ] || fail "$what: message is not one line: $(cat "$out/err")"
  grep -q '^mlsd_detect: ' "$out/err" || fail "$what: unexpected message $(cat "$out/err")"
}
check_refused "missing model" "$cli" --model "$out/none.onnx" --input "$data/images/building.jpg"
check_refused "not ONNX" "$cli" --model "$out/lines.json" --input "$data/images/building.jpg"
check_refused "missing image" "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$out/none.png"
check_refused "bad number" "$cli" --model "$models/mlsd_320x320_tiny.onnx" --score abc
check_refused "bad score" "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$data/images/building.jpg" --score 2
check_refused "unknown flag" "$cli" --model "$models/mlsd_320x320_tiny.onnx" --frobnicate
echo "PASS: mlsd_detect wrote $n segments and refused bad input"
