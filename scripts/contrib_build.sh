#!/usr/bin/env bash
# Builds modules/mlsd inside an OpenCV 4.6 source tree, as opencv_contrib modules are built:
# OPENCV_EXTRA_MODULES_PATH=<repo>/modules, BUILD_LIST=core,imgproc,imgcodecs,dnn,mlsd,ts,python3,
# then runs the module's tests there (opencv_test_mlsd, against opencv_ts), its perf tests
# (opencv_perf_mlsd, briefly) and the Python test.
#   scripts/contrib_build.sh            (after scripts/setup.sh; ccache makes reruns fast)
# The source is Debian's opencv source package (apt-get source, a deb-src entry is added if
# missing), kept in .cache/ outside git. protobuf is the system one (BUILD_PROTOBUF=OFF), as
# Debian builds OpenCV, so that opencv_dnn and ONNX's classes share one protobuf.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
cache=$repo/.cache
src=${OPENCV_SRC_DIR:-$cache/opencv-4.6.0}
build=${CONTRIB_BUILD_DIR:-$repo/build-contrib}
models=${MLSD_MODELS_DIR:-$repo/models}
jobs=${JOBS:-$(nproc)}
sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo

pkgs=(ccache python3-dev python3-numpy dpkg-dev cmake libonnx-dev libprotobuf-dev protobuf-compiler)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -f "$src/CMakeLists.txt" ]; then
  if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' |
      $sudo tee /etc/apt/sources.list.d/mlsd-deb-src.sources >/dev/null
    $sudo apt-get update -qq
  fi
  mkdir -p "$cache/dl"
  (cd "$cache/dl" && apt-get source --download-only opencv >/dev/null 2>&1)
  mkdir -p "$src"
  tar -xf "$cache"/dl/opencv_4.6.0+dfsg.orig.tar.xz -C "$src" --strip-components=1
fi

export CCACHE_DIR=${CCACHE_DIR:-$cache/ccache}
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
  -DOPENCV_EXTRA_MODULES_PATH="$repo/modules" \
  -DBUILD_LIST=core,imgproc,imgcodecs,dnn,mlsd,ts,python3 \
  -DBUILD_PROTOBUF=OFF -DPROTOBUF_UPDATE_FILES=ON -DOPENCV_DNN_OPENCL=OFF -DWITH_OPENCL=OFF \
  -DWITH_IPP=OFF -DWITH_ADE=OFF -DWITH_LAPACK=OFF -DWITH_EIGEN=OFF -DWITH_FFMPEG=OFF -DWITH_GTK=OFF \
  -DWITH_QUIRC=OFF -DWITH_QT=OFF -DWITH_ITT=OFF -DWITH_OPENEXR=OFF -DWITH_WEBP=OFF -DWITH_TIFF=OFF -DWITH_JASPER=OFF \
  -DWITH_OPENJPEG=OFF -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF -DWITH_IMGCODEC_PXM=OFF \
  -DWITH_IMGCODEC_PFM=OFF -DBUILD_TESTS=ON -DBUILD_PERF_TESTS=ON -DBUILD_EXAMPLES=OFF \
  -DBUILD_opencv_apps=OFF -DBUILD_DOCS=OFF -DBUILD_JAVA=OFF -DBUILD_opencv_python2=OFF \
  -DPYTHON3_EXECUTABLE=/usr/bin/python3 -DOPENCV_SKIP_PYTHON_LOADER=ON >"$build.cmake.log" 2>&1 ||
  { tail -30 "$build.cmake.log"; exit 1; }
grep -q "mlsd" "$build/modules/CMakeFiles/"* 2>/dev/null || grep -q "To be built:.*mlsd" "$build.cmake.log" ||
  { echo "contrib_build: mlsd is not among the modules to build:"; grep "To be built" "$build.cmake.log"; exit 1; }
t0=$(date +%s)
cmake --build "$build" -j "$jobs" --target opencv_test_mlsd opencv_perf_mlsd opencv_python3
echo "contrib_build: built in $(( $(date +%s) - t0 )) s"

export MLSD_MODELS_DIR=$models
"$build/bin/opencv_test_mlsd" --gtest_filter='-Mlsd_Memory.*'
# OpenCV's perf framework, a few samples each (times are printed, not checked).
"$build/bin/opencv_perf_mlsd" --perf_min_samples=3 --perf_force_samples=3 --perf_threads=2
PYTHONPATH=$(dirname "$(find "$build/lib" -name 'cv2*.so' | head -1)") \
  /usr/bin/python3 modules/mlsd/misc/python/test/test_mlsd.py
echo "contrib_build: passed"
