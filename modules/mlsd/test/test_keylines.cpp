// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// toKeyLines (opencv2/mlsd/keylines.hpp): segments as line_descriptor's KeyLines. Built where the
// standalone build found line_descriptor (MLSD_WITH_LINE_DESCRIPTOR); the module never needs it.

#ifdef MLSD_WITH_LINE_DESCRIPTOR

#include "test_precomp.hpp"
#include "opencv2/mlsd/keylines.hpp"
#include <opencv2/imgproc.hpp>

namespace opencv_test { namespace {

namespace ld = cv::line_descriptor;

// LSDDetector runs imgproc's LSD (its defaults, LSD_REFINE_ADV) and fills the KeyLines itself: the
// same segments moved into this module's coordinates (+0.5) must come back field for field.
TEST(Mlsd_KeyLines, fills_every_field_as_line_descriptors_lsd_detector)
{
    Mat gray = imread(findDataFile("images/building.jpg"), IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty());
    std::vector<ld::KeyLine> expected;
    ld::LSDDetector::createLSDDetector()->detect(gray, expected, 2, 1);
    std::vector<Vec4f> lines;
    createLineSegmentDetector(LSD_REFINE_ADV)->detect(gray, lines);
    ASSERT_EQ(lines.size(), expected.size());
    ASSERT_GT(lines.size(), 100u);
    for (Vec4f& l : lines)
        l += Vec4f::all(0.5f);
    std::vector<ld::KeyLine> got;
    cv::mlsd::toKeyLines(lines, gray.size(), got);
    ASSERT_EQ(got.size(), expected.size());
    const float eps = 1e-3f, maxX = float(gray.cols - 1), maxY = float(gray.rows - 1);
    // LSDDetector leaves a coordinate in (W - 1, W) where it is; toKeyLines clamps it to W - 1.
    // Anything else is a difference.
    auto same = [eps](float g, float e, float max) { return std::abs(g - e) <= eps || (e > max && g == max); };
    size_t clamped = 0;
    for (size_t i = 0; i < got.size(); i++)
    {
        const ld::KeyLine &g = got[i], &e = expected[i];
        EXPECT_TRUE(same(g.startPointX, e.startPointX, maxX) && same(g.startPointY, e.startPointY, maxY) &&
                    same(g.endPointX, e.endPointX, maxX) && same(g.endPointY, e.endPointY, maxY))
            << i << ": " << g.getStartPoint() << "-" << g.getEndPoint() << " against " << e.getStartPoint() << "-" << e.getEndPoint();
        EXPECT_EQ(g.sPointInOctaveX, g.startPointX) << i;
        EXPECT_EQ(g.ePointInOctaveY, g.endPointY) << i;
        EXPECT_EQ(g.class_id, e.class_id) << i;
        EXPECT_EQ(g.octave, 0) << i;
        if (norm(g.getStartPoint() - e.getStartPoint()) > eps || norm(g.getEndPoint() - e.getEndPoint()) > eps)
        {
            clamped++;
            continue;
        }
        EXPECT_NEAR(g.angle, e.angle, 1e-4f) << i;
        EXPECT_NEAR(g.lineLength, e.lineLength, eps) << i;
        EXPECT_NEAR(g.response, e.response, 1e-5f) << i;
        EXPECT_NEAR(g.size, e.size, 0.05f) << i;
        EXPECT_NEAR(g.pt.x, e.pt.x, eps) << i;
        EXPECT_NEAR(g.pt.y, e.pt.y, eps) << i;
        EXPECT_EQ(g.numOfPixels, e.numOfPixels) << i;
    }
    EXPECT_LT(clamped, got.size() / 20) << "segments ending in the last pixel column or row";
}

TEST(Mlsd_KeyLines, keeps_order_takes_scores_and_clamps_to_the_pixels)
{
    // (0.5, 0.5) is pixel (0, 0)'s centre here, (0, 0) in LSD's coordinates; the second segment
    // runs right to left and past the 10 x 8 image's last column.
    const std::vector<Vec4f> lines = {Vec4f(0.5f, 0.5f, 4.5f, 0.5f), Vec4f(12.f, 3.5f, 2.5f, 3.5f)};
    std::vector<ld::KeyLine> kls(3);
    cv::mlsd::toKeyLines(lines, Size(10, 8), kls, std::vector<float>{0.9f, 0.4f});
    ASSERT_EQ(kls.size(), 2u);
    EXPECT_EQ(kls[0].getStartPoint(), Point2f(0, 0));
    EXPECT_EQ(kls[0].getEndPoint(), Point2f(4, 0));
    EXPECT_FLOAT_EQ(kls[0].angle, 0.f);
    EXPECT_EQ(kls[0].numOfPixels, 5);
    EXPECT_FLOAT_EQ(kls[0].response, 0.9f);
    EXPECT_EQ(kls[1].getStartPoint(), Point2f(9, 3));
    EXPECT_EQ(kls[1].getEndPoint(), Point2f(2, 3));
    EXPECT_FLOAT_EQ(kls[1].angle, float(CV_PI));
    EXPECT_FLOAT_EQ(kls[1].lineLength, 7.f);
    EXPECT_EQ(kls[1].class_id, 1);
    // Without scores, LSDDetector's response: length over the longer side.
    cv::mlsd::toKeyLines(lines, Size(10, 8), kls);
    EXPECT_FLOAT_EQ(kls[1].response, 0.7f);
    cv::mlsd::toKeyLines(std::vector<Vec4f>(), Size(10, 8), kls);
    EXPECT_TRUE(kls.empty());
    EXPECT_THROW(cv::mlsd::toKeyLines(lines, Size(10, 8), kls, std::vector<float>{0.9f}), cv::Exception);
    EXPECT_THROW(cv::mlsd::toKeyLines(lines, Size(0, 8), kls), cv::Exception);
}

}} // namespace

#endif
