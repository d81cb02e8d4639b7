#!/usr/bin/env bash
# Images with no segment (flat gray, black, 1x1) and noise through every tool and sample as a
# user runs them: each exits 0 and writes every output (drawn images, JSON, line maps), and folder
# mode with drawing processes the whole folder. mlsd_scan, which exists to find a document, exits
# 1 with its one-line "no quadrilateral found" and writes nothing.
#   no_segment_smoke.sh BUILD_DIR SAMPLE_CHECK MODELS_DIR
set -u
build=$1; check=$2; models=${MLSD_MODELS_DIR:-$3}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$models/mlsd_512x512_large.onnx"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
tiny=$models/mlsd_320x320_tiny.onnx; large=$models/mlsd_512x512_large.onnx
mkdir -p "$out/in/sub"
# Binary PGM / PPM: flat gray, black, one pixel, uniform noise.
image() {  # image FILE MAGIC W H BYTES_SOURCE
  { printf 'P%s\n%d %d\n255\n' "$2" "$3" "$4"; "${@:5}"; } >"$1"
}
image "$out/in/flat.pgm" 5 640 480 bash -c 'head -c $((640 * 480)) /dev/zero | tr "\0" "\200"'
image "$out/in/black.ppm" 6 640 480 head -c $((640 * 480 * 3)) /dev/zero
image "$out/in/one.ppm" 6 1 1 printf '\012\310\036'
image "$out/in/sub/noise.ppm" 6 640 480 head -c $((640 * 480 * 3)) /dev/urandom
# Folder mode reads what photographs come as: the same images as PNG.
png() {  # png SRC W H DEST
  mkdir -p "$out/png" && "$check" sequence "$out/png" "$2" "$3" "$1" && mv "$out/png/seq_00.png" "$4"
}
mkdir -p "$out/folder_in/sub"
png "$out/in/flat.pgm" 640 480 "$out/folder_in/flat.png" && png "$out/in/black.ppm" 640 480 "$out/folder_in/black.png" &&
  png "$out/in/one.ppm" 1 1 "$out/folder_in/one.png" && png "$out/in/sub/noise.ppm" 640 480 "$out/folder_in/sub/noise.png" ||
  fail "could not write the PNG copies"
images=(flat.pgm black.ppm one.ppm sub/noise.ppm)
pngs=(flat.png black.png one.png sub/noise.png)

detect=$build/apps/mlsd_detect
for m in "$tiny" "$large"; do
  for f in "${images[@]}"; do
    n=$(basename "$f"); n=${n%.*}
    "$detect" --model "$m" --input "$out/in/$f" --output "$out/$n.png" --json "$out/$n.json" --line-map "$out/$n.map.png" \
              --squares >"$out/log" 2>&1 || { rc=$?; fail "mlsd_detect on $f ($(basename "$m")) exited $rc: $(tail -1 "$out/log")"; }
    for o in "$n.png" "$n.json" "$n.map.png"; do [ -s "$out/$o" ] || fail "mlsd_detect on $f wrote no $o"; done
    grep -q '"lines": \[' "$out/$n.json" || fail "$n.json has no lines array: $(head -c 200 "$out/$n.json")"
    rm -f "$out/$n.png" "$out/$n.json" "$out/$n.map.png"
  done
done
# Folder mode with drawing, line maps and JSON lines: every image, none stops the run.
"$detect" --model "$tiny" --input "$out/folder_in" --output "$out/folder" --line-map --json-lines "$out/folder.jsonl" --squares \
          --jobs 2 >/dev/null 2>"$out/log" || { rc=$?; fail "folder mode exited $rc: $(tail -1 "$out/log")"; }
for f in "${pngs[@]}"; do
  for o in "$f.segments.png" "$f.linemap.png"; do [ -s "$out/folder/$o" ] || fail "folder mode wrote no $o"; done
done
[ "$(grep -c '^{"image": ' "$out/folder.jsonl")" -eq ${#pngs[@]} ] || fail "folder.jsonl has not one line per image: $(cat "$out/folder.jsonl")"
grep -q "done: ${#pngs[@]} processed" "$out/log" || fail "folder mode summary: $(tail -1 "$out/log")"
# compare_lsd over the folder, the samples on each image.
"$build/apps/compare_lsd" --models "$tiny" --input "$out/folder_in" --output "$out/compare" --runs 1 >/dev/null 2>"$out/log" ||
  { rc=$?; fail "compare_lsd exited $rc: $(tail -1 "$out/log")"; }
[ -s "$out/compare/summary.md" ] || fail "compare_lsd wrote no summary.md"
if [ -x "$build/samples/lsd_side_by_side" ]; then
  for f in "${images[@]}"; do
    "$build/samples/lsd_side_by_side" --model="$tiny" --output="$out/sbs.png" "$out/in/$f" >"$out/log" 2>&1 ||
      { rc=$?; fail "lsd_side_by_side on $f exited $rc: $(tail -1 "$out/log")"; }
    [ -s "$out/sbs.png" ] || fail "lsd_side_by_side on $f wrote nothing"; rm -f "$out/sbs.png"
  done
fi
if [ -x "$build/samples/mlsd_video" ]; then
  mkdir -p "$out/seq"; "$check" sequence "$out/seq" 320 240 "$out/in/flat.pgm" "$out/in/black.ppm" "$out/in/sub/noise.ppm" ||
    fail "could not make the frame sequence"
  "$build/samples/mlsd_video" --model "$tiny" --input "$out/seq/seq_%02d.png" --output "$out/seq/out_%02d.png" \
    >"$out/log" 2>&1 || { rc=$?; fail "mlsd_video exited $rc: $(tail -1 "$out/log")"; }
  for i in 00 01 02; do [ -s "$out/seq/out_$i.png" ] || fail "mlsd_video wrote no frame $i"; done
fi
rc=0; "$build/apps/mlsd_scan" --model "$large" --input "$out/in/flat.pgm" --output "$out/scan.png" >/dev/null 2>"$out/log" || rc=$?
[ "$rc" -eq 1 ] || fail "mlsd_scan on a flat image exited $rc, not 1: $(cat "$out/log")"
[ "$(wc -l <"$out/log")" -eq 1 ] && grep -q "no quadrilateral found" "$out/log" || fail "mlsd_scan's message: $(cat "$out/log")"
[ ! -e "$out/scan.png" ] || fail "mlsd_scan wrote an output for a flat image"
echo "PASS: flat, black, 1x1 and noise images through mlsd_detect (one image and folder mode), compare_lsd, the samples; mlsd_scan refused"
