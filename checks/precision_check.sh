#!/usr/bin/env bash
# A reduced Params::precision (int16: PRECISION_INT16, bf16: PRECISION_BF16, int8: PRECISION_INT8)
# against FP32 on the development set (shared wireframe49), evaluation preset: prints both rows
# of sAP5/10/15 and fails unless sAP10 is within 0.5 points. Exits 77 (CTest's skip) where this build or CPU lacks
# that precision (INT16 and INT8: AVX-512 VNNI; BF16: AMX-BF16).
#   precision_check.sh MLSD_EVAL MODELS_DIR DATA_DIR MODEL_KEY [int16|bf16|int8]
set -u
cli=$1; models=${MLSD_MODELS_DIR:-$2}; data=${MLSD_TEST_DATA_PATH:-$3}; key=$4; precision=${5:-int16}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_$key.onnx" "$data/wireframe49/valid.json"
# mlsd_eval's last line (sAP5/10/15), or its failure: its own exit status, not a pipe's.
run() {
  "$cli" --gt "$data/wireframe49/valid.json" --images "$data/wireframe49/images" \
         --model "$models/mlsd_$key.onnx" --preset eval --precision "$1" >"$tmp/out.txt" 2>"$tmp/err.txt" || return
  tail -1 "$tmp/out.txt"
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
if ! reduced=$(run "$precision"); then
  # The refusal names the missing feature (AVX-512 VNNI, AMX-BF16); anything else is a failure.
  grep -Eq "AVX-512 VNNI|AMX-BF16" "$tmp/err.txt" && { echo "SKIP: $precision is not available here: $(tail -1 "$tmp/err.txt")"; exit 77; }
  echo "FAIL: mlsd_eval ($precision): $(tail -1 "$tmp/err.txt")"; exit 1
fi
fp32=$(run fp32) || { echo "FAIL: mlsd_eval (fp32): $(tail -1 "$tmp/err.txt")"; exit 1; }
printf "[ precision ] %s %-6s %s\n" "$key" "fp32:" "$fp32" "$key" "$precision:" "$reduced"
read -r _ _ _ a _ <<<"$fp32"; read -r _ _ _ b _ <<<"$reduced"
awk -v a="$a" -v b="$b" -v p="$precision" 'BEGIN { d = a - b; if (d < 0) d = -d; printf "sAP10 fp32 %s, %s %s, difference %.2f (allowed 0.5)\n", a, p, b, d; exit !(d <= 0.5) }' ||
  { echo "FAIL: $precision sAP10 is more than 0.5 from fp32"; exit 1; }
echo "PASS"
