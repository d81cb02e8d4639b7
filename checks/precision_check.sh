#!/usr/bin/env bash
# Params::precision = PRECISION_INT16 against FP32 on the development set (shared wireframe49),
# evaluation preset: prints both rows of sAP5/10/15 and fails unless sAP10 is within 0.5 points.
# Exits 77 (CTest's skip) where this build or CPU has no INT16 (AVX-512 VNNI).
#   precision_check.sh MLSD_EVAL MODELS_DIR DATA_DIR MODEL_KEY
set -u
cli=$1; models=${MLSD_MODELS_DIR:-$2}; data=${MLSD_TEST_DATA_PATH:-$3}; key=$4
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_$key.onnx" "$data/wireframe49/valid.json"
run() {
  "$cli" --gt "$data/wireframe49/valid.json" --images "$data/wireframe49/images" \
         --model "$models/mlsd_$key.onnx" --preset eval --precision "$1" 2>"$tmp/err.txt" | tail -1
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fp32=$(run fp32) || { echo "FAIL: mlsd_eval (fp32): $(tail -1 "$tmp/err.txt")"; exit 1; }
if ! int16=$(run int16); then
  grep -q "AVX-512 VNNI" "$tmp/err.txt" && { echo "SKIP: $(tail -1 "$tmp/err.txt")"; exit 77; }
  echo "FAIL: mlsd_eval (int16): $(tail -1 "$tmp/err.txt")"; exit 1
fi
echo "[ precision ] $key fp32:  $fp32"
echo "[ precision ] $key int16: $int16"
read -r _ _ _ a _ <<<"$fp32"; read -r _ _ _ b _ <<<"$int16"
awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; printf "sAP10 fp32 %s, int16 %s, difference %.2f (allowed 0.5)\n", a, b, d; exit !(d <= 0.5) }' ||
  { echo "FAIL: int16 sAP10 is more than 0.5 from fp32"; exit 1; }
echo "PASS"
