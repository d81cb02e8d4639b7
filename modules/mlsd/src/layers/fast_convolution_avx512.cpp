// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The convolution kernels built for AVX-512F (CMake gives this file -mavx512f -mfma); used
// only where cv::checkHardwareSupport(CV_CPU_AVX_512F) says the CPU has it.

#include "fast_convolution.hpp"

#if defined(__GNUC__) && defined(__AVX512F__) && defined(__FMA__)  // GCC or Clang: vector extensions
#include "fast_convolution_kernel.hpp"
#endif

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {

#if defined(__GNUC__) && defined(__AVX512F__) && defined(__FMA__)  // GCC or Clang: vector extensions
static void run3(const Problem& p, int b, int e) { runTiles<16, 8, 3, 9>(p, b, e); }
static void run1(const Problem& p, int b, int e) { runTiles<16, 8, 3, 1>(p, b, e); }
static void wgIn(const WinogradChunk& w) { winogradInput<16, kWinogradM>(w); }
static void wgOut(const WinogradChunk& w) { winogradOutput<16, kWinogradM>(w); }
Kernel kernelAvx512() { return Kernel{"AVX-512", 8, 16 * 3, run3, run1, 16, wgIn, wgOut}; }
#else
Kernel kernelAvx512() { return Kernel{"AVX-512", 8, 16 * 3, nullptr, nullptr, 16, nullptr, nullptr}; }
#endif

}}}} // namespace cv::mlsd::detail::fast_convolution
