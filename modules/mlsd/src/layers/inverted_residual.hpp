// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The inverted-residual layer's interface inside the module (inverted_residual_layer.cpp): the
// op type the graph rewrite (graph/speed_rewrites.cpp, fuseInvertedResiduals) gives the blocks
// it fuses, and how the loader hands the layer its kernel.

#ifndef OPENCV_MLSD_INVERTED_RESIDUAL_HPP
#define OPENCV_MLSD_INVERTED_RESIDUAL_HPP

#include "../mlsd_stages.hpp"

namespace cv {
namespace mlsd {
namespace detail {

//! The op type of a fused MobileNetV2 block. Inputs: the block's input, then the constants of
//! the 1x1 expand (weight, bias), the depthwise 3x3 (weight, bias) and the 1x1 project (weight,
//! bias). Attributes: mlsd_stride (1, or 2 with SAME padding), mlsd_residual (1: the block's
//! input is added to the projection). The expand and depthwise steps end in ReLU6, the projection
//! in none.
const char* const kInvertedResidualOp = "MlsdInvertedResidual";

//! Registers the layer with cv::dnn's LayerFactory under kInvertedResidualOp (once, thread-safe).
void registerInvertedResidualLayer();

//! Hands @p settings (their kernel) to @p layer when it is an inverted-residual layer, and says
//! whether it was; throws cv::Exception (StsBadArg) for a kernel without a depthwise step.
bool configureInvertedResidualLayer(dnn::Layer& layer, const FastConvolutionSettings& settings);

}}} // namespace cv::mlsd::detail

#endif
