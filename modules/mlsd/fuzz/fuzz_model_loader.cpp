// libFuzzer target: the model loader (ONNX parse, graph normalisation, cv::dnn import) on
// arbitrary bytes. Anything but a cv::Exception from the loader, or a loaded model that does not
// run, is a bug. Seeded with small graphs (fuzz/seeds/make_seeds.py) and the regression inputs in
// fuzz/corpus/model_loader (see scripts/reliability.sh).

#include "opencv2/mlsd.hpp"
#include "../src/mlsd_stages.hpp"

#include <opencv2/core/utils/logger.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    // Quiet, and on the calling thread: the seed graphs' tensors are tiny, and thread hand-offs
    // would cost more than the layers.
    static bool quiet = (cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT), cv::setNumThreads(0), true);
    (void)quiet;
    std::vector<uchar> bytes(data, data + size);
    cv::mlsd::detail::ModelInfo info;
    cv::dnn::Net net;
    try
    {
        net = cv::mlsd::detail::loadModelFromBuffer(bytes, "fuzz input", info);
    }
    catch (const cv::Exception&)
    {
        return 0;  // refused with an explanation: fine
    }
    // A model that loaded must run and produce the documented map shape.
    cv::Mat blob(std::vector<int>{1, info.inputChannels, info.inputSize.height, info.inputSize.width}, CV_32F, cv::Scalar(100));
    try
    {
        net.setInput(blob);
        cv::Mat out = net.forward(info.outputName);
        if (out.dims != 4 || out.size[1] != 16)
        {
            std::fprintf(stderr, "fuzz_model_loader: a loaded model gave a %d-dimensional output\n", out.dims);
            std::abort();
        }
    }
    catch (const cv::Exception& e)
    {
        // The loader accepted a graph cv::dnn cannot run: say why before the crash report.
        std::fprintf(stderr, "fuzz_model_loader: a loaded model failed to run: %s\n", e.what());
        std::abort();
    }
    return 0;
}
