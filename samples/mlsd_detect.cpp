// mlsd_detect: detect line segments in one image with an M-LSD model.
//
//   mlsd_detect --model M.onnx [--input IMG] [--output out.png] [--json out.json]
//               [--score 0.1] [--length 20] [--topk 200] [--no-clip] [--size S] [--aspect]
//               [--repeat N] [--threads T]
//
// Exit 0 on success; on bad input a one-line message on stderr and a non-zero exit.

#include <opencv2/mlsd.hpp>
#include "sample_utils.hpp"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

using sample::die;
using sample::jsonString;

const char* kDefaultImage = "/usr/share/doc/opencv-doc/examples/data/building.jpg";

const char* kUsage =
    "usage: mlsd_detect --model M.onnx [--input IMG] [--output out.png] [--json out.json]\n"
    "                   [--score S] [--length L] [--topk K] [--no-clip] [--size S] [--aspect]\n"
    "                   [--repeat N] [--threads T]\n"
    "  --model M     M-LSD ONNX model (e.g. models/mlsd_512x512_large.onnx)\n"
    "  --input IMG   image to read (default: OpenCV's building.jpg from Debian's opencv-doc)\n"
    "  --output P    write the image with the segments drawn (PNG, JPEG, ...)\n"
    "  --json J      write {\"image\", \"width\", \"height\", \"model\", \"lines\": [[x1, y1, x2, y2, score], ...]}\n"
    "  --score S     keep centres whose score is > S (default 0.10)\n"
    "  --length L    keep segments longer than L output-map pixels, the official pipeline's unit\n"
    "                (default 20; that is 2*L pixels of the network input)\n"
    "  --topk K      consider the K best centres (default 200)\n"
    "  --no-clip     keep segments exactly as the official pipeline returns them, unclipped\n"
    "  --size S      run the network at S x S (multiple of 32) instead of the model's size\n"
    "  --aspect      run at the image's aspect ratio (longer side kept) instead of stretching\n"
    "  --repeat N    time N detect() calls after 3 warm-ups; prints 'median_ms: <v>' last\n"
    "  --threads T   cv::setNumThreads(T) before detecting\n";

} // namespace

int main(int argc, char** argv)
{
    sample::toolName() = "mlsd_detect";
    std::string model, input = kDefaultImage, output, json;
    cv::mlsd::LineSegmentDetector::Params params;
    int repeat = 0, threads = -1;
    sample::Args args(argc, argv);
    while (args.next())
    {
        const std::string& a = args.flag();
        if (a == "--model") model = args.value();
        else if (a == "--input") input = args.value();
        else if (a == "--output") output = args.value();
        else if (a == "--json") json = args.value();
        else if (a == "--score") params.scoreThreshold = float(args.number());
        else if (a == "--length") params.lengthThreshold = float(2.0 * args.number());
        else if (a == "--topk") params.topK = int(args.number());
        else if (a == "--no-clip") params.clipToImage = false;
        else if (a == "--size") { const int v = int(args.number()); params.inputSize = cv::Size(v, v); }
        else if (a == "--aspect") params.keepAspectRatio = true;
        else if (a == "--repeat") repeat = int(args.number());
        else if (a == "--threads") threads = int(args.number());
        else if (a == "-h" || a == "--help") { std::cout << kUsage; return 0; }
        else die("unknown argument '" + a + "' (see --help)", 2);
    }
    if (model.empty())
        die("--model is required (see --help)", 2);
    if (repeat < 0)
        die("--repeat must be >= 0", 2);

    try
    {
        // Failures are reported in one line below; OpenCV's own warnings would only repeat them.
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        if (threads >= 0)
            cv::setNumThreads(threads);
        cv::Mat image = cv::imread(input, cv::IMREAD_COLOR);
        if (image.empty())
            die("cannot read image '" + input + "'");
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(model, params);

        std::vector<cv::Vec4f> lines;
        std::vector<float> scores;
        lsd->detectWithScores(image, lines, scores);

        if (!json.empty())
        {
            std::ofstream f(json);
            if (!f)
                die("cannot write '" + json + "'");
            f << "{\"image\": " << jsonString(input) << ", \"width\": " << image.cols << ", \"height\": " << image.rows
              << ", \"model\": " << jsonString(model) << ", \"lines\": [";
            char buf[160];
            for (size_t k = 0; k < lines.size(); k++)
            {
                std::snprintf(buf, sizeof(buf), "%s[%.4f, %.4f, %.4f, %.4f, %.6f]", k ? ", " : "", lines[k][0],
                              lines[k][1], lines[k][2], lines[k][3], scores[k]);
                f << buf;
            }
            f << "]}\n";
            if (!f)
                die("writing '" + json + "' failed");
        }
        if (!output.empty())
        {
            cv::Mat canvas = image.clone();
            lsd->drawSegments(canvas, lines);
            // JPEG at 90 keeps a drawn photo small; other formats ignore the setting.
            if (!cv::imwrite(output, canvas, {cv::IMWRITE_JPEG_QUALITY, 90}))
                die("cannot write '" + output + "'");
        }
        std::cout << lines.size() << " segments in " << input << " (" << image.cols << "x" << image.rows << ") with "
                  << model << " (" << lsd->getModelVariant() << ", " << lsd->getInputSize().width << "x"
                  << lsd->getInputSize().height << " input)" << std::endl;

        if (repeat > 0)
        {
            for (int k = 0; k < 3; k++)
                lsd->detect(image, lines);
            std::vector<double> ms;
            for (int k = 0; k < repeat; k++)
            {
                auto t0 = std::chrono::steady_clock::now();
                lsd->detect(image, lines);
                ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            }
            std::sort(ms.begin(), ms.end());
            const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
            std::printf("threads: %d\nmedian_ms: %.3f\n", cv::getNumThreads(), median);
        }
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
