// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Model loading: the layouts the loader accepts, and a clear cv::Exception for what it cannot use.

#include "test_precomp.hpp"
#include "../src/graph/graph_rewrites.hpp"
#include "test_onnx_builder.hpp"


#include <cstdio>
#include <fstream>
#include <iterator>

namespace opencv_test { namespace {

std::string writeTemp(const std::string& bytes, const std::string& suffix)
{
    const std::string path = tempFile(suffix);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

// The message of the cv::Exception that creating a detector from @p path throws ("" if none).
std::string loadError(const std::string& path)
{
    try
    {
        cv::mlsd::createLineSegmentDetector(path);
    }
    catch (const cv::Exception& e)
    {
        return e.err;
    }
    return std::string();
}

// A valid ONNX model of another network: one Relu.
std::string reluModel(std::vector<int64_t> dims)
{
    using namespace onnx_builder;
    onnx::ModelProto m = model("relu");
    onnx::GraphProto* g = m.mutable_graph();
    addValue(g->add_input(), "x", dims);
    addValue(g->add_output(), "y", dims);
    addNode(g, "Relu", "relu", {"x"}, {"y"});
    return serialize(m);
}

TEST(Mlsd_ModelLoading, missing_file)
{
    const std::string msg = loadError("/nonexistent/mlsd_320x320_tiny.onnx");
    EXPECT_NE(msg.find("cannot open model file"), std::string::npos) << msg;
}

TEST(Mlsd_ModelLoading, empty_file)
{
    const std::string path = writeTemp("", ".onnx");
    const std::string msg = loadError(path);
    std::remove(path.c_str());
    EXPECT_NE(msg.find("is empty"), std::string::npos) << msg;
}

TEST(Mlsd_ModelLoading, file_that_is_not_onnx)
{
    const std::string path = writeTemp("This is a text file, not a network.\n", ".onnx");
    const std::string msg = loadError(path);
    std::remove(path.c_str());
    EXPECT_NE(msg.find("is not an ONNX model"), std::string::npos) << msg;
}

TEST(Mlsd_ModelLoading, onnx_that_is_not_mlsd)
{
    // Image-shaped input, so it gets as far as the output checks.
    std::string path = writeTemp(reluModel({1, 3, 64, 64}), ".onnx");
    std::string msg = loadError(path);
    std::remove(path.c_str());
    EXPECT_NE(msg.find("not an M-LSD model"), std::string::npos) << msg;

    path = writeTemp(reluModel({1, 10}), ".onnx");
    msg = loadError(path);
    std::remove(path.c_str());
    EXPECT_NE(msg.find("not a 4-D image tensor"), std::string::npos) << msg;
}

TEST(Mlsd_ModelLoading, truncated_model)
{
    const std::string bytes = readBytes(findModel("mlsd_320x320_tiny.onnx"));
    ASSERT_GT(bytes.size(), 1000u);
    for (size_t cut : {size_t(10), bytes.size() / 3, bytes.size() - 100})
    {
        const std::string path = writeTemp(bytes.substr(0, cut), ".onnx");
        const std::string msg = loadError(path);
        std::remove(path.c_str());
        EXPECT_FALSE(msg.empty()) << "truncated at " << cut << " loaded without error";
        EXPECT_NE(msg.find("mlsd:"), std::string::npos) << msg;
    }
}

// The PyTorch-export layout (NCHW input [1,4,S,S], one raw [1,16,S/2,S/2] output) is what the
// loader turns the official graph into; saved as a file it must load and give the same lines.
TEST(Mlsd_ModelLoading, nchw_raw_map_layout_gives_the_same_lines)
{
    const std::string official = findModel("mlsd_320x320_tiny.onnx");
    onnx::ModelProto m;
    const std::string bytes = readBytes(official);
    ASSERT_TRUE(m.ParseFromString(bytes));
    cv::mlsd::detail::ModelInfo info = cv::mlsd::detail::normalizeGraph(m, "test");
    EXPECT_TRUE(info.officialLayout);
    EXPECT_EQ(info.inputSize, Size(320, 320));
    EXPECT_EQ(info.inputChannels, 4);
    // The paper's 0.6M (BN folded): the file's 614,275 values less 51 non-weight constants.
    EXPECT_EQ(info.weightCount, 614224);
    ASSERT_EQ(m.graph().input_size(), 1);
    ASSERT_EQ(m.graph().output_size(), 1);
    ASSERT_EQ(m.graph().input(0).type().tensor_type().shape().dim(1).dim_value(), 4);

    std::string nchw;
    ASSERT_TRUE(m.SerializeToString(&nchw));
    const std::string path = writeTemp(nchw, ".onnx");
    Ptr<cv::mlsd::LineSegmentDetector> a = cv::mlsd::createLineSegmentDetector(official);
    Ptr<cv::mlsd::LineSegmentDetector> b = cv::mlsd::createLineSegmentDetector(path);
    std::remove(path.c_str());
    Mat img = imread(findDataFile("images/home.jpg"), IMREAD_COLOR);
    std::vector<Vec4f> la, lb;
    a->detect(img, la);
    b->detect(img, lb);
    ASSERT_EQ(la.size(), lb.size());
    for (size_t i = 0; i < la.size(); i++)
        EXPECT_EQ(la[i], lb[i]);
}

TEST(Mlsd_ModelLoading, changed_input_shape_is_refused)
{
    onnx::ModelProto m;
    ASSERT_TRUE(m.ParseFromString(readBytes(findModel("mlsd_320x320_tiny.onnx"))));
    auto* dims = m.mutable_graph()->mutable_input(0)->mutable_type()->mutable_tensor_type()->mutable_shape();
    dims->mutable_dim(1)->set_dim_value(300);  // not a multiple of 32
    std::string bytes;
    m.SerializeToString(&bytes);
    const std::string path = writeTemp(bytes, ".onnx");
    const std::string msg = loadError(path);
    std::remove(path.c_str());
    EXPECT_NE(msg.find("multiple of 32"), std::string::npos) << msg;
}

}} // namespace
