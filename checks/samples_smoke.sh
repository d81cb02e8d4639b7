#!/usr/bin/env bash
# compare_lsd and the samples on the shared images: each exits 0 and writes non-empty, decodable
# images of the right size; compare_lsd's table has one row per method.
#   samples_smoke.sh compare|side_by_side|video PROGRAM SAMPLE_CHECK MODELS_DIR DATA_DIR
set -u
what=$1; cli=$2; check=$3; models=${MLSD_MODELS_DIR:-$4}; data=${MLSD_TEST_DATA_PATH:-$5}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$models/mlsd_512x512_tiny.onnx" "$data/images"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT

case $what in
compare)
  "$cli" --models "$models/mlsd_320x320_tiny.onnx,$models/mlsd_512x512_tiny.onnx" --input "$data/images" \
         --output "$out" --runs 1 2>"$out/err" || fail "compare_lsd exited $?: $(tail -1 "$out/err")"
  methods=$(( 2 + 1 + $(grep -c '^| FLD ' "$out/summary.md") ))
  n=0
  for img in "$data"/images/*; do
    name=$(basename "${img%.*}")
    png="$out/${name}_compare.png"
    [ -s "$png" ] || fail "no $png"
    # One panel per method, side by side: the image at height 360 (at least 260 wide) under a
    # 30 px label bar.
    read -r w h < <("$check" size "$img") || fail "cannot read $img"
    panel=$(awk -v w="$w" -v h="$h" 'BEGIN { p = int(w * 360 / h + 0.5); print (p < 260 ? 260 : p) }')
    "$check" image "$png" $((panel * methods)) 390 || fail "$png has the wrong size"
    n=$((n + 1))
  done
  [ "$n" -eq 5 ] || fail "expected 5 comparison images, found $n"
  rows=$(grep -c '^| ' "$out/summary.md")
  # header row + one per method
  [ "$rows" -eq $((methods + 1)) ] || fail "summary.md has $rows table rows for $methods methods"
  grep -q '^| M-LSD tiny 320 | ' "$out/summary.md" || fail "no row for M-LSD tiny 320"
  grep -q '^| LSD | ' "$out/summary.md" || fail "no row for LSD"
  echo "PASS: compare_lsd wrote $n comparison images and a $methods-method table"
  ;;
side_by_side)
  # OpenCV's --key=value form (the others use --key value), the image as the positional argument.
  "$cli" --model="$models/mlsd_320x320_tiny.onnx" --output="$out/sbs.png" "$data/images/building.jpg" >"$out/log" 2>&1 ||
    fail "lsd_side_by_side exited $?: $(tail -1 "$out/log")"
  "$check" image "$out/sbs.png" $((868 * 2)) 600 || fail "sbs.png is not the two 868x600 panels"
  grep -q '^M-LSD: [1-9][0-9]* segments$' "$out/log" || fail "no M-LSD count: $(cat "$out/log")"
  grep -q '^LSD: [1-9][0-9]* segments$' "$out/log" || fail "no LSD count: $(cat "$out/log")"
  "$cli" --model="$out/none.onnx" --output="$out/x.png" "$data/images/building.jpg" >/dev/null 2>&1 && fail "a missing model: exit 0"
  [ -e "$out/x.png" ] && fail "a missing model: an image was written"
  echo "PASS: lsd_side_by_side drew both detectors ($(tr '\n' ' ' <"$out/log"))"
  ;;
video)
  "$check" sequence "$out" 320 240 "$data"/images/* || fail "could not make the frame sequence"
  "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$out/seq_%02d.png" --output "$out/annotated.avi" \
         >"$out/log" 2>&1 || fail "mlsd_video exited $?: $(tail -1 "$out/log")"
  grep -q '^average_fps: [0-9.]*$' "$out/log" || fail "no average FPS line"
  [ "$(grep -c '^frame ' "$out/log")" -eq 5 ] || fail "expected 5 per-frame lines"
  "$check" video "$out/annotated.avi" 320 240 5 || fail "annotated.avi is not 5 frames of 320x240"
  "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$out/seq_%02d.png" --output "$out/out_%02d.png" \
         >/dev/null 2>&1 || fail "mlsd_video (frames) exited $?"
  for i in 00 01 02 03 04; do "$check" image "$out/out_$i.png" 320 240 || fail "frame $i"; done
  echo "PASS: mlsd_video annotated 5 frames as video and as images ($(tail -1 "$out/log"))"
  ;;
esac
