// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// OpenCV perf tests (contrib build: bin/opencv_perf_mlsd): detect(), the squares mode and the decode
// alone, per released model, on the shared building.jpg. Times are reported, never checked.

#include "perf_precomp.hpp"

namespace opencv_test { namespace {

typedef TestBaseWithParam<std::string> Perf_Mlsd;

const std::string kModels[] = {"mlsd_320x320_tiny.onnx", "mlsd_320x320_large.onnx", "mlsd_512x512_tiny.onnx",
                               "mlsd_512x512_large.onnx"};

PERF_TEST_P(Perf_Mlsd, detect, testing::ValuesIn(kModels))
{
    Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(mlsdModel(GetParam()));
    const Mat img = mlsdImage("building.jpg");
    std::vector<Vec4f> lines;
    lsd->detect(img, lines);  // warm-up: buffers and the layers' packed weights
    TEST_CYCLE() lsd->detect(img, lines);
    SANITY_CHECK_NOTHING();
}

PERF_TEST_P(Perf_Mlsd, detectSquares, testing::Values(std::string("mlsd_512x512_tiny.onnx"), std::string("mlsd_512x512_large.onnx")))
{
    Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(mlsdModel(GetParam()));
    const Mat img = mlsdImage("building.jpg");
    std::vector<std::vector<Point>> squares;
    lsd->detectSquares(img, squares);
    TEST_CYCLE() lsd->detectSquares(img, squares);
    SANITY_CHECK_NOTHING();
}

// The decode alone, on dense random maps (a centre almost everywhere: its worst case): what
// another runtime pays after its own forward pass.
PERF_TEST(Perf_Mlsd_Decode, dense_maps)
{
    RNG rng(1);
    int sz[] = {1, 16, 256, 256};
    Mat maps(4, sz, CV_32F);
    rng.fill(maps, RNG::UNIFORM, -8.f, 8.f);
    std::vector<Vec4f> lines;
    TEST_CYCLE() cv::mlsd::decodeSegments(maps, Size(512, 512), Size(868, 600), cv::mlsd::LineSegmentDetector::Params(), lines);
    SANITY_CHECK_NOTHING();
}

}} // namespace
