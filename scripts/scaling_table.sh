#!/usr/bin/env bash
# How cost grows: detect() median time and peak RSS per model against the network input size
# (320 ... 1024, Params::inputSize) on building.jpg, and against the image size at the model's
# own input size. Each row is its own mlsd_detect process, so peak RSS is that configuration's.
#   scripts/scaling_table.sh [THREADS] [RUNS]         (after scripts/setup.sh)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
threads=${1:-2}; runs=${2:-10}
build=${BUILD_DIR:-build}; models=${MLSD_MODELS_DIR:-$repo/models}
img=/usr/share/doc/opencv-doc/examples/data/building.jpg
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

measure() {  # prints "median_ms peak_MiB segments"
  /usr/bin/time -f "%M" -o "$tmp/rss" "$build/apps/mlsd_detect" "$@" --repeat "$runs" --threads "$threads" >"$tmp/out"
  awk -v rss="$(cat "$tmp/rss")" '/segments in/ { seg = $1 } /^median_ms:/ { ms = $2 } END { printf "%.1f %.0f %d\n", ms, rss / 1024, seg }' "$tmp/out"
}

echo "Network input size (building.jpg 868x600), $threads threads, median of $runs:"
echo
echo "| model | input | detect() ms | peak RSS MiB | segments |"
echo "|---|---|---|---|---|"
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  for s in 320 512 640 800 1024; do
    read -r ms rss seg < <(measure --model "$models/mlsd_$key.onnx" --input "$img" --size "$s")
    echo "| $key | ${s}x$s | $ms | $rss | $seg |"
  done
done
echo
echo "Image size at the model's own input size (building.jpg resized), $threads threads:"
echo
echo "| model | image | detect() ms | peak RSS MiB |"
echo "|---|---|---|---|"
for w in 434 868 1736 3472; do
  h=$((w * 600 / 868))
  "$build/checks/sample_check" sequence "$tmp" "$w" "$h" "$img"
  for key in 320x320_tiny 512x512_large; do
    read -r ms rss seg < <(measure --model "$models/mlsd_$key.onnx" --input "$tmp/seq_00.png")
    echo "| $key | ${w}x$h | $ms | $rss |"
  done
done
