// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution layer (src/layers/fast_convolution_layer.cpp) on one-layer graphs: its
// scalar reference kernel against cv::dnn's own convolution, and every vector kernel this build
// and CPU have (fast_convolution_kernels.cpp) against the scalar one; the detector with each.

#include "test_precomp.hpp"
#include "../src/graph/graph_rewrites.hpp"
#include "test_onnx_builder.hpp"

#include "../src/mlsd_stages.hpp"
#include "../src/layers/fast_convolution.hpp"

#include <opencv2/dnn.hpp>

namespace opencv_test { namespace {

struct ConvCase
{
    int cin, cout, h, w, k, dilation;
    std::string activation;  // "", "Relu" or "Clip6"
    bool residual;           // then y = Add(activation(conv(x)), x), cin == cout (false when left out)
};

std::ostream& operator<<(std::ostream& os, const ConvCase& c)
{
    return os << c.cin << "->" << c.cout << " " << c.h << "x" << c.w << " k" << c.k << " d" << c.dilation << " " << c.activation
              << (c.residual ? " +x" : "");
}

// x -> Conv (stride 1, "same" padding) [-> Relu | Clip(0, 6)] -> y, random weights and bias.
onnx::ModelProto convModel(const ConvCase& c, int stride = 1, int group = 1)
{
    using namespace onnx_builder;
    RNG rng(12345);
    onnx::ModelProto m = model("conv");
    onnx::GraphProto* g = m.mutable_graph();
    addValue(g->add_input(), "x", {1, c.cin, c.h, c.w});
    addValue(g->add_output(), "y", {1, c.cout, c.h, c.w});
    addFloatTensor(g, "w", {c.cout, c.cin / group, c.k, c.k}, rng, 1.f / std::sqrt(float(c.cin * c.k * c.k)));
    addFloatTensor(g, "b", {c.cout}, rng, 0.5f);
    const std::string convOut = c.activation.empty() ? (c.residual ? "u" : "y") : "t";
    onnx::NodeProto* n = addNode(g, "Conv", "conv", {"x", "w", "b"}, {convOut});
    const int64_t pad = c.k == 3 ? c.dilation : 0;
    addInts(n, "kernel_shape", {c.k, c.k});
    addInts(n, "strides", {stride, stride});
    addInts(n, "dilations", {c.dilation, c.dilation});
    addInts(n, "pads", {pad, pad, pad, pad});
    if (group != 1)
        addInt(n, "group", group);
    if (!c.activation.empty())
    {
        onnx::NodeProto* r = addNode(g, c.activation == "Relu" ? "Relu" : "Clip", "act", {"t"}, {c.residual ? "u" : "y"});
        if (c.activation == "Clip6")
        {
            addFloat(r, "min", 0.f);
            addFloat(r, "max", 6.f);
        }
    }
    if (c.residual)
        addNode(g, "Add", "add", {"u", "x"}, {"y"});
    return m;
}

// The fast convolution settings of the detector with Params::fastConvolutionKernel @p kernel.
cv::mlsd::detail::FastConvolutionSettings settingsFor(const std::string& kernel,
                                                      int precision = cv::mlsd::LineSegmentDetector::PRECISION_FP32)
{
    cv::mlsd::LineSegmentDetector::Params p;
    p.fastConvolutionKernel = kernel;
    p.precision = precision;
    return cv::mlsd::detail::fastConvolutionSettingsFor(p);
}

// @p m imported, its fast convolution layers (if routed) given @p settings as the loader does;
// how many were configured into @p configured where given.
dnn::Net importConfigured(const onnx::ModelProto& m, const cv::mlsd::detail::FastConvolutionSettings& settings,
                          int* configured = nullptr)
{
    const std::string bytes = onnx_builder::serialize(m);
    dnn::Net net = dnn::readNetFromONNX(bytes.data(), bytes.size());
    const int n = cv::mlsd::detail::configureFastConvolutions(net, settings);
    if (configured)
        *configured = n;
    return net;
}

// The output of @p m (importConfigured with @p settings) for @p input; its layer types into
// @p types where given.
Mat forward(const onnx::ModelProto& m, const Mat& input, std::vector<std::string>* types = nullptr,
            const cv::mlsd::detail::FastConvolutionSettings& settings = cv::mlsd::detail::FastConvolutionSettings())
{
    dnn::Net net = importConfigured(m, settings);
    net.setInput(input);
    Mat out = net.forward().clone();
    if (types)
        for (const std::string& name : net.getLayerNames())
            types->push_back(net.getLayer(name)->type);
    return out;
}

// The kernels this build and CPU have, best first, "scalar" last.
std::vector<std::string> kernels() { return cv::mlsd::detail::fastConvolutionKernels(); }

class Mlsd_FastConvolution : public testing::TestWithParam<ConvCase> {};

std::string convCaseName(const testing::TestParamInfo<ConvCase>& info);

TEST_P(Mlsd_FastConvolution, every_kernel_matches_the_scalar_one_and_cv_dnn)
{
    const ConvCase c = GetParam();
    Mat input(std::vector<int>{1, c.cin, c.h, c.w}, CV_32F);
    const float range = c.activation == "Clip6" ? 30.f : 3.f;  // enough to reach the clip
    randu(input, -range, range);
    const onnx::ModelProto stock = convModel(c);
    const Mat ref = forward(stock, input);
    const double maxRef = cv::norm(ref, NORM_INF), tolerance = 2e-5 * std::max(1.0, maxRef);
    // And it is not trivially equal: the activation did clip something, or there is none.
    if (c.activation == "Clip6")
    {
        EXPECT_EQ(maxRef, 6.0);
    }
    Mat scalar;
    std::vector<std::string> names = kernels();
    ASSERT_EQ(names.back(), "scalar");
    std::rotate(names.begin(), names.end() - 1, names.end());  // the scalar one first
    for (const std::string& kernel : names)
    {
        SCOPED_TRACE("kernel " + kernel);
        onnx::ModelProto routed = stock;
        ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
        std::vector<std::string> types;
        const Mat got = forward(routed, input, &types, settingsFor(kernel));
        // Routed: one MlsdFastConvolution layer with the activation folded in, nothing else.
        EXPECT_EQ(std::count(types.begin(), types.end(), "MlsdFastConvolution"), 1);
        EXPECT_EQ(std::count(types.begin(), types.end(), "ReLU") + std::count(types.begin(), types.end(), "ReLU6"), 0);
        EXPECT_EQ(std::count(types.begin(), types.end(), "Eltwise") + std::count(types.begin(), types.end(), "NaryEltwise"), 0);
        ASSERT_EQ(got.size, ref.size);
        if (kernel == "scalar")
        {
            EXPECT_LE(cv::norm(ref, got, NORM_INF), tolerance) << c << ": scalar kernel against cv::dnn, max |ref| " << maxRef;
            scalar = got;
        }
        else
        {
            EXPECT_LE(cv::norm(scalar, got, NORM_INF), tolerance) << c << ": " << kernel << " against the scalar kernel, max |ref| " << maxRef;
        }
    }
}

// The float data of initializer @p name of @p m.
std::vector<float> initializer(const onnx::ModelProto& m, const std::string& name)
{
    for (const onnx::TensorProto& t : m.graph().initializer())
        if (t.name() == name)
            return std::vector<float>(t.float_data().begin(), t.float_data().end());
    return std::vector<float>();
}

// What the layer does after the sum @p v for case @p c: the activation, then the residual
// (@p x, the input at that place; cin == cout there), for the tests' emulations.
float finished(const ConvCase& c, float v, float x)
{
    if (!c.activation.empty())
        v = std::max(v, 0.f);
    if (c.activation == "Clip6")
        v = std::min(v, 6.f);
    return c.residual ? v + x : v;
}

// Case @p c on random input (reaching the clip of a Clip6; never negative with @p nonNegative,
// as a ReLU's output, but for -1 at @p negativeAt where that is >= 0): cv::dnn's own convolution
// and the routed layer with the reduced @p precision, for the tests of INT16, INT8 and BF16.
struct ReducedRun
{
    onnx::ModelProto stock;
    Mat input, ref, got;
};

ReducedRun runReduced(const ConvCase& c, int precision, bool nonNegative = false, int negativeAt = -1)
{
    ReducedRun r;
    r.input.create(std::vector<int>{1, c.cin, c.h, c.w}, CV_32F);
    const float range = c.activation == "Clip6" ? 30.f : 3.f;
    randu(r.input, nonNegative ? 0.f : -range, range);
    if (negativeAt >= 0 && size_t(negativeAt) < r.input.total())
        r.input.ptr<float>()[negativeAt] = -1.f;
    r.stock = convModel(c);
    r.ref = forward(r.stock, r.input);
    onnx::ModelProto routed = r.stock;
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
    std::vector<std::string> types;
    r.got = forward(routed, r.input, &types, settingsFor("auto", precision));
    EXPECT_EQ(std::count(types.begin(), types.end(), "MlsdFastConvolution"), 1);
    EXPECT_EQ(r.got.size, r.ref.size);
    return r;
}

// The numbers of INT8's sample of @p x, as fast_convolution.hpp documents it: the first 64
// values of every 1024, the NaNs left out.
std::vector<float> int8SampleNumbers(const float* x, size_t total)
{
    std::vector<float> sample;
    for (size_t start = 0; start < total; start += 1024)
        for (size_t i = start; i < std::min(total, start + 64); i++)
            if (x[i] == x[i])
                sample.push_back(x[i]);
    return sample;
}

// INT8's clipping point of @p x (its numbers all >= 0, some > 0): the 99.99th percentile of its
// sample in 4096 bins over [0, the sample's largest], the bin's upper edge. A histogram here, as
// the documentation puts it; the layer finds the same bin from the sample's largest values.
double int8ClipPoint(const float* x, size_t total)
{
    const std::vector<float> sample = int8SampleNumbers(x, total);
    const double hi = *std::max_element(sample.begin(), sample.end());
    const int bins = 4096;
    std::vector<int64_t> histogram(bins, 0);
    const float toBin = float(bins / hi);
    for (float v : sample)
        histogram[std::min(bins - 1, std::max(0, int(v * toBin)))]++;
    const int64_t below = int64_t(std::ceil(0.9999 * double(sample.size())));
    int64_t seen = 0;
    for (int b = 0; b < bins; b++)
        if ((seen += histogram[b]) >= below)
            return hi * (b + 1) / bins;
    return hi;
}

// What the integer layer computes for case @p c on @p input, worked out here in 64-bit integers
// with the scales chosen as fast_convolution_layer.cpp documents them: inputs to [xLow, xHigh]
// by their largest magnitude (INT16) or their clipping point (INT8: int8ClipPoint), no zero
// point, weights to +-wLimit by the larger of max|w| / wLimit and sum|w| / (INT_MAX / xHigh - n)
// per output channel, exact integer sums.
Mat integerEmulation(const ConvCase& c, const ReducedRun& run, int xLow, int xHigh, int wLimit)
{
    const Mat& input = run.input;
    const int n = c.cin * 9, H = c.h, W = c.w, d = c.dilation;
    const std::vector<float> w = initializer(run.stock, "w"), b = initializer(run.stock, "b");
    double lo = 0, hi = 0;
    cv::minMaxIdx(input.reshape(1, 1), &lo, &hi);
    const double range = xLow == 0 ? int8ClipPoint(input.ptr<float>(), input.total()) : std::max(-lo, hi);
    const float sx = float(range / xHigh), inv = 1.f / sx;
    std::vector<int> xq(input.total());
    for (size_t i = 0; i < xq.size(); i++)
        xq[i] = std::max(xLow, std::min(xHigh, int(std::lrint(input.ptr<float>()[i] * inv))));
    Mat expected(run.got.dims, run.got.size.p, CV_32F);
    for (int o = 0; o < c.cout; o++)
    {
        double top = 0, l1 = 0;
        for (int i = 0; i < n; i++)
        {
            top = std::max(top, double(std::abs(w[size_t(o) * n + i])));
            l1 += std::abs(w[size_t(o) * n + i]);
        }
        const double s = std::max(top / wLimit, l1 / (double(INT_MAX / xHigh) - n));
        std::vector<int> wq(n);
        for (int i = 0; i < n; i++)
            wq[i] = int(std::lrint(w[size_t(o) * n + i] / s));
        const float scale = sx * float(s);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
            {
                int64_t acc = 0;
                for (int ci = 0; ci < c.cin; ci++)
                    for (int ky = 0; ky < 3; ky++)
                        for (int kx = 0; kx < 3; kx++)
                        {
                            const int yy = y + (ky - 1) * d, xx = x + (kx - 1) * d;
                            if (yy >= 0 && yy < H && xx >= 0 && xx < W)
                                acc += int64_t(wq[ci * 9 + ky * 3 + kx]) * xq[(size_t(ci) * H + yy) * W + xx];
                        }
                EXPECT_LT(std::abs(acc), int64_t(INT_MAX)) << "the scales let a sum overflow 32 bits";
                const float v = float(acc) * scale + b[o];
                const size_t at = (size_t(o) * H + y) * W + x;
                expected.ptr<float>()[at] = finished(c, v, c.residual ? input.ptr<float>()[at] : 0.f);
            }
    }
    return expected;
}

// PRECISION_INT16 (3x3 layers; the 1x1 ones stay FP32): the layer against the same quantisation
// worked out here in 64-bit integers (integerEmulation: 14-bit inputs, 16-bit weights), to float
// rounding; and against cv::dnn's FP32 convolution within what 14-bit data allow.
TEST_P(Mlsd_FastConvolution, int16_matches_its_quantisation_and_cv_dnn)
{
    const ConvCase c = GetParam();
    if (c.k != 3)
        return;
    if (!cv::mlsd::detail::int16Available())
        MLSD_SKIP("PRECISION_INT16: this build or CPU has no AVX-512 VNNI");
    const ReducedRun run = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_INT16);
    ASSERT_FALSE(HasFailure());
    const double maxRef = cv::norm(run.ref, NORM_INF);
    const double err = cv::norm(run.ref, run.got, NORM_INF);
    EXPECT_LE(err, 2e-3 * std::max(1.0, maxRef)) << c << ": against cv::dnn's FP32 convolution";
    std::printf("[ int16 ] %-28s max |int16 - fp32| %.2e of max |fp32| %.2f\n", convCaseName(testing::TestParamInfo<ConvCase>(c, 0)).c_str(),
                err, maxRef);
    if (c.h * c.w > 64 * 64)
        return;  // the emulation is plain loops: the small cases cover every path
    const Mat expected = integerEmulation(c, run, -8191, 8191, 32767);
    EXPECT_LE(cv::norm(expected, run.got, NORM_INF), 1e-5 * std::max(1.0, maxRef)) << c << ": against its own quantisation";
}

// PRECISION_INT8, on an input that is never negative (as the decoder's, a ReLU's outputs): the
// layer against the same quantisation worked out in 64-bit integers (integerEmulation: inputs to
// 0..255 from their clipping point, 8-bit weights), to float rounding, and against cv::dnn's FP32
// convolution within what 8-bit data allow (relative to the larger of the output's and the
// input's range: a ReLU6 clips the first, not the quantisation step). On an input with negative values the layer runs
// INT16 for that pass: bit for bit the INT16 layer's result.
TEST_P(Mlsd_FastConvolution, int8_matches_its_quantisation_and_cv_dnn)
{
    const ConvCase c = GetParam();
    if (c.k != 3)
        return;
    if (!cv::mlsd::detail::int8Available())
        MLSD_SKIP("PRECISION_INT8: this build or CPU has no AVX-512 VNNI");
    const ReducedRun run = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_INT8, true);
    ASSERT_FALSE(HasFailure());
    const double maxRef = cv::norm(run.ref, NORM_INF);
    const double err = cv::norm(run.ref, run.got, NORM_INF);
    const double scale = std::max(std::max(1.0, maxRef), cv::norm(run.input, NORM_INF));
    EXPECT_LE(err, 2.5e-2 * scale) << c << ": against cv::dnn's FP32 convolution";
    std::printf("[ int8 ] %-28s max |int8 - fp32| %.2e of max |fp32| %.2f\n", convCaseName(testing::TestParamInfo<ConvCase>(c, 0)).c_str(),
                err, maxRef);
    if (c.h * c.w > 64 * 64)
        return;  // the emulation is plain loops: the small cases cover every path
    const Mat expected = integerEmulation(c, run, 0, 255, 127);
    EXPECT_LE(cv::norm(expected, run.got, NORM_INF), 1e-5 * std::max(1.0, maxRef)) << c << ": against its own quantisation";

    theRNG().state = 2024;  // both on the same input
    const ReducedRun signedInt8 = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_INT8);
    theRNG().state = 2024;
    const ReducedRun signedInt16 = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_INT16);
    ASSERT_FALSE(HasFailure());
    EXPECT_EQ(cv::norm(signedInt8.got, signedInt16.got, NORM_INF), 0.0) << c << ": a signed input runs INT16";

    // One negative value where the clipping point's sample does not look (value 100 of the first
    // 1024: past the first 64): the quantisation sees it, and the pass runs INT16.
    theRNG().state = 2025;
    const ReducedRun hiddenInt8 = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_INT8, true, 100);
    theRNG().state = 2025;
    const ReducedRun hiddenInt16 = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_INT16, true, 100);
    ASSERT_FALSE(HasFailure());
    EXPECT_EQ(cv::norm(hiddenInt8.got, hiddenInt16.got, NORM_INF), 0.0) << c << ": one negative value outside the sample runs INT16";
}

// One INT8 layer object over passes: a signed input after non-negative ones runs INT16 (its
// weights packed then, at the first such input), and the pass after it INT8 again; each pass bit
// for bit what a fresh net of that precision gives.
TEST(Mlsd_FastConvolution, int8_layer_runs_int16_for_a_later_signed_input_and_int8_after_it)
{
    if (!cv::mlsd::detail::int8Available())
        MLSD_SKIP("PRECISION_INT8: this build or CPU has no AVX-512 VNNI");
    const int INT8 = cv::mlsd::LineSegmentDetector::PRECISION_INT8, INT16 = cv::mlsd::LineSegmentDetector::PRECISION_INT16;
    const ConvCase c{64, 64, 40, 40, 3, 1, "Relu"};
    onnx::ModelProto routed = convModel(c);
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
    const float lows[] = {0.f, -3.f, 0.f};
    const int precisions[] = {INT8, INT16, INT8};
    int configured = 0;
    dnn::Net net = importConfigured(routed, settingsFor("auto", INT8), &configured);
    ASSERT_EQ(configured, 1);
    for (int pass = 0; pass < 3; pass++)
    {
        SCOPED_TRACE("pass " + std::to_string(pass));
        Mat input(std::vector<int>{1, c.cin, c.h, c.w}, CV_32F);
        randu(input, lows[pass], 3.f);
        net.setInput(input);
        const Mat got = net.forward().clone();
        const Mat fresh = forward(routed, input, nullptr, settingsFor("auto", precisions[pass]));
        ASSERT_EQ(got.size, fresh.size);
        EXPECT_EQ(cv::norm(got, fresh, NORM_INF), 0.0);
    }
}

// INT8's clipping point (fast_convolution::int8Sample) against the histogram of its sample
// (int8ClipPoint) to the bit, at 1, 3 and 8 threads: heavy-tailed values with ties, zeros and
// NaNs, samples long enough that the point lies a few dozen values below the largest, a last
// block shorter than 64 and a tensor shorter than one block; and the ranges that decide INT16
// instead (a negative value in the sample, a sample with nothing above 0).
TEST(Mlsd_FastConvolution, int8_clipping_point_is_its_sample_histograms)
{
    if (!cv::mlsd::detail::int8Available())
        MLSD_SKIP("PRECISION_INT8: this build or CPU has no AVX-512 VNNI");
    const int threads = getNumThreads();
    RNG rng(31);
    for (size_t total : {size_t(50), size_t(1024 * 7 + 40), size_t(1024 * 1000 + 1000), size_t(1 << 22) + 17})
    {
        std::vector<float> x(total);
        for (float& v : x)
        {
            const double u = rng.uniform(0.0, 1.0);
            // 30% zeros (a ReLU's), 1% NaN, the rest log-normal rounded to 1/8: long tail, ties.
            v = u < 0.3 ? 0.f : u < 0.31 ? std::numeric_limits<float>::quiet_NaN()
                                         : float(std::floor(std::exp(rng.gaussian(1.5)) * 8) / 8);
        }
        const double expected = int8ClipPoint(x.data(), total);
        const std::vector<float> sample = int8SampleNumbers(x.data(), total);
        const float hi = *std::max_element(sample.begin(), sample.end());
        for (int t : {1, 3, 8})
        {
            setNumThreads(t);
            const cv::mlsd::detail::fast_convolution::Int8Sample s = cv::mlsd::detail::fast_convolution::int8Sample(x.data(), total);
            setNumThreads(threads);
            EXPECT_EQ(s.clip, expected) << total << " values, " << t << " threads";
            EXPECT_EQ(s.lo, 0.f) << total << " values";
            EXPECT_EQ(s.hi, hi) << total << " values";
            if (total > 100000)
                EXPECT_LT(s.clip, double(hi)) << total << " values: the point lies below the largest";
        }
        // A negative value in the sample (in its second block, or its last value): the range
        // says so (the layer runs INT16).
        const size_t at = total > 1024 + 3 ? 1024 + 3 : total - 1;
        x[at] = -2.f;
        const cv::mlsd::detail::fast_convolution::Int8Sample negative = cv::mlsd::detail::fast_convolution::int8Sample(x.data(), total);
        EXPECT_EQ(negative.lo, -2.f) << total << " values";
        // Zeros where the sample looks, values elsewhere: nothing above 0 (the layer runs INT16).
        for (size_t b = 0; b < total; b += 1024)
            for (size_t i = b; i < std::min(total, b + 64); i++)
                x[i] = 0.f;
        const cv::mlsd::detail::fast_convolution::Int8Sample zeros = cv::mlsd::detail::fast_convolution::int8Sample(x.data(), total);
        EXPECT_EQ(zeros.hi, 0.f) << total << " values";
        EXPECT_EQ(zeros.lo, 0.f) << total << " values";
    }
}

// bfloat16 as the BF16 kernel rounds (to nearest even), back in a float.
float roundedToBf16(float x)
{
    uint32_t u;
    std::memcpy(&u, &x, sizeof(u));
    u = (u + 0x7FFFu + ((u >> 16) & 1u)) & 0xFFFF0000u;
    std::memcpy(&x, &u, sizeof(u));
    return x;
}

// PRECISION_BF16 (3x3 and 1x1 layers): the layer against the same arithmetic worked out here in
// double (inputs and weights split into two bfloat16 each, x = hi + lo, the products hi hi,
// lo hi and hi lo, exact; sums in any order: FP32 rounding apart), against cv::dnn's FP32
// convolution within what the split's 16 significant bits allow, and not bit for bit the FP32
// kernel's result (which a layer left FP32 gives).
TEST_P(Mlsd_FastConvolution, bf16_matches_its_rounding_and_cv_dnn)
{
    const ConvCase c = GetParam();
    if (!cv::mlsd::detail::bf16Available())
        MLSD_SKIP("PRECISION_BF16: this build, CPU or OS has no AMX-BF16");
    const ReducedRun run = runReduced(c, cv::mlsd::LineSegmentDetector::PRECISION_BF16);
    ASSERT_FALSE(HasFailure());
    const Mat &input = run.input, &ref = run.ref, &got = run.got;
    const onnx::ModelProto& stock = run.stock;

    const double maxRef = cv::norm(ref, NORM_INF);
    const double err = cv::norm(ref, got, NORM_INF);
    // The same layer on the FP32 kernel: bit for bit what a layer left FP32 (a narrow 1x1) gives,
    // and what a layer on tiles never gives (its split sums round differently somewhere).
    onnx::ModelProto routed = stock;
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
    const Mat fp32 = forward(routed, input, nullptr, settingsFor("auto"));
    if (!cv::mlsd::detail::fast_convolution::bf16TilesPay(c.k * c.k, c.cin, c.cout))
    {
        EXPECT_EQ(cv::norm(fp32, got, NORM_INF), 0.0) << c << ": a layer left FP32";
        return;
    }
    EXPECT_GT(cv::norm(fp32, got, NORM_INF), 0.0) << c << ": the layer ran FP32, not on tiles";
    EXPECT_LE(err, 2e-4 * std::max(1.0, maxRef)) << c << ": against cv::dnn's FP32 convolution";
    std::printf("[ bf16 ] %-28s max |bf16 - fp32| %.2e of max |fp32| %.2f\n", convCaseName(testing::TestParamInfo<ConvCase>(c, 0)).c_str(),
                err, maxRef);
    if (c.h * c.w > 64 * 64)
        return;  // the emulation below is plain loops: the small cases cover every path

    const int taps = c.k * c.k, H = c.h, W = c.w, d = c.k == 3 ? c.dilation : 0;
    const std::vector<float> w = initializer(stock, "w"), b = initializer(stock, "b");
    std::vector<float> xh(input.total()), xl(input.total());
    for (size_t i = 0; i < xh.size(); i++)
    {
        xh[i] = roundedToBf16(input.ptr<float>()[i]);
        xl[i] = roundedToBf16(input.ptr<float>()[i] - xh[i]);
    }
    Mat expected(got.dims, got.size.p, CV_32F);
    double largestSum = 0;  // of |products|: the FP32 sums' rounding scales with it
    for (int o = 0; o < c.cout; o++)
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
            {
                double acc = 0, magnitude = 0;
                for (int ci = 0; ci < c.cin; ci++)
                    for (int k = 0; k < taps; k++)
                    {
                        const int yy = y + (k / c.k - c.k / 2) * d, xx = x + (k % c.k - c.k / 2) * d;
                        if (yy >= 0 && yy < H && xx >= 0 && xx < W)
                        {
                            const float wv = w[(size_t(o) * c.cin + ci) * taps + k], wh = roundedToBf16(wv), wl = roundedToBf16(wv - wh);
                            const size_t i = (size_t(ci) * H + yy) * W + xx;
                            const double prod = double(wh) * xh[i] + double(wh) * xl[i] + double(wl) * xh[i];
                            acc += prod;
                            magnitude += std::abs(prod);
                        }
                    }
                largestSum = std::max(largestSum, magnitude);
                const float v = float(acc + b[o]);
                const size_t at = (size_t(o) * H + y) * W + x;
                expected.ptr<float>()[at] = finished(c, v, c.residual ? input.ptr<float>()[at] : 0.f);
            }
    EXPECT_LE(cv::norm(expected, got, NORM_INF), 1e-6 * std::max(1.0, largestSum)) << c << ": against its own rounding";
}

// "in64_out64_40x40_k3d1_Relu": what a case is, in its test name (scripts/cross_arm64.sh leaves
// the 160 x 160 ones out under the emulator).
std::string convCaseName(const testing::TestParamInfo<ConvCase>& info)
{
    const ConvCase& c = info.param;
    return "in" + std::to_string(c.cin) + "_out" + std::to_string(c.cout) + "_" + std::to_string(c.h) + "x" + std::to_string(c.w) +
           "_k" + std::to_string(c.k) + "d" + std::to_string(c.dilation) + (c.activation.empty() ? "" : "_" + c.activation) +
           (c.residual ? "_residual" : "");
}

// Direct 3x3 (plain, dilated, channel counts off the 8-channel blocking, odd sizes), Winograd
// (128 -> 128 at 40 x 40 and odd 41 x 43 by the channel rule, at 160 x 160 and odd by the area
// rule), 1x1 with and without a partial last tile, and each path with a residual Add fused. The
// last three are 1x1 layers PRECISION_BF16 runs on tiles (channels off its 32-channel groups,
// outputs off its 32-channel steps); the narrower ones stay FP32 there.
INSTANTIATE_TEST_CASE_P(Layers, Mlsd_FastConvolution, testing::Values(
    ConvCase{64, 64, 40, 40, 3, 1, "Relu"},
    ConvCase{20, 13, 17, 23, 3, 1, ""},
    ConvCase{64, 16, 33, 31, 3, 2, "Relu"},
    ConvCase{8, 5, 9, 7, 3, 5, "Clip6"},
    ConvCase{128, 128, 40, 40, 3, 1, "Relu"},
    ConvCase{128, 128, 41, 43, 3, 1, "", true},
    ConvCase{128, 128, 160, 160, 3, 1, "Relu"},
    ConvCase{128, 136, 161, 163, 3, 1, ""},
    ConvCase{16, 96, 80, 80, 1, 1, "Clip6"},
    ConvCase{24, 10, 7, 11, 1, 1, ""},
    ConvCase{64, 64, 33, 35, 3, 1, "Relu", true},
    ConvCase{128, 128, 162, 160, 3, 1, "Relu", true},
    ConvCase{24, 24, 13, 9, 1, 1, "", true},
    ConvCase{64, 40, 19, 21, 1, 1, "Relu"},
    ConvCase{40, 136, 7, 9, 1, 1, "", false},
    ConvCase{72, 72, 11, 10, 1, 1, "Relu", true}), convCaseName);

// The stem: a 3x3 stride-2 convolution with auto_pad SAME_UPPER (as padIntoConvolution writes the
// released models' stems) and ReLU6, 4 -> 32 channels, at an even size (no padding before) and an
// odd one (one row and column before): every kernel against cv::dnn's own convolution.
TEST(Mlsd_FastConvolution, stride2_stem_matches_cv_dnn_with_every_kernel)
{
    for (Size size : {Size(64, 48), Size(35, 33)})
    {
        using namespace onnx_builder;
        RNG rng(4321);
        const int cin = 4, cout = 32, ho = (size.height + 1) / 2, wo = (size.width + 1) / 2;
        onnx::ModelProto m = model("stem");
        onnx::GraphProto* g = m.mutable_graph();
        addValue(g->add_input(), "x", {1, cin, size.height, size.width});
        addValue(g->add_output(), "y", {1, cout, ho, wo});
        addFloatTensor(g, "w", {cout, cin, 3, 3}, rng, 0.5f);
        addFloatTensor(g, "b", {cout}, rng, 0.5f);
        onnx::NodeProto* n = addNode(g, "Conv", "conv", {"x", "w", "b"}, {"t"});
        addInts(n, "kernel_shape", {3, 3});
        addInts(n, "strides", {2, 2});
        addString(n, "auto_pad", "SAME_UPPER");
        onnx::NodeProto* r = addNode(g, "Clip", "act", {"t"}, {"y"});
        addFloat(r, "min", 0.f);
        addFloat(r, "max", 6.f);
        Mat input(std::vector<int>{1, cin, size.height, size.width}, CV_32F);
        randu(input, -3.f, 3.f);
        const Mat ref = forward(m, input);
        ASSERT_EQ(ref.size[2], ho);
        ASSERT_EQ(ref.size[3], wo);
        for (const std::string& kernel : kernels())
        {
            SCOPED_TRACE("kernel " + kernel + ", " + std::to_string(size.width) + "x" + std::to_string(size.height));
            onnx::ModelProto routed = m;
            ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
            std::vector<std::string> types;
            const Mat got = forward(routed, input, &types, settingsFor(kernel));
            EXPECT_EQ(std::count(types.begin(), types.end(), "MlsdFastConvolution"), 1);
            ASSERT_EQ(got.size, ref.size);
            EXPECT_LE(cv::norm(ref, got, NORM_INF), 2e-5 * std::max(1.0, cv::norm(ref, NORM_INF)));
        }
    }
}

// One layer object on inputs of changing size, as with Params::keepAspectRatio: a 64-channel 3x3
// runs direct at 40 x 40 and Winograd from 128 x 128 (useWinograd's area rule), each path's
// weights packed when it first runs. Every kernel against cv::dnn's own convolution, at each size
// in turn and back.
TEST(Mlsd_FastConvolution, one_layer_runs_direct_and_winograd_as_its_input_size_changes)
{
    const ConvCase small{64, 64, 40, 40, 3, 1, "Relu"}, large{64, 64, 128, 128, 3, 1, "Relu"};
    const ConvCase sizes[] = {small, large, small, large};
    std::vector<Mat> inputs, refs;
    for (const ConvCase& c : sizes)
    {
        Mat input(std::vector<int>{1, c.cin, c.h, c.w}, CV_32F);
        randu(input, -3.f, 3.f);
        inputs.push_back(input);
        refs.push_back(forward(convModel(c), input));
    }
    for (const std::string& kernel : kernels())
    {
        SCOPED_TRACE("kernel " + kernel);
        onnx::ModelProto routed = convModel(small);
        ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
        int configured = 0;
        dnn::Net net = importConfigured(routed, settingsFor(kernel), &configured);
        ASSERT_EQ(configured, 1);
        for (size_t i = 0; i < inputs.size(); i++)
        {
            SCOPED_TRACE("run " + std::to_string(i) + ", " + std::to_string(sizes[i].w) + "x" + std::to_string(sizes[i].h));
            net.setInput(inputs[i]);
            const Mat got = net.forward();
            ASSERT_EQ(got.size, refs[i].size);
            EXPECT_LE(cv::norm(refs[i], got, NORM_INF), 2e-5 * std::max(1.0, cv::norm(refs[i], NORM_INF)));
        }
    }
}

// The fused block's depthwise step on its own: every kernel's rows against depthwiseAt(), at
// strides 1 and 2, for 1 to 5 output rows (at stride 1 the vector kernels take two rows at a
// time: odd counts leave one), widths with and without a partial last vector, and both left
// paddings. Each row's last vector may spill into the next row's start, which that row then
// overwrites: every output row is compared whole.
TEST(Mlsd_FastConvolution, depthwise_rows_match_their_reference_with_every_kernel)
{
    using cv::mlsd::detail::fast_convolution::DepthwiseRows;
    const int slack = cv::mlsd::detail::fast_convolution::kDepthwiseSlack;
    RNG rng(2468);
    for (const std::string& kernel : kernels())
    {
        const cv::mlsd::detail::fast_convolution::Kernel* k = settingsFor(kernel).kernel;
        ASSERT_TRUE(k && k->depthwise) << kernel;
        for (int stride : {1, 2})
            for (int count = 1; count <= 5; count++)
                for (int width : {1, 7, 16, 20, 32, 33, 40})
                    for (int padLeft : {0, 1})
                    {
                        SCOPED_TRACE(kernel + ": stride " + std::to_string(stride) + ", " + std::to_string(count) + " rows of " +
                                     std::to_string(width) + ", padLeft " + std::to_string(padLeft));
                        const int inputRows = stride * (count - 1) + 3;
                        // Each input row readable and zero from -1 to width + slack - 1.
                        std::vector<std::vector<float>> rows(inputRows, std::vector<float>(size_t(width + 1 + slack), 0.f));
                        std::vector<const float*> pointers;
                        for (std::vector<float>& r : rows)
                        {
                            for (int x = 0; x < width; x++)
                                r[x + 1] = rng.uniform(-3.f, 3.f);
                            pointers.push_back(r.data() + 1);
                        }
                        float weights[9];
                        for (float& w : weights)
                            w = rng.uniform(-1.f, 1.f);
                        DepthwiseRows d;
                        d.rows = pointers.data();
                        d.count = count;
                        d.width = width;
                        d.stride = stride;
                        d.padLeft = padLeft;
                        d.weights = weights;
                        d.bias = rng.uniform(-0.5f, 0.5f);
                        d.activation = cv::mlsd::detail::fast_convolution::ACT_RELU6;
                        d.outWidth = stride == 1 ? width : (width + 1) / 2;
                        std::vector<float> out(size_t(count) * d.outWidth + 64, std::numeric_limits<float>::quiet_NaN());
                        d.out = out.data();
                        k->depthwise(d);
                        for (int i = 0; i < count; i++)
                            for (int x = 0; x < d.outWidth; x++)
                            {
                                const float ref = cv::mlsd::detail::fast_convolution::depthwiseAt(d, i, x), got = out[size_t(i) * d.outWidth + x];
                                ASSERT_LE(std::abs(got - ref), 1e-5f * std::max(1.f, std::abs(ref))) << "row " << i << ", x " << x;
                            }
                        // Nothing written past what DepthwiseRows allows (the last row rounded up to whole vectors).
                        const size_t allowed = size_t(count - 1) * d.outWidth + size_t((d.outWidth + k->vec - 1) / k->vec * k->vec);
                        for (size_t at = allowed; at < out.size(); at++)
                            ASSERT_TRUE(cvIsNaN(out[at])) << "written at " << at << ", past " << allowed;
                    }
    }
}

// A MobileNetV2 block: x -> 1x1 expand -> ReLU6 -> depthwise 3x3 (stride 1 with pads 1, or 2 with
// SAME_UPPER, as padIntoConvolution writes the released models') -> ReLU6 -> 1x1 project [-> + x].
struct BlockCase
{
    int cin, expanded, cout, h, w, stride;
    bool residual;
};

onnx::ModelProto blockModel(const BlockCase& c)
{
    using namespace onnx_builder;
    RNG rng(777);
    onnx::ModelProto m = model("block");
    onnx::GraphProto* g = m.mutable_graph();
    const int ho = (c.h + c.stride - 1) / c.stride, wo = (c.w + c.stride - 1) / c.stride;
    addValue(g->add_input(), "x", {1, c.cin, c.h, c.w});
    addValue(g->add_output(), "y", {1, c.cout, ho, wo});
    addFloatTensor(g, "we", {c.expanded, c.cin, 1, 1}, rng, 2.f / std::sqrt(float(c.cin)));
    addFloatTensor(g, "be", {c.expanded}, rng, 0.5f);
    addFloatTensor(g, "wd", {c.expanded, 1, 3, 3}, rng, 0.5f);
    addFloatTensor(g, "bd", {c.expanded}, rng, 0.5f);
    addFloatTensor(g, "wp", {c.cout, c.expanded, 1, 1}, rng, 1.f / std::sqrt(float(c.expanded)));
    addFloatTensor(g, "bp", {c.cout}, rng, 0.5f);
    auto conv = [&](const char* name, const char* in, const char* w, const char* b, const char* out, int k, int stride, int group) {
        onnx::NodeProto* n = addNode(g, "Conv", name, {in, w, b}, {out});
        addInts(n, "kernel_shape", {k, k});
        addInts(n, "strides", {stride, stride});
        if (group != 1)
            addInt(n, "group", group);
        if (k == 3 && stride == 2)
            addString(n, "auto_pad", "SAME_UPPER");
        else
            addInts(n, "pads", std::vector<int64_t>(4, k == 3 ? 1 : 0));
    };
    auto clip = [&](const char* name, const char* in, const char* out) {
        onnx::NodeProto* r = addNode(g, "Clip", name, {in}, {out});
        addFloat(r, "min", 0.f);
        addFloat(r, "max", 6.f);
    };
    conv("expand", "x", "we", "be", "e", 1, 1, 1);
    clip("expand_relu6", "e", "er");
    conv("depthwise", "er", "wd", "bd", "d", 3, c.stride, c.expanded);
    clip("depthwise_relu6", "d", "dr");
    conv("project", "dr", "wp", "bp", c.residual ? "p" : "y", 1, 1, 1);
    if (c.residual)
        addNode(g, "Add", "add", {"p", "x"}, {"y"});
    return m;
}

// The fused block (src/layers/inverted_residual_layer.cpp) against cv::dnn's own three layers,
// with every kernel, at sizes that leave partial tiles, vectors and steps, and at strides 1 and 2
// (an odd size at stride 2 pads one row and column before); bit-identical for 1, 2 and 3 threads.
TEST(Mlsd_FastConvolution, inverted_residual_block_matches_cv_dnn_with_every_kernel)
{
    const BlockCase cases[] = {{16, 96, 24, 40, 40, 2, false}, {24, 144, 24, 13, 17, 1, true}, {32, 192, 32, 20, 20, 1, true},
                               {64, 384, 64, 9, 11, 1, true},  {24, 144, 32, 15, 13, 2, false}, {4, 8, 6, 5, 3, 1, false},
                               {16, 96, 16, 70, 83, 1, true}};
    const int threads = getNumThreads();
    for (const BlockCase& c : cases)
    {
        const std::string name = std::to_string(c.cin) + "->" + std::to_string(c.expanded) + "->" + std::to_string(c.cout) + " " +
                                 std::to_string(c.h) + "x" + std::to_string(c.w) + " s" + std::to_string(c.stride) +
                                 (c.residual ? " +x" : "");
        Mat input(std::vector<int>{1, c.cin, c.h, c.w}, CV_32F);
        randu(input, -3.f, 3.f);
        const onnx::ModelProto stock = blockModel(c);
        const Mat ref = forward(stock, input);
        const double maxRef = cv::norm(ref, NORM_INF);
        for (const std::string& kernel : kernels())
        {
            SCOPED_TRACE("kernel " + kernel + ", " + name);
            onnx::ModelProto fused = stock;
            ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(fused), 2);
            ASSERT_EQ(cv::mlsd::detail::fuseInvertedResiduals(fused), 1);
            ASSERT_EQ(fused.graph().node_size(), 1);
            std::vector<std::string> types;
            const Mat got = forward(fused, input, &types, settingsFor(kernel));
            EXPECT_EQ(std::count(types.begin(), types.end(), "MlsdInvertedResidual"), 1);
            ASSERT_EQ(got.size, ref.size);
            EXPECT_LE(cv::norm(ref, got, NORM_INF), 2e-5 * std::max(1.0, maxRef)) << "max |ref| " << maxRef;
            for (int t : {1, 3})
            {
                setNumThreads(t);
                const Mat again = forward(fused, input, nullptr, settingsFor(kernel));
                setNumThreads(threads);
                EXPECT_EQ(cv::norm(got, again, NORM_INF), 0.0) << t << " threads";
            }
        }
    }
}

// Only whole blocks are fused: a depthwise convolution whose output is read twice, or whose
// expand has no ReLU6, stays three layers.
TEST(Mlsd_FastConvolution, inverted_residual_fusion_leaves_other_shapes_alone)
{
    onnx::ModelProto twice = blockModel(BlockCase{16, 32, 16, 8, 8, 1, false});
    *twice.mutable_graph()->add_output() = twice.graph().output(0);
    twice.mutable_graph()->mutable_output(1)->set_name("dr");
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(twice), 2);
    EXPECT_EQ(cv::mlsd::detail::fuseInvertedResiduals(twice), 0);

    onnx::ModelProto noRelu6 = blockModel(BlockCase{16, 32, 16, 8, 8, 1, false});
    onnx::GraphProto* g = noRelu6.mutable_graph();
    for (int i = 0; i < g->node_size(); i++)
        if (g->node(i).name() == "expand_relu6")
            g->mutable_node(i)->set_op_type("Relu"), g->mutable_node(i)->clear_attribute();
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(noRelu6), 2);
    EXPECT_EQ(cv::mlsd::detail::fuseInvertedResiduals(noRelu6), 0);
}

TEST(Mlsd_FastConvolution, leaves_other_convolutions_alone)
{
    // Stride 2 with explicit padding (of stride 2, only the SAME_UPPER stem is routed),
    // depthwise, 5x5: cv::dnn's own layer runs them.
    onnx::ModelProto strided = convModel(ConvCase{16, 16, 32, 32, 3, 1, ""}, 2);
    onnx::ModelProto depthwise = convModel(ConvCase{16, 16, 32, 32, 3, 1, ""}, 1, 16);
    onnx::ModelProto k5 = convModel(ConvCase{16, 16, 32, 32, 5, 1, ""});
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(strided), 0);
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(depthwise), 0);
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(k5), 0);
}

// The graph names no kernel: a routed graph imported without configureFastConvolutions() has
// layers that refuse to run, with an exception rather than a crash.
TEST(Mlsd_FastConvolution, a_net_never_configured_refuses_to_run)
{
    onnx::ModelProto routed = convModel(ConvCase{16, 16, 8, 8, 3, 1, "Relu"});
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
    const std::string bytes = onnx_builder::serialize(routed);
    dnn::Net net = dnn::readNetFromONNX(bytes.data(), bytes.size());
    net.setInput(Mat(std::vector<int>{1, 16, 8, 8}, CV_32F, Scalar(1)));
    try
    {
        net.forward();
        ADD_FAILURE() << "a fast convolution layer ran without a kernel";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("has no kernel"), std::string::npos) << e.err;
    }
    // Settings without a kernel are refused too.
    EXPECT_THROW(cv::mlsd::detail::configureFastConvolutions(net, cv::mlsd::detail::FastConvolutionSettings()), cv::Exception);
}

// Settings go to one net's layers: configuring a second net from the same graph with another
// kernel leaves the first one's as they were.
TEST(Mlsd_FastConvolution, settings_stay_with_their_net)
{
    const std::vector<std::string> names = kernels();
    if (names.size() < 2)
        MLSD_SKIP("one kernel only (the scalar reference) in this build and CPU");
    onnx::ModelProto routed = convModel(ConvCase{32, 32, 20, 20, 3, 1, "Relu"});
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
    Mat input(std::vector<int>{1, 32, 20, 20}, CV_32F);
    RNG rng(4321);  // its own: the cases after this one draw from theRNG() as they did before it
    rng.fill(input, RNG::UNIFORM, -3.f, 3.f);
    int configured = 0;
    dnn::Net scalar = importConfigured(routed, settingsFor("scalar"), &configured);
    ASSERT_EQ(configured, 1);
    scalar.setInput(input);
    const Mat before = scalar.forward().clone();
    dnn::Net best = importConfigured(routed, settingsFor(names[0]), &configured);
    ASSERT_EQ(configured, 1);
    best.setInput(input);
    best.forward();
    scalar.setInput(input);
    EXPECT_EQ(cv::norm(before, scalar.forward(), NORM_INF), 0.0) << "the scalar net changed when another net was configured";
}

TEST(Mlsd_FastConvolution, kernels_are_listed_best_first_and_chosen_by_name)
{
    const std::vector<std::string> names = kernels();
    ASSERT_FALSE(names.empty());
    EXPECT_EQ(names.back(), "scalar");
    for (size_t i = 0; i < names.size(); i++)
        for (size_t j = i + 1; j < names.size(); j++)
            EXPECT_NE(names[i], names[j]);
    cv::mlsd::LineSegmentDetector::Params p;
    // "auto": the best vector kernel, or cv::dnn's layers ("") where there is none.
    EXPECT_EQ(cv::mlsd::detail::fastConvolutionSettingsFor(p).kernelName(), names.size() > 1 ? names[0] : std::string());
    p.fastConvolutionKernel = "ScAlAr";  // names are case-insensitive
    EXPECT_EQ(cv::mlsd::detail::fastConvolutionSettingsFor(p).kernelName(), "scalar");
    p.fastConvolution = false;  // off: the kernel does not matter
    EXPECT_EQ(cv::mlsd::detail::fastConvolutionSettingsFor(p).kernelName(), "");
    p.fastConvolution = true;
    p.target = dnn::DNN_TARGET_OPENCL;  // only the CPU target runs the layer
    EXPECT_EQ(cv::mlsd::detail::fastConvolutionSettingsFor(p).kernelName(), "");
}

TEST(Mlsd_FastConvolution, a_kernel_this_cpu_lacks_is_refused_with_the_list)
{
    cv::mlsd::LineSegmentDetector::Params p;
    p.fastConvolutionKernel = "AVX9000";
    try
    {
        cv::mlsd::detail::fastConvolutionSettingsFor(p);
        ADD_FAILURE() << "unknown kernel accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, cv::Error::StsNotImplemented);
        EXPECT_NE(e.err.find("'AVX9000' is not available"), std::string::npos) << e.err;
        EXPECT_NE(e.err.find("scalar"), std::string::npos) << e.err;
    }
    // The detector refuses it at creation and in setParams, and keeps working after the refusal.
    EXPECT_THROW(cv::mlsd::createLineSegmentDetector(findModel("mlsd_320x320_tiny.onnx"), p), cv::Exception);
    Ptr<cv::mlsd::LineSegmentDetector> det = cv::mlsd::createLineSegmentDetector(findModel("mlsd_320x320_tiny.onnx"));
    EXPECT_THROW(det->setParams(p), cv::Exception);
    EXPECT_EQ(det->getParams().fastConvolutionKernel, "auto");
    std::vector<Vec4f> lines;
    det->detect(Mat(320, 320, CV_8UC3, Scalar::all(128)), lines);
}

// The whole detector with each kernel and with cv::dnn's layers (fastConvolution off): the same
// segments.
// On the official decode: validation and merging are decisions at thresholds, which a 1e-5
// difference in the maps may flip for a segment sitting on one.
TEST(Mlsd_FastConvolution, detector_gives_the_same_segments_with_every_kernel)
{
    const Mat img = imread(findDataFile("images/building.jpg"), IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    for (const char* model : {"mlsd_512x512_tiny.onnx", "mlsd_512x512_large.onnx"})
    {
        cv::mlsd::LineSegmentDetector::Params off = cv::mlsd::LineSegmentDetector::Params::official();
        off.fastConvolution = false;
        Ptr<cv::mlsd::LineSegmentDetector> det = cv::mlsd::createLineSegmentDetector(findModel(model), off);
        std::vector<Vec4f> ref;
        det->detect(img, ref);
        ASSERT_GT(ref.size(), 20u) << model;
        for (const std::string& kernel : kernels())
        {
            cv::mlsd::LineSegmentDetector::Params on = cv::mlsd::LineSegmentDetector::Params::official();
            on.fastConvolutionKernel = kernel;
            det->setParams(on);  // re-imports the graph with that kernel
            std::vector<Vec4f> got;
            det->detect(img, got);
            ASSERT_EQ(got.size(), ref.size()) << model << " " << kernel;
            float worst = 0;
            for (size_t i = 0; i < got.size(); i++)
                for (int k = 0; k < 4; k++)
                    worst = std::max(worst, std::abs(got[i][k] - ref[i][k]));
            EXPECT_LE(worst, 0.01f) << model << " " << kernel;
        }
    }
}

}} // namespace
