// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution layer (src/layers/fast_convolution_layer.cpp) against cv::dnn's own convolution on the same
// one-layer graphs, and the detector with and without it.

#include "test_precomp.hpp"
#include "../src/graph/graph_rewrites.hpp"
#include "test_onnx_builder.hpp"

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

Mat forward(const onnx::ModelProto& m, const Mat& input, std::vector<std::string>* types = nullptr)
{
    const std::string bytes = onnx_builder::serialize(m);
    dnn::Net net = dnn::readNetFromONNX(bytes.data(), bytes.size());
    net.setInput(input);
    Mat out = net.forward().clone();
    if (types)
        for (const std::string& name : net.getLayerNames())
            types->push_back(net.getLayer(name)->type);
    return out;
}

class Mlsd_FastConvolution : public testing::TestWithParam<ConvCase> {};

TEST_P(Mlsd_FastConvolution, matches_cv_dnn)
{
    if (!cv::mlsd::detail::fastConvolutionAvailable())
        MLSD_SKIP("this CPU has neither AVX2+FMA nor AVX-512: the stock layers run");
    const ConvCase c = GetParam();
    Mat input(std::vector<int>{1, c.cin, c.h, c.w}, CV_32F);
    const float range = c.activation == "Clip6" ? 30.f : 3.f;  // enough to reach the clip
    randu(input, -range, range);
    onnx::ModelProto stock = convModel(c), routed = stock;
    ASSERT_EQ(cv::mlsd::detail::routeFastConvolutions(routed), 1);
    std::vector<std::string> types;
    const Mat ref = forward(stock, input), got = forward(routed, input, &types);
    // Routed: one MlsdFastConvolution layer with the activation folded in, nothing else.
    EXPECT_EQ(std::count(types.begin(), types.end(), "MlsdFastConvolution"), 1);
    EXPECT_EQ(std::count(types.begin(), types.end(), "ReLU") + std::count(types.begin(), types.end(), "ReLU6"), 0);
    EXPECT_EQ(std::count(types.begin(), types.end(), "Eltwise") + std::count(types.begin(), types.end(), "NaryEltwise"), 0);
    ASSERT_EQ(got.size, ref.size);
    const double maxRef = cv::norm(ref, NORM_INF), diff = cv::norm(ref, got, NORM_INF);
    EXPECT_LE(diff, 2e-5 * std::max(1.0, maxRef)) << c << ": max |ref| " << maxRef;
    // And it is not trivially equal: the activation did clip something, or there is none.
    if (c.activation == "Clip6")
    {
        EXPECT_EQ(cv::norm(ref, NORM_INF), 6.0);
    }
}

// Direct 3x3 (plain, dilated, channel counts off the 8-channel blocking, odd sizes), Winograd
// (128 -> 128 from 160 x 160, also odd), 1x1 with and without a partial last tile, and each
// path with a residual Add fused.
INSTANTIATE_TEST_CASE_P(Layers, Mlsd_FastConvolution, testing::Values(
    ConvCase{64, 64, 40, 40, 3, 1, "Relu"},
    ConvCase{20, 13, 17, 23, 3, 1, ""},
    ConvCase{64, 16, 33, 31, 3, 2, "Relu"},
    ConvCase{8, 5, 9, 7, 3, 5, "Clip6"},
    ConvCase{128, 128, 160, 160, 3, 1, "Relu"},
    ConvCase{128, 136, 161, 163, 3, 1, ""},
    ConvCase{16, 96, 80, 80, 1, 1, "Clip6"},
    ConvCase{24, 10, 7, 11, 1, 1, ""},
    ConvCase{64, 64, 33, 35, 3, 1, "Relu", true},
    ConvCase{128, 128, 162, 160, 3, 1, "Relu", true},
    ConvCase{24, 24, 13, 9, 1, 1, "", true}));

TEST(Mlsd_FastConvolution, leaves_other_convolutions_alone)
{
    // Stride 2, depthwise, 5x5: cv::dnn's own layer runs them.
    onnx::ModelProto strided = convModel(ConvCase{16, 16, 32, 32, 3, 1, ""}, 2);
    onnx::ModelProto depthwise = convModel(ConvCase{16, 16, 32, 32, 3, 1, ""}, 1, 16);
    onnx::ModelProto k5 = convModel(ConvCase{16, 16, 32, 32, 5, 1, ""});
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(strided), 0);
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(depthwise), 0);
    EXPECT_EQ(cv::mlsd::detail::routeFastConvolutions(k5), 0);
}

// The whole detector with Params::fastConvolution on and off: the same segments.
TEST(Mlsd_FastConvolution, detector_gives_the_same_segments_either_way)
{
    const Mat img = imread(findDataFile("images/building.jpg"), IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    for (const char* model : {"mlsd_512x512_tiny.onnx", "mlsd_512x512_large.onnx"})
    {
        cv::mlsd::LineSegmentDetector::Params on, off;
        off.fastConvolution = false;
        Ptr<cv::mlsd::LineSegmentDetector> det = cv::mlsd::createLineSegmentDetector(findModel(model), on);
        std::vector<Vec4f> a, b;
        det->detect(img, a);
        det->setParams(off);  // re-imports the graph without the custom layer
        det->detect(img, b);
        ASSERT_EQ(a.size(), b.size()) << model;
        ASSERT_GT(a.size(), 20u) << model;
        float worst = 0;
        for (size_t i = 0; i < a.size(); i++)
            for (int k = 0; k < 4; k++)
                worst = std::max(worst, std::abs(a[i][k] - b[i][k]));
        EXPECT_LE(worst, 0.01f) << model;
    }
}

}} // namespace
