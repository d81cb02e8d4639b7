#!/usr/bin/env bash
# mlsd_detect writes a decodable PNG and a JSON of the documented form on a shared image, takes
# --key value and --key=value alike, and refuses bad input with a non-zero exit and a one-line message.
set -u
cli=$1; models=${MLSD_MODELS_DIR:-$2}; data=${MLSD_TEST_DATA_PATH:-$3}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$data/images/building.jpg"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT

"$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$data/images/building.jpg" \
       --output "$out/lines.png" --json "$out/lines.json" || fail "mlsd_detect exited $?"
[ -s "$out/lines.png" ] || fail "no PNG written"
head -c 8 "$out/lines.png" | od -An -c | grep -q "P   N   G" || fail "output is not a PNG"
grep -q '"width": 868, "height": 600' "$out/lines.json" || fail "JSON lacks the image size"
n=$(grep -o '\[[-0-9.]*, [-0-9.]*, [-0-9.]*, [-0-9.]*, [0-9.]*\]' "$out/lines.json" | wc -l)
[ "$n" -gt 10 ] || fail "JSON holds only $n segments"

check_refused "missing model" mlsd_detect "$cli" --model "$out/none.onnx" --input "$data/images/building.jpg"
check_refused "not ONNX" mlsd_detect "$cli" --model "$out/lines.json" --input "$data/images/building.jpg"
check_refused "missing image" mlsd_detect "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$out/none.png"
check_refused "bad number" mlsd_detect "$cli" --model "$models/mlsd_320x320_tiny.onnx" --score abc
check_refused "bad score" mlsd_detect "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$data/images/building.jpg" --score 2
check_refused "unknown flag" mlsd_detect "$cli" --model "$models/mlsd_320x320_tiny.onnx" --frobnicate
check_refused "missing value" mlsd_detect "$cli" --model
check_refused "stray argument" mlsd_detect "$cli" --model "$models/mlsd_320x320_tiny.onnx" "$data/images/building.jpg"
check_refused "bad number, = form" mlsd_detect "$cli" --model="$models/mlsd_320x320_tiny.onnx" --topk=12abc

# cv::CommandLineParser's --key=value form gives what --key value gives.
"$cli" --model="$models/mlsd_320x320_tiny.onnx" --input="$data/images/building.jpg" --json="$out/eq.json" --score=0.10 \
  >/dev/null || fail "the --key=value form exited $?"
cmp -s "$out/lines.json" "$out/eq.json" || fail "the --key=value form gave another JSON"
"$cli" --help >"$out/help" || fail "--help exited $?"
for flag in --model --input --output --json --line-map --squares --preset --kernel --precision --jobs --shard --reduced-decode; do
  grep -q -- "$flag\b" "$out/help" || fail "--help does not list $flag"
done
echo "PASS: mlsd_detect wrote $n segments and refused bad input"
