#!/usr/bin/env bash
# mlsd_eval on the development set (shared wireframe49) must reproduce the official pipeline's
# sAP figures (its README) within 0.3 points; saved predictions must evaluate to the same figures.
#   eval_check.sh MLSD_EVAL MODELS_DIR DATA_DIR MODEL_KEY PRESET SAP5 SAP10 SAP15
set -u
cli=$1; models=${MLSD_MODELS_DIR:-$2}; data=${MLSD_TEST_DATA_PATH:-$3}; key=$4; preset=$5
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_$key.onnx" "$data/wireframe49/valid.json"
expected=("$6" "$7" "$8")
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
set -o pipefail
"$cli" --gt "$data/wireframe49/valid.json" --images "$data/wireframe49/images" \
       --model "$models/mlsd_$key.onnx" --preset "$preset" --predictions-out "$out/pred.json" >"$out/run.txt" 2>"$out/err.txt" ||
  { echo "FAIL: mlsd_eval exited $?: $(tail -1 "$out/err.txt")"; exit 1; }
last=$(tail -1 "$out/run.txt")
echo "$key $preset: $(tail -2 "$out/run.txt" | head -1) | $last | official: sAP5 ${expected[0]} sAP10 ${expected[1]} sAP15 ${expected[2]}"
read -r _ s5 _ s10 _ s15 <<<"$last"
got=("$s5" "$s10" "$s15")
for i in 0 1 2; do
  awk -v a="${got[$i]}" -v b="${expected[$i]}" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.3) }' ||
    { echo "FAIL: figure $i is ${got[$i]}, official ${expected[$i]} (tolerance 0.3)"; exit 1; }
done
again=$("$cli" --gt "$data/wireframe49/valid.json" --predictions "$out/pred.json" 2>/dev/null | tail -1)
[ "$again" = "$last" ] || { echo "FAIL: saved predictions give '$again', not '$last'"; exit 1; }
echo "PASS"
