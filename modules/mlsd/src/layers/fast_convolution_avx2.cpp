// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The convolution kernels built for AVX2 and FMA (CMake gives this file -mavx2 -mfma); used
// only where cv::checkHardwareSupport(CV_CPU_AVX2 and CV_CPU_FMA3) says the CPU has it.

#include "fast_convolution.hpp"

#if defined(__GNUC__) && defined(__AVX2__) && defined(__FMA__)  // GCC or Clang: vector extensions
#include "fast_convolution_kernel.hpp"
#endif

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {

#if defined(__GNUC__) && defined(__AVX2__) && defined(__FMA__)  // GCC or Clang: vector extensions
static void run3(const Problem& p, int b, int e) { runTiles<8, 6, 2, 9>(p, b, e); }
static void run1(const Problem& p, int b, int e) { runTiles<8, 6, 2, 1>(p, b, e); }
static void wgIn(const WinogradChunk& w) { winogradInput<8, kWinogradM>(w); }
static void wgOut(const WinogradChunk& w) { winogradOutput<8, kWinogradM>(w); }
Kernel kernelAvx2() { return Kernel{"AVX2", 6, 8 * 2, run3, run1, 8, wgIn, wgOut}; }
#else
Kernel kernelAvx2() { return Kernel{"AVX2", 6, 8 * 2, nullptr, nullptr, 8, nullptr, nullptr}; }
#endif

}}}} // namespace cv::mlsd::detail::fast_convolution
