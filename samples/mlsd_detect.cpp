// mlsd_detect: detect line segments (and boxes) in one image, or in a folder tree of images,
// with an M-LSD model.
//
//   mlsd_detect --model M.onnx [--input IMG] [--output out.png] [--json out.json] [--line-map map.png]
//               [--squares] [--top-squares N] [--preset official|controlnet] [--score 0.1] [--length-map 10]
//               [--topk 200] [--no-clip] [--size S] [--aspect] [--repeat N] [--threads T] [--kernel K]
//               [--precision fp32|int16]
//   mlsd_detect --model M.onnx --input DIR --output DIR [--jobs N] [--shard i/n]
//               [--json-lines out.jsonl] [--line-map] [--no-draw] [--squares] ...
//
// Exit 0 on success; on bad input a one-line message on stderr and a non-zero exit.

#include <opencv2/mlsd.hpp>
#include "detect_folder.hpp"
#include "sample_utils.hpp"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/filesystem.hpp>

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
    "usage: mlsd_detect --model M.onnx [--input IMG] [--output out.png] [--json out.json] [--line-map map.png]\n"
    "                   [--squares] [--top-squares N] [--preset official|controlnet] [--score S] [--length-map L]\n"
    "                   [--topk K] [--no-clip] [--size S] [--aspect] [--repeat N] [--threads T] [--kernel K]\n"
    "                   [--precision fp32|int16]\n"
    "       mlsd_detect --model M.onnx --input DIR --output DIR [--jobs N] [--shard i/n]\n"
    "                   [--json-lines out.jsonl] [--line-map] [--no-draw] [--reduced-decode] [--squares]\n"
    "                   [other flags as above]\n"
    "  --model M     M-LSD ONNX model (e.g. models/mlsd_512x512_large.onnx)\n"
    "  --input IMG   image to read (default: OpenCV's building.jpg from Debian's opencv-doc), or a folder\n"
    "  --output P    write the image with the segments (and the best square) drawn (PNG, JPEG, ...)\n"
    "  --json J      write {\"image\", \"width\", \"height\", \"model\", \"lines\": [[x1, y1, x2, y2, score], ...]}\n"
    "                (with --squares also \"squares\": [[[x,y] x 4], ...] and \"square_scores\", best first)\n"
    "  --line-map P  write the ControlNet-style line map: white 1-px segments on black, the image's size\n"
    "  --squares     the official box mode (pred_squares): draw the best square, list all in the JSON\n"
    "  --top-squares N  draw the N best squares (implies --squares)\n"
    "  --preset P    official: the official pipeline's output exactly (Params::official(): length > 20\n"
    "                map px, no validation, no merging, unclipped); controlnet: ControlNet's annotator\n"
    "                settings on it (score 0.1, length 0.1, top-K 200, 512x512 input), with --aspect its\n"
    "                sizing (short side 512, sides multiples of 64). Default: the drop-in decode (the\n"
    "                official segments validated against the image, one per line, clipped)\n"
    "  --score S     keep centres whose score is > S (default 0.10)\n"
    "  --length-map L  keep segments longer than L output-map pixels, the official pipeline's unit\n"
    "                (default 10, official 20; that is 2*L pixels of the network input)\n"
    "  --topk K      consider the K best centres (default 200)\n"
    "  --no-clip     keep segments exactly as the official pipeline returns them, unclipped\n"
    "  --size S      run the network at S x S (multiple of 32) instead of the model's size\n"
    "  --aspect      run at the image's aspect ratio (longer side kept) instead of stretching\n"
    "  --repeat N    time N detect() calls after 3 warm-ups; prints 'median_ms: <v>' last\n"
    "  --threads T   cv::setNumThreads(T) before detecting (folder mode with --jobs > 1: default 1)\n"
    "  --precision P fp32 (default) or int16 (Params::precision: the 3x3 convolutions on 16-bit integers,\n"
    "                lossy, needs AVX-512 VNNI; doc/performance.md has its speed and accuracy)\n"
    "  --kernel K    the fast convolution's kernel (Params::fastConvolutionKernel): auto (default), stock\n"
    "                (cv::dnn's own layers), or one this build and CPU have:";  // the list follows, at run time

const char* kUsageFolder =
    "\nfolder mode (--input is a folder; every .jpg/.jpeg/.png/.webp/.bmp below it, sorted):\n"
    "  --output DIR  per image <rel>.segments.png (drawn) and/or <rel>.linemap.png, rel = its path below --input\n"
    "  --jobs N      N detectors on N threads (default 1)\n"
    "  --shard i/n   only every n-th image from the i-th (0 <= i < n), for splitting a dataset across machines\n"
    "  --json-lines J  append {\"image\": rel, \"width\", \"height\", \"lines\", \"scores\"} per image\n"
    "  --line-map    write line maps; --no-draw: no drawn images\n"
    "  --reduced-decode  decode a JPEG at 1/2, 1/4 or 1/8 (IMREAD_REDUCED_*) when its sides are at least\n"
    "                2, 4 or 8 times the network input's; lines, line maps and JSON stay in the full image's\n"
    "                pixels, the drawn image is the decoded one. Lossy: doc/performance.md has its effect\n"
    "  A rerun with the same flags resumes: complete images are skipped, nothing is written twice.\n";

// The kernel detect() runs with @p p, as --repeat reports it.
std::string kernelName(const cv::mlsd::LineSegmentDetector::Params& p)
{
    const std::vector<cv::String> k = cv::mlsd::getFastConvolutionKernels();
    if (!p.fastConvolution)
        return "stock";
    if (p.fastConvolutionKernel != "auto")
        return p.fastConvolutionKernel;
    return k.size() > 1 ? k[0] : std::string("stock");
}

void parseShard(const std::string& v, int& index, int& count)
{
    const size_t slash = v.find('/');
    char* end = nullptr;
    if (slash != std::string::npos)
    {
        index = int(std::strtol(v.c_str(), &end, 10));
        const bool indexOk = end == v.c_str() + slash;
        count = int(std::strtol(v.c_str() + slash + 1, &end, 10));
        if (indexOk && *end == '\0' && slash > 0 && slash + 1 < v.size() && count >= 1 && index >= 0 && index < count)
            return;
    }
    die("bad value '" + v + "' for --shard (expected i/n with 0 <= i < n)", 2);
}

} // namespace

int main(int argc, char** argv)
{
    sample::toolName() = "mlsd_detect";
    std::string model, input = kDefaultImage, output, json, lineMap, preset, kernel, precision;
    cv::mlsd::LineSegmentDetector::Params params;
    int repeat = 0, threads = -1, topSquares = 0;
    bool lineMapFlag = false, noDraw = false, squaresMode = false, reducedDecode = false;
    sample::FolderJob folder;
    // Flags that change the defaults are applied after the preset, whatever their order.
    std::vector<std::pair<std::string, double>> overrides;
    sample::Args args(argc, argv);
    while (args.next())
    {
        const std::string& a = args.flag();
        if (a == "--model") model = args.value();
        else if (a == "--line-map") { if (args.hasValue()) lineMap = args.value(); else lineMapFlag = true; }
        else if (a == "--squares") squaresMode = true;
        else if (a == "--top-squares") { topSquares = int(args.number()); squaresMode = true; }
        else if (a == "--preset") preset = args.value();
        else if (a == "--jobs") folder.jobs = int(args.number());
        else if (a == "--shard") parseShard(args.value(), folder.shardIndex, folder.shardCount);
        else if (a == "--json-lines") folder.jsonLines = args.value();
        else if (a == "--no-draw") noDraw = true;
        else if (a == "--reduced-decode") reducedDecode = true;
        else if (a == "--input") input = args.value();
        else if (a == "--output") output = args.value();
        else if (a == "--json") json = args.value();
        else if (a == "--score" || a == "--length-map" || a == "--topk" || a == "--size") overrides.emplace_back(a, args.number());
        else if (a == "--no-clip" || a == "--aspect") overrides.emplace_back(a, 0);
        else if (a == "--repeat") repeat = int(args.number());
        else if (a == "--threads") threads = int(args.number());
        else if (a == "--kernel") kernel = args.value();
        else if (a == "--precision") precision = args.value();
        else if (a == "-h" || a == "--help")
        {
            std::cout << kUsage;
            for (const cv::String& k : cv::mlsd::getFastConvolutionKernels())
                std::cout << " " << k;
            std::cout << kUsageFolder;
            return 0;
        }
        else die("unknown argument '" + a + "' (see --help)", 2);
    }
    if (model.empty())
        die("--model is required (see --help)", 2);
    if (repeat < 0)
        die("--repeat must be >= 0", 2);
    if (topSquares < 0)
        die("--top-squares must be >= 0", 2);
    bool controlNetSize = false;
    if (preset == "controlnet")
        params = cv::mlsd::LineSegmentDetector::Params::forControlNet();
    else if (preset == "official")
        params = cv::mlsd::LineSegmentDetector::Params::official();
    else if (!preset.empty())
        die("unknown preset '" + preset + "' (known: official, controlnet)", 2);
    if (kernel == "stock")
        params.fastConvolution = false;
    else if (!kernel.empty())
        params.fastConvolutionKernel = kernel;
    if (precision == "int16")
        params.precision = cv::mlsd::LineSegmentDetector::PRECISION_INT16;
    else if (!precision.empty() && precision != "fp32")
        die("unknown precision '" + precision + "' (known: fp32, int16)", 2);
    for (const auto& o : overrides)
    {
        if (o.first == "--score") params.scoreThreshold = float(o.second);
        else if (o.first == "--length-map") params.lengthThreshold = float(2.0 * o.second);
        else if (o.first == "--topk") params.topK = int(o.second);
        else if (o.first == "--size") params.inputSize = cv::Size(int(o.second), int(o.second));
        else if (o.first == "--no-clip") params.clipToImage = false;
        // The annotator keeps the aspect ratio its own way (short side 512, multiples of 64).
        else if (o.first == "--aspect" && preset == "controlnet") controlNetSize = true;
        else if (o.first == "--aspect") params.keepAspectRatio = true;
    }

    if (cv::utils::fs::isDirectory(input))
    {
        if (output.empty())
            die("folder mode needs --output DIR (see --help)", 2);
        if (!json.empty() || !lineMap.empty() || repeat > 0)
            die("--json, --line-map FILE and --repeat are for one image; in folder mode use --json-lines and --line-map", 2);
        if (folder.jobs < 1 || folder.jobs > 256)
            die("--jobs must be in [1, 256]", 2);
        if (noDraw && !lineMapFlag && folder.jsonLines.empty())
            die("--no-draw without --line-map or --json-lines would write nothing", 2);
        folder.model = model;
        folder.inputDir = input;
        folder.outputDir = output;
        folder.draw = !noDraw;
        folder.lineMap = lineMapFlag;
        folder.squares = squaresMode;
        folder.controlNetSize = controlNetSize;
        folder.reducedDecode = reducedDecode;
        folder.params = params;
        try
        {
            // N detectors in parallel: each one's cv::dnn on one thread unless told otherwise.
            sample::quietOpenCV(threads >= 0 ? threads : (folder.jobs > 1 ? 1 : -1));
            if (!cv::utils::fs::createDirectories(output))
                die("cannot create output folder '" + output + "'");
            return sample::runFolder(folder);
        }
        catch (const cv::Exception& e)
        {
            die(e.err);
        }
    }
    if (lineMapFlag)
        die("--line-map needs a file name for one image (see --help)", 2);
    if (folder.jobs != 1 || folder.shardCount != 1 || !folder.jsonLines.empty() || noDraw || reducedDecode)
        die("--jobs, --shard, --json-lines, --no-draw and --reduced-decode need a folder as --input", 2);

    try
    {
        sample::quietOpenCV(threads);
        cv::Mat image = sample::readImageOrDie(input);
        if (controlNetSize)
            params.inputSize = cv::mlsd::controlNetInputSize(image.size());
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(model, params);

        std::vector<cv::Vec4f> lines;
        std::vector<float> scores;
        lsd->detectWithScores(image, lines, scores);
        std::vector<std::vector<cv::Point>> squares;
        std::vector<float> squareScores;
        if (squaresMode)
            lsd->detectSquares(image, squares, squareScores);

        if (!json.empty())
        {
            std::ofstream f(json);
            if (!f)
                die("cannot write '" + json + "'");
            f << "{\"image\": " << jsonString(input) << ", \"width\": " << image.cols << ", \"height\": " << image.rows
              << ", \"model\": " << jsonString(model) << ", " << sample::linesJson(lines, scores);
            if (squaresMode)
                f << ", " << sample::squaresJson(squares, squareScores);
            f << "}\n";
            if (!f)
                die("writing '" + json + "' failed");
        }
        if (!output.empty())
        {
            cv::Mat canvas = image.clone();
            lsd->drawSegments(canvas, lines);
            sample::drawSquares(canvas, squares, std::max(topSquares, 1));
            // JPEG at 90 keeps a drawn photo small; other formats ignore the setting.
            if (!cv::imwrite(output, canvas, {cv::IMWRITE_JPEG_QUALITY, 90}))
                die("cannot write '" + output + "'");
        }
        if (!lineMap.empty())
        {
            cv::Mat map;
            cv::mlsd::drawLineMap(image.size(), lines, map);
            if (!cv::imwrite(lineMap, map))
                die("cannot write '" + lineMap + "'");
        }
        if (squaresMode)
            std::cout << squares.size() << " squares" << (squares.empty() ? "" : ", the best with score ")
                      << (squares.empty() ? std::string() : std::to_string(squareScores[0])) << std::endl;
        std::cout << lines.size() << " segments in " << input << " (" << image.cols << "x" << image.rows << ") with "
                  << model << " (" << lsd->getModelVariant() << ", " << lsd->getInputSize().width << "x"
                  << lsd->getInputSize().height << " input"
                  << (params.inputSize != cv::Size() && params.inputSize != lsd->getInputSize()
                          ? ", run at " + std::to_string(params.inputSize.width) + "x" + std::to_string(params.inputSize.height)
                          : std::string())
                  << ")" << std::endl;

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
            std::printf("kernel: %s\nprecision: %s\nthreads: %d\nmedian_ms: %.3f\n", kernelName(params).c_str(),
                        params.precision == cv::mlsd::LineSegmentDetector::PRECISION_INT16 ? "int16" : "fp32", cv::getNumThreads(), median);
        }
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
