// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The squares mode against the official pred_squares on the shared images, for the two 512 models
// (reference/mlsd_official_squares.json, produced as its README says), and on hand-made maps.

#include "test_precomp.hpp"

#include <cstdio>

namespace opencv_test { namespace {

const double kCornerTolerance = 3.0;  // image px, each of the four corners, in the official order

std::vector<Point> referenceSquare(const FileNode& node)
{
    std::vector<Point> q;
    for (FileNodeIterator it = node.begin(); it != node.end(); ++it)
        q.push_back(Point(int((*it)[0]), int((*it)[1])));
    return q;
}

double cornerDistance(const std::vector<Point>& a, const std::vector<Point>& b)
{
    double worst = 0;
    for (int k = 0; k < 4; k++)
        worst = std::max(worst, cv::norm(a[k] - b[k]));
    return worst;
}

TEST(Mlsd_Squares, best_square_matches_official_pred_squares_on_shared_images)
{
    FileStorage fs(findDataFile("reference/mlsd_official_squares.json"), FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    // The official list, repeats and all, rank by rank.
    const cv::mlsd::SquareParams sp = cv::mlsd::SquareParams::official();
    FileNode pn = fs["params"];
    // The reference was made with the official defaults, which are ours.
    EXPECT_FLOAT_EQ(sp.scoreThreshold, float(pn["score"]));
    EXPECT_FLOAT_EQ(sp.outsideRatio, float(pn["outside_ratio"]));
    EXPECT_FLOAT_EQ(sp.insideRatio, float(pn["inside_ratio"]));
    EXPECT_FLOAT_EQ(sp.wOverlap, float(pn["w_overlap"]));
    EXPECT_FLOAT_EQ(sp.wDegree, float(pn["w_degree"]));
    EXPECT_FLOAT_EQ(sp.wLength, float(pn["w_length"]));
    EXPECT_FLOAT_EQ(sp.wArea, float(pn["w_area"]));
    EXPECT_FLOAT_EQ(sp.wCenter, float(pn["w_center"]));

    int pairs = 0, matched = 0;
    for (const std::string key : {"512x512_tiny", "512x512_large"})
    {
        Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(findModel("mlsd_" + key + ".onnx"));
        FileNode images = fs["images"];
        for (FileNodeIterator it = images.begin(); it != images.end(); ++it)
        {
            const std::string name = (*it).name();
            FileNode ref = (*it)["models"][key];
            Mat img = imread(findDataFile("images/" + name), IMREAD_COLOR);
            ASSERT_FALSE(img.empty()) << name;
            std::vector<std::vector<Point>> squares;
            std::vector<float> scores;
            std::vector<Vec4f> lines;
            lsd->detectSquares(img, squares, scores, lines, noArray(), sp);
            ASSERT_EQ(squares.size(), scores.size());
            const int refCount = int(ref["num_squares"]);
            pairs++;
            if (refCount == 0)
            {
                EXPECT_TRUE(squares.empty()) << key << " " << name << ": the official function finds no square";
                matched += squares.empty() ? 1 : 0;
                std::printf("[ squares ] %-13s %-17s official none, ours %zu\n", key.c_str(), name.c_str(), squares.size());
                continue;
            }
            int sameRank = 0;
            FileNode refSquares = ref["squares"];
            for (int r = 0; r < int(refSquares.size()) && r < int(squares.size()); r++)
                sameRank += cornerDistance(squares[r], referenceSquare(refSquares[r])) <= kCornerTolerance ? 1 : 0;
            const std::vector<Point> best = referenceSquare(ref["squares"][0]);
            const double d = squares.empty() ? -1 : cornerDistance(squares[0], best);
            const bool ok = !squares.empty() && d <= kCornerTolerance;
            matched += ok ? 1 : 0;
            std::printf("[ squares ] %-13s %-17s official %5d squares, best %.4f; ours %5zu, best %.4f; "
                        "corner distance %.1f px; same square at rank r: %d of %d; merged lines %d / %zu -> %s\n",
                        key.c_str(), name.c_str(), refCount, float(ref["scores"][0]), squares.size(),
                        scores.empty() ? 0.f : scores[0], d, sameRank, int(refSquares.size()), int(ref["lines"].size()), lines.size(), ok ? "match" : "MISS");
        }
    }
    const double rate = double(matched) / pairs;
    std::printf("[ squares ] best square within %.0f px of the official one: %d of %d image x model pairs (%.0f%%)\n",
                kCornerTolerance, matched, pairs, 100 * rate);
    EXPECT_GE(rate, 0.9);
}

// The default lists each quadrilateral once: the official list with its later repeats left out, in
// its order, scores included.
TEST(Mlsd_Squares, default_lists_each_official_square_once_in_official_order)
{
    Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(findModel("mlsd_512x512_large.onnx"));
    Mat img = imread(findDataFile("images/board.jpg"), IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    std::vector<std::vector<Point>> all, distinct;
    std::vector<float> allScores, distinctScores;
    lsd->detectSquares(img, all, allScores, noArray(), noArray(), cv::mlsd::SquareParams::official());
    lsd->detectSquares(img, distinct, distinctScores);
    std::vector<std::vector<Point>> expected;
    std::vector<float> expectedScores;
    for (size_t i = 0; i < all.size(); i++)
        if (std::find(expected.begin(), expected.end(), all[i]) == expected.end())
        {
            expected.push_back(all[i]);
            expectedScores.push_back(allScores[i]);
        }
    std::printf("[ squares ] board.jpg 512 large: official %zu entries, %zu distinct; default %zu\n", all.size(),
                expected.size(), distinct.size());
    ASSERT_GT(all.size(), expected.size()) << "the official list has no repeat on board.jpg any more";
    EXPECT_EQ(distinct, expected);
    EXPECT_EQ(distinctScores, expectedScores);
    ASSERT_GE(distinct.size(), 3u);
    EXPECT_NE(distinct[0], distinct[1]);
    EXPECT_NE(distinct[1], distinct[2]);
}

// Output maps (1 x 16 x 64 x 64, map px) holding the given segments, one centre each.
Mat mapsWithSegments(const std::vector<Vec4f>& segs)
{
    const int h = 64, w = 64;
    int sz[] = {1, 16, h, w};
    Mat maps(4, sz, CV_32F, Scalar(0));
    Mat(h, w, CV_32F, maps.ptr<float>(0, 7)).setTo(-20.f);  // centre logits: nothing
    for (const Vec4f& s : segs)
    {
        const int cx = cvRound((s[0] + s[2]) / 2), cy = cvRound((s[1] + s[3]) / 2), i = cy * w + cx;
        maps.ptr<float>(0, 7)[i] = 5.f;
        maps.ptr<float>(0, 8)[i] = s[0] - cx;
        maps.ptr<float>(0, 9)[i] = s[1] - cy;
        maps.ptr<float>(0, 10)[i] = s[2] - cx;
        maps.ptr<float>(0, 11)[i] = s[3] - cy;
    }
    return maps;
}

// A rectangle (10,10)-(50,40) in map px, each side a segment running 2 px past its corners.
std::vector<Vec4f> rectangleSides()
{
    return {Vec4f(8, 10, 52, 10), Vec4f(10, 8, 10, 42), Vec4f(50, 8, 50, 42), Vec4f(8, 40, 52, 40)};
}

TEST(Mlsd_Squares, finds_a_drawn_rectangle_with_corners_in_official_order)
{
    std::vector<std::vector<Point>> squares;
    std::vector<float> scores;
    std::vector<Vec4f> lines;
    std::vector<Point> corners;
    // 128 x 128 input (map 64 x 64), reported on a 256 x 128 image: x scales by 4, y by 2.
    cv::mlsd::decodeSquares(mapsWithSegments(rectangleSides()), Size(128, 128), Size(256, 128), cv::mlsd::SquareParams(),
                            squares, scores, lines, corners);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(corners.size(), 4u);
    ASSERT_EQ(squares.size(), 1u);
    ASSERT_EQ(scores.size(), 1u);
    const Point expected[4] = {Point(40, 20), Point(200, 20), Point(200, 80), Point(40, 80)};  // TL, TR, BR, BL
    for (int k = 0; k < 4; k++)
        // Official arithmetic: intersections are truncated in map px (9.99999 -> 9), so up to one
        // map px (4 x 2 image px) short.
        EXPECT_LE(cv::norm(squares[0][k] - expected[k]), 4.5) << "corner " << k << " at " << squares[0][k];
}

TEST(Mlsd_Squares, three_sides_give_no_square)
{
    std::vector<Vec4f> sides = rectangleSides();
    sides.pop_back();
    std::vector<std::vector<Point>> squares;
    std::vector<float> scores;
    cv::mlsd::decodeSquares(mapsWithSegments(sides), Size(128, 128), Size(128, 128), cv::mlsd::SquareParams(), squares, scores);
    EXPECT_TRUE(squares.empty());
    EXPECT_TRUE(scores.empty());
    // And nothing at all: every output empty, no failure.
    Mat lines, corners;
    cv::mlsd::decodeSquares(mapsWithSegments({}), Size(128, 128), Size(128, 128), cv::mlsd::SquareParams(), squares, scores,
                            lines, corners);
    EXPECT_TRUE(squares.empty());
    EXPECT_EQ(lines.total(), 0u);
    EXPECT_EQ(corners.total(), 0u);
}

TEST(Mlsd_Squares, refuses_bad_input_and_parameters)
{
    std::vector<std::vector<Point>> squares;
    cv::mlsd::SquareParams p;
    EXPECT_THROW(cv::mlsd::decodeSquares(Mat(4, 4, CV_32F), Size(128, 128), Size(128, 128), p, squares), cv::Exception);
    Mat maps = mapsWithSegments(rectangleSides());
    EXPECT_THROW(cv::mlsd::decodeSquares(maps, Size(0, 128), Size(128, 128), p, squares), cv::Exception);
    p.topK = 0;
    EXPECT_THROW(cv::mlsd::decodeSquares(maps, Size(128, 128), Size(128, 128), p, squares), cv::Exception);
    p = cv::mlsd::SquareParams();
    p.wArea = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(cv::mlsd::decodeSquares(maps, Size(128, 128), Size(128, 128), p, squares), cv::Exception);
    // Non-finite maps: no crash, no garbage corners.
    maps.setTo(std::numeric_limits<float>::quiet_NaN());
    EXPECT_NO_THROW(cv::mlsd::decodeSquares(maps, Size(128, 128), Size(128, 128), cv::mlsd::SquareParams(), squares));
    EXPECT_TRUE(squares.empty());
}

TEST(Mlsd_Squares, params_round_trip_through_file_storage)
{
    cv::mlsd::SquareParams p;
    p.scoreThreshold = 0.2f;
    p.topK = 77;
    p.outsideRatio = 0.3f;
    p.insideRatio = 0.4f;
    p.wOverlap = 1.f;
    p.wDegree = 2.f;
    p.wLength = 3.f;
    p.wArea = 4.f;
    p.wCenter = 5.f;
    FileStorage out(".yml", FileStorage::WRITE | FileStorage::MEMORY);
    out << "squares" << "{";
    p.write(out);
    out << "}";
    const std::string text = out.releaseAndGetString();
    FileStorage in(text, FileStorage::READ | FileStorage::MEMORY);
    cv::mlsd::SquareParams q;
    q.read(in["squares"]);
    EXPECT_EQ(q.scoreThreshold, p.scoreThreshold);
    EXPECT_EQ(q.topK, p.topK);
    EXPECT_EQ(q.outsideRatio, p.outsideRatio);
    EXPECT_EQ(q.insideRatio, p.insideRatio);
    EXPECT_EQ(q.wOverlap, p.wOverlap);
    EXPECT_EQ(q.wDegree, p.wDegree);
    EXPECT_EQ(q.wLength, p.wLength);
    EXPECT_EQ(q.wArea, p.wArea);
    EXPECT_EQ(q.wCenter, p.wCenter);
}

}} // namespace
