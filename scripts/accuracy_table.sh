#!/usr/bin/env bash
# Regenerates the tables of doc/accuracy.md with mlsd_eval on the development set (shared
# wireframe49): for the four models, the official decode (Params::official()) and the default
# (drop-in) decode at their own thresholds, the official decode at the default's thresholds, each
# default stage switched off (validation, merging, the refinement in the image), both decodes at the evaluation preset, the decode options; LSD and
# FLD through the same code. Every row: the operating point at the sAP^10 match rule (precision,
# recall, F), the near-duplicate rate, sAP^5/10/15 and FH-tol. Prints Markdown on stdout.
#   scripts/accuracy_table.sh [BUILD_DIR] [MODELS_DIR] [DATA_DIR]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$repo/build}; models=${2:-${MLSD_MODELS_DIR:-$repo/models}}
data=${3:-${MLSD_TEST_DATA_PATH:-$repo/../shared/testdata}}/wireframe49
eval_cli="$build/apps/mlsd_eval"

row() {  # label, then mlsd_eval arguments
  local label=$1; shift
  local out
  out=$("$eval_cli" --gt "$data/valid.json" "$@" 2>/dev/null | tail -4 | tr '\n' ' ')
  # out: "operating point (sAP10 rule): P p R r F f near duplicates: n of m (d%) FH-tol: F (at score >= T)
  #       sAP5: a sAP10: b sAP15: c"
  read -r _ _ _ _ _ p _ r _ f _ _ _ _ _ d _ fh _ _ _ _ _ s5 _ s10 _ s15 <<<"$out"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$label" "$p" "$r" "$f" "${d//[()]/}" "$s5" "$s10" "$s15" "$fh"
}

echo "| model, decode | P | R | F | near dup. | sAP5 | sAP10 | sAP15 | FH-tol |"
echo "|---|---|---|---|---|---|---|---|---|"
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  m=(--images "$data/images" --model "$models/mlsd_$key.onnx")
  row "$key official (its defaults)" "${m[@]}" --preset official
  row "$key official, length > 10 map px" "${m[@]}" --preset official --length-map 10
  row "$key default" "${m[@]}" --preset default
  row "$key default without validation" "${m[@]}" --preset default --validate off
  row "$key default without merging" "${m[@]}" --preset default --merge 0
  row "$key default without refinement" "${m[@]}" --preset default --refine-image off
  row "$key eval preset, official" "${m[@]}" --preset eval
  row "$key eval preset, validated and merged" "${m[@]}" --preset eval --validate on --fit on --merge 2
  row "$key official --refine" "${m[@]}" --preset official --refine
  row "$key official --aspect" "${m[@]}" --preset official --aspect
done
row "LSD (cv::createLineSegmentDetector, ADV, by NFA)" --images "$data/images" --method lsd
row "FLD (cv::ximgproc, by length)" --images "$data/images" --method fld
