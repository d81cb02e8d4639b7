// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// What conv_layer.cpp hands to the per-instruction-set kernels (conv_kernel.hpp): plain
// pointers and sizes, nothing from OpenCV (see the kernel header for why).

#ifndef OPENCV_MLSD_CONV_PROBLEM_HPP
#define OPENCV_MLSD_CONV_PROBLEM_HPP

#include <cstddef>

namespace cv {
namespace mlsd {
namespace detail {
namespace fastconv {

enum Activation { ACT_NONE = 0, ACT_RELU = 1, ACT_RELU6 = 2 };

struct Problem
{
    const float* input;    //!< cin zero-padded planes, planeStride floats apart
    size_t planeStride;
    int cin;
    int cinBlock;          //!< input channels per pass over a tile (see the kernel)
    int offsets[9];        //!< tap offsets in a padded plane, (ky * Wp + kx) * dilation; {0} for 1x1
    const float* weights;  //!< packed [ceil(cout / MR)][cin][taps][MR], zero beyond cout
    const float* bias;     //!< [ceil(cout / MR) * MR]
    int cout;
    float* output;         //!< cout planes of flattened positions, outStride floats apart
    size_t outStride;
    int activation;        //!< Activation
};

// One entry per instruction set; run3 (3x3) and run1 (1x1) compute tiles [tileBegin, tileEnd) of
// tileSize positions for all output channels; mr is the channel blocking of the packed weights.
struct Kernel
{
    const char* name;
    int mr;
    int tileSize;
    void (*run3)(const Problem& p, int tileBegin, int tileEnd);
    void (*run1)(const Problem& p, int tileBegin, int tileEnd);
};

//! The AVX-512 and AVX2 (+FMA) kernels; run3 == run1 == nullptr where the compiler could not build them.
Kernel kernelAvx512();
Kernel kernelAvx2();

}}}} // namespace cv::mlsd::detail::fastconv

#endif
