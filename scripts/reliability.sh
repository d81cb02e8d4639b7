#!/usr/bin/env bash
# Reliability checks: hostile inputs under sanitizers, and fuzzing:
#  1. builds everything with clang, AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer
#     included) and the libFuzzer targets, into build-asan/;
#  2. runs the GoogleTest suite there (the slow dataset evaluations are left to the normal build);
#  3. runs each fuzz target for FUZZ_SECONDS (default 30), seeded with the regression inputs kept
#     in modules/mlsd/fuzz/corpus/ and, for the model loader, small graphs made by
#     modules/mlsd/fuzz/seeds/make_seeds.py (inputs capped at 32 KiB, so that it runs fast; the
#     released model goes through it once first), and fails on any crash.
#   scripts/reliability.sh          (after scripts/setup.sh)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
build=${ASAN_BUILD_DIR:-build-asan}
models=${MLSD_MODELS_DIR:-$repo/models}
seconds=${FUZZ_SECONDS:-30}

. scripts/lib/packages.sh
install_missing_packages reliability clang libclang-rt-14-dev
scripts/fetch_models.sh "$models" >/dev/null

CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMLSD_BUILD_FUZZERS=ON \
  -DMLSD_MODELS_DIR="$models" >/dev/null
cmake --build "$build" -j "$(nproc)"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_odr_violation=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$repo/modules/mlsd/fuzz/lsan.supp:print_suppressions=0
echo "reliability: test suite under ASan + UBSan + LSan"
# Left to the normal build: the dataset evaluations (slow here), the install, training, doc and
# Slurm checks (nothing of ours to instrument there: folder mode's resume after a kill runs here
# in Mlsd_UseCases.folder), the Python package (an instrumented library cannot be loaded into an
# uninstrumented python3) and the RSS test (ASan's
# quarantine holds freed memory, so RSS grows by design; LeakSanitizer checks leaks instead), and
# the parity test with the SSE kernels on every model and with the scalar kernel and the stock
# layers on all but 320 tiny (minutes each under ASan: 512 tiny scalar alone took 225 s; every
# kernel runs under it in the layer tests and the detector's every-kernel test, and the scalar
# kernel and the stock layers in the 320 tiny parity case), and the LSD scenarios on all but 320
# tiny (20 epochs of a 640x480 image each: minutes per case under ASan; the decode they exercise is
# the same code for every model). CTest names end in "  # GetParam() = ...".
ctest --test-dir "$build" --output-on-failure -j2 \
  -E 'Mlsd_Eval|Mlsd_Memory|Mlsd_Install|Mlsd_Training|Mlsd_Doc|Mlsd_Slurm|Mlsd_Python|Parity.*_(SSE2|SSE3|SSE4_1)( |$)|Parity.*(512x512_tiny|large)_(scalar|stock)( |$)|LsdScenarios.*/(320x320_large|512x512_tiny|512x512_large)( |$)'

corpus=$(mktemp -d); trap 'rm -rf "$corpus"' EXIT
for t in model_loader decode; do
  mkdir -p "$corpus/$t"
  cp modules/mlsd/fuzz/corpus/$t/* "$corpus/$t/" 2>/dev/null || true
done
/usr/bin/python3 modules/mlsd/fuzz/seeds/make_seeds.py "$corpus/model_loader" >/dev/null
head -c 20000 /dev/zero >"$corpus/decode/zeros"
echo "reliability: the released model through fuzz_model_loader once"
"$build/modules/mlsd/fuzz/fuzz_model_loader" -rss_limit_mb=4096 "$models/mlsd_320x320_tiny.onnx" 2>&1 | tail -1
declare -A max_len=([model_loader]=32768 [decode]=3000000)
for t in model_loader decode; do
  rm -f "$build"/crash_${t}_*
  echo "reliability: fuzzing $t for ${seconds}s"
  "$build/modules/mlsd/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len="${max_len[$t]}" -rss_limit_mb=4096 \
    -timeout=60 -print_final_stats=1 -artifact_prefix="$build/crash_${t}_" "$corpus/$t" 2>&1 |
    grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec|==[0-9]+==ERROR|SUMMARY|INFO: Running with)" || true
  # libFuzzer exits non-zero and leaves crash_* files on a finding.
  if ls "$build"/crash_${t}_* >/dev/null 2>&1; then
    crash=$(ls "$build"/crash_${t}_* | head -1)
    echo "reliability: fuzz_$t found a crash: $crash; its report:"
    "$build/modules/mlsd/fuzz/fuzz_$t" -rss_limit_mb=4096 "$crash" 2>&1 | grep -Ev "^(INFO|Running|Executed|\*\*\*)" | head -40 || true
    exit 1
  fi
done
echo "reliability: passed"
