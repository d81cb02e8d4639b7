// Lines matched across two views, as SLAM front ends match them: M-LSD's segments as
// line_descriptor KeyLines (opencv2/mlsd/keylines.hpp), their LBD descriptors
// (BinaryDescriptor::compute), nearest-neighbour matching (BinaryDescriptorMatcher::match), beside
// line_descriptor's own LSDDetector on the same pair. The second view is the image under a known
// random homography (apps/common/view_pairs.hpp, mlsd_eval --repeatability's), so that every match
// can be checked.
//
//   line_matching --model models/mlsd_512x512_large.onnx [--seed S] [--limit N] [--output matches.png] [IMAGE|FOLDER]
//
// One pair per image (a folder: its .jpg, .jpeg and .png by name, at most N), pair 0 of image i
// drawn with seed S. Per pair and detector a line "pair <i> <detector>: keylines <view 1> <view 2>
// matches <m> correct <c>", then per detector over all pairs (sums of counts, then one ratio):
//   <detector>: pairs <n> keylines/image <v> matches/pair <v> correct/pair <v> precision <v> matching-score <v>
// - matches: every keyline of view 1 with its nearest view-2 descriptor (Hamming distance);
// - correct: the matches whose view-2 segment, mapped back into view 1 by H^-1, lies within 5 px of
//   the view-1 segment (structural distance: mean end-point distance, better end-point pairing);
// - precision = correct / matches;
// - matching score = correct / the smaller of the two views' counts of keylines in the common
//   region: both end points at least 2 px inside the outermost pixel centres of their own view
//   and, mapped into the other view, of that one (mlsd_eval --repeatability's valid region,
//   app::inCommonRegion).
// --output draws the correct matches of the first pair, M-LSD's above LSDDetector's.

#include <opencv2/mlsd.hpp>
#include <opencv2/mlsd/keylines.hpp>
#include "command_line.hpp"
#include "view_pairs.hpp"
#include <opencv2/core/utils/filesystem.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ld = cv::line_descriptor;

static const char* keys =
    "{help h   | false | print this help }"
    "{model    |       | M-LSD ONNX model, e.g. models/mlsd_512x512_large.onnx }"
    "{seed     | 0     | seed of the homographies }"
    "{limit    | 0     | a folder: at most N images (0: all) }"
    "{output   |       | draw the first pair's correct matches into this image }"
    "{@input   | /usr/share/doc/opencv-doc/examples/data/building.jpg | an image, or a folder of images }";

static const double kCorrect = 5.0;  // px, structural distance of a correct match

// Counts over pairs, for one detector.
struct Tally
{
    size_t pairs = 0, keylines = 0, matches = 0, correct = 0, common = 0;
};

// How many of @p kls (one view's) lie in the common region of the two views, H mapping into the
// other. KeyLines and pixels are both in LSD's convention (pixel centre at +0), as is H.
static size_t countInCommonRegion(const std::vector<ld::KeyLine>& kls, const cv::Matx33d& H, cv::Size size)
{
    return size_t(std::count_if(kls.begin(), kls.end(), [&](const ld::KeyLine& k) {
        return app::inCommonRegion(k.getStartPoint(), k.getEndPoint(), H, size, 0.0);
    }));
}

static std::vector<std::string> imagesOf(const std::string& input, int limit)
{
    if (!cv::utils::fs::isDirectory(input))
        return std::vector<std::string>(1, input);
    std::vector<cv::String> all;
    cv::glob(input, all, false);
    std::vector<std::string> images;
    for (const cv::String& p : all)
    {
        std::string ext = p.substr(std::min(p.size(), p.find_last_of('.')));
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (ext == ".jpg" || ext == ".jpeg" || ext == ".png")
            images.push_back(p);
    }
    std::sort(images.begin(), images.end());
    if (limit > 0 && size_t(limit) < images.size())
        images.resize(size_t(limit));
    if (images.empty())
        app::die("no .jpg or .png image in '" + input + "'");
    return images;
}

int main(int argc, char** argv)
{
    app::toolName() = "line_matching";
    const app::CommandLine cl(argc, argv, keys, "LBD line matching across a known homography: M-LSD beside LSDDetector");
    const std::string model = cl.text("model"), output = cl.text("output");
    if (model.empty())
        app::die("--model is required (see --help)", 2);
    const double seed = cl.number("seed"), limit = cl.number("limit");
    if (!(seed >= 0 && seed <= 4294967295.0) || seed != std::floor(seed) || !(limit >= 0) || limit != std::floor(limit))
        app::die("--seed and --limit must be whole numbers >= 0", 2);
    try
    {
        const cv::Ptr<cv::mlsd::LineSegmentDetector> mlsd = cv::mlsd::createLineSegmentDetector(model);
        // LSDDetector's defaults are imgproc LSD's (it always refines with LSD_REFINE_ADV); one octave
        // (the pyramid's scale 2 is then unused), so that both detectors see the full image only.
        const cv::Ptr<ld::LSDDetector> lsd = ld::LSDDetector::createLSDDetector();
        const cv::Ptr<ld::BinaryDescriptor> lbd = ld::BinaryDescriptor::createBinaryDescriptor();
        const cv::Ptr<ld::BinaryDescriptorMatcher> matcher = ld::BinaryDescriptorMatcher::createBinaryDescriptorMatcher();
        const char* names[2] = {"M-LSD", "LSDDetector"};
        Tally tally[2];
        std::vector<cv::Mat> drawn;
        const std::vector<std::string> images = imagesOf(cl.text("@input"), int(limit));
        for (size_t i = 0; i < images.size(); i++)
        {
            const cv::Mat view1 = cv::imread(images[i], cv::IMREAD_COLOR);
            if (view1.empty())
                app::die("cannot read image '" + images[i] + "'");
            const cv::Matx33d H = app::randomHomography(view1.size(), unsigned(seed), int(i), 0), back = H.inv();
            cv::Mat view2;
            cv::warpPerspective(view1, view2, H, view1.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar());
            for (int d = 0; d < 2; d++)
            {
                std::vector<ld::KeyLine> kls[2];
                cv::Mat descriptors[2];
                for (int v = 0; v < 2; v++)
                {
                    const cv::Mat& view = v == 0 ? view1 : view2;
                    if (d == 0)
                    {
                        std::vector<cv::Vec4f> lines;
                        std::vector<float> scores;
                        mlsd->detectWithScores(view, lines, scores);
                        cv::mlsd::toKeyLines(lines, view.size(), kls[v], scores);
                    }
                    else
                        lsd->detect(view, kls[v], 2, 1);
                    // compute() refuses an empty list with a message on stdout instead of an empty result.
                    if (!kls[v].empty())
                        lbd->compute(view, kls[v], descriptors[v]);
                }
                std::vector<cv::DMatch> matches;
                if (!kls[0].empty() && !kls[1].empty())
                    matcher->match(descriptors[0], descriptors[1], matches);
                std::vector<char> correct(matches.size(), 0);
                for (size_t m = 0; m < matches.size(); m++)
                {
                    const ld::KeyLine &a = kls[0][matches[m].queryIdx], &b = kls[1][matches[m].trainIdx];
                    correct[m] = app::structuralDistance(a.getStartPoint(), a.getEndPoint(), app::mapPoint(back, b.getStartPoint()),
                                                         app::mapPoint(back, b.getEndPoint())) <= kCorrect;
                }
                const size_t good = size_t(std::count(correct.begin(), correct.end(), 1));
                Tally& t = tally[d];
                t.pairs++;
                t.keylines += kls[0].size() + kls[1].size();
                t.matches += matches.size();
                t.correct += good;
                t.common += std::min(countInCommonRegion(kls[0], H, view1.size()), countInCommonRegion(kls[1], back, view1.size()));
                std::printf("pair %zu %s: keylines %zu %zu matches %zu correct %zu\n", i, names[d], kls[0].size(),
                            kls[1].size(), matches.size(), good);
                if (!output.empty() && i == 0)
                {
                    // drawLineMatches draws into a canvas it was given when told not to draw single lines.
                    cv::Mat canvas(view1.rows, 2 * view1.cols, view1.type());
                    ld::drawLineMatches(view1, kls[0], view2, kls[1], matches, canvas, cv::Scalar(0, 255, 0),
                                        cv::Scalar(0, 255, 0), correct, ld::DrawLinesMatchesFlags::NOT_DRAW_SINGLE_LINES);
                    cv::putText(canvas, std::string(names[d]) + ": " + std::to_string(good) + " correct matches",
                                cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 255, 255), 2);
                    drawn.push_back(canvas);
                }
            }
        }
        for (int d = 0; d < 2; d++)
        {
            const Tally& t = tally[d];
            const double pairs = double(t.pairs);
            std::printf("%s: pairs %zu keylines/image %.1f matches/pair %.1f correct/pair %.1f precision %.3f matching-score %.3f\n",
                        names[d], t.pairs, t.keylines / (2 * pairs), t.matches / pairs, t.correct / pairs,
                        t.matches ? double(t.correct) / t.matches : 0.0, t.common ? double(t.correct) / t.common : 0.0);
        }
        if (!output.empty())
        {
            cv::Mat sheet;
            cv::vconcat(drawn, sheet);
            if (!cv::imwrite(output, sheet))
                app::die("cannot write '" + output + "'");
        }
    }
    catch (const cv::Exception& e)
    {
        app::die(e.err);
    }
    return 0;
}
