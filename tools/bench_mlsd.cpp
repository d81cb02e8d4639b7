// Benchmarks (Google Benchmark): detect() end to end per model on building.jpg and on a
// 12-megapixel copy of it, and its parts (pre-processing, against the official order too;
// network; decode), at 1 and 2 threads.
//   build/tools/bench_mlsd [--benchmark_filter=...]
// Models from $MLSD_MODELS_DIR (default: the build's models folder), image from $MLSD_IMAGE
// (default: Debian opencv-doc's building.jpg).

#include "opencv2/mlsd.hpp"
#include "../modules/mlsd/src/mlsd_stages.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <string>

#ifndef MLSD_MODELS_DEFAULT
#define MLSD_MODELS_DEFAULT "models"
#endif

namespace {

const char* kModels[] = {"mlsd_320x320_tiny.onnx", "mlsd_320x320_large.onnx", "mlsd_512x512_tiny.onnx",
                         "mlsd_512x512_large.onnx"};

std::string modelPath(int i)
{
    const char* dir = std::getenv("MLSD_MODELS_DIR");
    return std::string(dir && *dir ? dir : MLSD_MODELS_DEFAULT) + "/" + kModels[i];
}

const cv::Mat& image()
{
    static cv::Mat img = [] {
        const char* p = std::getenv("MLSD_IMAGE");
        cv::Mat m = cv::imread(p && *p ? p : "/usr/share/doc/opencv-doc/examples/data/building.jpg", cv::IMREAD_COLOR);
        if (m.empty())
            std::abort();
        return m;
    }();
    return img;
}

// A 12-megapixel photograph's size (4000x3000, as phones and document scanners produce), made
// from the benchmark image: what its pre-processing costs against the network's.
const cv::Mat& photo()
{
    static cv::Mat img = [] {
        cv::Mat m;
        cv::resize(image(), m, cv::Size(4000, 3000), 0, 0, cv::INTER_CUBIC);
        return m;
    }();
    return img;
}

const cv::Mat& imageArg(int64_t photoArg) { return photoArg ? photo() : image(); }

// args: model index, threads, image (0: the benchmark image, 1: its 12-megapixel copy)
void BM_Detect(benchmark::State& state)
{
    cv::setNumThreads(int(state.range(1)));
    cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(modelPath(int(state.range(0))));
    const cv::Mat& img = imageArg(state.range(2));
    std::vector<cv::Vec4f> lines;
    lsd->detect(img, lines);
    for (auto _ : state)
        lsd->detect(img, lines);
    state.SetLabel(std::string(kModels[state.range(0)]) + (state.range(2) ? " 4000x3000" : ""));
    state.counters["segments"] = double(lines.size());
}

// args: model index (its input size), threads, image (as BM_Detect), order (0: makeInputBlob,
// 1: makeInputBlobOfficialOrder, the official pred_lines() order spelled out)
void BM_Preprocess(benchmark::State& state)
{
    cv::setNumThreads(int(state.range(1)));
    const int S = state.range(0) < 2 ? 320 : 512;
    const cv::Mat& img = imageArg(state.range(2));
    cv::Mat blob;
    for (auto _ : state)
        if (state.range(3))
            cv::mlsd::detail::makeInputBlobOfficialOrder(img, cv::Size(S, S), 4, blob);
        else
            cv::mlsd::detail::makeInputBlob(img, cv::Size(S, S), 4, blob);
    state.SetLabel(std::to_string(S) + "x" + std::to_string(S) + (state.range(2) ? " from 4000x3000" : "") +
                   (state.range(3) ? " official order" : ""));
}

// A loaded network with its input blob, for the benchmarks of the parts: as detect() runs it
// (the module's convolution layer where the CPU allows), or with cv::dnn's layers only.
struct Loaded
{
    explicit Loaded(int model, bool stock = false)
    {
        const cv::mlsd::detail::FastConvolutionSettings fast = stock ? cv::mlsd::detail::FastConvolutionSettings() : cv::mlsd::detail::fastConvolutionSettingsFor(cv::mlsd::LineSegmentDetector::Params());
        net = cv::mlsd::detail::loadModel(modelPath(model), info, fast);
        cv::mlsd::detail::makeInputBlob(image(), info.inputSize, info.inputChannels, blob);
    }
    cv::Mat forward()
    {
        net.setInput(blob);
        return net.forward(info.outputName);
    }
    cv::mlsd::detail::ModelInfo info;
    cv::dnn::Net net;
    cv::Mat blob;
};

void runNetwork(benchmark::State& state, bool stock)
{
    cv::setNumThreads(int(state.range(1)));
    Loaded m(int(state.range(0)), stock);
    m.forward();
    for (auto _ : state)
        benchmark::DoNotOptimize(m.forward());
    state.SetLabel(kModels[state.range(0)]);
}

void BM_Network(benchmark::State& state) { runNetwork(state, false); }
void BM_NetworkStock(benchmark::State& state) { runNetwork(state, true); }

void BM_Decode(benchmark::State& state)
{
    cv::setNumThreads(int(state.range(1)));
    Loaded m(int(state.range(0)));
    const cv::Mat maps = m.forward().clone();
    std::vector<cv::Vec4f> lines;
    for (auto _ : state)
        cv::mlsd::decodeSegments(maps, m.info.inputSize, image().size(), cv::mlsd::LineSegmentDetector::Params(), lines);
    state.SetLabel(kModels[state.range(0)]);
}

// The decode stages as detect() runs them: args model, decode (0: Params::official(), 1: the
// default, validated and merged), on the network's own input image.
void BM_DecodeStages(benchmark::State& state)
{
    cv::setNumThreads(1);
    Loaded m(int(state.range(0)));
    const cv::Mat maps = m.forward().clone();
    const cv::mlsd::LineSegmentDetector::Params p =
        state.range(1) ? cv::mlsd::LineSegmentDetector::Params() : cv::mlsd::LineSegmentDetector::Params::official();
    std::vector<cv::mlsd::detail::Segment> segments;
    for (auto _ : state)
    {
        cv::Mat gray;
        if (state.range(1))
            gray = cv::mlsd::detail::validationImage(m.blob);
        cv::mlsd::detail::decodeStages(maps, gray.empty() ? nullptr : &gray, m.info.inputSize, image().size(), p, segments);
    }
    state.SetLabel(std::string(kModels[state.range(0)]) + (state.range(1) ? " default" : " official"));
    state.counters["segments"] = double(segments.size());
}

void allModels(benchmark::internal::Benchmark* b)
{
    for (int m = 0; m < 4; m++)
        for (int t : {1, 2})
            b->Args({m, t});
    b->ArgNames({"model", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

void allModelsBothImages(benchmark::internal::Benchmark* b)
{
    for (int m = 0; m < 4; m++)
        for (int t : {1, 2})
            for (int photo : {0, 1})
                b->Args({m, t, photo});
    b->ArgNames({"model", "threads", "photo"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

} // namespace

BENCHMARK(BM_Detect)->Apply(allModelsBothImages);
BENCHMARK(BM_Network)->Apply(allModels);
BENCHMARK(BM_NetworkStock)->Apply(allModels);
BENCHMARK(BM_Preprocess)->ArgsProduct({{0, 2}, {1, 2}, {0, 1}, {0, 1}})->ArgNames({"model", "threads", "photo", "official"})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Decode)->Args({0, 1})->Args({2, 1})->ArgNames({"model", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(BM_DecodeStages)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->ArgNames({"model", "default"})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
