// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// What area_resize.cpp (the tables, the threads, the choice of build) hands the row kernels of
// area_resize.simd.hpp (one build per instruction set).

#ifndef OPENCV_MLSD_AREA_RESIZE_HPP
#define OPENCV_MLSD_AREA_RESIZE_HPP

#include <opencv2/core.hpp>
#include <vector>

namespace cv {
namespace mlsd {
namespace detail {
namespace area_resize {

//! One axis of OpenCV's INTER_AREA table: the taps of output i are [offset[i], offset[i + 1]),
//! each a source index and a weight, in the order OpenCV sums them.
struct Taps
{
    std::vector<int> offset, source;
    std::vector<float> weight;
};

//! A resize to run: an 8-bit image with 1, 3 or 4 channels, shrunk to dsize, written as floats
//! into three planes of dsize (RGB: BGR(A) channel c into plane 2 - c, gray into all three).
//! @p fused: whether every acc + a * b of the sums is fused into one rounding, as the linked
//! OpenCV rounds them (area_resize.cpp reads that from its build information), or rounded twice.
struct Job
{
    const Mat* src;
    Size dsize;
    const Taps* x;
    const Taps* y;
    float* planes[3];
    bool fused;
};

}}}} // namespace cv::mlsd::detail::area_resize

#endif
