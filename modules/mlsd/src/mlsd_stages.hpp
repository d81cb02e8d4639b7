// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The stages behind cv::mlsd::LineSegmentDetector, one file each, exported for the module's tests,
// fuzz targets and timing tool (not public API; tools/mlsd_speed reaches the library through this
// header and the public one only). This header speaks of bytes, ModelInfo, FastConvolutionSettings
// and cv::dnn::Net only; the ONNX side is graph/graph_rewrites.hpp.
//   model_loading.cpp            ONNX file -> rewritten graph -> cv::dnn::Net
//   graph/importer_rewrites.cpp  the in-memory rewrites that OpenCV 4.6's importer needs
//   graph/speed_rewrites.cpp     the rewrites that make the network faster
//   graph/onnx_graph.cpp         the ONNX graph helpers those use
//   layers/fast_convolution_layer.cpp  the custom cv::dnn layer for the dense convolutions
//   preprocessing.cpp            image -> network input blob
//   area_resize.cpp              its INTER_AREA resize for photographs, straight into the blob
//   decode/                      network output maps -> segments and squares (decode/decode_stages.hpp:
//                                the official segments, validation, merging, the squares mode)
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

namespace fast_convolution { struct Kernel; }

//! How one net runs its fast convolution layers (layers/fast_convolution_layer.cpp): Params'
//! fastConvolution, fastConvolutionKernel, backend, target and precision, resolved once by
//! fastConvolutionSettingsFor() and handed by the loader to the layers of the net it imports.
struct CV_EXPORTS FastConvolutionSettings
{
    //! The kernel, an entry of the build's kernel list (lives as long as the program); null:
    //! cv::dnn's own layers, nothing routed.
    const fast_convolution::Kernel* kernel = nullptr;
    //! LineSegmentDetector::Precision: PRECISION_INT16 (PRECISION_INT8) runs the stride-1 3x3
    //! layers on 16-bit (8-bit) integers (needs a kernel and int16Available(), int8Available()), PRECISION_BF16 the stride-1 3x3 layers and
    //! the 1x1 ones fast_convolution::bf16TilesPay() names on AMX tiles (needs a kernel and
    //! bf16Available()); the other layers stay FP32.
    int precision = LineSegmentDetector::PRECISION_FP32;

    //! The kernel's name as fastConvolutionKernels() lists it, "" for cv::dnn's own layers.
    std::string kernelName() const;
    bool operator==(const FastConvolutionSettings& o) const { return kernel == o.kernel && precision == o.precision; }
    bool operator!=(const FastConvolutionSettings& o) const { return !(*this == o); }
};

//! layers/fast_convolution_kernels.cpp: the settings the detector runs with @p p. The kernel is
//! Params::fastConvolutionKernel ("auto" or "": the best vector kernel; other names
//! case-insensitive), or none (cv::dnn's own layers) with fastConvolution off, another backend or
//! target, or "auto" where only the scalar reference runs. Throws cv::Exception: StsNotImplemented
//! (listing what there is) for a kernel this build or CPU does not have, StsOutOfRange for an
//! unknown precision, StsNotImplemented for PRECISION_INT16 (PRECISION_INT8, PRECISION_BF16)
//! without a kernel or without int16Available() (int8Available(), bf16Available()).
CV_EXPORTS FastConvolutionSettings fastConvolutionSettingsFor(const LineSegmentDetector::Params& p);

//! Reads, parses, rewrites and imports @p path into a ready cv::dnn::Net. With a kernel in
//! @p fastConvolution, the dense stride-1 3x3 and 1x1 convolutions and the stride-2 stem go to the
//! module's fast convolution layer, configured for that kernel and precision (see
//! configureFastConvolutions()); without one, everything runs in cv::dnn's own layers.
CV_EXPORTS dnn::Net loadModel(const std::string& path, ModelInfo& info,
                              const FastConvolutionSettings& fastConvolution = FastConvolutionSettings());

//! Same, from bytes already in memory; @p modelName names them in error messages.
CV_EXPORTS dnn::Net loadModelFromBuffer(const std::vector<uchar>& bytes, const std::string& modelName, ModelInfo& info,
                                        const FastConvolutionSettings& fastConvolution = FastConvolutionSettings());

//! layers/fast_convolution_layer.cpp: hands @p settings to every fast convolution layer of @p net,
//! each of which packs its weights for that kernel and precision (its FP32 ones when a forward
//! pass first takes their path); returns how many. The loader
//! calls it right after cv::dnn imports the routed graph; whoever imports one itself (the tests)
//! must call it before the net's first forward, which a layer never configured refuses with
//! cv::Exception (StsError), as a layer that has run refuses new settings (cv::dnn sized its
//! buffers for the old kernel). The settings reach this net's layers only: each imported net has
//! layer objects of its own. Throws cv::Exception (StsBadArg) when @p net has such layers and
//! @p settings no kernel.
CV_EXPORTS int configureFastConvolutions(dnn::Net& net, const FastConvolutionSettings& settings);

//! Whether @p layer of an imported net is a fast convolution layer or an inverted-residual block
//! (for the timing tool's per-layer records).
CV_EXPORTS bool isFastConvolutionLayer(const dnn::Layer& layer);

//! The bytes of a model file, with the loader's checks (exists, not empty, plausible size).
CV_EXPORTS std::vector<uchar> readModelFile(const std::string& path);

//! layers/fast_convolution_kernels.cpp: the fast convolution kernels this build has and this CPU
//! runs, best first, "scalar" (the plain C++ reference) last.
CV_EXPORTS std::vector<std::string> fastConvolutionKernels();

//! Whether this build and CPU run PRECISION_INT16 (AVX-512 VNNI).
CV_EXPORTS bool int16Available();

//! Whether this build and CPU run PRECISION_INT8 (AVX-512 VNNI, as INT16).
CV_EXPORTS bool int8Available();

//! Whether this build and CPU run PRECISION_BF16 (AMX-BF16, the tile state granted by the OS).
CV_EXPORTS bool bf16Available();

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
