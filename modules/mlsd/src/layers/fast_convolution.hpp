// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution layer's interface inside the module: the op type and attributes the graph
// rewrite (graph/speed_rewrites.cpp) gives the nodes it runs, and what the layer
// (fast_convolution_layer.cpp) hands to its kernels: plain pointers and sizes. The graph carries
// only each node's geometry; which kernel and precision the layers run is no attribute but
// FastConvolutionSettings (mlsd_stages.hpp), which the loader hands to the layer objects of the net
// it imported (configureFastConvolutions), so that a name is resolved once, and two nets loaded
// with different settings never share them. The kernels are
// the universal-intrinsics ones (fast_convolution.simd.hpp, one build per instruction set) and
// the plain C++ reference (fast_convolution_scalar.cpp); fast_convolution_kernels.cpp lists
// those this build has and this CPU runs.

#ifndef OPENCV_MLSD_FAST_CONVOLUTION_HPP
#define OPENCV_MLSD_FAST_CONVOLUTION_HPP

#include <opencv2/core/cvdef.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cv {
namespace mlsd {
namespace detail {

//! The op type of the nodes the layer runs. Attributes: mlsd_dilation (of a 3x3; 1 for a 1x1),
//! mlsd_activation (fast_convolution::Activation, applied before the residual), mlsd_residual
//! (1: the node's last input is added to the output), mlsd_stride (2: the stem, a 3x3 with
//! auto_pad SAME_UPPER; absent: 1).
const char* const kFastConvolutionOp = "MlsdFastConvolution";

//! Registers the layer with cv::dnn's LayerFactory under kFastConvolutionOp (once, thread-safe).
void registerFastConvolutionLayer();

namespace fast_convolution {

enum Activation { ACT_NONE = 0, ACT_RELU = 1, ACT_RELU6 = 2 };

struct Problem
{
    const float* input;    //!< cin zero-padded planes, planeStride floats apart
    size_t planeStride;
    int cin;
    int offsets[9];        //!< tap offsets in a padded plane, (ky * Wp + kx) * dilation; {0} for 1x1
    const float* weights;  //!< packed [ceil(cout / MR)][cin][taps][MR], zero beyond cout
    const float* bias;     //!< [ceil(cout / MR) * MR]
    int cout;
    float* output;         //!< cout planes, outStride floats apart, see outWidth
    size_t outStride;
    int activation;        //!< Activation
    const float* residual; //!< added after the activation, laid out as output; or nullptr
    //! 0: output (and residual) hold the flattened positions themselves. Else the positions are
    //! rows of rowLen of which the first outWidth are the layer's: the kernel writes those (and
    //! reads the residual) as outRows x outWidth planes, and drops the rest.
    int outWidth, rowLen, outRows;
};

//! A Problem of packed weights (packDirectWeights) and their bias, everything else zero: the
//! caller sets the planes.
inline Problem directProblem(int cin, const float* weights, const float* bias, int cout, int activation)
{
    Problem p = Problem();
    p.cin = cin;
    p.weights = weights;
    p.bias = bias;
    p.cout = cout;
    p.activation = activation;
    return p;
}

//! Where the flattened position @p q goes in an outRows x outWidth plane (Problem::outWidth > 0),
//! -1 where it is dropped (a padding column, or past the last row).
inline long outputIndex(int q, int outWidth, int rowLen, int outRows)
{
    const int y = q / rowLen, x = q - y * rowLen;
    return y < outRows && x < outWidth ? long(y) * outWidth + x : -1;
}

//! Stores the @p count values of the positions from @p q one by one where outputIndex() places
//! them (plus the residual, when there is one): a vector straddling padding columns or the end.
inline void storeLanes(const float* lanes, int count, int q, float* out, const float* residual, int outWidth, int rowLen,
                       int outRows)
{
    for (int i = 0; i < count; i++)
    {
        const long k = outputIndex(q + i, outWidth, rowLen, outRows);
        if (k >= 0)
            out[k] = residual ? lanes[i] + residual[k] : lanes[i];
    }
}

//! Where the @p vec positions from @p q go when they lie within one output row, -1 when they
//! straddle padding columns or the end (the kernel then stores them lane by lane).
inline long vectorOutputIndex(int q, int vec, int outWidth, int rowLen, int outRows)
{
    const long first = outputIndex(q, outWidth, rowLen, outRows);
    return first >= 0 && outputIndex(q + vec - 1, outWidth, rowLen, outRows) == first + vec - 1 ? first : -1;
}

// Output tile side of the Winograd convolution, F(kWinogradM x kWinogradM, 3x3).
const int kWinogradM = 4;

// One chunk of tile rows of a Winograd F(4x4, 3x3) convolution (fast_convolution.simd.hpp).
struct WinogradChunk
{
    // Input: cin planes, planeStride apart, of padded rows rowLen apart, each row in m phases
    // phaseOffset apart (phase r holds padded columns r, M + r, 2M + r, ...).
    const float* padded;
    size_t planeStride, rowLen, phaseOffset;
    int cin, cout;
    int ty0, rows;         //!< first tile row, tile rows
    int tx0, tileCols;     //!< first tile column, tile columns (a multiple of VEC)
    size_t positions;      //!< floats per channel in V and products (>= rows * tileCols, whole kernel tiles)
    float* V;              //!< [(M + 2)^2][cin][positions], transformed input
    float* products;       //!< [(M + 2)^2][cout][positions], the GEMMs' products
    const float* bias;
    int activation;
    // Output: cout planes, outPlaneStride apart, of rows outRowLen apart in M phases
    // outPhaseOffset apart.
    float* out;
    size_t outPlaneStride, outRowLen, outPhaseOffset;
};

// Output rows of a depthwise 3x3 convolution (the inverted-residual layer's middle step), for one
// channel: out row i, x = activation(bias + sum over ky, kx of weights[3 ky + kx] *
// rows[stride i + ky][stride x + kx - padLeft]). The input rows are padded: readable, and zero,
// from index -1 to width + kDepthwiseSlack - 1, so that no kernel tests a bound (a row above or
// below the image is a padded row of zeros). The output rows lie outWidth apart; a kernel may
// write out[0, (count - 1) outWidth + outWidth rounded up to its vec): what a row's last vector
// spills past its width is overwritten by the rows after it.
struct DepthwiseRows
{
    const float* const* rows;  //!< stride * (count - 1) + 3 input rows
    int count;                 //!< output rows
    int width, stride, padLeft;
    const float* weights;      //!< 9, row by row
    float bias;
    int activation;            //!< Activation
    float* out;
    int outWidth;
};

//! Zero floats a DepthwiseRows' input rows need past their width: the reads of a last vector of
//! up to 16 outputs at stride 2, with room.
const int kDepthwiseSlack = 40;

//! Output (i, x) of a DepthwiseRows, one tap at a time: the reference the vector kernels are
//! tested against (every kernel sums the taps in this order).
inline float depthwiseAt(const DepthwiseRows& r, int i, int x)
{
    float acc = r.bias;
    for (int ky = 0; ky < 3; ky++)
        for (int kx = 0; kx < 3; kx++)
            acc += r.weights[ky * 3 + kx] * r.rows[r.stride * i + ky][r.stride * x + kx - r.padLeft];
    if (r.activation != ACT_NONE)
        acc = acc > 0.f ? acc : 0.f;
    if (r.activation == ACT_RELU6)
        acc = acc < 6.f ? acc : 6.f;
    return acc;
}

// One entry per kernel build; run3 (3x3) and run1 (1x1) compute tiles [tileBegin, tileEnd) of
// tileSize positions for all output channels; mr is the channel blocking of the packed weights.
// The scalar reference has no Winograd transforms (null): the layer then runs its 3x3 layers
// direct.
struct Kernel
{
    const char* name;
    int mr;
    int tileSize;
    void (*run3)(const Problem& p, int tileBegin, int tileEnd);
    void (*run1)(const Problem& p, int tileBegin, int tileEnd);
    int vec;  //!< floats per vector: Winograd tile rows are padded to a multiple of it
    void (*winogradInput)(const WinogradChunk& w);   //!< F(4x4, 3x3) transforms
    void (*winogradOutput)(const WinogradChunk& w);
    void (*depthwise)(const DepthwiseRows& r);       //!< depthwise 3x3, stride 1 or 2
    //! A row of W input floats into the kWinogradM phases of a zeroed padded row (phaseOffset
    //! apart): phase ph holds columns kWinogradM j + ph - 1 (the first, column -1, stays zero).
    void (*winogradSplitRow)(const float* src, int W, float* row, size_t phaseOffset);
    //! The kWinogradM phases of an output row (phase ph holds columns kWinogradM j + ph) into
    //! W floats, plus @p residual's where it is not null.
    void (*winogradMergeRow)(const float* row, size_t phaseOffset, int W, const float* residual, float* dst);
};

//! A bias (or none: zeros) as every kernel reads it: per block of mr output channels, zero past cout.
inline void packBias(const float* b, int cout, int mr, std::vector<float>& bias)
{
    bias.assign(size_t((cout + mr - 1) / mr) * mr, 0.f);
    if (b)
        std::copy(b, b + cout, bias.begin());
}

//! A convolution's weights [cout][cin][taps] packed as run3 / run1 read them: per block of mr
//! output channels, per input channel and tap, the mr weights side by side; zero past cout.
inline void packDirectWeights(const float* w, int cout, int cin, int taps, int mr, std::vector<float>& packed)
{
    packed.assign(size_t((cout + mr - 1) / mr) * cin * taps * mr, 0.f);
    for (int o = 0; o < cout; o++)
        for (int c = 0; c < cin; c++)
            for (int k = 0; k < taps; k++)
                packed[((size_t(o / mr) * cin + c) * taps + k) * mr + o % mr] = w[(size_t(o) * cin + c) * taps + k];
}

//! The weights and the bias (packBias) of a convolution, as the kernels read them.
inline void packDirectWeights(const float* w, const float* b, int cout, int cin, int taps, int mr,
                              std::vector<float>& packed, std::vector<float>& bias)
{
    packDirectWeights(w, cout, cin, taps, mr, packed);
    packBias(b, cout, mr, bias);
}

// The integer 3x3 direct convolutions (fast_convolution_integer.simd.hpp), INT16 and INT8:
// quantised inputs, several channels per 32-bit word (2 x s16 "pairs" or 4 x u8 "quads"), weights
// alike (s16 or s8), int32 sums turned back into floats per output channel. One problem, one
// quantisation job and one kernel entry serve both: the word's layout is the only difference.
struct IntegerProblem
{
    const uint32_t* input; //!< words (ceil(cin / channels per word)) padded planes, planeStride apart
    size_t planeStride;
    int words;
    int offsets[9];        //!< as Problem::offsets
    const int32_t* weights; //!< packed [ceil(cout / MR)][words][9][MR], as the input's words
    const float* scale;    //!< [ceil(cout / MR) * MR]: input scale x weight scale
    const float* bias;     //!< [ceil(cout / MR) * MR]
    int cout;
    float* output;         //!< as Problem::output
    size_t outStride;
    int activation;
    const float* residual; //!< as Problem::residual
    int outWidth, rowLen, outRows;  //!< as Problem's
};

// The quantisation of a layer's input into IntegerProblem::input's padded planes of words.
struct QuantizeJob
{
    const float* input;    //!< cin planes of height x width
    int cin, height, width, dilation;
    int paddedWidth;       //!< padded row length, width + 2 dilation
    size_t planeStride;    //!< of the output planes, in words
    float invScale;        //!< 1 / the input's scale
    int low, high;         //!< quantised values are saturated to [low, high] (no zero point: 0 is 0)
    uint32_t* output;
    std::atomic<int>* negative;  //!< set to 1 where an input below 0 is met (may be null)
};

//! One integer kernel: INT16 (vpdpwssd on 2 x s16) or INT8 (vpdpbusd on 4 x u8 inputs and
//! 4 x s8 weights); channelsPerWord 2 or 4.
struct IntegerKernel
{
    const char* name;
    int mr;
    int tileSize;
    int channelsPerWord;
    void (*run3)(const IntegerProblem& p, int tileBegin, int tileEnd);
    void (*quantize)(const QuantizeJob& j, int wordBegin, int wordEnd);
    //! the smallest and largest x[i] (0 where there are none), NaNs left out
    void (*range)(const float* x, size_t n, float& lo, float& hi);
};

// BF16 convolution, stride-1 3x3 or 1x1, on AMX tiles (fast_convolution_bf16.simd.hpp): inputs
// and weights split into two bfloat16 each, FP32 sums.
struct Bf16Problem
{
    //! groups, groupStride words apart: per padded position its 32 channels as 16 words of
    //! 2 x bf16 (the even channel in the low half); channels past cin zero
    const uint32_t* input;
    const uint32_t* inputLow;  //!< the same of what bf16 leaves out of each input
    size_t groupStride;
    int groups;            //!< ceil(cin / 32)
    int taps;              //!< 9 or 1
    int offsets[9];        //!< as Problem::offsets
    //! per block of 16 output channels, group and tap, a tile of 16 rows (pairs of input channels)
    //! x 16 words (one per output channel: its weights of the pair, 2 x bf16): packed
    //! [ceil(cout / blockChannels) * blockChannels / 16][groups][taps][16][16][2], zero past cout and cin
    const uint16_t* weights;
    const uint16_t* weightsLow;  //!< the same of what bf16 leaves out of each weight
    const float* bias;     //!< [cout] (read for the channels below cout only)
    int cout;
    float* output;         //!< as Problem::output
    size_t outStride;
    int activation;
    const float* residual; //!< as Problem::residual
    int outWidth, rowLen, outRows;  //!< as Problem's
};

// A layer's input as Bf16Problem::input's padded groups.
struct Bf16ConvertJob
{
    const float* input;    //!< cin planes of height x width
    int cin, height, width;
    int pad;               //!< zero rows and columns around the planes: the dilation of a 3x3, 0 for a 1x1
    int paddedWidth;       //!< width + 2 pad
    size_t groupStride;    //!< words from one group to the next, 16 per padded position and slack
    uint32_t* output;
    uint32_t* outputLow;   //!< what bf16 leaves out of each input, alike
};

struct Bf16Kernel
{
    const char* name;
    int tileSize;          //!< positions per tile of run()
    int blockChannels;     //!< output channels per step: cout is padded to a multiple of it
    void (*run)(const Bf16Problem& p, int tileBegin, int tileEnd);
    //! jobs groups x (height + 1): a row of a group each, and each group's padding
    void (*convert)(const Bf16ConvertJob& j, int jobBegin, int jobEnd);
};

//! Which stride-1 layers PRECISION_BF16 runs on tiles: every 3x3, and the 1x1 layers whose input
//! fills the kernel's groups of 32 channels (or whose output is wide). The kernel converts each
//! input into its two halves and pads the channels to whole groups, which the few products of a
//! narrow 1x1 do not repay (doc/performance.md has the per-layer times); those stay FP32.
inline bool bf16TilesPay(int taps, int cin, int cout)
{
    return taps == 9 || cin >= 64 || (cin >= 32 && cout >= 128);
}

//! The BF16 kernel where this build has it, this CPU has AMX-BF16 and the OS lets the process
//! use the tile state (run null elsewhere); fast_convolution_kernels.cpp.
Bf16Kernel availableBf16Kernel();

//! The integer kernel of @p precision (LineSegmentDetector::PRECISION_INT16 or PRECISION_INT8)
//! this build has and this CPU runs (run3 null where there is none: the build lacks AVX512_ICL,
//! or the CPU VNNI); fast_convolution_kernels.cpp.
IntegerKernel availableIntegerKernel(int precision);

//! What PRECISION_INT8 scales a layer's input by (fast_convolution_layer.cpp says why): of a
//! sample of the @p total values at @p x, the first 64 of every 1024 (NaNs left out), the smallest
//! and largest number (0 and 0 where there is none) and, where the smallest is >= 0 and the
//! largest positive and finite, the clipping point: the upper edge of the bin, of 4096 over
//! [0, largest], that holds the ceil(0.9999 n)-th smallest of its n numbers (else the largest).
//! The same whatever the thread count. Needs the INT8 kernel (availableIntegerKernel).
struct Int8Sample
{
    float lo = 0.f, hi = 0.f;
    double clip = 0;
};
CV_EXPORTS Int8Sample int8Sample(const float* x, size_t total);

//! The plain C++ reference kernel (fast_convolution_scalar.cpp), name "scalar".
Kernel scalarKernel();

//! The kernels this build has and this CPU runs, best first (dispatched instruction sets, then
//! the baseline's), then the scalar reference; fast_convolution_kernels.cpp. The entries live as
//! long as the program: FastConvolutionSettings points at them.
const std::vector<Kernel>& availableKernels();

} // namespace fast_convolution
}}} // namespace cv::mlsd::detail

#endif
