#!/usr/bin/env bash
# Repeatability and localisation of LSD, FLD and the four M-LSD models under random homographies
# (mlsd_eval --repeatability, SOLD2 and DeepLSD's protocol: apps/mlsd_eval/repeatability.hpp) on
# the development set (shared wireframe49), two homographies per image, seed 0, one thread; each
# model at the defaults, with the refinement in the image switched off (--refine-image off: the
# decode before it), and for two models the official output.
# Prints a Markdown table on stdout. Takes minutes (the large models at 512 the most):
#   scripts/repeatability_table.sh [BUILD_DIR] [MODELS_DIR] [DATA_DIR]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}; models=${2:-${MLSD_MODELS_DIR:-$repo/models}}
data=${3:-${MLSD_TEST_DATA_PATH:-$repo/../shared/testdata}}/wireframe49
eval_cli="$build/apps/mlsd_eval"

row() {  # label, then mlsd_eval arguments
  local label=$1; shift
  local out
  out=$("$eval_cli" --repeatability --images "$data/images" --pairs 2 "$@" 2>/dev/null | tail -1) ||
    { echo "repeatability_table.sh: mlsd_eval failed for '$label'" >&2; exit 1; }
  # out: "repeatability: pairs n lines/image v Rep-3 v Rep-5 v Loc-5-struct v Loc-5-orth v Rep-5-orth v shift-Rep-5 v shift-Rep-5-orth v"
  read -r _ _ _ _ lines _ r3 _ r5 _ ls _ lo _ r5o _ shift _ shifto <<<"$out"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$label" "$r3" "$r5" "$ls" "$lo" "$r5o" "$shift" "$shifto" "$lines"
}

echo "| detector | Rep-3 | Rep-5 | Loc-5 structural (px) | Loc-5 orthogonal (px) | Rep-5 orth | shift Rep-5 | shift Rep-5 orth | lines/image |"
echo "|---|---|---|---|---|---|---|---|---|"
row "LSD (cv::createLineSegmentDetector defaults)" --method lsd
row "LSD, segments >= 20 px" --method lsd --min-length 20
row "FLD (cv::ximgproc defaults)" --method fld
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  row "M-LSD $key default" --model "$models/mlsd_$key.onnx"
  row "M-LSD $key default, refinement off" --model "$models/mlsd_$key.onnx" --refine-image off
  case $key in
    320x320_tiny|512x512_large) row "M-LSD $key official" --model "$models/mlsd_$key.onnx" --preset official ;;
  esac
done
