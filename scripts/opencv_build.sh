#!/usr/bin/env bash
# Builds another OpenCV here from Debian's source package with the module inside it, as an
# opencv_contrib module (the contrib check: opencv_test_mlsd, opencv_perf_mlsd, cv2.mlsd), then
# the standalone module against that OpenCV, and runs the tests of both.
#   scripts/opencv_build.sh 4.10 [--no-tests]        (after scripts/setup.sh: models, test data)
# 4.10: Debian trixie's opencv 4.10.0+dfsg-5 (a deb-src entry for trixie is added if missing:
# source lists only, no binary package changes). Its .dsc is not served, so the two tarballs are
# fetched by apt's own downloader with the hashes apt knows, unpacked, and debian/patches applied.
# OpenCV is built minimal (core, imgproc, imgcodecs, dnn, and ts, python3, mlsd for the contrib
# check; system protobuf as Debian builds it, TBB) in
# ${MLSD_OPENCV_CACHE:-~/.cache/mlsd}/opencv-<version>/build and installed into .../install,
# outside the source tree (an install export may not name folders in it) and kept between clones:
# a rerun only rebuilds what changed. Then the module, samples and tests are built against that
# install in build-<version>/ (their RUNPATH names that OpenCV: build-4.10/apps/mlsd_detect
# runs as it is) and, unless --no-tests, the test suite runs there, but the training tests (they
# do not touch OpenCV), the dataset evaluations (the parity test checks the same lines in
# seconds), the Slurm job array (its scripts do not touch OpenCV; folder mode's resume is
# checked here by Mlsd_UseCases.folder) and the LSD scenarios (the contrib check just ran them
# against this OpenCV).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
version=${1:-}
tests=1
[ "${2:-}" = "--no-tests" ] && tests=0
case "$version" in
  4.10) deb_version=4.10.0+dfsg-5; suite=trixie; upstream=4.10.0 ;;
  *) echo "usage: scripts/opencv_build.sh 4.10 [--no-tests]" >&2; exit 2 ;;
esac
cache=${MLSD_OPENCV_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mlsd}/opencv-$version
src=$cache/src; obj=$cache/build; prefix=$cache/install
build=$repo/build-$version
models=${MLSD_MODELS_DIR:-$repo/models}
jobs=${JOBS:-$(nproc)}
. scripts/lib/packages.sh
t0=$(date +%s)

pkgs=(ccache cmake patch xz-utils libprotobuf-dev protobuf-compiler libonnx-dev libtbb-dev libjpeg-dev libpng-dev zlib1g-dev
      python3-dev python3-numpy)
install_missing_packages opencv_build "${pkgs[@]}"

# 1. The source: Debian's package, patched as Debian builds it.
if [ ! -f "$src/.complete" ]; then
  # grep -q reads from a process substitution here and below, not a pipe: it stops at the first
  # match, and under pipefail the writer's SIGPIPE would fail the check (seen in CI for ldd).
  if ! grep -qx "Version: $deb_version" < <(apt-cache showsrc opencv 2>/dev/null); then
    if ! grep -rqs "Suites: $suite\$" /etc/apt/sources.list.d/*.sources; then
      printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' "$suite" |
        $sudo tee /etc/apt/sources.list.d/mlsd-$suite-src.sources >/dev/null
    fi
    $sudo apt-get update -qq
  fi
  mkdir -p "$cache/dl"
  apt-get source --print-uris "opencv=$deb_version" | grep -E "\.orig\.tar\.xz|\.debian\.tar\.xz" |
    while read -r uri name size hash; do
      [ -f "$cache/dl/$name" ] || /usr/lib/apt/apt-helper download-file "${uri//\'/}" "$cache/dl/$name" "$hash" >/dev/null 2>&1
    done
  rm -rf "$src"; mkdir -p "$src"
  tar -xJf "$cache/dl/opencv_${deb_version%-*}.orig.tar.xz" -C "$src" --strip-components=1
  tar -xJf "$cache/dl/opencv_$deb_version.debian.tar.xz" -C "$src"
  (cd "$src" && while read -r p; do
     case "$p" in ''|'#'*) continue ;; esac
     patch -p1 -s <"debian/patches/$p"
   done <debian/patches/series)
  touch "$src/.complete"
fi

# 2. OpenCV, minimal, with this repository's modules/mlsd inside it as an opencv_contrib module
# (OPENCV_EXTRA_MODULES_PATH): one OpenCV build serves the contrib check (opencv_test_mlsd against
# opencv_ts, opencv_perf_mlsd, cv2.mlsd) and the standalone build below. The +dfsg tarball has no
# 3rdparty/: the codecs and parsers it would bundle are off or the system's. No ccache: OpenCV turns
# its precompiled headers off under ccache, and they save more on a fresh build than ccache does;
# the build folder is kept instead, so a rerun recompiles only what changed (the module).
# Configured every time: the module's sources are globbed, and the repository may have moved.
# CPU_DISPATCH is OpenCV's default plus AVX512_ICL, the build the module's INT16 kernel needs (VNNI).
cmake -S "$src" -B "$obj" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DOPENCV_EXTRA_MODULES_PATH="$repo/modules" -DBUILD_LIST=core,imgproc,imgcodecs,dnn,ts,python3,mlsd \
  -DBUILD_PROTOBUF=OFF -DPROTOBUF_UPDATE_FILES=ON -DCPU_DISPATCH="SSE4_1;SSE4_2;AVX;FP16;AVX2;AVX512_SKX;AVX512_ICL" \
  -DWITH_TBB=ON -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF -DWITH_FLATBUFFERS=OFF -DWITH_OPENCL=OFF \
  -DWITH_IPP=OFF -DWITH_ADE=OFF -DWITH_LAPACK=OFF -DWITH_EIGEN=OFF -DWITH_QUIRC=OFF -DWITH_ITT=OFF \
  -DWITH_OPENEXR=OFF -DWITH_WEBP=OFF -DWITH_TIFF=OFF -DWITH_AVIF=OFF -DWITH_GDAL=OFF -DWITH_GDCM=OFF \
  -DBUILD_TESTS=ON -DBUILD_PERF_TESTS=ON -DBUILD_EXAMPLES=OFF -DBUILD_opencv_apps=OFF \
  -DBUILD_DOCS=OFF -DBUILD_JAVA=OFF -DBUILD_opencv_python2=OFF \
  -DPYTHON3_EXECUTABLE=/usr/bin/python3 -DOPENCV_SKIP_PYTHON_LOADER=ON \
  >"$cache/cmake.log" 2>&1 || { tail -30 "$cache/cmake.log"; exit 1; }
grep -q "To be built:.*mlsd" "$cache/cmake.log" ||
  { echo "opencv_build: mlsd is not among the modules to build:" >&2; grep "To be built" "$cache/cmake.log" >&2; exit 1; }
# Only the targets named here: "all" would build OpenCV's own test programs too (BUILD_TESTS is
# global). The install needs nothing else (tests are not installed).
cmake --build "$obj" -j "$jobs" --target opencv_core opencv_imgproc opencv_imgcodecs opencv_dnn \
  opencv_mlsd opencv_test_mlsd opencv_perf_mlsd opencv_python3 >"$cache/build.log" 2>&1 ||
  { grep -E "error|Error" "$cache/build.log" | head -30; exit 1; }
cmake --install "$obj" >/dev/null
echo "opencv_build: OpenCV $upstream with the module inside it in $obj, installed in $prefix ($(( $(date +%s) - t0 )) s)"

if [ "$tests" = 1 ]; then
  # The contrib check: the module's test sources against opencv_ts (but the RSS test, 1000
  # detections, which the standalone suite below runs), OpenCV's perf framework
  # with a few samples each (times are printed, not checked), and the Python test of cv2.mlsd.
  MLSD_MODELS_DIR=$models "$obj/bin/opencv_test_mlsd" --gtest_filter='-Mlsd_Memory.*'
  MLSD_MODELS_DIR=$models "$obj/bin/opencv_perf_mlsd" --perf_min_samples=3 --perf_force_samples=3 --perf_threads=2
  MLSD_MODELS_DIR=$models PYTHONPATH=$(dirname "$(find "$obj/lib" -name 'cv2*.so' | head -1)") \
    /usr/bin/python3 modules/mlsd/misc/python/test/test_mlsd.py
  echo "opencv_build: contrib check passed ($(( $(date +%s) - t0 )) s)"
fi

# 3. The module against it.
ocv_dir=$(dirname "$(find "$prefix" -name OpenCVConfig.cmake | head -1)")
if [ -f "$build/CMakeCache.txt" ] && ! grep -qx "OpenCV_DIR:PATH=$ocv_dir" "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DOpenCV_DIR="$ocv_dir" \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DMLSD_MODELS_DIR="$models" >"$build.cmake.log" 2>&1 ||
  { tail -30 "$build.cmake.log"; exit 1; }
cmake --build "$build" -j "$jobs" >"$build.build.log" 2>&1 || { grep -E "error|Error" "$build.build.log" | head -30; exit 1; }
grep -q "$prefix/lib.*/libopencv_core" < <(ldd "$build/apps/mlsd_detect") ||
  { echo "opencv_build: build-$version/apps/mlsd_detect does not load OpenCV $upstream" >&2; exit 1; }
echo "opencv_build: module built against OpenCV $upstream in build-$version ($(( $(date +%s) - t0 )) s)"

# The Python package is built for the system OpenCV (beside Debian's cv2): the native suite runs it.
if [ "$tests" = 1 ]; then
  ctest --test-dir "$build" --output-on-failure -j2 -E 'Mlsd_Training|Mlsd_Eval|Mlsd_Slurm|Mlsd_Python|LsdScenarios'
fi
echo "opencv_build: done in $(( $(date +%s) - t0 )) s"
