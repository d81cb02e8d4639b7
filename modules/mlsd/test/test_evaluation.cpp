// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Evaluation metrics on hand-computed cases.

#include "test_precomp.hpp"
#include "opencv2/mlsd/evaluation.hpp"

namespace opencv_test { namespace {

using cv::mlsd::PixelFScore;
using cv::mlsd::StructuralAP;

const Size k128(128, 128);

TEST(Mlsd_StructuralAP, perfect_and_swapped_predictions_score_one)
{
    StructuralAP sap;
    std::vector<Vec4f> gt = {Vec4f(10, 10, 100, 10), Vec4f(20, 30, 20, 90)};
    sap.add({Vec4f(100, 10, 10, 10), Vec4f(20, 30, 20, 90)}, {0.9f, 0.8f}, gt, k128);
    for (double ap : sap.compute())
        EXPECT_DOUBLE_EQ(ap, 1.0);
}

TEST(Mlsd_StructuralAP, duplicate_on_one_ground_truth_is_a_false_positive)
{
    // TP, FP (duplicate of the first), TP: recall .5 .5 1, precision 1 .5 .667 ->
    // envelope 1 up to recall .5, then 2/3: AP = .5 * 1 + .5 * 2/3.
    StructuralAP sap({5.f});
    std::vector<Vec4f> gt = {Vec4f(10, 10, 100, 10), Vec4f(20, 30, 20, 90)};
    sap.add({Vec4f(10, 10, 100, 10), Vec4f(10.5f, 10, 100, 10), Vec4f(20, 30, 20, 90)}, {0.9f, 0.8f, 0.7f}, gt, k128);
    EXPECT_NEAR(sap.compute()[0], 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
}

TEST(Mlsd_StructuralAP, threshold_is_strict_on_the_squared_distance_sum)
{
    // One end point off by (1, 2) in the 128 frame: distance 1 + 4 = 5.
    std::vector<Vec4f> gt = {Vec4f(10, 10, 100, 10)};
    StructuralAP sap({5.f, 5.01f});
    sap.add({Vec4f(11, 12, 100, 10)}, {1.f}, gt, k128);
    std::vector<double> ap = sap.compute();
    EXPECT_EQ(ap[0], 0.0);
    EXPECT_EQ(ap[1], 1.0);
}

TEST(Mlsd_StructuralAP, rescales_each_axis_of_a_non_square_image_to_128)
{
    // Both end points 2 px lower. On a 256x128 image y is unscaled: 4 + 4 = 8, above 5, below 10.
    // On a 128x256 image y is halved: 1 + 1 = 2, below 5.
    std::vector<Vec4f> gt = {Vec4f(10, 10, 100, 10)}, pred = {Vec4f(10, 12, 100, 12)};
    StructuralAP wide({5.f, 10.f}), tall({5.f, 10.f});
    wide.add(pred, {1.f}, gt, Size(256, 128));
    tall.add(pred, {1.f}, gt, Size(128, 256));
    EXPECT_EQ(wide.compute(), std::vector<double>({0.0, 1.0}));
    EXPECT_EQ(tall.compute(), std::vector<double>({1.0, 1.0}));
}

TEST(Mlsd_StructuralAP, ranks_over_the_whole_set_and_ties_keep_insertion_order)
{
    // Image 1: a false positive at score .5; image 2: a true positive at the same score.
    // Tie kept in insertion order: FP then TP -> precision at recall 1 is .5 -> AP .5.
    std::vector<Vec4f> gt = {Vec4f(10, 10, 100, 10)};
    StructuralAP a({5.f});
    a.add({Vec4f(50, 50, 60, 60)}, {0.5f}, {}, k128);
    a.add({Vec4f(10, 10, 100, 10)}, {0.5f}, gt, k128);
    EXPECT_DOUBLE_EQ(a.compute()[0], 0.5);
    // The other way round the TP comes first: AP 1.
    StructuralAP b({5.f});
    b.add({Vec4f(10, 10, 100, 10)}, {0.5f}, gt, k128);
    b.add({Vec4f(50, 50, 60, 60)}, {0.5f}, {}, k128);
    EXPECT_DOUBLE_EQ(b.compute()[0], 1.0);
    // A higher score wins regardless of order.
    StructuralAP c({5.f});
    c.add({Vec4f(50, 50, 60, 60)}, {0.4f}, {}, k128);
    c.add({Vec4f(10, 10, 100, 10)}, {0.5f}, gt, k128);
    EXPECT_DOUBLE_EQ(c.compute()[0], 1.0);
}

TEST(Mlsd_StructuralAP, empty_sets)
{
    StructuralAP none;
    EXPECT_EQ(none.compute(), std::vector<double>(3, 0.0));
    StructuralAP noPred;
    noPred.add({}, {}, {Vec4f(0, 0, 10, 10)}, k128);
    EXPECT_EQ(noPred.compute(), std::vector<double>(3, 0.0));
    StructuralAP noGt;
    noGt.add({Vec4f(0, 0, 10, 10)}, {1.f}, {}, k128);
    EXPECT_EQ(noGt.compute(), std::vector<double>(3, 0.0));
    EXPECT_THROW(noGt.add({Vec4f(0, 0, 1, 1)}, {}, {}, k128), cv::Exception);
    EXPECT_THROW(noGt.add({}, {}, {}, Size(0, 10)), cv::Exception);
}

TEST(Mlsd_PixelFScore, perfect_empty_and_distant_predictions)
{
    std::vector<Vec4f> gt = {Vec4f(10, 20, 200, 20), Vec4f(50, 30, 50, 150)};
    PixelFScore perfect;
    perfect.add(gt, {0.9f, 0.9f}, gt, Size(256, 192));
    EXPECT_NEAR(perfect.compute(), 1.0, 1e-9);

    PixelFScore empty;
    empty.add({}, {}, gt, Size(256, 192));
    EXPECT_EQ(empty.compute(), 0.0);

    PixelFScore distant;
    distant.add({Vec4f(10, 180, 200, 180)}, {0.9f}, gt, Size(256, 192));
    EXPECT_EQ(distant.compute(), 0.0);

    // Half the ground truth found, nothing wrong: precision 1, recall about .6 (the found
    // segment is the longer one) -> F about .75.
    PixelFScore half;
    float t = -1;
    half.add({gt[0]}, {0.3f}, gt, Size(256, 192));
    const double f = half.compute(&t);
    EXPECT_GT(f, 0.70);
    EXPECT_LT(f, 0.80);
    EXPECT_LE(t, 0.3f);
}

}} // namespace
