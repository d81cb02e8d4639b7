#!/usr/bin/env bash
# Peak memory of one mlsd_detect run (read building.jpg, load the model, detect, draw), as
# /usr/bin/time -f %M reports it, per model and precision; the first row is the program alone
# (--help: the shared libraries it loads, Debian's OpenCV with imgcodecs' dependencies).
#   scripts/memory_table.sh [PRECISIONS]       (after scripts/setup.sh; default "fp32 int16 int8")
# A precision this CPU lacks prints "refused" in its column.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
precisions=${1:-fp32 int16 int8}
build=${BUILD_DIR:-build}; models=${MLSD_MODELS_DIR:-$repo/models}
img=/usr/share/doc/opencv-doc/examples/data/building.jpg
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

rss() {  # peak RSS in MiB of one run, or "refused"
  if /usr/bin/time -f "%M" -o "$tmp/rss" "$build/apps/mlsd_detect" "$@" >/dev/null 2>&1; then
    echo $(( $(tail -1 "$tmp/rss") / 1024 ))
  else
    echo refused
  fi
}

echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1)"
echo
printf "| model |"; for p in $precisions; do printf " %s MiB |" "$p"; done; echo
printf "|---|"; for p in $precisions; do printf -- "---|"; done; echo
libraries=$(rss --help)
printf "| mlsd_detect --help (the libraries alone) |"; for p in $precisions; do printf " %s |" "$libraries"; done; echo
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  printf "| %s |" "$key"
  for p in $precisions; do
    printf " %s |" "$(rss --model "$models/mlsd_$key.onnx" --input "$img" --precision "$p" --output "$tmp/out.png")"
  done
  echo
done
