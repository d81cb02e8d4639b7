// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Line maps (ControlNet's conditioning image) and the annotator's input size.

#include "test_precomp.hpp"

namespace opencv_test { namespace {

TEST(Mlsd_LineMap, draws_truncated_end_points_as_the_annotator)
{
    Mat map;
    // (2.9, 1.7)-(2.9, 6.2) truncates to column 2, rows 1..6; the second one lies outside.
    cv::mlsd::drawLineMap(Size(8, 8), std::vector<Vec4f>{Vec4f(2.9f, 1.7f, 2.9f, 6.2f), Vec4f(20, 20, 30, 30)}, map);
    ASSERT_EQ(map.type(), CV_8UC1);
    ASSERT_EQ(map.size(), Size(8, 8));
    EXPECT_EQ(countNonZero(map), 6);
    for (int y = 1; y <= 6; y++)
        EXPECT_EQ(map.at<uchar>(y, 2), 255) << "row " << y;
    EXPECT_EQ(countNonZero(map == 0) + countNonZero(map == 255), 64);
    // Vec4i and a 1xN CV_32FC4 Mat (as detect() returns) give the same map.
    Mat viaInts, viaMat;
    cv::mlsd::drawLineMap(Size(8, 8), std::vector<Vec4i>{Vec4i(2, 1, 2, 6)}, viaInts);
    cv::mlsd::drawLineMap(Size(8, 8), Mat(1, 1, CV_32FC4, Scalar(2.9, 1.7, 2.9, 6.2)), viaMat);
    EXPECT_EQ(cv::norm(viaInts, map, NORM_INF), 0);
    EXPECT_EQ(cv::norm(viaMat, map, NORM_INF), 0);
    // No segments: all black.
    cv::mlsd::drawLineMap(Size(5, 4), noArray(), map);
    EXPECT_EQ(map.size(), Size(5, 4));
    EXPECT_EQ(countNonZero(map), 0);
}

TEST(Mlsd_LineMap, refuses_bad_arguments_and_skips_non_finite_segments)
{
    Mat map;
    EXPECT_THROW(cv::mlsd::drawLineMap(Size(0, 8), noArray(), map), cv::Exception);
    EXPECT_THROW(cv::mlsd::drawLineMap(Size(8, 8), noArray(), map, 0), cv::Exception);
    EXPECT_THROW(cv::mlsd::drawLineMap(Size(8, 8), Mat(1, 3, CV_32F, Scalar(1)), map), cv::Exception);
    EXPECT_THROW(cv::mlsd::drawLineMap(Size(8, 8), Mat(1, 4, CV_8U, Scalar(1)), map), cv::Exception);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    cv::mlsd::drawLineMap(Size(8, 8), std::vector<Vec4f>{Vec4f(nan, 1, 2, 3), Vec4f(0, 0, inf, 3)}, map);
    EXPECT_EQ(countNonZero(map), 0);
}

TEST(Mlsd_LineMap, controlnet_input_size_is_short_side_512_in_multiples_of_64)
{
    EXPECT_EQ(cv::mlsd::controlNetInputSize(Size(868, 600)), Size(768, 512));
    EXPECT_EQ(cv::mlsd::controlNetInputSize(Size(600, 868)), Size(512, 768));
    EXPECT_EQ(cv::mlsd::controlNetInputSize(Size(512, 384)), Size(704, 512));  // 682.7 -> 10.67 x 64 -> 11 x 64
    EXPECT_EQ(cv::mlsd::controlNetInputSize(Size(100, 100), 256), Size(256, 256));
    EXPECT_THROW(cv::mlsd::controlNetInputSize(Size(0, 10)), cv::Exception);
    EXPECT_THROW(cv::mlsd::controlNetInputSize(Size(10, 10), 8), cv::Exception);
    // The preset the size goes with.
    const cv::mlsd::LineSegmentDetector::Params p = cv::mlsd::LineSegmentDetector::Params::forControlNet();
    EXPECT_EQ(p.scoreThreshold, 0.1f);
    EXPECT_EQ(p.lengthThreshold, 0.2f);
    EXPECT_EQ(p.topK, 200);
    EXPECT_FALSE(p.clipToImage);
}

}} // namespace
