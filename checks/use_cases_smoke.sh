#!/usr/bin/env bash
# Smoke tests of the use cases (squares mode, document scanning, ControlNet line maps, folders) on
# the shared images; each part names what failed.
#   use_cases_smoke.sh squares|scan|linemap|folder TOOL SAMPLE_CHECK MODELS_DIR DATA_DIR
set -u
what=$1; cli=$2; check=$3; models=${MLSD_MODELS_DIR:-$4}; data=${MLSD_TEST_DATA_PATH:-$5}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_512x512_large.onnx" "$models/mlsd_320x320_tiny.onnx" "$data/images" "$data/wireframe49/images"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
large=$models/mlsd_512x512_large.onnx

# A uniform grey 96 x 64 image (binary PGM): no line, no square.
blank() { { printf 'P5 96 64 255\n'; head -c $((96 * 64)) /dev/zero | tr '\0' '\200'; } >"$1"; }

case $what in
squares)
  "$cli" --model "$large" --input "$data/images/board.jpg" --squares --top-squares 3 \
         --output "$out/board.png" --json "$out/board.json" >"$out/log" || fail "mlsd_detect --squares exited $?"
  "$check" image "$out/board.png" 640 480 || fail "drawn image"
  grep -q '"squares": \[\[\[[0-9]*, [0-9]*\], \[' "$out/board.json" || fail "JSON lacks \"squares\""
  grep -q '"square_scores": \[-\?[0-9]' "$out/board.json" || fail "JSON lacks \"square_scores\""
  grep -q '"lines": \[\[' "$out/board.json" || fail "JSON lacks \"lines\""
  n=$(grep -o '\], \[\[' "$out/board.json" | wc -l)
  grep -q '^[0-9]* squares, the best with score' "$out/log" || fail "no squares summary: $(cat "$out/log")"
  blank "$out/blank.pgm"
  "$cli" --model "$large" --input "$out/blank.pgm" --squares --json "$out/blank.json" >/dev/null || fail "blank image: exit $?"
  grep -q '"squares": \[\], "square_scores": \[\]' "$out/blank.json" || fail "blank image has squares: $(cat "$out/blank.json")"
  echo "PASS: mlsd_detect --squares drew and listed the squares of board.jpg, none on a blank image"
  ;;
scan)
  "$cli" --model "$large" --input "$data/images/sudoku.png" --output "$out/scan.png" --corners "$out/c.png" \
         >"$out/log" || fail "mlsd_scan exited $?"
  read -r w h < <("$check" size "$out/scan.png") || fail "rectified image does not decode"
  # The sudoku grid (the official best square, ~440 x 490 px in the photo) rectified upright.
  [ "$w" -gt 400 ] && [ "$w" -lt 600 ] && [ "$h" -gt 400 ] && [ "$h" -lt 600 ] || fail "rectified size ${w}x${h}"
  "$check" image "$out/c.png" 558 563 || fail "corners image"
  "$cli" --model "$large" --input "$data/images/sudoku.png" --output "$out/fixed.png" --size 300x200 >/dev/null || fail "--size"
  "$check" image "$out/fixed.png" 300 200 || fail "--size 300x200 not honoured"
  blank "$out/blank.pgm"
  check_refused "no quadrilateral" mlsd_scan "$cli" --model "$large" --input "$out/blank.pgm" --output "$out/none.png"
  grep -q "no quadrilateral found" "$out/err" || fail "no-square message: $(cat "$out/err")"
  [ ! -e "$out/none.png" ] || fail "an output was written although no square was found"
  # Sheet music: the squares mode's best "square" is a thin strip with a negative score, no document.
  notes=/usr/share/doc/opencv-doc/examples/data/notes.png
  if [ -r "$notes" ]; then
    check_refused "no document" mlsd_scan "$cli" --model "$large" --input "$notes" --output "$out/notes.png"
    grep -q "no document" "$out/err" || fail "no-document message: $(cat "$out/err")"
    [ ! -e "$out/notes.png" ] || fail "an output was written for sheet music"
  fi
  check_refused "missing image" mlsd_scan "$cli" --model "$large" --input "$out/nothing.png" --output "$out/x.png"
  check_refused "bad size" mlsd_scan "$cli" --model "$large" --input "$data/images/sudoku.png" --output "$out/x.png" --size 3x
  echo "PASS: mlsd_scan rectified sudoku.png to ${w}x${h} and refused a blank image"
  ;;
linemap)
  "$cli" --model "$large" --input "$data/images/building.jpg" --preset controlnet --aspect \
         --line-map "$out/map.png" >/dev/null || fail "mlsd_detect --line-map exited $?"
  on=$("$check" linemap "$out/map.png" 868 600) || fail "line map"
  "$cli" --model "$large" --input "$data/images/home.jpg" --line-map "$out/home.png" >/dev/null || fail "default settings"
  "$check" linemap "$out/home.png" 512 384 >/dev/null || fail "line map of home.jpg"
  check_refused "line map without a file" mlsd_detect "$cli" --model "$large" --input "$data/images/home.jpg" --line-map
  check_refused "unknown preset" mlsd_detect "$cli" --model "$large" --preset nope
  echo "PASS: ControlNet line map of building.jpg ($on line pixels)"
  ;;
folder)
  # A folder tree: the shared images, 20 of the development set's in a subfolder, a corrupt
  # "image" and a text file.
  in=$out/in; mkdir -p "$in/wireframe"
  cp "$data"/images/* "$in/"
  ls "$data"/wireframe49/images | head -20 | while IFS= read -r f; do cp "$data/wireframe49/images/$f" "$in/wireframe/"; done
  echo "not an image" >"$in/corrupt.jpg"
  echo "notes" >"$in/notes.txt"
  total=$(( $(ls "$in" | grep -c '\.\(jpg\|png\)$') - 1 + $(ls "$in/wireframe" | wc -l) ))
  run() { "$cli" --model "$large" --input "$in" --threads 1 --line-map "$@"; }

  # Killed part-way, then resumed: every output complete, one JSON line per image.
  "$cli" --model "$large" --input "$in" --threads 1 --line-map --output "$out/o" --json-lines "$out/all.jsonl" \
         2>"$out/first.err" &
  pid=$!  # the tool itself (not a subshell), so that the kill stops it
  for _ in $(seq 1 600); do  # until a few images are done (at most 60 s: sanitizer builds are slow)
    [ -f "$out/all.jsonl" ] && [ "$(wc -l <"$out/all.jsonl")" -ge 3 ] && break
    sleep 0.1
  done
  kill -9 $pid; wait $pid 2>/dev/null
  before=$(wc -l <"$out/all.jsonl")
  [ "$before" -lt "$total" ] || fail "the first run finished before it was killed"
  # What a kill in the middle of a write leaves: a partial last line.
  printf '{"image": "wireframe/x.png", "width": 5' >>"$out/all.jsonl"
  run --output "$out/o" --json-lines "$out/all.jsonl" 2>"$out/resume.err" || fail "resumed run exited $?: $(tail -1 "$out/resume.err")"
  grep -q "already done" "$out/resume.err" || fail "resume did not report what was done"
  grep -q "partial last line" "$out/resume.err" || fail "the partial line was not reported"
  grep -q "cannot read image '.*corrupt.jpg'" "$out/resume.err" || fail "corrupt file not reported"
  grep -q "1 unreadable" "$out/resume.err" || fail "corrupt file not counted"
  lines=$(wc -l <"$out/all.jsonl")
  [ "$lines" -eq "$total" ] || fail "$lines JSON lines for $total images"
  [ "$(grep -c '^{"image": ".*", "width": [0-9]*, "height": [0-9]*, "lines": \[.*\], "scores": \[.*\]}$' "$out/all.jsonl")" -eq "$total" ] \
    || fail "a JSON line is not of the documented form"
  dups=$(grep -o '^{"image": "[^"]*"' "$out/all.jsonl" | sort | uniq -d | wc -l)
  [ "$dups" -eq 0 ] || fail "$dups images have more than one JSON line"
  [ -z "$(find "$out/o" -name '*.mlsd-partial')" ] || fail "temporary files left behind"
  n=0
  while IFS= read -r f; do
    "$check" image "$f" -1 -1 || fail "$f does not decode"
    n=$((n + 1))
  done < <(find "$out/o" -name '*.png')
  [ "$n" -eq $((2 * total)) ] || fail "$n output images for $total images (drawn + line map each)"
  # A third run has nothing to do but retry the corrupt file, and writes nothing.
  run --output "$out/o" --json-lines "$out/all.jsonl" 2>"$out/third.err" || fail "third run"
  grep -q "$total already done, 1 to do" "$out/third.err" || fail "third run: $(head -1 "$out/third.err")"
  [ "$(wc -l <"$out/all.jsonl")" -eq "$total" ] || fail "third run appended lines"

  # Shards 0/2 and 1/2 cover every image once.
  for i in 0 1; do
    "$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$in" --output "$out/s$i" --no-draw --jobs 2 \
           --shard $i/2 --json-lines "$out/s$i.jsonl" 2>/dev/null || fail "shard $i/2"
  done
  cat "$out/s0.jsonl" "$out/s1.jsonl" | grep -o '^{"image": "[^"]*"' | sort >"$out/shards"
  grep -o '^{"image": "[^"]*"' "$out/all.jsonl" | sort >"$out/whole"
  cmp -s "$out/shards" "$out/whole" || fail "shards 0/2 + 1/2 are not the whole folder once"
  [ "$(wc -l <"$out/s0.jsonl")" -gt 0 ] && [ "$(wc -l <"$out/s1.jsonl")" -gt 0 ] || fail "an empty shard"
  check_refused "bad shard" mlsd_detect "$cli" --model "$large" --input "$in" --output "$out/x" --shard 2/2
  check_refused "folder without --output" mlsd_detect "$cli" --model "$large" --input "$in"

  # --reduced-decode: 4000x3000 and 4001x3003 JPEGs are decoded at 1/8 for 320 tiny (both sides
  # >= 8 x 320); their JSON lines and line maps keep the full size, the drawn images are the decoded
  # ones, and the line maps (lines scaled back to the full image) light about as many pixels as
  # the full decode's.
  mkdir -p "$out/photos"
  "$check" photo "$out/photos/building.jpg" 4000 3000 "$data/images/building.jpg" || fail "making a photo"
  "$check" photo "$out/photos/board.jpg" 4001 3003 "$data/images/board.jpg" || fail "making a photo"
  tiny=$models/mlsd_320x320_tiny.onnx
  for mode in full reduced; do
    "$cli" --model "$tiny" --input "$out/photos" --output "$out/p_$mode" --line-map --json-lines "$out/p_$mode.jsonl" \
           $([ $mode = reduced ] && echo --reduced-decode) 2>/dev/null || fail "--input photos ($mode decode)"
    grep -q '^{"image": "building.jpg", "width": 4000, "height": 3000, "lines": \[\[' "$out/p_$mode.jsonl" &&
      grep -q '^{"image": "board.jpg", "width": 4001, "height": 3003, "lines": \[\[' "$out/p_$mode.jsonl" ||
      fail "$mode decode: JSON lines $(cut -c1-80 "$out/p_$mode.jsonl")"
    "$check" linemap "$out/p_$mode/building.jpg.linemap.png" 4000 3000 >"$out/p_$mode.on" || fail "$mode decode: line map"
    "$check" linemap "$out/p_$mode/board.jpg.linemap.png" 4001 3003 >>"$out/p_$mode.on" || fail "$mode decode: line map"
  done
  "$check" image "$out/p_reduced/building.jpg.segments.png" 500 375 && "$check" image "$out/p_reduced/board.jpg.segments.png" 501 376 ||
    fail "reduced decode: drawn images"
  "$check" image "$out/p_full/building.jpg.segments.png" 4000 3000 || fail "full decode: drawn image"
  while read -r a b; do
    [ $((2 * b)) -ge "$a" ] && [ "$b" -le $((2 * a)) ] || fail "reduced decode: line map of $b pixels against $a"
  done < <(paste "$out/p_full.on" "$out/p_reduced.on")
  check_refused "--reduced-decode on one image" mlsd_detect "$cli" --model "$tiny" --input "$out/photos/building.jpg" --reduced-decode
  echo "PASS: folder of $total images: killed after $before, resumed to one line each; shards cover it once; reduced decode"
  ;;
*) fail "unknown part $what" ;;
esac
