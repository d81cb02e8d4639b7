// mlsd_speed: the standalone build's timing tool (the contrib build has the OpenCV perf tests,
// modules/mlsd/perf, besides). Every time is a median over --runs after 3 warm-ups, and what is
// compared is timed alternately in one loop, so that a noisy machine moves both alike.
//   mlsd_speed [--what compare] --threads T --runs N --image IMG --dump-dir DIR [--profile K]
//              [--per-layer 1] [--precision fp32|int16|bf16|int8] [--extras 0]
//     The C++ half of scripts/speed_compare.sh. For each released model: detect() and its parts,
//     the network as detect() runs it against cv::dnn's own layers, its FLOPs, the costliest
//     layers (cv::dnn::Net::getPerfProfile), and the official NHWC input blob written for ONNX
//     Runtime; then LSD and FLD, and the machine's FMA peak. --precision: Params::precision of
//     detect() and of the timed network; --extras 0 leaves out the aspect-ratio, LSD and FLD
//     records; --per-layer 1 adds a record per fast convolution layer: its shape, its time and
//     the stock net's time for the same work (scripts/speed_compare.sh --versions).
//   mlsd_speed --what photo --threads T --runs N [--image IMG]
//     detect() on the image against a 4000x3000 copy of it per model, and the pre-processing of
//     that copy in the official order against makeInputBlob per input size (scripts/photo_table.sh).
//   mlsd_speed --what decode --threads T --runs N [--image IMG]
//     The decode stages per model: Params::official(), the default without the refinement, the default.
// Output: whitespace-separated records, one per line (the scripts above read them).

#include "opencv2/mlsd.hpp"
#include "app_utils.hpp"
#include "mlsd_stages.hpp"
#include "timing.hpp"

#include <opencv2/imgcodecs.hpp>
#ifdef MLSD_WITH_XIMGPROC
#include <opencv2/ximgproc/fast_line_detector.hpp>
#endif
#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#include <immintrin.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#ifndef MLSD_MODELS_DEFAULT
#define MLSD_MODELS_DEFAULT "models"
#endif

namespace {

const char* const kModelKeys[] = {"320x320_tiny", "320x320_large", "512x512_tiny", "512x512_large"};

// --what photo: "photo_detect KEY building_ms photo_ms" per model, then
// "photo_preprocess S official_order_ms ours_ms" for S = 320 and 512 (4-channel input).
void photoRecords(const std::string& models, const cv::Mat& img, int runs)
{
    // A 12-megapixel photograph's size, as phones and document scanners produce.
    cv::Mat photo;
    cv::resize(img, photo, cv::Size(4000, 3000), 0, 0, cv::INTER_CUBIC);
    for (const char* key : kModelKeys)
    {
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(models + "/mlsd_" + key + ".onnx");
        std::vector<cv::Vec4f> lines;
        const std::pair<double, double> ms = alternatedMs(runs, [&] { lsd->detect(img, lines); }, [&] { lsd->detect(photo, lines); });
        std::printf("photo_detect %s %.3f %.3f\n", key, ms.first, ms.second);
    }
    for (int S : {320, 512})
    {
        cv::Mat blob;
        const std::pair<double, double> ms =
            alternatedMs(runs, [&] { cv::mlsd::detail::makeInputBlobOfficialOrder(photo, cv::Size(S, S), 4, blob); },
                         [&] { cv::mlsd::detail::makeInputBlob(photo, cv::Size(S, S), 4, blob); });
        std::printf("photo_preprocess %d %.3f %.3f\n", S, ms.first, ms.second);
    }
}

// The decode as detect() runs it after the network: the validation's gray input (from the
// network's input blob), the image for the refinement, and the stages with @p params.
void decodeAsDetect(const cv::Mat& maps, const cv::Mat& blob, const cv::Mat& img, cv::Size inputSize,
                    const cv::mlsd::LineSegmentDetector::Params& params, std::vector<cv::mlsd::detail::Segment>& out)
{
    const cv::Mat gray = cv::mlsd::detail::validationImage(blob);
    const cv::Mat image8u = cv::mlsd::detail::refinementImage(img);
    cv::mlsd::detail::decodeStages(maps, &gray, &image8u, inputSize, img.size(), params, out);
}

// --what decode: "decode_stages KEY official_ms validated_ms default_ms official_segments
// validated_segments default_segments" per model: the stages as detect() runs them on the
// network's maps. official: Params::official(); validated: the defaults without the refinement
// (validation and merging, reading the network's input image); default: the defaults (the
// refinement too, reading the image itself). The differences are the stages' costs.
void decodeRecords(const std::string& models, const cv::Mat& img, int runs)
{
    typedef cv::mlsd::LineSegmentDetector::Params Params;
    for (const char* key : kModelKeys)
    {
        cv::mlsd::detail::ModelInfo info;
        cv::dnn::Net net = cv::mlsd::detail::loadModel(models + "/mlsd_" + key + ".onnx", info,
                                                       cv::mlsd::detail::fastConvolutionSettingsFor(Params()));
        cv::Mat blob;
        cv::mlsd::detail::makeInputBlob(img, info.inputSize, info.inputChannels, blob);
        net.setInput(blob);
        const cv::Mat maps = net.forward(info.outputName).clone();
        const Params official = Params::official(), standard;
        Params validated = standard;
        validated.refineInImage = false;
        std::vector<cv::mlsd::detail::Segment> a, b, c;
        const auto validatedDecode = [&] {
            const cv::Mat gray = cv::mlsd::detail::validationImage(blob);
            cv::mlsd::detail::decodeStages(maps, &gray, nullptr, info.inputSize, img.size(), validated, b);
        };
        const std::pair<double, double> ms = alternatedMs(
            runs, [&] { cv::mlsd::detail::decodeStages(maps, nullptr, nullptr, info.inputSize, img.size(), official, a); },
            validatedDecode);
        const std::pair<double, double> refined = alternatedMs(
            runs, validatedDecode,
            [&] { decodeAsDetect(maps, blob, img, info.inputSize, standard, c); });
        // The validated time from the second alternation too: the refinement's cost is their difference.
        std::printf("decode_stages %s %.3f %.3f %.3f %zu %zu %zu\n", key, ms.first, refined.first, refined.second, a.size(),
                    b.size(), c.size());
    }
}

// Peak of fused multiply-adds: independent FMA chains per thread, as wide as the CPU allows.
double fmaPeakGflops(int threads)
{
    const long iters = 20000000;
    auto kernel = [iters](double* out) {
#if defined(__AVX512F__)
        __m512 a[12], b = _mm512_set1_ps(1.0000001f), c = _mm512_set1_ps(1e-7f);
        for (int k = 0; k < 12; k++) a[k] = _mm512_set1_ps(float(k));
        for (long i = 0; i < iters; i++)
            for (int k = 0; k < 12; k++) a[k] = _mm512_fmadd_ps(a[k], b, c);
        float s = 0;
        for (int k = 0; k < 12; k++) s += _mm512_reduce_add_ps(a[k]);
        *out = s;
        return 12.0 * 16 * 2;
#elif defined(__AVX2__) && defined(__FMA__)
        __m256 a[12], b = _mm256_set1_ps(1.0000001f), c = _mm256_set1_ps(1e-7f);
        for (int k = 0; k < 12; k++) a[k] = _mm256_set1_ps(float(k));
        for (long i = 0; i < iters; i++)
            for (int k = 0; k < 12; k++) a[k] = _mm256_fmadd_ps(a[k], b, c);
        float v[8], s = 0;
        for (int k = 0; k < 12; k++) { _mm256_storeu_ps(v, a[k]); for (float x : v) s += x; }
        *out = s;
        return 12.0 * 8 * 2;
#else
        float a[12];
        for (int k = 0; k < 12; k++) a[k] = float(k);
        for (long i = 0; i < iters; i++)
            for (int k = 0; k < 12; k++) a[k] = a[k] * 1.0000001f + 1e-7f;
        float s = 0;
        for (float x : a) s += x;
        *out = s;
        return 12.0 * 2;
#endif
    };
    std::vector<double> sinks(threads);
    std::vector<double> flopsPerIter(threads);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; t++)
        pool.emplace_back([&, t] { flopsPerIter[t] = kernel(&sinks[t]); });
    for (std::thread& worker : pool) worker.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double flops = 0;
    for (double f : flopsPerIter) flops += f * double(iters);
    return flops / s / 1e9;
}

// 2 FLOP per multiply-add of every convolution: weights [Cout, Cin/group, kh, kw] times the output
// area. (cv::dnn::Net::getFLOPS counts depthwise convolutions as dense ones.) Convolutions are
// ~all of M-LSD's arithmetic; element-wise layers and resizes are left out.
double convGflop(cv::dnn::Net& net, const cv::dnn::MatShape& input)
{
    std::vector<int> ids;
    std::vector<std::vector<cv::dnn::MatShape> > ins, outs;
    net.getLayersShapes(input, ids, ins, outs);
    double flop = 0;
    for (size_t i = 0; i < ids.size(); i++)
    {
        cv::Ptr<cv::dnn::Layer> layer = net.getLayer(ids[i]);
        if ((layer->type != "Convolution" && !cv::mlsd::detail::isFastConvolutionLayer(*layer)) || layer->blobs.empty() || outs[i].empty() ||
            outs[i][0].size() != 4)
            continue;
        flop += 2.0 * double(layer->blobs[0].total()) * outs[i][0][2] * outs[i][0][3];
    }
    return flop / 1e9;
}

// One record per fast convolution layer: its shape, its time, and the time the stock net spends
// on the same work: the Convolution of that name plus the layers the routing fused into it (the
// Relu / Clip and residual Add that the stock net has and ours lacks, attributed to the routed
// convolution before them in the net's topological order).
void printLayerComparison(const char* key, cv::dnn::Net& net, cv::dnn::Net& stock, const cv::Mat& blob,
                          const cv::mlsd::detail::ModelInfo& info, int runs)
{
    std::map<std::string, double> ours, stockWork;
    for (const auto& layer : layerMedians(net, blob, info.outputName, runs))
        ours[layer.first] = layer.second;
    std::string owner;
    for (const auto& layer : layerMedians(stock, blob, info.outputName, runs))
    {
        const int id = net.getLayerId(layer.first);
        if (id >= 0 && cv::mlsd::detail::isFastConvolutionLayer(*net.getLayer(id)))
            owner = layer.first;
        else if (id >= 0)
            owner.clear();
        if (!owner.empty())
            stockWork[owner] += layer.second;
    }
    std::vector<int> ids;
    std::vector<std::vector<cv::dnn::MatShape> > ins, outs;
    net.getLayersShapes(cv::dnn::MatShape{1, info.inputChannels, info.inputSize.height, info.inputSize.width}, ids, ins, outs);
    for (size_t i = 0; i < ids.size(); i++)
    {
        cv::Ptr<cv::dnn::Layer> layer = net.getLayer(ids[i]);
        if (!cv::mlsd::detail::isFastConvolutionLayer(*layer) || outs[i].empty() || outs[i][0].size() != 4)
            continue;
        const cv::Mat& w = layer->blobs[0];
        std::printf("conv %s %s %d %d %d %d %d %.4f %.4f\n", key, layer->name.c_str(), w.size[2], w.size[1], w.size[0],
                    outs[i][0][2], outs[i][0][3], ours.at(layer->name), stockWork[layer->name]);
    }
}

// The flags (cv::CommandLineParser keys; app::CommandLine also takes "--key value").
const char* kKeys =
    "{help h    | false   | print this help }"
    "{what      | compare | compare (scripts/speed_compare.sh), photo (scripts/photo_table.sh) or decode }"
    "{threads   | 2       | cv::setNumThreads }"
    "{runs      | 15      | timed runs per median }"
    "{image     | /usr/share/doc/opencv-doc/examples/data/building.jpg | the image }"
    "{dump-dir  |         | compare: write the official NHWC input blobs here, for ONNX Runtime }"
    "{profile   | 5       | compare: how many of the costliest layers to list per model }"
    "{per-layer | 0       | compare: 1 adds a record per fast convolution layer }"
    "{precision | fp32    | compare: fp32, int16, bf16 or int8 (Params::precision) }"
    "{extras    | 1       | compare: 0 leaves out the aspect-ratio, LSD and FLD records }";

const char* kAbout = "mlsd_speed: timings of detect() and its parts, as records for the scripts that make doc/performance.md's tables.";

} // namespace

int main(int argc, char** argv)
{
    app::toolName() = "mlsd_speed";
    const app::CommandLine cl(argc, argv, kKeys, kAbout);
    const std::string what = cl.text("what"), imagePath = cl.text("image"), dumpDir = cl.text("dump-dir");
    const int threads = int(cl.number("threads")), runs = int(cl.number("runs")), profile = int(cl.number("profile"));
    const bool perLayer = cl.number("per-layer") == 1, extras = cl.number("extras") == 1;

    if (what != "compare" && what != "photo" && what != "decode")
        app::die("--what must be compare, photo or decode", 2);
    const int precision = app::precisionNamed(cl.text("precision"));
    if (threads < 1 || runs < 1)
        app::die("--threads and --runs must be >= 1", 2);
    cv::setNumThreads(threads);
    const cv::Mat img = app::readImageOrDie(imagePath);
    cv::Mat gray;
    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
    const char* dir = std::getenv("MLSD_MODELS_DIR");
    const std::string models = dir && *dir ? dir : MLSD_MODELS_DEFAULT;

    try
    {
        std::printf("opencv %s\n", CV_VERSION);
        if (what == "photo")
        {
            photoRecords(models, img, runs);
            return 0;
        }
        if (what == "decode")
        {
            decodeRecords(models, img, runs);
            return 0;
        }
        std::printf("peak_gflops %d %.1f\n", threads, fmaPeakGflops(threads));
        cv::mlsd::LineSegmentDetector::Params params;
        params.precision = precision;
        const cv::mlsd::detail::FastConvolutionSettings fast = cv::mlsd::detail::fastConvolutionSettingsFor(params);
        const std::string kernel = fast.kernelName();
        std::printf("kernel %s\n", kernel.empty() ? "none" : kernel.c_str());
        std::printf("precision %s\n", app::precisionName(precision));
        for (const char* key : kModelKeys)
        {
            const std::string path = models + "/mlsd_" + key + ".onnx";
            cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(path, params);
            std::vector<cv::Vec4f> lines;
            const double detectMs = medianMs(runs, [&] { lsd->detect(img, lines); });

            cv::mlsd::detail::ModelInfo info;
            // The network as detect() runs it (fast convolution layers where the CPU allows),
            // and with cv::dnn's own layers only, timed alternately.
            cv::dnn::Net net = cv::mlsd::detail::loadModel(path, info, fast);
            cv::dnn::Net stock = cv::mlsd::detail::loadModel(path, info);
            cv::Mat blob, maps;
            const double preMs = medianMs(runs, [&] { cv::mlsd::detail::makeInputBlob(img, info.inputSize, info.inputChannels, blob); });
            const std::pair<double, double> networkMs = alternatedMs(
                runs, [&] { net.setInput(blob); maps = net.forward(info.outputName); },
                [&] { stock.setInput(blob); stock.forward(info.outputName); });
            const double netMs = networkMs.first, stockMs = networkMs.second;
            maps = maps.clone();
            std::vector<cv::mlsd::detail::Segment> decoded;
            const double decMs = medianMs(runs, [&] { decodeAsDetect(maps, blob, img, info.inputSize, params, decoded); });
            const double gflop = convGflop(net, cv::dnn::MatShape{1, info.inputChannels, info.inputSize.height, info.inputSize.width});
            std::printf("model %s %.3f %.3f %.3f %.3f %.3f %zu %.3f\n", key, detectMs, preMs, netMs, decMs, gflop, lines.size(), stockMs);

            // Costliest layers of one more forward pass.
            std::vector<std::pair<double, std::string> > byTime;
            for (const auto& layer : layerMedians(net, blob, info.outputName, 1))
                byTime.push_back(std::make_pair(layer.second, layer.first));
            std::sort(byTime.rbegin(), byTime.rend());
            for (int k = 0; k < profile && k < int(byTime.size()); k++)
                std::printf("layer %s %.3f %s\n", key, byTime[k].first, byTime[k].second.c_str());
            if (perLayer && !kernel.empty())
                printLayerComparison(key, net, stock, blob, info, runs);

            if (!dumpDir.empty())
            {
                // The official input: NHWC [1,S,S,4] float32, RGB + ones, 0..255.
                const int S = info.inputSize.height, W = info.inputSize.width, C = info.inputChannels;
                std::vector<float> nhwc(size_t(S) * W * C);
                for (int c = 0; c < C; c++)
                    for (int y = 0; y < S; y++)
                        for (int x = 0; x < W; x++)
                            nhwc[(size_t(y) * W + x) * C + c] = blob.ptr<float>(0, c)[y * W + x];
                std::ofstream f(dumpDir + "/input_" + std::to_string(S) + ".bin", std::ios::binary);
                f.write(reinterpret_cast<const char*>(nhwc.data()), std::streamsize(nhwc.size() * sizeof(float)));
            }
        }
        // Aspect-ratio input (Params::keepAspectRatio) against the square official input: time, and
        // the share of square-input segments found again within 4 px at both ends.
        for (const char* key : kModelKeys)
        {
            if (!extras)
                break;
            const std::string path = models + "/mlsd_" + key + ".onnx";
            cv::mlsd::LineSegmentDetector::Params p;
            cv::Ptr<cv::mlsd::LineSegmentDetector> sq = cv::mlsd::createLineSegmentDetector(path, p);
            p.keepAspectRatio = true;
            cv::Ptr<cv::mlsd::LineSegmentDetector> ar = cv::mlsd::createLineSegmentDetector(path, p);
            std::vector<cv::Vec4f> a, b;
            const double msSq = medianMs(runs, [&] { sq->detect(img, a); });
            const double msAr = medianMs(runs, [&] { ar->detect(img, b); });
            int found = 0;
            for (const cv::Vec4f& r : a)
                for (const cv::Vec4f& q : b)
                {
                    const float same = std::max(std::hypot(r[0] - q[0], r[1] - q[1]), std::hypot(r[2] - q[2], r[3] - q[3]));
                    const float swapped = std::max(std::hypot(r[0] - q[2], r[1] - q[3]), std::hypot(r[2] - q[0], r[3] - q[1]));
                    if (std::min(same, swapped) <= 4.f) { found++; break; }
                }
            const cv::Size in = cv::mlsd::detail::networkInputSize(sq->getInputSize(), p, img.size());
            std::printf("aspect %s %dx%d %.3f %.3f %zu %zu %d\n", key, in.width, in.height, msSq, msAr, a.size(), b.size(), found);
        }
        if (!extras)
            return 0;
        cv::Ptr<cv::LineSegmentDetector> lsd = cv::createLineSegmentDetector();
        std::vector<cv::Vec4f> l;
        std::printf("lsd %.3f\n", medianMs(runs, [&] { lsd->detect(gray, l); }));
#ifdef MLSD_WITH_XIMGPROC
        cv::Ptr<cv::ximgproc::FastLineDetector> fld = cv::ximgproc::createFastLineDetector();
        std::printf("fld %.3f\n", medianMs(runs, [&] { fld->detect(gray, l); }));
#endif
    }
    catch (const cv::Exception& e)
    {
        app::die(e.err);
    }
    return 0;
}
