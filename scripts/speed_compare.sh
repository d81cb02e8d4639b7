#!/usr/bin/env bash
# Side-by-side speed: our detect() against ONNX Runtime running the unmodified official ONNX at
# the same thread count, with classical LSD and FLD on the same image, in one run.
#   scripts/speed_compare.sh [THREADS] [RUNS] [IMAGE]      (after scripts/setup.sh)
# ONNX Runtime comes from npm (onnxruntime-node@1.30.0, installed with --ignore-scripts: its
# install script fetches CUDA parts and fails offline; the CPU library ships in the package) into
# .cache/ort, outside git. Prints a Markdown table of medians and ratios.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
threads=${1:-2}; runs=${2:-15}; image=${3:-/usr/share/doc/opencv-doc/examples/data/building.jpg}
build=${BUILD_DIR:-build}; models=${MLSD_MODELS_DIR:-$repo/models}
ort_dir=$repo/.cache/ort
if [ ! -d "$ort_dir/node_modules/onnxruntime-node" ]; then
  mkdir -p "$ort_dir"
  (cd "$ort_dir" && npm install --silent --ignore-scripts --no-audit --no-fund onnxruntime-node@1.30.0 >/dev/null)
fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
MLSD_MODELS_DIR=$models "$build/tools/mlsd_speed" --threads "$threads" --runs "$runs" --image "$image" \
  --dump-dir "$tmp" >"$tmp/ours.txt"
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  s=${key%%x*}
  NODE_PATH=$ort_dir/node_modules node scripts/ort_bench.js "$models/mlsd_$key.onnx" "$tmp/input_$s.bin" "$threads" "$runs" |
    sed "s/^/$key /" >>"$tmp/ort.txt"
done
awk -v threads="$threads" -v runs="$runs" -v image="$image" '
  FNR == NR { ort[$1] = $3; next }
  $1 == "peak_gflops" { peak = $3 }
  $1 == "kernel" { kernel = $2 }
  $1 == "model" { n++; key[n] = $2; det[n] = $3; pre[n] = $4; net[n] = $5; dec[n] = $6; gf[n] = $7; seg[n] = $8; stock[n] = $9 }
  $1 == "layer" { layers[$2] = layers[$2] sprintf("%s %.1f ms; ", $4, $3) }
  $1 == "lsd" { lsd = $2 } $1 == "fld" { fld = $2 }
  $1 == "aspect" { na++; ak[na] = $2; ain[na] = $3; asq[na] = $4; aar[na] = $5; an1[na] = $6; an2[na] = $7; af[na] = $8 }
  END {
    printf "Image %s, %d threads, median of %d runs; FMA peak measured %.0f GFLOP/s; fast convolution kernel: %s.\n\n", image, threads, runs, peak, kernel
    print "| model | GFLOP | ours detect() ms | pre / net / decode ms | stock cv::dnn net ms | ONNX Runtime ms | ours/ORT (detect) | ours/ORT (network) | ours GFLOP/s (% peak) | ORT GFLOP/s (% peak) |"
    print "|---|---|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= n; i++) {
      k = key[i]; o = ort[k]
      printf "| %s | %.1f | %.1f | %.1f / %.1f / %.2f | %.1f | %.1f | %.2f | %.2f | %.0f (%.0f%%) | %.0f (%.0f%%) |\n", k, gf[i], det[i], pre[i], net[i], dec[i], stock[i], o, det[i] / o, net[i] / o, gf[i] / net[i] * 1000, 100 * gf[i] / net[i] * 1000 / peak, gf[i] / o * 1000, 100 * gf[i] / o * 1000 / peak
    }
    printf "\nClassical, same image: LSD %.1f ms, FLD %.1f ms.\n\nCostliest layers (ours):\n", lsd, fld
    for (i = 1; i <= n; i++) printf "- %s: %s\n", key[i], layers[key[i]]
    print "\nAspect-ratio input (Params::keepAspectRatio) against the square input, same image:\n"
    print "| model | input | square ms | aspect ms | speed-up | square segments | aspect segments | square segments found again (4 px) |"
    print "|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= na; i++) printf "| %s | %s | %.1f | %.1f | %.2fx | %d | %d | %.0f%% |\n", ak[i], ain[i], asq[i], aar[i], asq[i] / aar[i], an1[i], an2[i], 100 * af[i] / an1[i]
  }' "$tmp/ort.txt" "$tmp/ours.txt"
