// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Decoding on hand-built maps, where the right answer is obvious: the official segments
// (Params::official()), then the merging stage.

#include "test_precomp.hpp"
#include "../src/mlsd_stages.hpp"

#include <functional>

namespace opencv_test { namespace {

typedef cv::mlsd::LineSegmentDetector::Params Params;

// A 1 x 16 x h x w blob whose centre map is -20 (sigmoid ~ 0) everywhere.
Mat emptyMaps(int h, int w)
{
    const int sz[] = {1, 16, h, w};
    Mat m(4, sz, CV_32F, Scalar(0));
    Mat(h, w, CV_32F, m.ptr<float>(0, 7)).setTo(-20.f);
    return m;
}

void setCentre(Mat& m, int x, int y, float logit, float dxs, float dys, float dxe, float dye)
{
    m.ptr<float>(0, 7)[y * m.size[3] + x] = logit;
    m.ptr<float>(0, 8)[y * m.size[3] + x] = dxs;
    m.ptr<float>(0, 9)[y * m.size[3] + x] = dys;
    m.ptr<float>(0, 10)[y * m.size[3] + x] = dxe;
    m.ptr<float>(0, 11)[y * m.size[3] + x] = dye;
}

Params noLength()
{
    Params p = Params::official();
    p.lengthThreshold = 0.f;
    return p;
}

void decode(const Mat& maps, const Params& p, std::vector<Vec4f>& lines, std::vector<float>& scores,
            Size image = Size(32, 32))
{
    cv::mlsd::decodeSegments(maps, Size(32, 32), image, p, lines, scores);
}

TEST(Mlsd_Decode, single_centre_gives_start_and_end_in_input_pixels)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 5, 4, 3.f, -6.f, 0.5f, 6.f, -0.5f);
    std::vector<Vec4f> lines; std::vector<float> scores;
    decode(m, noLength(), lines, scores);
    ASSERT_EQ(lines.size(), 1u);
    // map cell (5, 4) + displacement, times 2 (map -> 32 px input), image = input.
    EXPECT_NEAR(lines[0][0], -2.f, 1e-5);
    EXPECT_NEAR(lines[0][1], 9.f, 1e-5);
    EXPECT_NEAR(lines[0][2], 22.f, 1e-5);
    EXPECT_NEAR(lines[0][3], 7.f, 1e-5);
    EXPECT_NEAR(scores[0], 1.f / (1.f + std::exp(-3.f)), 1e-6);
}

TEST(Mlsd_Decode, nms_suppresses_a_lower_neighbour)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 5, 5, 2.f, -4, 0, 4, 0);
    setCentre(m, 6, 6, 1.9f, -4, 0, 4, 0);   // diagonal neighbour: suppressed
    setCentre(m, 8, 5, 1.5f, -4, 0, 4, 0);   // two cells away: survives
    std::vector<Vec4f> lines; std::vector<float> scores;
    decode(m, noLength(), lines, scores);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NEAR(lines[0][1], 10.f, 1e-5);
    EXPECT_NEAR(lines[1][0], 8.f, 1e-5);   // (8 - 4) * 2
}

TEST(Mlsd_Decode, nms_plateau_keeps_every_tied_cell_lower_index_first)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 7, 3, 2.f, 0, -3, 0, 3);
    setCentre(m, 6, 3, 2.f, 0, -4, 0, 4);
    std::vector<Vec4f> lines; std::vector<float> scores;
    decode(m, noLength(), lines, scores);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NEAR(lines[0][0], 12.f, 1e-5);  // cell (6,3) has the lower row-major index
    EXPECT_NEAR(lines[1][0], 14.f, 1e-5);
    EXPECT_EQ(scores[0], scores[1]);
}

TEST(Mlsd_Decode, score_threshold_is_strict)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 4, 4, 0.f, -4, 0, 4, 0);  // sigmoid(0) = 0.5 exactly
    std::vector<Vec4f> lines; std::vector<float> scores;
    Params p = noLength();
    p.scoreThreshold = 0.5f;
    decode(m, p, lines, scores);
    EXPECT_EQ(lines.size(), 0u);
    p.scoreThreshold = 0.49f;
    decode(m, p, lines, scores);
    EXPECT_EQ(lines.size(), 1u);
}

TEST(Mlsd_Decode, length_threshold_is_strict_and_in_input_pixels)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 8, 8, 2.f, -3, -4, 3, 4);  // 10 map px = 20 input px
    std::vector<Vec4f> lines; std::vector<float> scores;
    Params p = noLength();
    p.lengthThreshold = 20.f;
    decode(m, p, lines, scores);
    EXPECT_EQ(lines.size(), 0u);
    p.lengthThreshold = 19.9f;
    decode(m, p, lines, scores);
    EXPECT_EQ(lines.size(), 1u);
}

TEST(Mlsd_Decode, top_k_cuts_before_thresholds)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 1, 1, 4.f, 0, 0, 0, 0.5f);  // best two: too short
    setCentre(m, 4, 1, 3.f, 0, 0, 0, 0.5f);
    setCentre(m, 7, 1, 2.f, -5, 0, 5, 0);
    setCentre(m, 10, 1, 1.f, -5, 0, 5, 0);
    std::vector<Vec4f> lines; std::vector<float> scores;
    Params p = noLength();
    p.lengthThreshold = 4.f;
    p.topK = 2;
    decode(m, p, lines, scores);
    EXPECT_EQ(lines.size(), 0u);
    p.topK = 3;
    decode(m, p, lines, scores);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NEAR(lines[0][0], 4.f, 1e-5);
    p.topK = 200;
    decode(m, p, lines, scores);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_GT(scores[0], scores[1]);
}

TEST(Mlsd_Decode, scales_each_axis_to_a_non_square_image)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 4, 8, 2.f, -2, -1, 2, 1);
    std::vector<Vec4f> lines; std::vector<float> scores;
    decode(m, noLength(), lines, scores, Size(320, 64));  // x * 10, y * 2 from the 32 px input
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NEAR(lines[0][0], 2 * 2 * 10.f, 1e-4);
    EXPECT_NEAR(lines[0][1], 7 * 2 * 2.f, 1e-4);
    EXPECT_NEAR(lines[0][2], 6 * 2 * 10.f, 1e-4);
    EXPECT_NEAR(lines[0][3], 9 * 2 * 2.f, 1e-4);
}

TEST(Mlsd_Decode, clipping_keeps_the_inside_part_and_drops_outside_segments)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 1, 4, 3.f, -6.f, 0, 6.f, 0);       // crosses x = 0
    setCentre(m, 14, 14, 2.f, 4.f, 4.f, 8.f, 8.f);   // wholly outside (beyond x, y = 32)
    std::vector<Vec4f> lines; std::vector<float> scores;
    Params p = noLength();
    decode(m, p, lines, scores);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NEAR(lines[0][0], -10.f, 1e-5);
    p.clipToImage = true;
    decode(m, p, lines, scores);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NEAR(lines[0][0], 0.f, 1e-5);
    EXPECT_NEAR(lines[0][1], 8.f, 1e-5);
    EXPECT_NEAR(lines[0][2], 14.f, 1e-5);
    EXPECT_NEAR(lines[0][3], 8.f, 1e-5);
}

TEST(Mlsd_Decode, vec4i_output_is_rounded)
{
    Mat m = emptyMaps(16, 16);
    setCentre(m, 5, 5, 3.f, -2.2f, 0.3f, 2.2f, -0.3f);
    std::vector<Vec4i> lines;
    cv::mlsd::decodeSegments(m, Size(32, 32), Size(32, 32), noLength(), lines);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0], Vec4i(6, 11, 14, 9));  // 5.6, 10.6, 14.4, 9.4
}

TEST(Mlsd_Decode, rejects_bad_maps_and_params)
{
    std::vector<Vec4f> lines;
    Params p;
    EXPECT_THROW(cv::mlsd::decodeSegments(Mat(16, 16, CV_32F), Size(32, 32), Size(32, 32), p, lines), cv::Exception);
    Mat m = emptyMaps(16, 16);
    EXPECT_THROW(cv::mlsd::decodeSegments(m, Size(0, 32), Size(32, 32), p, lines), cv::Exception);
    // One field out of its range at a time, the others the defaults.
    const std::vector<std::pair<const char*, std::function<void(Params&)>>> bad = {
        {"topK 0", [](Params& q) { q.topK = 0; }},
        {"scoreThreshold 1.5", [](Params& q) { q.scoreThreshold = 1.5f; }},
        {"lengthThreshold NaN", [](Params& q) { q.lengthThreshold = std::nanf(""); }},
        {"mergeAngle 91", [](Params& q) { q.mergeAngle = 91.f; }},
        {"mergeOverlap -0.1", [](Params& q) { q.mergeOverlap = -0.1f; }},
        {"validationAngle 0", [](Params& q) { q.validationAngle = 0.f; }},
        {"nfaThreshold NaN", [](Params& q) { q.nfaThreshold = std::nanf(""); }},
    };
    for (const auto& b : bad)
    {
        p = Params();
        b.second(p);
        EXPECT_THROW(cv::mlsd::decodeSegments(m, Size(32, 32), Size(32, 32), p, lines), cv::Exception) << b.first;
    }
}

// Merging: three centres predicting one segment (a stack of near copies) and one predicting a
// parallel segment 6 input px away. Official: four segments; merged: the best copy and the parallel one.
TEST(Mlsd_Decode, merging_keeps_the_best_of_near_copies_and_distinct_parallels)
{
    Mat m = emptyMaps(32, 32);
    // Centres at (10, 10), (12, 10), (14, 10): a horizontal segment from map x 4 to 20, y 10.
    setCentre(m, 10, 10, 2.f, -6.f, 0.f, 10.f, 0.f);
    setCentre(m, 12, 10, 3.f, -8.f, 0.25f, 8.f, 0.25f);   // the best
    setCentre(m, 14, 10, 1.f, -10.f, -0.25f, 6.5f, -0.25f);
    setCentre(m, 12, 13, 0.5f, -8.f, 0.f, 8.f, 0.f);      // 3 map px = 6 input px below
    Params p = noLength();
    std::vector<Vec4f> lines; std::vector<float> scores;
    cv::mlsd::decodeSegments(m, Size(64, 64), Size(64, 64), p, lines, scores);
    EXPECT_EQ(lines.size(), 4u);
    EXPECT_EQ(cv::mlsd::countNearDuplicates(lines), 2);
    p.mergeDistance = 2.f;  // and the default angle and overlap
    cv::mlsd::decodeSegments(m, Size(64, 64), Size(64, 64), p, lines, scores);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NEAR(lines[0][0], 8.f, 1e-4);    // (12 - 8) * 2: the best one's own end points
    EXPECT_NEAR(lines[0][1], 20.5f, 1e-4);
    EXPECT_NEAR(lines[0][2], 40.f, 1e-4);
    EXPECT_NEAR(scores[0], 1.f / (1.f + std::exp(-3.f)), 1e-6);
    EXPECT_NEAR(lines[1][1], 26.f, 1e-4);
    EXPECT_EQ(cv::mlsd::countNearDuplicates(lines), 0);
}

TEST(Mlsd_Decode, near_duplicate_rule)
{
    const Vec4f best(0, 0, 100, 0);
    EXPECT_TRUE(cv::mlsd::detail::isNearDuplicate(Vec4f(10, 1, 90, 1.5f), best, 3.f, 2.f, 0.5f));
    EXPECT_TRUE(cv::mlsd::detail::isNearDuplicate(Vec4f(90, 1, 10, 1.5f), best, 3.f, 2.f, 0.5f));  // either order
    EXPECT_FALSE(cv::mlsd::detail::isNearDuplicate(Vec4f(10, 3, 90, 3), best, 3.f, 2.f, 0.5f));      // too far
    EXPECT_FALSE(cv::mlsd::detail::isNearDuplicate(Vec4f(10, 0, 90, 8), best, 3.f, 10.f, 0.5f));    // 5.7 degrees
    EXPECT_FALSE(cv::mlsd::detail::isNearDuplicate(Vec4f(80, 0, 180, 0), best, 3.f, 2.f, 0.5f));    // 20% overlap
    EXPECT_TRUE(cv::mlsd::detail::isNearDuplicate(Vec4f(80, 0, 180, 0), best, 3.f, 2.f, 0.19f));
    EXPECT_FALSE(cv::mlsd::detail::isNearDuplicate(Vec4f(110, 0, 150, 0), best, 3.f, 2.f, 0.f));   // disjoint
    EXPECT_FALSE(cv::mlsd::detail::isNearDuplicate(Vec4f(5, 0, 5, 0), best, 3.f, 2.f, 0.5f));      // degenerate
}

}} // namespace

namespace opencv_test { namespace {

// Regression (a fuzz_decode input): end points ~2e38 apart overflowed the clip's float
// differences into inf, and 0 * inf gave NaN coordinates.
TEST(Mlsd_Decode, clipping_huge_segments_stays_finite)
{
    const int sz[] = {1, 16, 16, 16};
    Mat m(4, sz, CV_32F, Scalar(0));
    Mat(16, 16, CV_32F, m.ptr<float>(0, 7)).setTo(-20.f);
    m.ptr<float>(0, 7)[8 * 16 + 8] = 3.f;
    m.ptr<float>(0, 8)[8 * 16 + 8] = -2e38f;
    m.ptr<float>(0, 10)[8 * 16 + 8] = 2e38f;
    cv::mlsd::LineSegmentDetector::Params p = cv::mlsd::LineSegmentDetector::Params::official();
    p.lengthThreshold = 0.f;
    p.clipToImage = true;
    std::vector<Vec4f> lines;
    cv::mlsd::decodeSegments(m, Size(32, 32), Size(16, 16), p, lines);  // map px = image px
    // At 1e38 magnitudes double cancellation leaves the clipped x anywhere in [0, 16]; what
    // matters is a finite segment inside the image, on the row it crosses. (In input pixels the
    // ends overflow float: then the segment is dropped, which is as good.)
    ASSERT_LE(lines.size(), 1u);
    if (lines.empty())
        return;
    for (int k = 0; k < 4; k++)
    {
        EXPECT_TRUE(std::isfinite(lines[0][k]));
        EXPECT_GE(lines[0][k], 0.f);
        EXPECT_LE(lines[0][k], 16.f);
    }
    EXPECT_EQ(lines[0][1], 8.f);
    EXPECT_EQ(lines[0][3], 8.f);
}

}} // namespace

namespace opencv_test { namespace {

// The refinement on its own (detail::refineSegments), as it sees a segment from the network's
// grid: a few degrees off the edge, its ends 5 px either side of it (beyond the 4 px search, so
// only the middle of the segment sees the edge), with a weaker edge of the same polarity 3 px
// beside the strong one (a step of a staircase). The strong edge's line, not the segment's
// direction and not the weaker edge, is where it ends: both end points on it.
TEST(Mlsd_Decode, refinement_puts_a_tilted_segment_on_the_strong_edge_beside_a_weaker_one)
{
    const double slope = 0.05, y0 = 240.3;  // the strong edge: y = y0 + slope (x - 320)
    const double norm = std::sqrt(1 + slope * slope);
    auto across = [&](double x, double y) { return (y - y0 - slope * (x - 320)) / norm; };
    Mat img(480, 640, CV_32F);
    for (int y = 0; y < img.rows; y++)
        for (int x = 0; x < img.cols; x++)
        {
            // A pixel's share below each edge (its value sits at its centre, (x + 0.5, y + 0.5)).
            const double d = across(x + 0.5, y + 0.5);
            const double strong = std::min(1.0, std::max(0.0, d + 0.5)), weak = std::min(1.0, std::max(0.0, d - 3 + 0.5));
            img.at<float>(y, x) = float(40 + 150 * strong + 30 * weak);
        }
    GaussianBlur(img, img, Size(), 1.0);
    Mat u8;
    img.convertTo(u8, CV_8U);

    auto onEdge = [&](double x, double off) { return Vec2f(float(x - off * slope / norm), float(y0 + slope * (x - 320) + off / norm)); };
    const Vec2f a = onEdge(80, 5), b = onEdge(560, -5);
    std::vector<cv::mlsd::detail::Segment> segments(1);
    segments[0].line = Vec4f(a[0], a[1], b[0], b[1]);
    segments[0].score = 0.9f;
    Params p;  // the defaults: refinement on, LSD's orientation
    cv::mlsd::detail::refineSegments(u8, Vec2d(1.25, 0.9375), segments, p);  // 640 x 480 from 512 x 512
    ASSERT_EQ(segments.size(), 1u) << "the segment lies along a strong edge: kept";
    const Vec4f& l = segments[0].line;
    const double off1 = across(l[0], l[1]), off2 = across(l[2], l[3]);
    std::printf("[ refine ] end points off the strong edge: %.3f, %.3f px (given: 5, -5)\n", off1, off2);
    EXPECT_LE(std::abs(off1), 0.1);
    EXPECT_LE(std::abs(off2), 0.1);
}

}} // namespace
