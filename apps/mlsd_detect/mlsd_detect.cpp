// mlsd_detect: detect line segments (and squares) in one image, or in a folder tree of images,
// with an M-LSD model.
//
//   mlsd_detect --model M.onnx [--input IMG] [--output out.png] [--json out.json] [--line-map map.png]
//               [--squares] [--top-squares N] [--preset official|controlnet] [--score 0.1] [--length-map 10]
//               [--topk 200] [--no-clip] [--size S] [--aspect] [--repeat N] [--threads T] [--kernel K]
//               [--precision fp32|int16|bf16|int8]
//   mlsd_detect --model M.onnx --input DIR --output DIR [--jobs N] [--shard i/n]
//               [--json-lines out.jsonl] [--line-map] [--no-draw] [--squares] ...
//
// Exit 0 on success; on bad input a one-line message on stderr and a non-zero exit.

#include <opencv2/mlsd.hpp>
#include "detect_folder.hpp"
#include "app_utils.hpp"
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

using app::die;
using app::jsonString;

const char* kDefaultImage = "/usr/share/doc/opencv-doc/examples/data/building.jpg";

// The flags (cv::CommandLineParser keys; app::CommandLine also takes "--key value"). Help text
// holds no '|', '{' or '}': the parser splits on them.
std::string keys()
{
    std::string kernels;
    for (const cv::String& k : cv::mlsd::getFastConvolutionKernels())
        kernels += " " + k;
    return
        "{help h       | false | print this help }"
        "{model        |       | M-LSD ONNX model (e.g. models/mlsd_512x512_large.onnx); required }"
        "{input        | " + std::string(kDefaultImage) + " | image to read (default: OpenCV's building.jpg from Debian's opencv-doc), or a folder (folder mode) }"
        "{output       |       | write the image with the segments (and the best square) drawn; folder mode: the output folder }"
        "{json         |       | write a JSON object: image, width, height, model, lines as [[x1, y1, x2, y2, score], ...] (with --squares also squares and square_scores, best first) }"
        "{line-map     |       | write the ControlNet-style line map (white 1-px segments on black, the image's size) to this file; folder mode: no value, a <rel>.linemap.png per image }"
        "{squares      | false | the official squares mode (pred_squares): draw the best square, list all in the JSON }"
        "{top-squares  | 0     | draw the N best squares (implies --squares) }"
        "{preset       |       | official: the official pipeline's output exactly (Params::official()); controlnet: ControlNet's annotator settings (score 0.1, length 0.1, top-K 200, 512x512 input), with --aspect its sizing (short side 512, sides multiples of 64). Default: the drop-in decode (the official segments validated against the image, one per line, clipped) }"
        "{score        |       | keep centres whose score is > S (default 0.10) }"
        "{length-map   |       | keep segments longer than L output-map pixels, the official pipeline's unit (default 10, official 20; 2*L pixels of the network input) }"
        "{topk         |       | consider the K best centres (default 200) }"
        "{no-clip      | false | keep segments exactly as the official pipeline returns them, unclipped }"
        "{size         |       | run the network at S x S (multiple of 32) instead of the model's size }"
        "{aspect       | false | run at the image's aspect ratio (longer side kept) instead of stretching }"
        "{repeat       | 0     | time N detect() calls after 3 warm-ups; prints 'median_ms: <v>' last }"
        "{threads      | -1    | cv::setNumThreads(T) before detecting (folder mode with --jobs > 1: default 1) }"
        "{precision    | fp32  | fp32, int16, bf16 or int8 (Params::precision: int16 (int8) the 3x3 convolutions on 16-bit (8-bit) integers, needs AVX-512 VNNI; bf16 the 3x3 and the wider 1x1 ones on AMX tiles, each value as two bfloat16, needs AMX-BF16; all lossy, doc/performance.md has their speed and accuracy) }"
        "{kernel       |       | the fast convolution's kernel (Params::fastConvolutionKernel): auto (default), stock (cv::dnn's own layers), or one this build and CPU have:" + kernels + " }"
        "{jobs         | 1     | folder mode: N detectors on N threads }"
        "{shard        | 0/1   | folder mode: only every n-th image from the i-th (i/n, 0 <= i < n), for splitting a dataset across machines }"
        "{json-lines   |       | folder mode: append one JSON object per image (image: its path below --input, width, height, lines, scores) to this file }"
        "{no-draw      | false | folder mode: no drawn images }"
        "{reduced-decode | false | folder mode: decode a JPEG at 1/2, 1/4 or 1/8 (IMREAD_REDUCED_*) when its sides are at least 2, 4 or 8 times the network input's; lines, line maps and JSON stay in the full image's pixels. Lossy: doc/performance.md has its effect }";
}

const char* kAbout =
    "mlsd_detect: line segments (and squares) in one image, or in every .jpg/.jpeg/.png/.webp/.bmp below a folder\n"
    "(folder mode: per image <rel>.segments.png and/or <rel>.linemap.png below --output; a rerun with the same\n"
    "flags resumes, nothing is written twice). Flags take --key value or --key=value.";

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

// The official preset lists the official squares, repeats included; otherwise each one once.
cv::mlsd::SquareParams squareParams(const std::string& preset)
{
    return preset == "official" ? cv::mlsd::SquareParams::official() : cv::mlsd::SquareParams();
}

} // namespace

int main(int argc, char** argv)
{
    app::toolName() = "mlsd_detect";
    const app::CommandLine cl(argc, argv, keys(), kAbout, {"line-map"});
    const std::string model = cl.text("model"), input = cl.text("input"), output = cl.text("output"),
                      json = cl.text("json"), lineMap = cl.text("line-map"), preset = cl.text("preset"),
                      kernel = cl.text("kernel"), precision = cl.text("precision");
    const bool lineMapFlag = cl.has("line-map") && lineMap.empty(), noDraw = cl.has("no-draw"),
               squaresMode = cl.has("squares") || cl.has("top-squares"), reducedDecode = cl.has("reduced-decode");
    const int repeat = int(cl.number("repeat")), threads = int(cl.number("threads")), topSquares = int(cl.number("top-squares"));
    app::FolderJob folder;
    folder.jobs = int(cl.number("jobs"));
    parseShard(cl.text("shard"), folder.shardIndex, folder.shardCount);
    folder.jsonLines = cl.text("json-lines");
    cv::mlsd::LineSegmentDetector::Params params;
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
    params.precision = app::precisionNamed(precision);
    // Flags that change the preset's values.
    if (cl.has("score")) params.scoreThreshold = float(cl.number("score"));
    if (cl.has("length-map")) params.lengthThreshold = float(2.0 * cl.number("length-map"));
    if (cl.has("topk")) params.topK = int(cl.number("topk"));
    if (cl.has("size")) params.inputSize = cv::Size(int(cl.number("size")), int(cl.number("size")));
    if (cl.has("no-clip")) params.clipToImage = false;
    // The annotator keeps the aspect ratio its own way (short side 512, multiples of 64).
    if (cl.has("aspect") && preset == "controlnet") controlNetSize = true;
    else if (cl.has("aspect")) params.keepAspectRatio = true;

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
        folder.squareParams = squareParams(preset);
        try
        {
            // N detectors in parallel: each one's cv::dnn on one thread unless told otherwise.
            app::quietOpenCV(threads >= 0 ? threads : (folder.jobs > 1 ? 1 : -1));
            if (!cv::utils::fs::createDirectories(output))
                die("cannot create output folder '" + output + "'");
            return app::runFolder(folder);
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
        app::quietOpenCV(threads);
        cv::Mat image = app::readImageOrDie(input);
        if (controlNetSize)
            params.inputSize = cv::mlsd::controlNetInputSize(image.size());
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(model, params);

        std::vector<cv::Vec4f> lines;
        std::vector<float> scores;
        lsd->detectWithScores(image, lines, scores);
        std::vector<std::vector<cv::Point>> squares;
        std::vector<float> squareScores;
        if (squaresMode)
            lsd->detectSquares(image, squares, squareScores, cv::noArray(), cv::noArray(), squareParams(preset));

        if (!json.empty())
        {
            std::ofstream f(json);
            if (!f)
                die("cannot write '" + json + "'");
            f << "{\"image\": " << jsonString(input) << ", \"width\": " << image.cols << ", \"height\": " << image.rows
              << ", \"model\": " << jsonString(model) << ", " << app::linesJson(lines, scores);
            if (squaresMode)
                f << ", " << app::squaresJson(squares, squareScores);
            f << "}\n";
            if (!f)
                die("writing '" + json + "' failed");
        }
        if (!output.empty())
        {
            cv::Mat canvas = image.clone();
            lsd->drawSegments(canvas, lines);
            app::drawSquares(canvas, squares, std::max(topSquares, 1));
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
                        app::precisionName(params.precision), cv::getNumThreads(), median);
        }
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
