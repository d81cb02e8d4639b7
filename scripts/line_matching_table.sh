#!/usr/bin/env bash
# LBD line matching across a known homography (samples/line_matching.cpp: KeyLines, BinaryDescriptor,
# nearest-neighbour BinaryDescriptorMatcher, correct within 5 px) for the four M-LSD models at their
# defaults and line_descriptor's LSDDetector, on the development set (shared wireframe49), one pair
# per image, seed 0, one thread. Prints a Markdown table on stdout. Takes minutes:
#   scripts/line_matching_table.sh [BUILD_DIR] [MODELS_DIR] [DATA_DIR]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}; models=${2:-${MLSD_MODELS_DIR:-$repo/models}}
data=${3:-${MLSD_TEST_DATA_PATH:-$repo/../shared/testdata}}/wireframe49
cli="$build/samples/line_matching"
[ -x "$cli" ] || { echo "line_matching_table.sh: no $cli (built where OpenCV has line_descriptor)" >&2; exit 1; }

# row LABEL LINE: a table row from a total line
# "<detector>: pairs n keylines/image v matches/pair v correct/pair v precision v matching-score v".
row() {
  local _d _p pairs _k keylines _m matches _c correct _pr precision _s score
  read -r _d _p pairs _k keylines _m matches _c correct _pr precision _s score <<<"$2"
  printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$1" "$pairs" "$keylines" "$matches" "$correct" "$precision" "$score"
}

echo "| detector | pairs | keylines/image | matches/pair | correct/pair | precision | matching score |"
echo "|---|---|---|---|---|---|---|"
lsd=
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  out=$(OPENCV_FOR_THREADS_NUM=1 "$cli" --model "$models/mlsd_$key.onnx" --seed 0 "$data/images") ||
    { echo "line_matching_table.sh: line_matching failed for $key" >&2; exit 1; }
  row "M-LSD $key (default Params)" "$(grep '^M-LSD: ' <<<"$out")"
  # LSDDetector does not depend on the model: the same line every run.
  this=$(grep '^LSDDetector: ' <<<"$out")
  [ -z "$lsd" ] || [ "$lsd" = "$this" ] || { echo "line_matching_table.sh: LSDDetector differs between runs" >&2; exit 1; }
  lsd=$this
done
row "LSDDetector (line_descriptor, default LSDParam, 1 octave)" "$lsd"
