// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution layer: a cv::dnn custom layer for the network's dense stride-1
// convolutions, 3x3 (plain and dilated) and 1x1, and its stride-2 3x3 stem, with their ReLU /
// ReLU6 and a residual Add fused. The 3x3 ones are ~80% of M-LSD's operations, and OpenCV 4.6's
// convolution (Debian's build dispatches it up to AVX2, without Winograd) runs them far below
// the FMA peak (doc/performance.md has the figures). The layer lays the data out for its kernel
// (FastConvolutionSettings::kernel, handed over by configureFastConvolutions()) and splits the work
// across threads:
//  - a register-blocked direct kernel (fast_convolution.simd.hpp), which also runs the 1x1 ones;
//  - Winograd F(4x4, 3x3) for the 3x3 layers where it pays (useWinograd), its products run as
//    GEMMs by the 1x1 kernel;
//  - the stem (stride 2) through the direct kernel on the input's 4 phases (forwardStride2);
//  - with PRECISION_INT16 (PRECISION_INT8), the stride-1 3x3 layers on 16-bit (8-bit) integers
//    (forwardInteger, fast_convolution_integer.simd.hpp);
//  - with PRECISION_BF16, the stride-1 3x3 and 1x1 layers on AMX tiles (forwardBf16,
//    fast_convolution_bf16.simd.hpp).
// The graph side, which nodes become this layer's op type, is graph/speed_rewrites.cpp.

#include "../precomp.hpp"
#include "fast_convolution.hpp"
#include "inverted_residual.hpp"

#include <opencv2/dnn/layer.details.hpp>
#include <opencv2/dnn/shape_utils.hpp>

#include <atomic>
#include <cfloat>
#include <climits>
#include <cstring>
#include <functional>
#include <mutex>
#include <unordered_map>

namespace cv {
namespace mlsd {
namespace detail {

namespace {

size_t roundUp(size_t x, size_t a) { return (x + a - 1) / a * a; }

// INT8's inputs are clipped at their kInt8ClipQuantile, estimated from a sample of them in
// kInt8ClipBins bins over [0, the sample's largest]: at the largest value the 255 steps are too
// coarse for the bulk of a ReLU's outputs, and the few values clipped cost less
// (doc/performance.md, "Reduced precision: PRECISION_INT8", has both measured). The sample is a
// 16th of the values, in blocks of kInt8SampleBlock contiguous ones, one per kInt8SampleSpan: it
// reads a 16th of the tensor, where every 16th value would read all of it. A value the sample
// misses can lie beyond its range: a negative one the quantisation reports (forwardInteger), a
// larger or infinite one saturates.
constexpr double kInt8ClipQuantile = 0.9999;
const int kInt8ClipBins = 4096, kInt8SampleBlock = 64, kInt8SampleSpan = 16 * kInt8SampleBlock;
// Below this (or above its inverse) a largest value is treated as none (scale 1): the bins' and
// the quantisation's inverse steps would overflow float.
const double kTinyRange = 1e-30;

} // namespace

namespace fast_convolution {

// The bin that holds the sample's ceil(kInt8ClipQuantile n)-th smallest of its n numbers is the
// one where a histogram of the sample would reach that count; it is found from the few largest
// numbers alone, kept per stripe of blocks in parallel (the same whatever the split). Blocks
// whose largest number is not above the kept ones are skipped.
Int8Sample int8Sample(const float* in, size_t total)
{
    const IntegerKernel kernel = availableIntegerKernel(LineSegmentDetector::PRECISION_INT8);
    CV_Assert(kernel.range && total > 0);
    const size_t blocks = (total + kInt8SampleSpan - 1) / kInt8SampleSpan;
    const size_t size = (blocks - 1) * kInt8SampleBlock + std::min<size_t>(kInt8SampleBlock, total - (blocks - 1) * kInt8SampleSpan);
    // The sought number and the at most keep - 1 above it (n <= size).
    const size_t keep = size - size_t(std::ceil(kInt8ClipQuantile * double(size))) + 1;
    const int stripes = int(std::min<size_t>(blocks, size_t(4 * std::max(1, getNumThreads()))));
    struct Stripe
    {
        float lo = FLT_MAX, hi = -FLT_MAX;
        size_t numbers = 0;
        std::vector<float> top;  // the largest numbers (up to keep), a min-heap
    };
    std::vector<Stripe> parts(stripes);
    parallel_for_(Range(0, stripes), [&](const Range& rs) {
        for (int k = rs.start; k < rs.end; k++)
        {
            float lo = FLT_MAX, hi = -FLT_MAX;
            size_t numbers = 0;
            std::vector<float> top;
            top.reserve(keep);
            const size_t b1 = blocks * (k + 1) / stripes;
            for (size_t b = blocks * k / stripes; b < b1; b++)
            {
                const float* x = in + b * kInt8SampleSpan;
                const int n = int(std::min<size_t>(kInt8SampleBlock, total - b * kInt8SampleSpan));
#if defined(__GNUC__)
                if (b + 4 < b1)
                    __builtin_prefetch(x + 4 * kInt8SampleSpan);
#endif
                // The block's range (NaNs left out) and its NaNs, then its numbers above the
                // kept ones, if any.
                float blo, bhi;
                int nans = 0;
                for (int i = 0; i < n; i++)
                    nans += x[i] != x[i];
                kernel.range(x, size_t(n), blo, bhi);
                if (nans == n)
                    continue;
                numbers += size_t(n - nans);
                lo = std::min(lo, blo);
                hi = std::max(hi, bhi);
                if (top.size() == keep && !(bhi > top.front()))
                    continue;
                for (int i = 0; i < n; i++)
                {
                    const float v = x[i];
                    if (!(v == v))
                        continue;
                    if (top.size() < keep)
                    {
                        top.push_back(v);
                        std::push_heap(top.begin(), top.end(), std::greater<float>());
                    }
                    else if (v > top.front())
                    {
                        std::pop_heap(top.begin(), top.end(), std::greater<float>());
                        top.back() = v;
                        std::push_heap(top.begin(), top.end(), std::greater<float>());
                    }
                }
            }
            parts[k].lo = lo;
            parts[k].hi = hi;
            parts[k].numbers = numbers;
            parts[k].top.swap(top);
        }
    });
    Int8Sample r;
    size_t numbers = 0;
    std::vector<float> top;
    r.lo = FLT_MAX;
    r.hi = -FLT_MAX;
    for (const Stripe& st : parts)
    {
        numbers += st.numbers;
        r.lo = std::min(r.lo, st.lo);
        r.hi = std::max(r.hi, st.hi);
        top.insert(top.end(), st.top.begin(), st.top.end());
    }
    if (numbers == 0)
        r.lo = r.hi = 0.f;
    r.clip = r.hi;
    if (r.lo < 0 || !(r.hi >= kTinyRange && r.hi < 1 / kTinyRange))
        return r;
    // The sought number is the (numbers - below + 1)-th largest, among the kept ones.
    const size_t below = size_t(std::ceil(kInt8ClipQuantile * double(numbers)));
    const size_t rank = numbers - below;  // 0: the largest
    CV_Assert(rank < top.size());
    std::nth_element(top.begin(), top.begin() + rank, top.end(), std::greater<float>());
    const int bins = kInt8ClipBins;
    const float toBin = float(bins / double(r.hi));
    const int bin = std::min(bins - 1, std::max(0, int(top[rank] * toBin)));
    r.clip = double(r.hi) * (bin + 1) / bins;
    return r;
}

} // namespace fast_convolution

namespace {

class FastConvolutionLayer CV_FINAL : public dnn::Layer
{
public:
    explicit FastConvolutionLayer(const dnn::LayerParams& params) : Layer(params)
    {
        dilation = params.get<int>("mlsd_dilation", 1);
        activation = params.get<int>("mlsd_activation", fast_convolution::ACT_NONE);
        residual = params.get<int>("mlsd_residual", 0) != 0;
        stride = params.get<int>("mlsd_stride", 1);
        if (blobs.empty() || blobs.size() > 2 || blobs[0].dims != 4 || blobs[0].type() != CV_32F ||
            (blobs.size() == 2 && (blobs[1].type() != CV_32F || !blobs[1].isContinuous())) ||
            blobs[0].size[2] != blobs[0].size[3] || (blobs[0].size[2] != 3 && blobs[0].size[2] != 1) ||
            dilation < 1 || dilation > 64 || (stride != 1 && stride != 2) ||
            (stride == 2 && (blobs[0].size[2] != 3 || dilation != 1 || params.get<int>("mlsd_residual", 0) != 0)))
            CV_Error(Error::StsBadArg, "mlsd: MlsdFastConvolution '" + name + "' needs a float 3x3 or 1x1 weight, a dilation in 1..64, "
                                       "stride 1 (or 2 for a plain 3x3 without residual)");
        taps = blobs[0].size[2] * blobs[0].size[3];
        cout = blobs[0].size[0];
        cin = blobs[0].size[1];
        if (blobs.size() == 2 && int(blobs[1].total()) != cout)
            CV_Error(Error::StsBadArg, "mlsd: MlsdFastConvolution '" + name + "' has a bias that does not match its weight");
    }

    // The kernel and precision of this layer's net (configureFastConvolutions); the integer and
    // BF16 weights packed for them (the FP32 ones when a forward pass first needs them: packFor).
    // Until then the layer refuses to run (forward). Not once it has run: cv::dnn sized its
    // buffers for the kernel it had.
    void configure(const FastConvolutionSettings& settings)
    {
        CV_Assert(settings.kernel);
        if (hasRun)
            CV_Error(Error::StsError, "mlsd: MlsdFastConvolution '" + name + "' has run already: configure a freshly imported net");
        configured = false;
        kernel = *settings.kernel;

        // The bias, as every path reads it; the FP32 weights are packed when a forward pass first
        // needs them (packFor).
        const int mr = kernel.mr, blocksN = (cout + mr - 1) / mr;
        const float* w = blobs[0].ptr<float>();
        fast_convolution::packBias(blobs.size() == 2 ? blobs[1].ptr<float>() : nullptr, cout, mr, bias);
        blocks = blocksN;
        packed.clear();
        packed.shrink_to_fit();
        wgWeights.clear();
        wgWeights.shrink_to_fit();

        // PRECISION_INT16 and PRECISION_INT8: the 3x3 layers run the integer kernels, direct (the
        // 1x1 ones, memory-bound in M-LSD, stay FP32: doc/performance.md, "Reduced precision").
        // An INT8 layer runs INT16 for the inputs that are not all >= 0: it packs those weights
        // the first time it meets one (forwardInteger).
        const bool int8 = settings.precision == LineSegmentDetector::PRECISION_INT8;
        runsInteger = taps == 9 && stride == 1 && (settings.precision == LineSegmentDetector::PRECISION_INT16 || int8);
        int16Weights = IntegerWeights();
        if (runsInteger)
            packInteger(int8 ? nullptr : w, LineSegmentDetector::PRECISION_INT16, int16Weights);
        int8Weights = IntegerWeights();
        if (runsInteger && int8)
            packInteger(w, LineSegmentDetector::PRECISION_INT8, int8Weights);
        // PRECISION_BF16: the stride-1 layers bf16TilesPay() names run the AMX kernel, direct
        // (on tiles the products cost less than Winograd's transforms would).
        runsBf16 = stride == 1 && settings.precision == LineSegmentDetector::PRECISION_BF16 && fast_convolution::bf16TilesPay(taps, cin, cout);
        if (runsBf16)
            packBf16(w);

        // Winograd F(4x4, 3x3) where it pays (see useWinograd).
        winograd = !runsInteger && !runsBf16 && taps == 9 && stride == 1 && dilation == 1 && cin >= 32 && cout >= 32 && kernel.winogradInput;
        if (winograd)
            zeros.assign(size_t(blocksN) * mr, 0.f);
        configured = true;
    }

    static Ptr<dnn::Layer> create(dnn::LayerParams& params) { return makePtr<FastConvolutionLayer>(params); }

    bool getMemoryShapes(const std::vector<dnn::MatShape>& inputs, const int /*requiredOutputs*/,
                         std::vector<dnn::MatShape>& outputs, std::vector<dnn::MatShape>& internals) const CV_OVERRIDE
    {
        if (inputs.size() != (residual ? 2u : 1u) || inputs[0].size() != 4 || inputs[0][1] != cin)
            CV_Error(Error::StsBadArg, "mlsd: MlsdFastConvolution '" + name + "' expects one NCHW input with " + std::to_string(cin) +
                                       " channels" + (residual ? " and a residual" : ""));
        outputs.assign(1, inputs[0]);
        outputs[0][1] = cout;
        if (stride == 2)
        {
            // auto_pad SAME_UPPER (graph/speed_rewrites.cpp routes no other stride-2 padding).
            outputs[0][2] = (inputs[0][2] + 1) / 2;
            outputs[0][3] = (inputs[0][3] + 1) / 2;
        }
        if (residual && inputs[1] != outputs[0])
            CV_Error(Error::StsBadArg, "mlsd: MlsdFastConvolution '" + name + "': the residual input's shape differs from the output's");
        if (int64(inputs[0][0]) * std::max(cin, cout) * (inputs[0][2] + 8) * (inputs[0][3] + 8) > int64(INT_MAX) / 4)
            CV_Error(Error::StsNoMem, "mlsd: MlsdFastConvolution '" + name + "': the input is too large for its buffers");
        // The importer asks for the output shape while it builds the net, before the kernel is
        // known; the buffers depend on the kernel (forward refuses to run without one).
        if (!configured)
            return false;
        if (runsBf16)
        {
            // Two bf16 are 4 bytes, as a float: each split half of the groups fits a float buffer.
            const Geometry g = bf16Geometry(inputs[0][2], inputs[0][3]);
            const size_t words = size_t(bf16Groups) * (kBf16GroupChannels / 2) * g.planeStride;
            if (words > size_t(INT_MAX))
                CV_Error(Error::StsNoMem, "mlsd: MlsdFastConvolution '" + name + "': the input is too large for its buffers");
            internals.assign(2, dnn::MatShape{1, int(words)});
            return false;
        }
        if (taps == 1)
        {
            // The positions past the last whole tile, run through small zero-padded buffers.
            internals.assign(1, dnn::MatShape{1, cin * kernel.tileSize});
            internals.push_back(dnn::MatShape{1, cout * kernel.tileSize});
            return false;
        }
        if (stride == 2)
        {
            const Stride2Geometry g = stride2Geometry(inputs[0][2], inputs[0][3]);
            internals.assign(1, dnn::MatShape{1, int(size_t(cin) * 4 * g.phaseStride)});
            return false;
        }
        if (runsInteger)
        {
            // A word is 4 bytes a position, as a float: the planes fit a float buffer. INT16's
            // pairs are the more words (an INT8 layer may run either).
            const Geometry g = geometry(inputs[0][2], inputs[0][3], int16Weights.kernel.tileSize);
            internals.assign(1, dnn::MatShape{1, int(size_t(int16Weights.words) * g.planeStride)});
            return false;
        }
        if (useWinograd(inputs[0][2], inputs[0][3]))
            return false;  // band buffers of its own, per thread
        const Geometry g = geometry(inputs[0][2], inputs[0][3], kernel.tileSize);
        internals.assign(1, dnn::MatShape{1, int(size_t(cin) * g.planeStride)});
        return false;
    }

    void forward(InputArrayOfArrays inputsArr, OutputArrayOfArrays outputsArr, OutputArrayOfArrays internalsArr) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        if (!configured)
            CV_Error(Error::StsError, "mlsd: MlsdFastConvolution '" + name + "' has no kernel: its net was imported without "
                                      "cv::mlsd::detail::configureFastConvolutions() (the module's loader calls it)");
        hasRun = true;
        std::vector<Mat> inputs, outputs, internals;
        inputsArr.getMatVector(inputs);
        outputsArr.getMatVector(outputs);
        internalsArr.getMatVector(internals);
        const Mat& src = inputs[0];
        Mat& dst = outputs[0];
        const Mat* skip = residual ? &inputs[1] : nullptr;
        packFor(src.size[2], src.size[3]);
        if (runsBf16)
            return forwardBf16(src, skip, dst, internals);
        if (taps == 1)
            return forward1x1(src, skip, dst, internals);
        if (stride == 2)
            return forwardStride2(src, dst, internals);
        if (runsInteger)
            return forwardInteger(src, skip, dst, internals);
        if (useWinograd(src.size[2], src.size[3]))
            return forwardWinograd(src, skip, dst);
        const int H = src.size[2], W = src.size[3], d = dilation;
        const Geometry g = geometry(H, W, kernel.tileSize);
        float* padded = internals[0].ptr<float>();
        fast_convolution::Problem p = problem();
        p.input = padded;
        p.planeStride = g.planeStride;
        setTapOffsets(p.offsets, g.paddedWidth, d);
        setOutputPlanes(p, H, W, g.paddedWidth);

        for (int n = 0; n < src.size[0]; n++)
        {
            const float* in = src.ptr<float>(n);
            // Zero-padded copy of the input planes (rows of W + 2d, d zero rows above and below).
            parallel_for_(Range(0, cin), [&](const Range& r) {
                for (int c = r.start; c < r.end; c++)
                {
                    float* plane = padded + size_t(c) * g.planeStride;
                    const float* s = in + size_t(c) * H * W;
                    std::fill(plane, plane + size_t(d) * g.paddedWidth + d, 0.f);
                    for (int y = 0; y < H; y++)
                    {
                        float* row = plane + size_t(y + d) * g.paddedWidth + d;
                        std::copy(s + size_t(y) * W, s + size_t(y + 1) * W, row);
                        std::fill(row + W, row + W + 2 * d, 0.f);  // right pad, next row's left pad
                    }
                    std::fill(plane + size_t(H + d) * g.paddedWidth + d, plane + g.planeStride, 0.f);
                }
            });
            p.output = dst.ptr<float>(n);
            p.residual = skip ? skip->ptr<float>(n) : nullptr;
            runParallel(p, int(g.outStride / kernel.tileSize), kernel.run3);
        }
    }

    // Stride 2, auto_pad SAME_UPPER (the stem): the padded input split into its 4 phases (even /
    // odd rows x even / odd columns), so that each tap reads one phase at a constant offset on
    // the Ho x (Wo + 1) output grid, and the stride-1 direct kernel runs it unchanged.
    void forwardStride2(const Mat& src, Mat& dst, std::vector<Mat>& internals)
    {
        const int H = src.size[2], W = src.size[3], Ho = (H + 1) / 2, Wo = (W + 1) / 2;
        const Stride2Geometry g = stride2Geometry(H, W);
        // SAME_UPPER: the total padding is split with the odd one after.
        const int padTop = std::max((Ho - 1) * 2 + 3 - H, 0) / 2, padLeft = std::max((Wo - 1) * 2 + 3 - W, 0) / 2;
        float* phases = internals[0].ptr<float>();
        fast_convolution::Problem p = problem();
        p.input = phases;
        p.planeStride = 4 * g.phaseStride;
        for (int ky = 0; ky < 3; ky++)
            for (int kx = 0; kx < 3; kx++)
                p.offsets[ky * 3 + kx] = int(((ky % 2) * 2 + kx % 2) * g.phaseStride) + (ky / 2) * g.phaseWidth + kx / 2;
        setOutputPlanes(p, Ho, Wo, g.phaseWidth);
        for (int n = 0; n < src.size[0]; n++)
        {
            const float* in = src.ptr<float>(n);
            // Phase (py, px), element (r, c): padded row 2 r + py, column 2 c + px.
            parallel_for_(Range(0, cin * 4), [&](const Range& r) {
                for (int k = r.start; k < r.end; k++)
                {
                    const int c = k / 4, py = (k % 4) / 2, px = k % 2;
                    float* plane = phases + size_t(k) * g.phaseStride;
                    std::fill(plane, plane + g.phaseStride, 0.f);
                    const float* s = in + size_t(c) * H * W;
                    // Columns col with 0 <= 2 col + px - padLeft < W, a branch-free inner loop.
                    const int x0 = px - padLeft, c0 = x0 < 0 ? (1 - x0) / 2 : 0, c1 = std::min(Wo, (W - 1 - x0) / 2) + 1;
                    for (int row = 0; row <= Ho; row++)
                    {
                        const int y = 2 * row + py - padTop;
                        if (y < 0 || y >= H)
                            continue;
                        float* d = plane + size_t(row) * g.phaseWidth;
                        const float* sr = s + size_t(y) * W + x0;
                        for (int col = c0; col < c1; col++)
                            d[col] = sr[2 * col];
                    }
                }
            });
            p.output = dst.ptr<float>(n);
            runParallel(p, int(g.outStride / kernel.tileSize), kernel.run3);
        }
    }

    // Integer data, PRECISION_INT16 and PRECISION_INT8: the weights of one precision for its
    // kernel, with one scale per output channel, and the range its inputs are quantised to.
    struct IntegerWeights
    {
        fast_convolution::IntegerKernel kernel = {"none", 0, 0, 0, nullptr, nullptr, nullptr};
        int words = 0;             // ceil(cin / kernel.channelsPerWord)
        int low = 0, high = 0;     // quantised inputs
        std::vector<int32_t> packed;
        std::vector<float> scale;  // per output channel
    };

    // INT16: inputs are quantised to +-kInt16ActivationLimit, weights to at most +-32767; 8191
    // balances the two errors on M-LSD's layers (doc/performance.md, "Reduced precision"). INT8:
    // inputs that are never negative (a ReLU's: the decoder's 3x3 layers) to 0..255 without a
    // zero point, weights to at most +-127. Either way the weight scale of each output channel
    // is chosen so that the int32 sums cannot overflow whatever the input: sum |w_q| x the
    // largest |x_q| < 2^31.
    static const int kInt16ActivationLimit = 8191, kInt8ActivationLimit = 255;

    // Weights for the integer kernel of @p precision: per output channel the scale that meets
    // both bounds, round(w / scale), 2 (4) input channels to a word, the first in the low bits,
    // packed per block of mr output channels, per word and tap. With @p w null, only the kernel
    // and the layout (the weights and scales are left empty).
    void packInteger(const float* w, int precision, IntegerWeights& iw)
    {
        const bool int8 = precision == LineSegmentDetector::PRECISION_INT8;
        const char* precisionName = int8 ? "PRECISION_INT8" : "PRECISION_INT16";
        iw.kernel = fast_convolution::availableIntegerKernel(precision);
        if (!iw.kernel.run3)
            CV_Error(Error::StsNotImplemented, "mlsd: MlsdFastConvolution '" + name + "': " + precisionName +
                                               " needs AVX-512 VNNI (OpenCV's AVX512_ICL), which this build or CPU lacks");
        const int per = iw.kernel.channelsPerWord, bits = 32 / per, weightLimit = (1 << (bits - 1)) - 1;
        iw.high = int8 ? kInt8ActivationLimit : kInt16ActivationLimit;
        iw.low = int8 ? 0 : -kInt16ActivationLimit;
        const int mr = iw.kernel.mr, blocksN = (cout + mr - 1) / mr, n = cin * 9;
        // Rounding adds at most n / 2 to sum |w_q|: keep n below the budget.
        const double budget = double(INT_MAX / iw.high) - n;
        iw.words = (cin + per - 1) / per;
        if (!w)
            return;
        iw.packed.assign(size_t(blocksN) * iw.words * 9 * mr, 0);
        iw.scale.assign(size_t(blocksN) * mr, 0.f);
        for (int o = 0; o < cout; o++)
        {
            const float* wo = w + size_t(o) * n;
            double top = 0, l1 = 0;
            for (int i = 0; i < n; i++)
            {
                top = std::max(top, double(std::abs(wo[i])));
                l1 += std::abs(wo[i]);
            }
            const double s = top > 0 ? std::max(top / weightLimit, l1 / budget) : 1.0;
            iw.scale[o] = float(s);
            for (int c = 0; c < cin; c++)
                for (int k = 0; k < 9; k++)
                {
                    const int q = std::max(-weightLimit, std::min(weightLimit, int(std::lrint(wo[c * 9 + k] / s))));
                    uint32_t& word = reinterpret_cast<uint32_t&>(iw.packed[((size_t(o / mr) * iw.words + c / per) * 9 + k) * mr + o % mr]);
                    word |= (uint32_t(q) & ((1u << bits) - 1)) << (bits * (c % per));
                }
        }
        scaleNow.assign(iw.scale.size(), 0.f);
    }

    // PRECISION_INT16 and PRECISION_INT8, 3x3: the input quantised with one scale per tensor and
    // forward pass, from its range, into the padded planes of words; the kernel writes the float
    // output planes as the FP32 direct path's. An INT8 layer whose input has a value below 0
    // runs INT16 for that pass: 8 bits without a zero point hold no negative values.
    void forwardInteger(const Mat& src, const Mat* skip, Mat& dst, std::vector<Mat>& internals)
    {
        const int H = src.size[2], W = src.size[3], d = dilation;
        const Geometry g = geometry(H, W, int16Weights.kernel.tileSize);
        uint32_t* planes = reinterpret_cast<uint32_t*>(internals[0].ptr<float>());
        for (int n = 0; n < src.size[0]; n++)
        {
            const float* in = src.ptr<float>(n);
            const size_t total = size_t(cin) * H * W;
            // INT8: scaled by the sample's clipping point, where the sample has a positive value
            // and no negative one and the quantisation finds none either (8 bits without a zero
            // point hold no negative values); else, and for INT16, by the whole input's range.
            bool int8 = false;
            if (int8Weights.kernel.run3)
            {
                const fast_convolution::Int8Sample sample = fast_convolution::int8Sample(in, total);
                if (sample.lo >= 0 && sample.hi > 0)
                {
                    std::atomic<int> negative(0);
                    quantiseInput(in, H, W, g.paddedWidth, g.planeStride, int8Weights, sample.clip, &negative, planes);
                    int8 = negative.load() == 0;
                }
            }
            if (!int8)
            {
                if (int16Weights.packed.empty())
                    packInteger(blobs[0].ptr<float>(), LineSegmentDetector::PRECISION_INT16, int16Weights);
                // The range, per chunk in parallel (cv::minMaxIdx runs on one thread), then over
                // the chunks: the same values whatever the split.
                const size_t chunk = 1 << 16;
                const int chunks = int((total + chunk - 1) / chunk);
                std::vector<float> lows(chunks, 0.f), highs(chunks, 0.f);
                parallel_for_(Range(0, chunks), [&](const Range& r) {
                    for (int k = r.start; k < r.end; k++)
                        int16Weights.kernel.range(in + size_t(k) * chunk, std::min(chunk, total - size_t(k) * chunk), lows[k], highs[k]);
                });
                const double lo = *std::min_element(lows.begin(), lows.end()), hi = *std::max_element(highs.begin(), highs.end());
                quantiseInput(in, H, W, g.paddedWidth, g.planeStride, int16Weights, std::max(-lo, hi), nullptr, planes);
            }

            const IntegerWeights& iw = int8 ? int8Weights : int16Weights;
            fast_convolution::IntegerProblem p;
            p.input = planes;
            p.planeStride = g.planeStride;
            p.words = iw.words;
            setTapOffsets(p.offsets, g.paddedWidth, d);
            p.weights = iw.packed.data();
            p.scale = scaleNow.data();
            p.bias = bias.data();
            p.cout = cout;
            p.output = dst.ptr<float>(n);
            p.activation = activation;
            p.residual = skip ? skip->ptr<float>(n) : nullptr;
            setOutputPlanes(p, H, W, g.paddedWidth);
            const int tiles = int(g.outStride / iw.kernel.tileSize);
            parallel_for_(Range(0, tiles), [&](const Range& r) { iw.kernel.run3(p, r.start, r.end); },
                          std::min(double(tiles), 8.0 * std::max(1, getNumThreads())));
        }
    }

    // The input @p in quantised for @p iw with @p range mapped to iw.high, into the layer's
    // padded planes of words @p planes, and the output scales set to match; a value below 0 met
    // sets @p negative (where given).
    void quantiseInput(const float* in, int H, int W, int paddedWidth, size_t planeStride, const IntegerWeights& iw, double range,
                       std::atomic<int>* negative, uint32_t* planes)
    {
        // An all-zero (or non-finite, or vanishingly small) input keeps scale 1: zeros stay
        // zeros, the rest saturates.
        const float sx = range >= kTinyRange && range < 1 / kTinyRange ? float(range / iw.high) : 1.f;
        for (int o = 0; o < cout; o++)
            scaleNow[o] = sx * iw.scale[o];
        fast_convolution::QuantizeJob j;
        j.input = in;
        j.cin = cin;
        j.height = H;
        j.width = W;
        j.dilation = dilation;
        j.paddedWidth = paddedWidth;
        j.planeStride = planeStride;
        j.invScale = 1.f / sx;
        j.low = iw.low;
        j.high = iw.high;
        j.output = planes;
        j.negative = negative;
        parallel_for_(Range(0, iw.words), [&](const Range& r) { iw.kernel.quantize(j, r.start, r.end); });
    }

    // PRECISION_BF16: input channels per group, one AMX tile's depth; the values of both the
    // inputs and the weights split into two bfloat16, and three of the four products summed
    // (fast_convolution_bf16.simd.hpp says why).
    static const int kBf16GroupChannels = 32;

    // Weights for the BF16 kernel, x = hi + lo, each rounded to nearest even: per block of 16
    // output channels, group of 32 input channels and tap, a tile of 16 rows (input channel
    // pairs) x 16 output channels x 2; zero past cout and cin.
    void packBf16(const float* w)
    {
        bf16Kernel = fast_convolution::availableBf16Kernel();
        if (!bf16Kernel.run)
            CV_Error(Error::StsNotImplemented, "mlsd: MlsdFastConvolution '" + name +
                                               "': PRECISION_BF16 needs Intel AMX-BF16, which this build, CPU or OS lacks");
        const int columns = 16, depth = kBf16GroupChannels, tileValues = columns * depth;
        const int blocksN = (cout + bf16Kernel.blockChannels - 1) / bf16Kernel.blockChannels * bf16Kernel.blockChannels / columns;
        bf16Groups = (cin + depth - 1) / depth;
        packedBf16.assign(size_t(blocksN) * bf16Groups * taps * tileValues, 0);
        packedBf16Low.assign(packedBf16.size(), 0);
        for (int o = 0; o < cout; o++)
            for (int c = 0; c < cin; c++)
                for (int k = 0; k < taps; k++)
                {
                    const size_t tile = (size_t(o / columns) * bf16Groups + c / depth) * taps + k;
                    const int pair = (c % depth) / 2;
                    const size_t at = tile * tileValues + (size_t(pair) * columns + o % columns) * 2 + c % 2;
                    const float x = w[(size_t(o) * cin + c) * taps + k];
                    packedBf16[at] = toBf16(x);
                    const float hi = fromBf16(packedBf16[at]);
                    packedBf16Low[at] = std::isfinite(hi) ? toBf16(x - hi) : 0;  // as the kernel's inputs
                }
    }

    static float fromBf16(uint16_t h)
    {
        const uint32_t u = uint32_t(h) << 16;
        float x;
        std::memcpy(&x, &u, sizeof(x));
        return x;
    }

    // Round to nearest even, as the kernel rounds its inputs; a NaN stays a (quiet) NaN.
    static uint16_t toBf16(float x)
    {
        uint32_t u;
        std::memcpy(&u, &x, sizeof(u));
        if ((u & 0x7FFFFFFFu) > 0x7F800000u)
            return uint16_t((u >> 16) | 0x40u);
        return uint16_t((u + 0x7FFFu + ((u >> 16) & 1u)) >> 16);
    }

    // PRECISION_BF16: the input split into the padded groups (no scale: bfloat16 has FP32's
    // range), then one pass of the kernel, which writes the float output planes.
    void forwardBf16(const Mat& src, const Mat* skip, Mat& dst, std::vector<Mat>& internals)
    {
        const int H = src.size[2], W = src.size[3];
        const Geometry g = bf16Geometry(H, W);
        const size_t groupStride = g.planeStride * (kBf16GroupChannels / 2);
        for (int n = 0; n < src.size[0]; n++)
        {
            fast_convolution::Bf16ConvertJob j;
            j.input = src.ptr<float>(n);
            j.cin = cin;
            j.height = H;
            j.width = W;
            j.pad = taps == 9 ? dilation : 0;
            j.paddedWidth = g.paddedWidth;
            j.groupStride = groupStride;
            j.output = reinterpret_cast<uint32_t*>(internals[0].ptr<float>());
            j.outputLow = reinterpret_cast<uint32_t*>(internals[1].ptr<float>());
            parallel_for_(Range(0, bf16Groups * (H + 1)), [&](const Range& r) { bf16Kernel.convert(j, r.start, r.end); });

            fast_convolution::Bf16Problem p;
            p.input = j.output;
            p.inputLow = j.outputLow;
            p.groupStride = groupStride;
            p.groups = bf16Groups;
            p.taps = taps;
            if (taps == 9)
                setTapOffsets(p.offsets, g.paddedWidth, dilation);
            else
                std::fill(p.offsets, p.offsets + 9, 0);
            p.weights = packedBf16.data();
            p.weightsLow = packedBf16Low.data();
            p.bias = bias.data();  // the kernel reads it for the channels below cout only
            p.cout = cout;
            p.output = dst.ptr<float>(n);
            p.activation = activation;
            p.residual = skip ? skip->ptr<float>(n) : nullptr;
            setOutputPlanes(p, H, W, g.paddedWidth);
            const int tiles = int(g.outStride / bf16Kernel.tileSize);
            parallel_for_(Range(0, tiles), [&](const Range& r) { bf16Kernel.run(p, r.start, r.end); },
                          std::min(double(tiles), 8.0 * std::max(1, getNumThreads())));
        }
    }

    void forward1x1(const Mat& src, const Mat* skip, Mat& dst, std::vector<Mat>& internals)
    {
        const int HW = src.size[2] * src.size[3], T = kernel.tileSize, full = HW / T, rem = HW - full * T;
        fast_convolution::Problem p = problem();
        p.planeStride = p.outStride = size_t(HW);
        for (int n = 0; n < src.size[0]; n++)
        {
            // Whole tiles straight from the input planes into the output planes.
            p.input = src.ptr<float>(n);
            p.output = dst.ptr<float>(n);
            p.residual = skip ? skip->ptr<float>(n) : nullptr;
            runParallel(p, full, kernel.run1);
            if (rem == 0)
                continue;
            float* tailIn = internals[0].ptr<float>();
            float* tailOut = internals[1].ptr<float>();
            std::fill(tailIn, tailIn + size_t(cin) * T, 0.f);
            for (int c = 0; c < cin; c++)
                std::copy(p.input + size_t(c) * HW + size_t(full) * T, p.input + size_t(c + 1) * HW, tailIn + size_t(c) * T);
            fast_convolution::Problem t = p;
            t.input = tailIn;
            t.output = tailOut;
            t.planeStride = t.outStride = size_t(T);
            t.residual = nullptr;
            kernel.run1(t, 0, 1);
            for (int o = 0; o < cout; o++)
            {
                float* d = p.output + size_t(o) * HW + size_t(full) * T;
                std::copy(tailOut + size_t(o) * T, tailOut + size_t(o) * T + rem, d);
                if (p.residual)
                    for (int i = 0; i < rem; i++)
                        d[i] += p.residual[size_t(o) * HW + size_t(full) * T + i];
            }
        }
    }

    // Winograd F(4x4, 3x3), a band of tile rows per job: the band's padded input rows (in m phases),
    // its column chunks transformed, multiplied and transformed back into the band's output rows,
    // and those written into the output planes (plus the residual). Only a band's rows exist
    // beside the input and output, per thread: no padded copy of the whole input, no second
    // output.
    void forwardWinograd(const Mat& src, const Mat* skip, Mat& dst)
    {
        const int H = src.size[2], W = src.size[3], m = fast_convolution::kWinogradM, N = m + 2;
        const WinogradGeometry g = winogradGeometry(H, W);
        // A band is a few chunk rows where there are enough for every thread to have several
        // bands: each band pads two input rows that the band above pads too.
        const int chunkRows = (g.tileRows + g.rowsPerChunk - 1) / g.rowsPerChunk, colChunks = g.tilesPerRow / g.tileCols;
        const int bandTileRows = g.rowsPerChunk * std::max(1, std::min(4, chunkRows / (4 * std::max(1, getNumThreads()))));
        const int bands = (g.tileRows + bandTileRows - 1) / bandTileRows;
        const size_t bandPlane = size_t(m * bandTileRows + 2) * g.rowLen, outBandPlane = size_t(m * bandTileRows) * g.outRowLen;
        for (int n = 0; n < src.size[0]; n++)
        {
            const float* in = src.ptr<float>(n);
            float* out = dst.ptr<float>(n);
            const float* res = skip ? skip->ptr<float>(n) : nullptr;
            parallel_for_(Range(0, bands), [&](const Range& r) {
                // Transformed input, products, the band's padded input and output rows, per
                // thread (kept between calls).
                static thread_local std::vector<float> buf;
                const size_t transformed = size_t(N * N) * (cin + cout) * g.positions;
                const size_t need = transformed + size_t(cin) * bandPlane + size_t(cout) * outBandPlane;
                if (buf.size() < need)
                    buf.assign(need, 0.f);
                float* padded = buf.data() + transformed;
                float* outRows = padded + size_t(cin) * bandPlane;
                for (int band = r.start; band < r.end; band++)
                {
                    const int ty0 = band * bandTileRows, rows = std::min(bandTileRows, g.tileRows - ty0), y0 = m * ty0;
                    // Padded row k of the band holds image row y0 + k - 1 (zeros above and below the
                    // image); phase ph of a row holds image columns m j + ph - 1.
                    for (int c = 0; c < cin; c++)
                        for (int k = 0; k < m * rows + 2; k++)
                        {
                            float* row = padded + size_t(c) * bandPlane + size_t(k) * g.rowLen;
                            std::fill(row, row + g.rowLen, 0.f);
                            const int y = y0 + k - 1;
                            if (y >= 0 && y < H)
                                kernel.winogradSplitRow(in + (size_t(c) * H + y) * W, W, row, g.phaseOffset);
                        }
                    for (int cr = 0; cr < rows; cr += g.rowsPerChunk)
                        for (int chunk = 0; chunk < colChunks; chunk++)
                            winogradChunk(g, padded, bandPlane, cr, std::min(g.rowsPerChunk, rows - cr), chunk * g.tileCols,
                                          outRows, outBandPlane, buf.data());
                    // The band's output rows, from their m phases, into the output planes.
                    for (int o = 0; o < cout; o++)
                        for (int y = y0; y < std::min(H, y0 + m * rows); y++)
                            kernel.winogradMergeRow(outRows + size_t(o) * outBandPlane + size_t(y - y0) * g.outRowLen,
                                                    g.outPhaseOffset, W, res ? res + (size_t(o) * H + y) * W : nullptr,
                                                    out + (size_t(o) * H + y) * W);
                }
            }, bands);
        }
    }

    // The FP32 weights of the path forward() takes for an input of H x W, packed the first time
    // it takes it: a layer holds only what its inputs use. Most 3x3 layers only ever run one of
    // direct and Winograd (whose weights are 4x the direct ones), and the integer and BF16 paths
    // neither. No lock: cv::dnn runs a net's layers one at a time, and one net is never run from
    // two threads at once (cv::dnn::Net is not reentrant; the detector serialises detect()).
    void packFor(int H, int W)
    {
        if (runsBf16 || runsInteger)
            return;
        if (useWinograd(H, W))
        {
            if (wgWeights.empty())
                packWinograd();
        }
        else if (packed.empty())
        {
            // The mr weights of a block side by side, broadcast one by one; the bias is configure()'s.
            fast_convolution::packDirectWeights(blobs[0].ptr<float>(), cout, cin, taps, kernel.mr, packed);
        }
    }

    void packWinograd()
    {
        // U[xi] = (G g G^T) per (o, c), packed per xi as the 1x1 kernel reads weights, with
        // G = [1/4 0 0; -1/6 -1/6 -1/6; -1/6 1/6 -1/6; 1/24 1/12 1/6; 1/24 -1/12 1/6; 0 0 1].
        const int N = fast_convolution::kWinogradM + 2, mr = kernel.mr;
        const double G[6][3] = {{0.25, 0, 0}, {-1.0 / 6, -1.0 / 6, -1.0 / 6}, {-1.0 / 6, 1.0 / 6, -1.0 / 6},
                                {1.0 / 24, 1.0 / 12, 1.0 / 6}, {1.0 / 24, -1.0 / 12, 1.0 / 6}, {0, 0, 1}};
        const float* w = blobs[0].ptr<float>();
        wgWeights.assign(size_t(N * N) * blocks * cin * mr, 0.f);
        // Each output channel writes its own entries: in parallel, as it runs in a first forward pass.
        parallel_for_(Range(0, cout), [&](const Range& r) {
            for (int o = r.start; o < r.end; o++)
                for (int c = 0; c < cin; c++)
                {
                    const float* g = w + (size_t(o) * cin + c) * 9;
                    for (int i = 0; i < N; i++)
                        for (int j = 0; j < N; j++)
                        {
                            double u = 0;
                            for (int ky = 0; ky < 3; ky++)
                                for (int kx = 0; kx < 3; kx++)
                                    u += G[i][ky] * g[ky * 3 + kx] * G[j][kx];
                            wgWeights[((size_t(i * N + j) * blocks + o / mr) * cin + c) * mr + o % mr] = float(u);
                        }
                }
        });
    }

    // The rule comes from per-layer timings of the direct and Winograd paths (the table is in
    // doc/performance.md). The transforms cost per input and output element, the GEMMs save per
    // channel pair: Winograd needs many channels, or large maps where the direct kernel's tiles
    // lose their cache.
    bool useWinograd(int H, int W) const
    {
        const int64 area = int64(H) * W;
        return winograd && ((cin >= 128 && cout >= 128 && area >= 40 * 40) || area >= 128 * 128);
    }

    fast_convolution::Problem problem() const
    {
        return fast_convolution::directProblem(cin, packed.data(), bias.data(), cout, activation);
    }

    // The taps of a stride-1 3x3 convolution with dilation d on padded rows of paddedWidth: one
    // constant offset each (fast_convolution.simd.hpp, "the trick").
    static void setTapOffsets(int* offsets, int paddedWidth, int d)
    {
        for (int ky = 0; ky < 3; ky++)
            for (int kx = 0; kx < 3; kx++)
                offsets[ky * 3 + kx] = (ky * paddedWidth + kx) * d;
    }

    // The kernel (Problem or IntegerProblem) writes rows x width output planes (and adds the
    // residual) itself, from its flattened grid of rows of rowLen positions.
    template <class KernelProblem>
    static void setOutputPlanes(KernelProblem& p, int rows, int width, int rowLen)
    {
        p.outStride = size_t(rows) * width;
        p.outWidth = width;
        p.rowLen = rowLen;
        p.outRows = rows;
    }

    static void runParallel(const fast_convolution::Problem& p, int tiles, void (*run)(const fast_convolution::Problem&, int, int))
    {
        if (tiles <= 0)
            return;
        parallel_for_(Range(0, tiles), [&](const Range& r) { run(p, r.start, r.end); },
                      std::min(double(tiles), 8.0 * std::max(1, getNumThreads())));
    }

    int64 getFLOPS(const std::vector<dnn::MatShape>& inputs, const std::vector<dnn::MatShape>& outputs) const CV_OVERRIDE
    {
        CV_UNUSED(inputs);
        return int64(dnn::total(outputs[0])) * cin * taps * 2;
    }

private:
    struct Geometry
    {
        int paddedWidth;     // padded row length, W + 2d
        size_t outStride;    // H * paddedWidth positions, rounded up to whole tiles (the tiles the kernel runs)
        size_t planeStride;  // padded plane, plus what the last tile's loads read beyond it
    };

    struct WinogradGeometry
    {
        int tileRows, tilesPerRow;       // tiles per row rounded up to whole vectors or kernel tiles
        int rowsPerChunk, tileCols;      // a chunk: tile rows x tile columns
        size_t rowLen, phaseOffset;                   // padded input rows
        size_t positions;                             // per channel in a chunk, whole kernel tiles
        size_t outRowLen, outPhaseOffset;             // output rows
    };

    struct Stride2Geometry
    {
        int phaseWidth;      // phase row length, Wo + 1
        size_t phaseStride;  // one phase plane, (Ho + 1) rows, plus what the last tile's loads read beyond it
        size_t outStride;    // Ho * phaseWidth positions, rounded up to whole tiles (the tiles the kernel runs)
    };

    Stride2Geometry stride2Geometry(int H, int W) const
    {
        Stride2Geometry g;
        const int Ho = (H + 1) / 2, Wo = (W + 1) / 2;
        g.phaseWidth = Wo + 1;
        g.outStride = roundUp(size_t(Ho) * g.phaseWidth, size_t(kernel.tileSize));
        g.phaseStride = roundUp(size_t(Ho + 1) * g.phaseWidth + kernel.tileSize + 2, 16);
        return g;
    }

    WinogradGeometry winogradGeometry(int H, int W) const
    {
        WinogradGeometry g;
        const int m = fast_convolution::kWinogradM;
        g.tileRows = (H + m - 1) / m;
        const int tw = (W + m - 1) / m;
        // Tiles per row in whole kernel tiles when a row holds more than one (the GEMM's positions
        // are whole kernel tiles anyway), else in whole vectors.
        g.tilesPerRow = int(roundUp(size_t(tw), size_t(tw > kernel.tileSize ? kernel.tileSize : kernel.vec)));
        g.phaseOffset = roundUp(size_t(g.tilesPerRow) + 1, 16);  // loads reach P_r[tilesPerRow]
        g.rowLen = size_t(m) * g.phaseOffset;
        // One kernel tile of positions (48 on AVX-512) a chunk where the row allows, else whole
        // rows up to about that.
        const int target = kernel.tileSize;
        g.tileCols = g.tilesPerRow >= target && g.tilesPerRow % target == 0 ? target : g.tilesPerRow;
        g.rowsPerChunk = g.tileCols == g.tilesPerRow ? std::max(1, target / g.tilesPerRow) : 1;
        g.positions = roundUp(size_t(g.rowsPerChunk) * g.tileCols, size_t(kernel.tileSize));
        g.outPhaseOffset = size_t(g.tilesPerRow);
        g.outRowLen = size_t(m) * g.tilesPerRow;
        return g;
    }

    // One chunk of a band: tile rows [ty0, ty0 + rows) x columns [tx0, tx0 + tileCols) of the
    // band's padded rows transformed (V), the N^2 GEMMs (products), transformed back into the
    // band's output rows. @p scratch holds V, then the products.
    void winogradChunk(const WinogradGeometry& g, const float* padded, size_t planeStride, int ty0, int rows, int tx0,
                       float* outRows, size_t outPlaneStride, float* scratch) const
    {
        const int N = fast_convolution::kWinogradM + 2;
        fast_convolution::WinogradChunk w;
        w.padded = padded;
        w.planeStride = planeStride;
        w.rowLen = g.rowLen;
        w.phaseOffset = g.phaseOffset;
        w.cin = cin;
        w.cout = cout;
        w.ty0 = ty0;
        w.rows = rows;
        w.tx0 = tx0;
        w.tileCols = g.tileCols;
        w.positions = g.positions;
        w.V = scratch;
        w.products = scratch + size_t(N * N) * cin * g.positions;
        w.bias = bias.data();
        w.activation = activation;
        w.out = outRows;
        w.outPlaneStride = outPlaneStride;
        w.outRowLen = g.outRowLen;
        w.outPhaseOffset = g.outPhaseOffset;
        // Positions past this chunk's tiles are never read back, but stay zero so that the GEMMs
        // never meet stale denormals or NaNs.
        const size_t used = size_t(w.rows) * g.tileCols;
        for (size_t i = 0; i < size_t(N * N) * cin; i++)
            std::fill(w.V + i * g.positions + used, w.V + (i + 1) * g.positions, 0.f);
        kernel.winogradInput(w);
        fast_convolution::Problem p = problem();
        p.bias = zeros.data();
        p.activation = fast_convolution::ACT_NONE;
        p.planeStride = p.outStride = g.positions;
        for (int xi = 0; xi < N * N; xi++)
        {
            p.input = w.V + size_t(xi) * cin * g.positions;
            p.weights = wgWeights.data() + size_t(xi) * blocks * cin * kernel.mr;
            p.output = w.products + size_t(xi) * cout * g.positions;
            kernel.run1(p, 0, int(g.positions / kernel.tileSize));
        }
        kernel.winogradOutput(w);
    }

    Geometry geometry(int H, int W, int tileSize) const { return paddedGeometry(H, W, dilation, tileSize); }

    // PRECISION_BF16's planes: a 1x1 reads no neighbours, no padding.
    Geometry bf16Geometry(int H, int W) const { return paddedGeometry(H, W, taps == 9 ? dilation : 0, bf16Kernel.tileSize); }

    static Geometry paddedGeometry(int H, int W, int d, int tileSize)
    {
        Geometry g;
        g.paddedWidth = W + 2 * d;
        g.outStride = roundUp(size_t(H) * g.paddedWidth, size_t(tileSize));
        g.planeStride = roundUp(size_t(H + 2 * d) * g.paddedWidth + tileSize + 2 * d, 16);
        return g;
    }

    bool configured = false, hasRun = false;
    fast_convolution::Kernel kernel = {"none", 0, 0, nullptr, nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr};
    int dilation = 1, stride = 1, activation = 0, cin = 0, cout = 0, blocks = 0, taps = 9;
    bool winograd = false, residual = false;
    std::vector<float> packed, bias, wgWeights, zeros;  // packed and wgWeights: see packFor
    // PRECISION_INT16 and PRECISION_INT8 (3x3 only): the INT16 weights (with PRECISION_INT8 the
    // INT8 ones, and the INT16 ones packed only at the first input with a value below 0), and the
    // per-forward scales (the input's folded in).
    bool runsInteger = false;
    IntegerWeights int16Weights, int8Weights;
    std::vector<float> scaleNow;
    // PRECISION_BF16 (3x3 and 1x1): the kernel, the weight tiles of both halves.
    bool runsBf16 = false;
    int bf16Groups = 0;
    fast_convolution::Bf16Kernel bf16Kernel = {"none", 0, 0, nullptr, nullptr};
    std::vector<uint16_t> packedBf16, packedBf16Low;
};

} // namespace

void registerFastConvolutionLayer()
{
    static std::once_flag registered;
    std::call_once(registered, [] { dnn::LayerFactory::registerLayer(kFastConvolutionOp, FastConvolutionLayer::create); });
}

// The layer objects are the net's own: cv::dnn creates one per node of the imported graph
// (Net::getLayer creates it, where the importer has not yet, and the net keeps it for its
// forward passes), so settings given here reach this net and no other.
int configureFastConvolutions(dnn::Net& net, const FastConvolutionSettings& settings)
{
    CV_TRACE_FUNCTION();
    int count = 0;
    for (const std::string& layerName : net.getLayerNames())
    {
        const Ptr<dnn::Layer> layer = net.getLayer(net.getLayerId(layerName));
        if (layer->type == kInvertedResidualOp && !settings.kernel)
            CV_Error(Error::StsBadArg, "mlsd: the network has inverted-residual layers ('" + layerName +
                                       "'), but the settings name no kernel for them");
        if (configureInvertedResidualLayer(*layer, settings))
        {
            count++;
            continue;
        }
        if (layer->type != kFastConvolutionOp)
            continue;
        FastConvolutionLayer* fast = dynamic_cast<FastConvolutionLayer*>(layer.get());
        if (!fast)
            CV_Error(Error::StsBadArg, "mlsd: layer '" + layerName + "' has the op type " + kFastConvolutionOp +
                                       " but is not the module's fast convolution layer");
        if (!settings.kernel)
            CV_Error(Error::StsBadArg, "mlsd: the network has fast convolution layers ('" + layerName +
                                       "'), but the settings name no kernel for them");
        fast->configure(settings);
        count++;
    }
    return count;
}

bool isFastConvolutionLayer(const dnn::Layer& layer)
{
    return layer.type == kFastConvolutionOp || layer.type == kInvertedResidualOp;
}

}}} // namespace cv::mlsd::detail
