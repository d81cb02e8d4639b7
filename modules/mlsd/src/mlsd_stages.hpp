// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The stages behind cv::mlsd::LineSegmentDetector, one file each (exported for the module's own
// tests, benchmarks and fuzz targets; not public API). This header speaks of bytes, ModelInfo and
// cv::dnn::Net only; the ONNX side is graph/graph_rewrites.hpp.
//   model_loading.cpp            ONNX file -> rewritten graph -> cv::dnn::Net
//   graph/importer_rewrites.cpp  the in-memory rewrites that OpenCV 4.6's importer needs
//   graph/speed_rewrites.cpp     the rewrites that make the network faster
//   graph/onnx_graph.cpp         the ONNX graph helpers those use
//   layers/fast_convolution_layer.cpp  the custom cv::dnn layer for the dense convolutions
//   preprocessing.cpp            image -> network input blob
//   area_resize.cpp              its INTER_AREA resize for photographs, straight into the blob
//   decode/                      network output maps -> segments and boxes (decode/decode_stages.hpp:
//                                the official segments, validation, merging, the box mode)
//   line_map.cpp                 segments -> ControlNet line maps (public: cv::mlsd::drawLineMap)
//   line_segment_detector.cpp    the detector that ties them together

#ifndef OPENCV_MLSD_STAGES_HPP
#define OPENCV_MLSD_STAGES_HPP

#include "opencv2/mlsd.hpp"
#include "decode/decode_stages.hpp"
#include <string>
#include <vector>

namespace cv {
namespace mlsd {
namespace detail {

//! What the loader learnt from the graph.
struct ModelInfo
{
    Size inputSize;          //!< network input, width x height (S x S for the released models)
    int inputChannels = 0;   //!< 4 (RGB + ones, as the official models) or 3 (RGB)
    bool officialLayout = false;  //!< tf2onnx export (NHWC input, "scores"/"offsets" outputs)
    int64_t weightCount = 0; //!< number of convolution weights and biases
    std::string variant;     //!< "tiny" or "large"
    std::string outputName;  //!< graph output holding the 16 maps, [1,16,H/2,W/2]
};

//! Reads, parses, rewrites and imports @p path into a ready cv::dnn::Net; with a
//! @p fastConvolutionKernel name (fastConvolutionKernels(), or "auto"), the dense stride-1 3x3
//! and 1x1 convolutions go to the module's fast convolution layer
//! (layers/fast_convolution_layer.cpp) running that kernel; empty: cv::dnn's own layers.
//! @p precision (LineSegmentDetector::Precision) goes to the routed 3x3 layers.
CV_EXPORTS dnn::Net loadModel(const std::string& path, ModelInfo& info, const std::string& fastConvolutionKernel = std::string(),
                              int precision = 0);

//! Same, from bytes already in memory; @p modelName names them in error messages.
CV_EXPORTS dnn::Net loadModelFromBuffer(const std::vector<uchar>& bytes, const std::string& modelName, ModelInfo& info,
                                        const std::string& fastConvolutionKernel = std::string(), int precision = 0);

//! The bytes of a model file, with the loader's checks (exists, not empty, plausible size).
CV_EXPORTS std::vector<uchar> readModelFile(const std::string& path);

//! layers/fast_convolution_kernels.cpp: the fast convolution kernels this build has and this CPU
//! runs, best first, "scalar" (the plain C++ reference) last.
CV_EXPORTS std::vector<std::string> fastConvolutionKernels();

//! @p kernel resolved: "auto" (or "") is the best vector kernel here, "" where there is none;
//! another name is returned as this build spells it. Throws cv::Exception (StsNotImplemented)
//! for a kernel this build or CPU does not have.
CV_EXPORTS std::string resolveFastConvolutionKernel(const std::string& kernel);

//! The kernel the detector runs with @p p: Params::fastConvolutionKernel resolved ("auto": the
//! best vector kernel), or "" for cv::dnn's own layers (fastConvolution off, another backend or
//! target, no vector kernel here). Throws cv::Exception (StsNotImplemented) for a kernel this
//! build or CPU does not have.
CV_EXPORTS std::string fastConvolutionKernelFor(const LineSegmentDetector::Params& p);

//! Throws (StsOutOfRange for an unknown value, StsNotImplemented where it cannot run) unless
//! @p p.precision can run with @p kernel, the one fastConvolutionKernelFor(p) resolved.
CV_EXPORTS void checkPrecision(const LineSegmentDetector::Params& p, const std::string& kernel);

//! Whether this build and CPU run PRECISION_INT16 (AVX-512 VNNI).
CV_EXPORTS bool int16Available();

//! line_segment_detector.cpp: throws cv::Exception (StsOutOfRange) naming the first field of @p p
//! out of its range.
CV_EXPORTS void checkDetectorParams(const LineSegmentDetector::Params& p);

//! preprocessing.cpp: the network input size for one image: Params::inputSize (or the model's), with the shorter
//! side following the image's aspect ratio when Params::keepAspectRatio is set.
CV_EXPORTS Size networkInputSize(Size modelSize, const LineSegmentDetector::Params& p, Size imageSize);

//! Image (CV_8UC1/3/4, any size) -> float blob [1, channels, inputSize.height, inputSize.width],
//! RGB(+ones) in 0..255, resized with INTER_AREA like the official pipeline.
CV_EXPORTS void makeInputBlob(InputArray image, Size inputSize, int channels, Mat& blob);

//! The same blob in the official pred_lines() order, spelled out (colour conversion of the full
//! 8-bit image, cv::resize, the planes): the reference makeInputBlob is tested against and timed
//! beside.
CV_EXPORTS void makeInputBlobOfficialOrder(const Mat& image8u, Size inputSize, int channels, Mat& blob);

//! area_resize.cpp: cv::resize(image, dst, dsize, 0, 0, INTER_AREA) for an 8-bit 1-, 3- or 4-channel
//! image shrunk by fractional factors, bit for bit, written as floats into three planes of
//! dsize (RGB: BGR(A) channel c into plane 2 - c, gray into all three). Returns false, having
//! written nothing, for any other case (enlarging, whole factors, no kernels in this build, a
//! rounding it cannot match).
CV_EXPORTS bool areaResizeToPlanes(const Mat& image, Size dsize, float* const planes[3]);

//! area_resize.cpp: how the linked OpenCV rounds its INTER_AREA sums, read once from its build
//! information: 0 each product rounded before its sum, 1 the two fused; -1 where it is not known
//! (or this build has no kernels), and areaResizeToPlanes() then always returns false.
CV_EXPORTS int areaResizeRounding();

}}} // namespace cv::mlsd::detail

#endif
