#!/usr/bin/env bash
# Side-by-side speed: our detect() against ONNX Runtime running the unmodified official ONNX at
# the same thread count, with classical LSD and FLD on the same image, in one run; a row per model
# and precision (Params::precision: fp32, int16 and int8 where the CPU has AVX-512 VNNI, bf16
# where it has AMX-BF16), ORT in FP32.
#   scripts/speed_compare.sh [THREADS] [RUNS] [IMAGE]      (after scripts/setup.sh)
#   scripts/speed_compare.sh 2 15; scripts/speed_compare.sh 1 9   (doc/performance.md's two tables)
#   scripts/speed_compare.sh --versions [THREADS] [RUNS] [IMAGE]
# --versions: per OpenCV version (build/ against the system OpenCV, build-4.10/ from
# scripts/opencv_build.sh 4.10, or the build folders in $VERSION_BUILDS), the network with our
# fast convolution layers against the same network on that version's stock layers, whole and per
# layer shape (each routed convolution against the stock layers doing the same work, both from
# cv::dnn's per-layer profile in one process), no ONNX Runtime.
# ONNX Runtime comes from npm (onnxruntime-node@1.30.0, installed with --ignore-scripts: its
# install script fetches CUDA parts and fails offline; the CPU library ships in the package) into
# .cache/ort, outside git. Prints a Markdown table of medians and ratios.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
versions=0
[ "${1:-}" = "--versions" ] && { versions=1; shift; }
threads=${1:-2}; runs=${2:-15}; image=${3:-/usr/share/doc/opencv-doc/examples/data/building.jpg}
build=${BUILD_DIR:-build}; models=${MLSD_MODELS_DIR:-$repo/models}

if [ "$versions" = 1 ]; then
  for b in ${VERSION_BUILDS:-build build-4.10}; do
    [ -x "$b/tools/mlsd_speed" ] || { echo "speed_compare: $b/tools/mlsd_speed is not built; skipped" >&2; continue; }
    MLSD_MODELS_DIR=$models "$b/tools/mlsd_speed" --threads "$threads" --runs "$runs" --image "$image" \
      --profile 0 --per-layer 1 | sed "s|^|$b |"
  done | awk -v threads="$threads" -v runs="$runs" '
    $2 == "opencv" { nb++; build[nb] = $1; ver[$1] = $3 }
    $2 == "model" { nm[$1]++; m = $1 SUBSEP nm[$1]; mk[m] = $3; ours[m] = $6; stock[m] = $10 }
    $2 == "conv" {
      # Shape class: kernel, channels in -> out, output size; summed over the layers of that class.
      c = sprintf("%s %dx%d %d->%d at %dx%d", $3, $5, $5, $6, $7, $8, $9)
      if (!(c in seen)) { seen[c] = 1; nc++; cls[nc] = c }
      co[c, $1] += $10; cs[c, $1] += $11; cn[c, $1]++
    }
    END {
      printf "Network only, %d threads, median of %d runs; ours = fast convolution layers, stock = that OpenCV'"'"'s own layers.\n\n", threads, runs
      printf "| model |"; for (b = 1; b <= nb; b++) printf " %s ours ms | %s stock ms | stock/ours |", ver[build[b]], ver[build[b]]; print ""
      printf "|---|"; for (b = 1; b <= nb; b++) printf "---|---|---|"; print ""
      for (i = 1; i <= nm[build[1]]; i++) {
        printf "| %s |", mk[build[1] SUBSEP i]
        for (b = 1; b <= nb; b++) { m = build[b] SUBSEP i; printf " %.1f | %.1f | %.2f |", ours[m], stock[m], stock[m] / ours[m] }
        print ""
      }
      printf "\nPer layer shape (model, kernel, channels, output size; layers of that shape summed, ms):\n\n"
      printf "| layers |"; for (b = 1; b <= nb; b++) printf " %s n | ours | stock | stock/ours |", ver[build[b]]; print ""
      printf "|---|"; for (b = 1; b <= nb; b++) printf "---|---|---|---|"; print ""
      for (i = 1; i <= nc; i++) {
        c = cls[i]; printf "| %s |", c
        for (b = 1; b <= nb; b++) {
          k = c SUBSEP build[b]
          if (cn[k]) printf " %d | %.2f | %.2f | %.2f |", cn[k], co[k], cs[k], cs[k] / co[k]; else printf " | | | |"
        }
        print ""
      }
    }'
  exit 0
fi

ort_dir=$repo/.cache/ort
if [ ! -d "$ort_dir/node_modules/onnxruntime-node" ]; then
  mkdir -p "$ort_dir"
  (cd "$ort_dir" && npm install --silent --ignore-scripts --no-audit --no-fund onnxruntime-node@1.30.0 >/dev/null)
fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
MLSD_MODELS_DIR=$models "$build/tools/mlsd_speed" --threads "$threads" --runs "$runs" --image "$image" \
  --dump-dir "$tmp" >"$tmp/ours.txt"
# The reduced precisions (Params::precision), where this CPU has them: the same records again.
for precision in int16 bf16 int8; do
  if ! MLSD_MODELS_DIR=$models "$build/tools/mlsd_speed" --threads "$threads" --runs "$runs" --image "$image" \
    --precision $precision --extras 0 >>"$tmp/ours.txt" 2>"$tmp/$precision.err"; then
    echo "speed_compare: no $precision rows: $(cat "$tmp/$precision.err")" >&2
  fi
done
for key in 320x320_tiny 320x320_large 512x512_tiny 512x512_large; do
  s=${key%%x*}
  NODE_PATH=$ort_dir/node_modules node scripts/ort_bench.js "$models/mlsd_$key.onnx" "$tmp/input_$s.bin" "$threads" "$runs" |
    sed "s/^/$key /" >>"$tmp/ort.txt"
done
awk -v threads="$threads" -v runs="$runs" -v image="$image" '
  FNR == NR { ort[$1] = $3; next }
  $1 == "peak_gflops" { peak = $3 }
  $1 == "kernel" { kernel = $2 }
  $1 == "precision" { precision = $2 }
  $1 == "model" { n++; key[n] = $2; prec[n] = precision; det[n] = $3; pre[n] = $4; net[n] = $5; dec[n] = $6; gf[n] = $7; seg[n] = $8; stock[n] = $9 }
  $1 == "layer" && precision == "fp32" { layers[$2] = layers[$2] sprintf("%s %.1f ms; ", $4, $3) }
  $1 == "lsd" { lsd = $2 } $1 == "fld" { fld = $2 }
  $1 == "aspect" { na++; ak[na] = $2; ain[na] = $3; asq[na] = $4; aar[na] = $5; an1[na] = $6; an2[na] = $7; af[na] = $8 }
  END {
    printf "Image %s, %d threads, median of %d runs; FMA peak measured %.0f GFLOP/s; fast convolution kernel: %s.\n\n", image, threads, runs, peak, kernel
    print "ONNX Runtime runs FP32 in every row; ours/ORT below 1 is ahead. GFLOP/s counts the FP32 operations the network stands for.\n"
    print "| model | precision | GFLOP | ours detect() ms | pre / net / decode ms | stock cv::dnn net ms | ONNX Runtime ms | ours/ORT (detect) | ours/ORT (network) | ours GFLOP/s (% peak) | ORT GFLOP/s (% peak) |"
    print "|---|---|---|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= n; i++) {
      k = key[i]; o = ort[k]
      printf "| %s | %s | %.1f | %.1f | %.1f / %.1f / %.2f | %.1f | %.1f | %.2f | %.2f | %.0f (%.0f%%) | %.0f (%.0f%%) |\n", k, prec[i], gf[i], det[i], pre[i], net[i], dec[i], stock[i], o, det[i] / o, net[i] / o, gf[i] / net[i] * 1000, 100 * gf[i] / net[i] * 1000 / peak, gf[i] / o * 1000, 100 * gf[i] / o * 1000 / peak
    }
    printf "\nClassical, same image: LSD %.1f ms, FLD %.1f ms.\n\nCostliest layers (ours, fp32):\n", lsd, fld
    for (i = 1; i <= n; i++) if (prec[i] == "fp32") printf "- %s: %s\n", key[i], layers[key[i]]
    print "\nAspect-ratio input (Params::keepAspectRatio) against the square input, same image:\n"
    print "| model | input | square ms | aspect ms | speed-up | square segments | aspect segments | square segments found again (4 px) |"
    print "|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= na; i++) printf "| %s | %s | %.1f | %.1f | %.2fx | %d | %d | %.0f%% |\n", ak[i], ain[i], asq[i], aar[i], asq[i] / aar[i], an1[i], an2[i], 100 * af[i] / an1[i]
  }' "$tmp/ort.txt" "$tmp/ours.txt"
