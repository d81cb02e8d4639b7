#!/usr/bin/env bash
# Regenerates the table of doc/accuracy.md: mlsd_eval on the development set (shared
# wireframe49) for the four models at display and evaluation settings, each decode option on
# and off, and LSD / FLD through the same code. Prints Markdown rows on stdout.
#   scripts/accuracy_table.sh [BUILD_DIR] [MODELS_DIR] [DATA_DIR]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}; models=${2:-${MLSD_MODELS_DIR:-$repo/models}}
data=${3:-${MLSD_TEST_DATA_PATH:-$repo/../shared/testdata}}/wireframe49
eval_cli="$build/samples/mlsd_eval"

row() {  # label, then mlsd_eval arguments
  local label=$1; shift
  local t0 t1 out
  t0=$(date +%s.%N)
  out=$("$eval_cli" --gt "$data/valid.json" "$@" 2>/dev/null | tail -2 | tr '\n' ' ')
  t1=$(date +%s.%N)
  # out: "FH-tol: F (at score >= T) sAP5: a sAP10: b sAP15: c"
  read -r _ fh _ _ _ _ _ s5 _ s10 _ s15 <<<"$out"
  printf '| %s | %s | %s | %s | %s | %s |\n' "$label" "$s5" "$s10" "$s15" "$fh" \
    "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')"
}

echo "| model, settings, decode | sAP5 | sAP10 | sAP15 | FH-tol | eval s |"
echo "|---|---|---|---|---|---|"
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  for preset in display eval; do
    m=(--images "$data/images" --model "$models/mlsd_$key.onnx" --preset "$preset")
    row "$key $preset official" "${m[@]}"
    row "$key $preset --refine" "${m[@]}" --refine
    row "$key $preset --merge 4" "${m[@]}" --merge 4
    row "$key $preset --aspect" "${m[@]}" --aspect
  done
done
row "LSD (cv::createLineSegmentDetector, ADV, by NFA)" --images "$data/images" --method lsd
row "FLD (cv::ximgproc, by length)" --images "$data/images" --method fld
