// mlsd_scan: a document / screen scanner on M-LSD's squares mode. Finds the best square
// (cv::mlsd::LineSegmentDetector::detectSquares, the official pred_squares), and rectifies it with
// a perspective warp.
//
//   mlsd_scan --model M.onnx --input IMG --output OUT.png [--size WxH] [--corners out.png] [--threads T]
//             [--min-score S] [--min-area A] [--max-aspect R]
//
// The squares mode always ranks some square first when there is any; the scan takes it as a document
// only when it clears three bars (score, share of the image, aspect ratio), and otherwise says
// "no document" and writes nothing.
//
// Exit 0 with the rectified image written; 1 with a one-line message when no document is found
// or the input is bad; 2 for bad usage.

#include <opencv2/mlsd.hpp>
#include "app_utils.hpp"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace {

using app::die;

// The flags (cv::CommandLineParser keys; app::CommandLine also takes "--key value").
const char* kKeys =
    "{help h     | false | print this help }"
    "{model      |       | M-LSD ONNX model (the squares mode was tuned on the 512 models: mlsd_512x512_large.onnx); required }"
    "{input      |       | photo of a document, screen, board, ...; required }"
    "{output     |       | the best square, rectified; required }"
    "{size       |       | output size WxH (default: from the square's side lengths) }"
    "{corners    |       | also write the photo with the square drawn }"
    "{threads    | -1    | cv::setNumThreads(T) }"
    "{min-score  | 0     | the best square is a document only when its score (the squares mode's) is > S }"
    "{min-area   | 0.05  | ... when it covers at least this share of the image's area }"
    "{max-aspect | 4     | ... when its longer side is at most R times its shorter side }";

const char* kAbout =
    "mlsd_scan: the best square of M-LSD's squares mode rectified with a perspective warp, or 'no document'\n"
    "(exit 1, nothing written) when it does not clear the three bars. Flags take --key value or --key=value.";

double dist(cv::Point2f a, cv::Point2f b)
{
    return std::hypot(a.x - b.x, a.y - b.y);
}

// Top-left, top-right, bottom-right, bottom-left by position (smallest x + y is top-left, ...);
// the squares mode's own order is this already for the squares it builds, but a strongly
// rotated one may start elsewhere. Keeps @p q when the rule does not give four distinct corners.
std::vector<cv::Point2f> orderCorners(const std::vector<cv::Point>& q)
{
    int tl = 0, br = 0, tr = 0, bl = 0;
    for (int k = 1; k < 4; k++)
    {
        if (q[k].x + q[k].y < q[tl].x + q[tl].y) tl = k;
        if (q[k].x + q[k].y > q[br].x + q[br].y) br = k;
        if (q[k].y - q[k].x < q[tr].y - q[tr].x) tr = k;
        if (q[k].y - q[k].x > q[bl].y - q[bl].x) bl = k;
    }
    const int idx[4] = {tl, tr, br, bl};
    bool distinct = true;
    for (int a = 0; a < 4; a++)
        for (int b = a + 1; b < 4; b++)
            distinct = distinct && idx[a] != idx[b];
    std::vector<cv::Point2f> r;
    for (int k = 0; k < 4; k++)
        r.push_back(cv::Point2f(q[distinct ? idx[k] : k]));
    return r;
}

} // namespace

int main(int argc, char** argv)
{
    app::toolName() = "mlsd_scan";
    const app::CommandLine cl(argc, argv, kKeys, kAbout);
    const std::string model = cl.text("model"), input = cl.text("input"), output = cl.text("output"),
                      corners = cl.text("corners");
    const int threads = int(cl.number("threads"));
    const double minScore = cl.number("min-score"), minArea = cl.number("min-area"), maxAspect = cl.number("max-aspect");
    cv::Size size;
    if (cl.has("size"))
    {
        const std::string v = cl.text("size");
        int w = 0, h = 0;
        char tail = 0;
        if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 16384 || h > 16384)
            die("bad value '" + v + "' for --size (expected WxH, 1..16384 each)", 2);
        size = cv::Size(w, h);
    }
    if (model.empty() || input.empty() || output.empty())
        die("--model, --input and --output are required (see --help)", 2);
    if (!(minArea >= 0 && minArea <= 1))
        die("--min-area must be in [0, 1]", 2);
    if (!(maxAspect >= 1))
        die("--max-aspect must be >= 1", 2);

    try
    {
        app::quietOpenCV(threads);
        cv::Mat image = app::readImageOrDie(input);
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(model);
        std::vector<std::vector<cv::Point>> squares;
        std::vector<float> scores;
        lsd->detectSquares(image, squares, scores);
        if (squares.empty())
            die("no quadrilateral found in '" + input + "'");  // the words scripts read: kept

        const std::vector<cv::Point2f> q = orderCorners(squares[0]);
        // The bars: a document is the squares mode's confident choice, a real part of the photo, and
        // shaped like a page, a screen or a board (a strip of sheet music or a thin bar is not).
        const double area = std::abs(cv::contourArea(q)) / (double(image.cols) * image.rows);
        const cv::RotatedRect rect = cv::minAreaRect(q);
        const double aspect = std::max(rect.size.width, rect.size.height) / std::max(1.f, std::min(rect.size.width, rect.size.height));
        if (!(scores[0] > minScore) || area < minArea || aspect > maxAspect)
        {
            char buf[256];
            std::snprintf(buf, sizeof(buf),
                          "no document in '%s': the best square has score %.3f (--min-score %.3g), covers %.1f%% of the "
                          "image (--min-area %.3g), aspect %.2f (--max-aspect %.3g)",
                          input.c_str(), scores[0], minScore, 100.0 * area, minArea, aspect, maxAspect);
            die(buf);
        }
        if (size == cv::Size())
            size = cv::Size(std::max(1, int(std::lround(std::max(dist(q[0], q[1]), dist(q[3], q[2]))))),
                            std::max(1, int(std::lround(std::max(dist(q[0], q[3]), dist(q[1], q[2]))))));
        const std::vector<cv::Point2f> target = {cv::Point2f(0, 0), cv::Point2f(float(size.width), 0),
                                                 cv::Point2f(float(size.width), float(size.height)),
                                                 cv::Point2f(0, float(size.height))};
        cv::Mat warped;
        cv::warpPerspective(image, warped, cv::getPerspectiveTransform(q, target), size, cv::INTER_LINEAR,
                            cv::BORDER_REPLICATE);
        if (!cv::imwrite(output, warped))
            die("cannot write '" + output + "'");
        if (!corners.empty())
        {
            cv::Mat canvas = image.clone();
            app::drawSquares(canvas, squares, 1);
            if (!cv::imwrite(corners, canvas))
                die("cannot write '" + corners + "'");
        }
        std::printf("quadrilateral (%d, %d) (%d, %d) (%d, %d) (%d, %d), score %.4f (best of %zu) -> %s (%dx%d)\n",
                    int(q[0].x), int(q[0].y), int(q[1].x), int(q[1].y), int(q[2].x), int(q[2].y), int(q[3].x),
                    int(q[3].y), scores[0], squares.size(), output.c_str(), size.width, size.height);
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
