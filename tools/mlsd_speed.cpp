// mlsd_speed: the C++ half of scripts/speed_compare.sh. For each released model it times, on one
// image and at the thread count asked, detect() and its parts, counts the network's FLOPs, lists
// the costliest layers (cv::dnn::Net::getPerfProfile), and writes the official NHWC input blob
// for ONNX Runtime; it also times classical LSD and FLD and measures the machine's FMA peak.
//   mlsd_speed --threads T --runs N --image IMG --dump-dir DIR [--profile K] [--per-layer 1]
//              [--precision fp32|int16] [--extras 0]
// --precision: Params::precision of detect() and of the timed network; --extras 0 leaves out the
// aspect-ratio, LSD and FLD records.
// --per-layer 1 adds a record per fast convolution layer: its shape, its time and the stock
// net's time for the same work (scripts/speed_compare.sh --versions).
// Output: whitespace-separated records, one per line (see scripts/speed_compare.sh).

#include "opencv2/mlsd.hpp"
#include "../modules/mlsd/src/mlsd_stages.hpp"
#include "../modules/mlsd/src/layers/fast_convolution.hpp"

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

double medianMs(int runs, const std::function<void()>& f)
{
    for (int i = 0; i < 3; i++) f();
    std::vector<double> ms;
    for (int i = 0; i < runs; i++)
    {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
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
    for (auto& th : pool) th.join();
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
        if ((layer->type != "Convolution" && layer->type != "MlsdFastConvolution") || layer->blobs.empty() || outs[i].empty() ||
            outs[i][0].size() != 4)
            continue;
        flop += 2.0 * double(layer->blobs[0].total()) * outs[i][0][2] * outs[i][0][3];
    }
    return flop / 1e9;
}

// Per-layer medians of cv::dnn's profile over @p runs forward passes: (layer name, ms), in the
// net's order.
std::vector<std::pair<std::string, double> > layerMedians(cv::dnn::Net& net, const cv::Mat& blob,
                                                          const std::string& output, int runs)
{
    const std::vector<cv::String> names = net.getLayerNames();
    std::vector<std::vector<double> > t(names.size());
    for (int r = 0; r < runs; r++)
    {
        net.setInput(blob);
        net.forward(output);
        std::vector<double> ticks;
        net.getPerfProfile(ticks);
        for (size_t i = 0; i < ticks.size() && i < t.size(); i++)
            t[i].push_back(ticks[i] * 1000.0 / cv::getTickFrequency());
    }
    std::vector<std::pair<std::string, double> > med;
    for (size_t i = 0; i < names.size(); i++)
    {
        std::sort(t[i].begin(), t[i].end());
        med.push_back(std::make_pair(names[i], t[i].empty() ? 0.0 : t[i][t[i].size() / 2]));
    }
    return med;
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
        if (id >= 0 && net.getLayer(id)->type == cv::mlsd::detail::kFastConvolutionOp)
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
        if (layer->type != cv::mlsd::detail::kFastConvolutionOp || outs[i].empty() || outs[i][0].size() != 4)
            continue;
        const cv::Mat& w = layer->blobs[0];
        std::printf("conv %s %s %d %d %d %d %d %.4f %.4f\n", key, layer->name.c_str(), w.size[2], w.size[1], w.size[0],
                    outs[i][0][2], outs[i][0][3], ours.at(layer->name), stockWork[layer->name]);
    }
}

} // namespace

int main(int argc, char** argv)
{
    int threads = 2, runs = 15, profile = 5;
    bool perLayer = false, extras = true;
    int precision = cv::mlsd::LineSegmentDetector::PRECISION_FP32;
    std::string imagePath = "/usr/share/doc/opencv-doc/examples/data/building.jpg", dumpDir;
    for (int i = 1; i + 1 < argc; i += 2)
    {
        const std::string a = argv[i], v = argv[i + 1];
        if (a == "--threads") threads = std::atoi(v.c_str());
        else if (a == "--runs") runs = std::atoi(v.c_str());
        else if (a == "--image") imagePath = v;
        else if (a == "--dump-dir") dumpDir = v;
        else if (a == "--profile") profile = std::atoi(v.c_str());
        else if (a == "--per-layer") perLayer = v == "1";
        else if (a == "--precision" && (v == "fp32" || v == "int16"))
            precision = v == "int16" ? cv::mlsd::LineSegmentDetector::PRECISION_INT16 : cv::mlsd::LineSegmentDetector::PRECISION_FP32;
        else if (a == "--extras") extras = v == "1";
        else { std::fprintf(stderr, "mlsd_speed: unknown argument %s\n", a.c_str()); return 2; }
    }
    if (threads < 1 || runs < 1) { std::fprintf(stderr, "mlsd_speed: --threads and --runs must be >= 1\n"); return 2; }
    cv::setNumThreads(threads);
    const cv::Mat img = cv::imread(imagePath, cv::IMREAD_COLOR);
    if (img.empty()) { std::fprintf(stderr, "mlsd_speed: cannot read %s\n", imagePath.c_str()); return 1; }
    cv::Mat g;
    cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
    const char* dir = std::getenv("MLSD_MODELS_DIR");
    const std::string models = dir && *dir ? dir : MLSD_MODELS_DEFAULT;

    try
    {
        std::printf("opencv %s\n", CV_VERSION);
        std::printf("peak_gflops %d %.1f\n", threads, fmaPeakGflops(threads));
        cv::mlsd::LineSegmentDetector::Params params;
        params.precision = precision;
        const cv::mlsd::detail::FastConvolutionSettings fast = cv::mlsd::detail::fastConvolutionSettingsFor(params);
        const std::string kernel = fast.kernelName();
        std::printf("kernel %s\n", kernel.empty() ? "none" : kernel.c_str());
        std::printf("precision %s\n", precision == cv::mlsd::LineSegmentDetector::PRECISION_INT16 ? "int16" : "fp32");
        for (const char* key : {"320x320_tiny", "320x320_large", "512x512_tiny", "512x512_large"})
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
            double netMs = 0, stockMs = 0;
            {
                std::vector<double> a, b;
                net.setInput(blob); net.forward(info.outputName); stock.setInput(blob); stock.forward(info.outputName);
                for (int r = 0; r < runs; r++)
                {
                    int64 t0 = cv::getTickCount();
                    net.setInput(blob); maps = net.forward(info.outputName);
                    int64 t1 = cv::getTickCount();
                    stock.setInput(blob); stock.forward(info.outputName);
                    int64 t2 = cv::getTickCount();
                    a.push_back((t1 - t0) * 1000.0 / cv::getTickFrequency());
                    b.push_back((t2 - t1) * 1000.0 / cv::getTickFrequency());
                }
                std::sort(a.begin(), a.end()); std::sort(b.begin(), b.end());
                netMs = a[a.size() / 2]; stockMs = b[b.size() / 2];
            }
            maps = maps.clone();
            const double decMs = medianMs(runs, [&] {
                cv::mlsd::decodeSegments(maps, info.inputSize, img.size(), cv::mlsd::LineSegmentDetector::Params(), lines);
            });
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
        for (const char* key : {"320x320_tiny", "320x320_large", "512x512_tiny", "512x512_large"})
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
        cv::Ptr<cv::LineSegmentDetector> classical = cv::createLineSegmentDetector();
        std::vector<cv::Vec4f> l;
        std::printf("lsd %.3f\n", medianMs(runs, [&] { classical->detect(g, l); }));
#ifdef MLSD_WITH_XIMGPROC
        cv::Ptr<cv::ximgproc::FastLineDetector> fld = cv::ximgproc::createFastLineDetector();
        std::printf("fld %.3f\n", medianMs(runs, [&] { fld->detect(g, l); }));
#endif
    }
    catch (const cv::Exception& e)
    {
        std::fprintf(stderr, "mlsd_speed: %s\n", e.err.c_str());
        return 1;
    }
    return 0;
}
