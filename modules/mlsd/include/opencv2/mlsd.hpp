// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_HPP
#define OPENCV_MLSD_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/dnn.hpp>

// OpenCV 5 changes the dnn engine, how custom layers are fed, and where cv::LineSegmentDetector
// (the base class below) lives: not supported yet, and refused here rather than half working.
#if CV_VERSION_MAJOR != 4
#error "mlsd needs OpenCV 4 (tested: 4.6 and 4.10); what OpenCV 5 changes for it and the plan: doc/opencv5.md"
#endif
#include "opencv2/mlsd/squares.hpp"
#include "opencv2/mlsd/evaluation.hpp"

/**
@defgroup mlsd M-LSD: deep line segment detection

M-LSD (Gu et al., AAAI 2022) is a light-weight network that predicts, for every cell of a map at half
the input resolution, how likely the cell is the centre of a line segment and the displacements
from that centre to the segment's two end points ("tri-points" representation, after
TP-LSD (Huang et al., ECCV 2020)). This module runs the four released M-LSD models (tiny and large,
320x320 and 512x512 input) through cv::dnn and returns segments where
cv::LineSegmentDetector (LSD (Grompone von Gioi et al., TPAMI 2010)) would, so that it can replace it
behind a `cv::Ptr<cv::LineSegmentDetector>`.

Coordinate convention: segments are in pixels of the image passed to detect(), computed as the
official pipeline does: a network-input coordinate `u` (0..S) maps to `u * W / S` (and `v * H / S`),
so the image spans [0, W] x [0, H] and pixel (i, j) covers [i, i + 1) x [j, j + 1), its centre at
(i + 0.5, j + 0.5); the refinement (Params::refineInImage) reads the image in the same frame, so an
edge between pixel columns 149 and 150 is at x = 150. cv::LineSegmentDetector puts pixel (0, 0)'s
centre at the origin instead (lsd.cpp's +0.5 moves its 2x2 gradient onto the pixel grid), so the same
edge is at 149.5 there: subtract 0.5 from these coordinates to compare them with LSD's.

References (doc/mlsd.bib holds them as BibTeX; in OpenCV's own documentation build, where bibtex is
available, they would be `@cite` keys):
- Gu2022MLSD: G. Gu, B. Ko, S. Go, S.-H. Lee, J. Lee, M. Shin. Towards Light-weight and Real-time
  Line Segment Detection. AAAI 2022.
- Huang2020TPLSD: S. Huang, F. Qin, P. Xiong, N. Ding, Y. He, X. Liu. TP-LSD: Tri-Points Based Line
  Segment Detector. ECCV 2020.
- GromponeVonGioi2010LSD: R. Grompone von Gioi, J. Jakubowicz, J.-M. Morel, G. Randall. LSD: A Fast
  Line Segment Detector with a False Detection Control. IEEE TPAMI 32(4), 2010.
- Sandler2018MobileNetV2: M. Sandler et al. MobileNetV2: Inverted Residuals and Linear Bottlenecks. CVPR 2018.
- Zhou2019LCNN: Y. Zhou, H. Qi, Y. Ma. End-to-End Wireframe Parsing. ICCV 2019 (the sAP definition).
*/

namespace cv {
namespace mlsd {

//! @addtogroup mlsd
//! @{

/** @brief M-LSD line segment detector, a drop-in cv::LineSegmentDetector.

Create it with cv::mlsd::createLineSegmentDetector(). The model file is one of the official ONNX
exports (`mlsd_320x320_tiny.onnx`, ...) or a PyTorch export with NCHW input `[1,4,S,S]` or
`[1,3,S,S]` and the raw 16-map output `[1,16,S/2,S/2]`; the loader rewrites the graph in memory
so that OpenCV's ONNX importer accepts it, the file itself is never changed.

A detector may be shared between threads: detect() calls on one object are serialised (the
underlying cv::dnn::Net is not reentrant). For parallel throughput give each thread its own
detector.
*/
class CV_EXPORTS_W LineSegmentDetector : public cv::LineSegmentDetector
{
public:
    /** Arithmetic of the fast convolution layers (Params::precision). */
    enum Precision
    {
        PRECISION_FP32 = 0, //!< single precision throughout (default)
        /** The 3x3 convolutions on 16-bit integers through AVX-512 VNNI (vpdpwssd, twice FP32's
            multiply-adds per instruction): each input quantised to +-8191 with one scale per
            tensor, taken from its largest magnitude at every forward pass; weights to 16 bits
            with one scale per output channel, bounded so that the 32-bit sums cannot overflow;
            FP32 outputs. The 1x1 convolutions and every other layer stay FP32. Lossy and opt-in:
            doc/performance.md ("Reduced precision") has its speed, its line parity and sAP against
            FP32, and why not 8-bit data. */
        PRECISION_INT16 = 1,
        /** The stride-1 3x3 convolutions and the 1x1 ones with wide enough inputs as bfloat16
            matrix products on Intel AMX tiles (tdpbf16ps): each input and weight split into two
            bfloat16 (about 16 significant bits together) and three of the four products summed,
            in FP32; outputs FP32. The stem, the narrow 1x1 convolutions and every other layer stay
            FP32. Opt-in, and lossy only at FP32's rounding scale; offered only where the CPU has
            AMX-BF16 (Intel Xeon Sapphire Rapids and later): AVX512_BF16's dot products alone
            measured no faster than FP32 on the CPUs tried (doc/performance.md, "PRECISION_BF16
            on AMX tiles", has its speed, line parity and sAP). */
        PRECISION_BF16 = 2,
        /** The 3x3 convolutions on 8-bit integers through AVX-512 VNNI (vpdpbusd, four times
            FP32's multiply-adds per instruction): each input that is never negative (the output
            of a ReLU: every 3x3 layer of the released models) quantised to 0..255 with one scale
            per tensor, taken at every forward pass from the 99.99th percentile of a 16th of its
            values (the few larger values saturate); weights to 8 bits
            with one scale per output channel, bounded so that the 32-bit sums cannot overflow;
            FP32 outputs. A 3x3 input with values below 0, or whose sampled 16th is nowhere above
            0, runs as #PRECISION_INT16 for that pass;
            the 1x1 convolutions and every other layer stay FP32. Lossy and opt-in: it keeps the
            detections (sAP, F) rather than the network's outputs bit for bit;
            doc/performance.md ("Reduced precision: PRECISION_INT8") has its speed, sAP, F and
            line parity against FP32 and INT16. */
        PRECISION_INT8 = 3
    };

    /** @brief Detection settings.

    The default is the drop-in detector: the official pipeline's segments (score > 0.10, top-K
    200, but length > 20 input px instead of its 40), then these stages, in this order, each one switched by its fields:
    1. **validation** (#validateSegments): each segment is moved onto the edge its supporting pixels
       fit (#fitToImage), tested against the image a contrario, as LSD validates its own, and kept
       only when it is meaningful (-log10(NFA) > #nfaThreshold); this is also where detect()'s
       width, prec and nfa come from;
    2. **merging** (#mergeDistance > 0): a segment that lies along a better-scoring one already kept
       (direction within #mergeAngle, both ends within #mergeDistance of its line, overlapping it by
       #mergeOverlap of the shorter's length) is dropped, so that one line gives one segment;
    3. **refinement** (#refineInImage) in the image itself, at its own resolution: position across
       the edge, width and NFA from the image's pixels, end points in LSD's order (#orientByGradient);
    4. **clipping** (#clipToImage) to the image rectangle.

    official() switches them all off: the official M-LSD pipeline's output, exactly (the parity
    tests run it). forEvaluation() and forControlNet() start from it. doc/accuracy.md has what each
    stage changes (near-duplicate rate, precision, recall, sAP) for every model.
    */
    struct CV_EXPORTS_W_SIMPLE Params
    {
        CV_WRAP Params();

        //! @name The official segments: what the network's centre and displacement maps give
        //! @{

        /** Keep a centre only when its score (sigmoid of the centre map, 0..1) is strictly greater
            than this. Default 0.10, as the official pipeline. Range [0, 1]. */
        CV_PROP_RW float scoreThreshold;

        /** Keep a segment only when it is strictly longer than this, measured in pixels of the
            network's S x S input (the image after resizing to the model's input size). The
            official pipeline thresholds the same length in output-map pixels, which are twice as
            large: its 20 map px is 40 here (official()). The default, 20, keeps the shorter
            segments that validation confirms (doc/accuracy.md: recall). On a square image of side
            N a segment of L input px is L * N / S image px long. Range [0, inf). */
        CV_PROP_RW float lengthThreshold;

        /** How many centres, best first, are considered before the two thresholds are applied
            (official default 200). Range [1, 100000]. */
        CV_PROP_RW int topK;

        /** Beyond the official decode (off by default): average each segment's end points with
            those its 3x3 neighbour cells predict for the same segment, weighted by their centre
            score. */
        CV_PROP_RW bool refineEndpoints;
        //! @}

        //! @name Validation: the segment's support in the image, a contrario (LSD's test)
        //! @{

        /** Keep only the segments the image supports (default true): count the pixels of the
            best rectangle along the segment (every band of whole-pixel rows up to 3 network-input
            px either side of it) whose gradient is aligned with the segment's normal within
            #validationAngle, either sign (a thin bright line has opposite gradients on its two
            sides), and keep the segment when -log10(NFA) > #nfaThreshold, NFA being the number of
            tests times the binomial tail of that count, as in LSD. Computed on the network's
            input image (the image resized to the input size, as gray). With it off, detect()
            still measures width, prec and nfa (when asked for) but drops nothing. */
        CV_PROP_RW bool validateSegments;

        /** The angle tolerance of validation, degrees, either side of the normal (LSD's ang_th,
            22.5). A pixel is aligned by chance with probability #validationAngle / 90. Range
            [0.5, 89.5]. */
        CV_PROP_RW float validationAngle;

        /** Validation keeps a segment when -log10(NFA) is strictly greater than this (LSD's
            log_eps, 0: at most one false detection expected per image of noise). Any finite value. */
        CV_PROP_RW float nfaThreshold;

        /** Move each segment onto the line that the aligned pixels of its best rectangle fit
            (weighted by their gradient, its extent unchanged), where the moved segment is better
            supported (default true). The network's displacements are regressed at the output
            map's half resolution; the image's edges are sharper than that. */
        CV_PROP_RW bool fitToImage;
        //! @}

        //! @name Merging: one segment per line
        //! @{

        /** Largest direction difference, degrees, between a segment and a better one for it to
            be a near duplicate. Range [0, 90]. Default 3. */
        CV_PROP_RW float mergeAngle;

        /** Largest distance, network-input pixels, of each end point of a segment from the line
            through a better one for it to be a near duplicate; 0 switches merging off. Range
            [0, inf). Default 2. */
        CV_PROP_RW float mergeDistance;

        /** Smallest overlap of the two segments' extents along the better one's line, as a
            fraction of the shorter one's length, for a near duplicate. Range [0, 1]. Default 0.5. */
        CV_PROP_RW float mergeOverlap;
        //! @}

        //! @name Refinement: where each segment is, in the image itself
        //! @{

        /** Refine each kept segment in the image as given, at its own resolution (default true):
            moved onto the edge its pixels support (every 2 px along it, the strongest gradient
            across it aligned with its normal, sub-pixel, within 1.5 network-input px (4 image px
            at least); a robust least-squares line through the points of its dominant polarity, so
            that a thin bar, whose two sides have opposite polarities, always gives the same
            side; then the same again along that line, square to the edge and close to it), its
            extent along the line kept; then its width and -log10(NFA) measured at its
            own pixels in the image (LSD's test on the best band of five rows along it) and, with
            #validateSegments, the segment dropped where that is not > #nfaThreshold. The network
            decides what is a line, the image where it is: the segments no longer sit up to a grid
            cell off their edge nor move with the network's S x S grid when the image moves. A
            segment with no edge to move onto stays where it is (and is tested there). It reads a
            band of pixels along each segment, never the whole image; segments that become near
            duplicates are merged again (#mergeDistance, in image px). */
        CV_PROP_RW bool refineInImage;

        /** With #refineInImage: order each segment's end points as LSD does, so that walking from
            the first to the second the brighter side is on the left in image coordinates (x
            right, y down), for line descriptors that depend on it (default true); the side is the
            segment's dominant polarity. Off: the order of the official pipeline's displacements. */
        CV_PROP_RW bool orientByGradient;
        //! @}

        //! @name Clipping
        //! @{

        /** Clip every segment to the image rectangle [0, W] x [0, H] (in float; a segment wholly
            outside is dropped). The official pipeline does not clip, and its segments can end
            well outside the image; official() switches this off. Default true. */
        CV_PROP_RW bool clipToImage;
        //! @}

        //! @name Engine: the network's input size, cv::dnn backend and target, the fast convolution
        //! @{

        /** Network input size; empty (default) is the model's own (320x320 or 512x512). The
            network is fully convolutional, so other sizes work (multiples of 32, up to 4096):
            larger finds finer segments and costs more, roughly in proportion to the area. */
        CV_PROP_RW Size inputSize;

        /** Run at the image's aspect ratio instead of stretching it to a square: the longer side
            of the input size is kept and the shorter follows the image (rounded to a multiple of
            32). Fewer pixels for non-square images, hence faster; see doc/accuracy.md for its
            effect on accuracy. Default false (the official pipeline stretches). */
        CV_PROP_RW bool keepAspectRatio;

        /** cv::dnn backend passed to cv::dnn::Net::setPreferableBackend (default
            cv::dnn::DNN_BACKEND_OPENCV). */
        CV_PROP_RW int backend;

        /** cv::dnn target passed to cv::dnn::Net::setPreferableTarget (default
            cv::dnn::DNN_TARGET_CPU). */
        CV_PROP_RW int target;

        /** Run the network's dense convolutions (3x3 and 1x1, ~90% of its operations) through
            this module's own cv::dnn layer instead of cv::dnn's convolution (default true;
            doc/performance.md has the speed-ups measured): vector kernels in OpenCV's universal
            intrinsics, built for the baseline and dispatched at run time (x86-64: SSE4_1, AVX2,
            AVX512_SKX; aarch64: NEON), with Winograd F(4x4, 3x3) where it pays, and the
            encoder's MobileNetV2 blocks (1x1, depthwise 3x3, 1x1) each run as one layer, so that
            their expanded tensors never exist whole (except with PRECISION_BF16). It is used only
            with the OpenCV backend on the CPU target and where a vector kernel exists; elsewhere
            the stock layers run whatever this says. The maps agree with cv::dnn's to ~1e-5 of
            their range, the segments to 0.01 px (see doc/performance.md). Changing it (or
            backend / target so that the choice changes) in setParams() re-imports the model. */
        CV_PROP_RW bool fastConvolution;

        /** Which of the fast convolution's kernels runs (with #fastConvolution): "auto"
            (default) is the best vector kernel this CPU has; "scalar" is the plain C++
            reference the vector kernels are tested against (slower than cv::dnn's own layers:
            for checking, not for speed); or the name of one build, as OpenCV names its
            dispatch modes ("AVX512_SKX", "AVX2", "SSE4_1", "SSE2" or "SSE3" baseline on x86-64,
            "NEON" on aarch64; case-insensitive), to run a narrower one than the CPU allows. A
            kernel this build or CPU does not have is refused with a cv::Exception
            (StsNotImplemented) listing those it has. Changing it in setParams() re-imports the
            model. */
        CV_PROP_RW String fastConvolutionKernel;

        /** #PRECISION_FP32 (default), #PRECISION_INT16, #PRECISION_BF16 or #PRECISION_INT8 (with
            #fastConvolution). INT16 and INT8 need a CPU and build with AVX-512 VNNI (OpenCV's
            AVX512_ICL dispatch mode: Intel Ice Lake and later server cores, AMD Zen 4 and
            later), BF16 one with AMX-BF16 (and a
            Linux that grants the process the tile state); elsewhere, with #fastConvolution off,
            or with a backend or target other than OpenCV's CPU, they are refused with a
            cv::Exception (StsNotImplemented). Changing it in setParams() re-imports the model. */
        CV_PROP_RW int precision;
        //! @}

        /** @brief The official M-LSD pipeline's decode (its `pred_lines`, display settings): score
            > 0.10, length > 20 output-map px (40 input px), top-K 200; no validation, no merging,
            no clipping. Its segments are the official ones to a small fraction of a pixel.
            @return the defaults with those thresholds, #validateSegments and #fitToImage false,
            #mergeDistance 0, #refineInImage, #orientByGradient and #clipToImage false. */
        static Params official();

        /** @brief The evaluation preset: official() with top-K 1000, score > 0, no length threshold.
            With these settings the official weights reproduce the paper's sAP figures; the
            display thresholds drop the low-score segments that recall needs.
            @return official() with those three fields changed. */
        static Params forEvaluation();

        /** @brief The settings of ControlNet's "mlsd" annotator (lllyasviel/ControlNet
            `annotator/mlsd`, its defaults), on official(): score > 0.10, length > 0.1 output-map px (0.2 input px,
            practically no threshold), top-K 200, no clipping, 512 x 512 input. The annotator runs its
            network at the image's own size after resizing the short side to 512 and both sides to
            multiples of 64: set #inputSize to controlNetInputSize() of each image for that. Use it
            with `mlsd_512x512_large.onnx` and draw the result with drawLineMap().
            @return official() with those fields changed. */
        static Params forControlNet();

        /** @brief Reads the fields present in @p fn (names as the members); absent ones keep their value.
            @param fn a map node, e.g. `fs["params"]`; an empty node changes nothing. */
        void read(const FileNode& fn);
        /** @brief Writes all fields, under the members' names.
            @param fs storage open for writing, positioned inside a map. */
        void write(FileStorage& fs) const;
    };

    /** @brief Detects line segments in @p image.

    @param image `CV_8UC1` (gray), `CV_8UC3` (BGR) or `CV_8UC4` (BGRA, alpha ignored), any size,
           continuous or not. Gray and BGRA give the same segments as the equivalent BGR image.
           16-bit images (`CV_16U`, 0..65535) and floating-point ones (`CV_32F`, `CV_64F`, 0..1,
           values outside saturate) of 1, 3 or 4 channels are converted to 8 bits first, as the
           network was trained on 8-bit images; NaN or infinite values are refused.
    @param lines output segments `(x1, y1, x2, y2)` in image pixels, best score first:
           `std::vector<Vec4f>`, `std::vector<Vec4i>` (rounded) or an `Nx1 CV_32FC4` Mat (LSD's
           shape). Empty (no segment) is an ordinary result: drawSegments() and compareSegments()
           take it.
    @param width `Nx1 CV_64F` (or `std::vector<double>`; a `std::vector<float>` gets them
           converted), as LSD's type: the width in image pixels of the band that supports each
           segment, measured from the image: with Params::refineInImage, the band across the edge
           where the gradient stays above half its peak (median along the segment); otherwise the
           best band of pixels along it whose gradient is aligned with it at the network's
           resolution. 0 where no band is supported (possible only with validation off).
    @param prec `Nx1 CV_64F`, as LSD's: the probability that a pixel is aligned by chance,
           Params::validationAngle / 90 (0.25 at the default 22.5 degrees, as the sign of the
           gradient is not used; LSD's oriented test has 0.125 at its own default).
    @param nfa `Nx1 CV_64F`, as LSD's: -log10(NFA) of the segment's supporting rectangle (larger is
           better; > Params::nfaThreshold for every segment kept when validation is on). What
           differs from LSD in meaning: the rectangle is the one along the network's segment that
           the image supports best (not a region grown from the pixels), and the alignment ignores
           the gradient's sign (hence prec).
    Width, prec and nfa are computed only when asked for or when validation is on.
    */
    CV_WRAP virtual void detect(InputArray image, OutputArray lines,
                                OutputArray width = noArray(), OutputArray prec = noArray(),
                                OutputArray nfa = noArray()) CV_OVERRIDE = 0;

    /** @brief Detects line segments and returns each one's confidence.
    @param image as in detect().
    @param lines as in detect().
    @param scores `Nx1 CV_32F` (or `std::vector<float>`), the centre score of each segment
           (the network's confidence, in (0, 1)).
    */
    CV_WRAP virtual void detectWithScores(InputArray image, OutputArray lines, OutputArray scores) = 0;

    /** @brief The squares mode: squares, the official pipeline's name for the quadrilaterals (documents,
    screens, boards) it builds from the segments, as its `pred_squares` (see cv::mlsd::SquareParams for what it computes).

    Runs the network as detect() does (this detector's input size and engine settings), then
    cv::mlsd::decodeSquares() with @p params; this detector's own thresholds do not apply.
    @param image as in detect().
    @param squares the squares, best first, each 4 corners `CV_32SC2` (integers, image
           pixels) in the order top-left, top-right, bottom-right, bottom-left:
           `std::vector<std::vector<Point>>` for example. Empty when none is found.
    @param scores `1xN CV_32F` score of each square (higher is better; may be negative).
    @param lines `1xM CV_32FC4`, the merged lines the corners were found on, image pixels.
    @param corners `1xK CV_32SC2`, every corner candidate, image pixels.
    @param params the squares mode's thresholds and weights (default: the official ones).
    */
    CV_WRAP virtual void detectSquares(InputArray image, OutputArrayOfArrays squares, OutputArray scores = noArray(),
                                       OutputArray lines = noArray(), OutputArray corners = noArray(),
                                       const cv::mlsd::SquareParams& params = cv::mlsd::SquareParams()) = 0;

    /** @brief Draws segments on @p image, exactly as cv::LineSegmentDetector::drawSegments.
    @param image the image to draw on (gray images are converted to BGR, as imgproc does).
    @param lines segments as returned by detect(). */
    CV_WRAP virtual void drawSegments(InputOutputArray image, InputArray lines) CV_OVERRIDE = 0;

    /** @brief Compares two sets of segments, exactly as cv::LineSegmentDetector::compareSegments.
    @param size the image size the segments belong to.
    @param lines1 first set (drawn in blue).
    @param lines2 second set (drawn in red).
    @param image optional output showing both sets.
    @return the number of non-overlapping pixels. */
    CV_WRAP virtual int compareSegments(const Size& size, InputArray lines1, InputArray lines2,
                                        InputOutputArray image = noArray()) CV_OVERRIDE = 0;

    /** @brief The current settings.
    @return a copy of the detector's Params. */
    CV_WRAP virtual cv::mlsd::LineSegmentDetector::Params getParams() const = 0;
    /** @brief Replaces the settings; throws cv::Exception when a field is out of range (the old
    settings then stay).
    @param params the new settings. */
    CV_WRAP virtual void setParams(const cv::mlsd::LineSegmentDetector::Params& params) = 0;

    /** @brief The model's input size, read from the model graph (Params::inputSize may override it).
    @return S x S: 320x320 or 512x512 for the released models. */
    CV_WRAP virtual Size getInputSize() const = 0;
    /** @brief The model variant, read from the model graph (its number of weights).
    @return `"tiny"` (M-LSD-tiny, ~0.6M weights) or `"large"` (M-LSD, ~1.5M). */
    CV_WRAP virtual String getModelVariant() const = 0;
};

/** @brief Loads an M-LSD model and returns a detector.

@param model path of the ONNX file (e.g. `mlsd_512x512_large.onnx`). Its input size and variant
       are read from the graph, not from the name.
@param params detection settings.
@return the detector, ready to use.
@throws cv::Exception when the file is missing or unreadable, is not ONNX, is not an M-LSD graph,
        or cv::dnn cannot run it; the message says which.
*/
CV_EXPORTS_W Ptr<cv::mlsd::LineSegmentDetector> createLineSegmentDetector(
    const String& model, const cv::mlsd::LineSegmentDetector::Params& params = cv::mlsd::LineSegmentDetector::Params());

/** @brief The fast convolution kernels this build and CPU have, best first, for
LineSegmentDetector::Params::fastConvolutionKernel: the dispatched instruction sets the CPU
supports (x86-64: "AVX512_SKX", "AVX2", "SSE4_1"), the baseline build ("SSE2" or "SSE3" on x86-64,
"NEON" on aarch64), and "scalar", the plain C++ reference, last. "auto" runs the first one, or
cv::dnn's own layers where "scalar" is the only one.
@return the kernels' names, best first; never empty ("scalar" is always there).
*/
CV_EXPORTS_W std::vector<String> getFastConvolutionKernels();

/** @brief Turns M-LSD output maps into segments: the decode stages of detect().

The network part of detect() produces @p maps; this is the rest. Useful with another runtime.
The official segments: sigmoid of the centre map (channel 7), 3x3 max-suppression (a cell survives
when it equals its neighbourhood's maximum; ties keep every tied cell), the `topK` best survivors
(ties by lower row-major index), thresholds, then `start = c + (ch 8, ch 9)`,
`end = c + (ch 10, ch 11)`; then validation (when @p image is given), merging and clipping as
@p params says (LineSegmentDetector::Params), scaled to @p imageSize. With
LineSegmentDetector::Params::official() it is the official pipeline's decode.

@param maps `1 x C x h x w` CV_32F blob, C >= 12, channel order as the official models.
@param inputSize the network's input size S (width, height); map pixels are S / w input pixels.
@param imageSize size of the image the segments are reported for.
@param params the decode fields (backend, target and the other engine fields are ignored).
@param lines `Nx1 CV_32FC4`, `std::vector<Vec4f>` or `std::vector<Vec4i>`, best score first.
@param scores `Nx1 CV_32F` centre scores, or noArray().
@param image the image the maps were computed from, as passed to detect() (of @p imageSize):
       validation and the refinement need it; without it (noArray()) both are skipped whatever
       @p params says.
*/
CV_EXPORTS_W void decodeSegments(InputArray maps, Size inputSize, Size imageSize,
                                 const cv::mlsd::LineSegmentDetector::Params& params,
                                 OutputArray lines, OutputArray scores = noArray(), InputArray image = noArray());

/** @brief Draws segments as a line map: the conditioning image of ControlNet's "mlsd" models.

White (255) lines on black, 8-bit single channel, drawn as that annotator does: end points
truncated toward zero to integers, cv::line with 8-connectivity and no anti-aliasing.
@param size the map's size (the image's, for lines from detect()).
@param lines segments `(x1, y1, x2, y2)` in pixels of @p size: `std::vector<Vec4f>`, an `Nx1` or `1xN CV_32FC4`
       Mat (as detect() returns) or `std::vector<Vec4i>`.
@param map output `CV_8UC1` image of @p size.
@param thickness line thickness in pixels (the annotator's 1).
*/
CV_EXPORTS_W void drawLineMap(Size size, InputArray lines, OutputArray map, int thickness = 1);

/** @brief The network input size ControlNet's annotator uses for an image: the short side scaled
to @p resolution, then both sides rounded to the nearest multiple of 64.
@param imageSize the image's size.
@param resolution the annotator's detection resolution (its default 512).
@return the size to put in LineSegmentDetector::Params::inputSize (each side at least 64).
*/
CV_EXPORTS_W Size controlNetInputSize(Size imageSize, int resolution = 512);

//! @}

}} // namespace cv::mlsd

#endif // OPENCV_MLSD_HPP
