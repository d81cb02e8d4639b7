#!/usr/bin/env bash
# Folder-mode throughput of mlsd_detect (images/s, whole run: loading, decoding the image files,
# detection, drawing, PNG encoding and the JSON line), on a folder of the shared images: the five
# photos and the 49 development-set images. Prints a Markdown table for doc/performance.md.
#   scripts/folder_throughput.sh [ROUNDS]      (after scripts/setup.sh; default 3 rounds, median)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
rounds=${1:-3}
cli=${BUILD_DIR:-build}/apps/mlsd_detect
models=${MLSD_MODELS_DIR:-models}
data=${MLSD_TEST_DATA_PATH:-../shared/testdata}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/in"
cp "$data"/images/* "$data"/wireframe49/images/* "$tmp/in/"
n=$(ls "$tmp/in" | wc -l)

rate() {  # model jobs -> images/s of one fresh run (the tool's own figure, its last progress line)
  rm -rf "$tmp/out" "$tmp/l.jsonl"
  "$cli" --model "$models/$1" --input "$tmp/in" --output "$tmp/out" --jobs "$2" --json-lines "$tmp/l.jsonl" \
         --line-map 2>&1 >/dev/null | grep -o '[0-9.]* images/s' | tail -1 | cut -d' ' -f1
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

echo "$n images ($(nproc) cores), drawn PNG + line map + JSON line per image, median of $rounds runs"
echo
echo "| model | --jobs 1 (images/s) | --jobs 2 (images/s) | ratio |"
echo "|---|---|---|---|"
for m in mlsd_320x320_tiny.onnx mlsd_512x512_large.onnx; do
  one=(); two=()
  for _ in $(seq "$rounds"); do  # alternated, so that drift on a shared machine hits both alike
    one+=("$(rate "$m" 1)"); two+=("$(rate "$m" 2)")
  done
  a=$(printf '%s\n' "${one[@]}" | median); b=$(printf '%s\n' "${two[@]}" | median)
  echo "| ${m%.onnx} | $a | $b | $(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.2f", b / a }') |"
done
