#!/usr/bin/env bash
# Regenerates every picture under doc/images and the model table of doc/tutorial.md, with the
# samples themselves (after scripts/setup.sh). Each command is also printed next to its picture.
#   scripts/make_doc_images.sh [BUILD_DIR]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
a=${1:-build}/apps
m=${MLSD_MODELS_DIR:-models}
img=/usr/share/doc/opencv-doc/examples/data
out=doc/images
mkdir -p "$out"

# Each command and the last line it prints (the tools: what they found).
run() { echo "+ $*"; "$@" | tail -n 1; }

# README: the classic LSD demo image, two M-LSD models next to LSD and FLD. Its labels carry no
# time: a picture is made whenever the docs change, on a machine that may be busy
# (doc/performance.md has timings from quiet runs).
run "$a/compare_lsd" --models "$m/mlsd_320x320_tiny.onnx,$m/mlsd_512x512_large.onnx" --input "$img/building.jpg" \
    --output "$out" --panel-height 240 --ext jpg --runs 1 --official --no-times
rm -f "$out/summary.md"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --output "$out/building_mlsd_512_large.jpg"

# Tutorial: one knob at a time on home.jpg with 512 large.
h="$img/home.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --output "$out/home_default.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --preset official --output "$out/home_official.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --score 0.05 --output "$out/home_score_0.05.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --score 0.3 --output "$out/home_score_0.3.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --length-map 5 --output "$out/home_length_5.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --length-map 40 --output "$out/home_length_40.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$h" --topk 20 --output "$out/home_topk_20.jpg"

# Tutorial: the use cases (squares mode, document scanning, ControlNet line maps, folders).
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$img/board.jpg" --squares --top-squares 3 \
    --output "$out/board_squares.jpg"
run "$a/mlsd_scan" --model "$m/mlsd_512x512_large.onnx" --input "$img/sudoku.png" --output "$out/sudoku_scan.jpg" \
    --corners "$out/sudoku_corners.jpg"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$img/building.jpg" --preset controlnet --aspect \
    --line-map "$out/building_line_map.png"
folder=$(mktemp -d)
mkdir -p "$folder/in"; cp "$img/home.jpg" "$img/building.jpg" "$img/board.jpg" "$folder/in/"
run "$a/mlsd_detect" --model "$m/mlsd_512x512_large.onnx" --input "$folder/in" --output "$folder/out" --jobs 2 \
    --line-map --no-draw --json-lines "$folder/lines.jsonl" --preset controlnet --aspect
cp "$folder/out/home.jpg.linemap.png" "$out/folder_home_line_map.png"
rm -rf "$folder"

# Tutorial: choosing a model (speed and segment counts on the shared images).
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
run "$a/compare_lsd" --models "$m/mlsd_320x320_tiny.onnx,$m/mlsd_320x320_large.onnx,$m/mlsd_512x512_tiny.onnx,$m/mlsd_512x512_large.onnx" \
    --input "${MLSD_TEST_DATA_PATH:-../shared/testdata}/images" --output "$tmp" --runs 5
cat "$tmp/summary.md"
ls -l "$out"
