// onednn_layers: oneDNN as a measuring stick (Debian's libdnnl-dev; built only where it is
// installed). For every convolution of a released model it prints the time the module's network
// spends on it (the fast convolution layer, or cv::dnn's own where the module routes none, both
// with what is fused into them), cv::dnn's own layers' time, and what oneDNN's convolution reaches
// on this CPU for the same shape in FP32, BF16 and INT8, each in the layout oneDNN picks for it
// (channel-blocked: nChw16c and the like) and with the implementation it picks (its name is
// printed); then the sums per class of layer. oneDNN's times leave out the reorders into and out
// of its layouts: a network kept in them from end to end pays those once.
//   OMP_NUM_THREADS=T OMP_WAIT_POLICY=passive build/tools/onednn_layers --model M.onnx --threads T [--runs N] [--image IMG]
// (Debian's oneDNN runs on OpenMP; a spinning OpenMP pool beside OpenCV's threads slows both.)

#include "opencv2/mlsd.hpp"
#include "app_utils.hpp"
#include "mlsd_stages.hpp"
#include "timing.hpp"

#include <opencv2/dnn/all_layers.hpp>
#include <oneapi/dnnl/dnnl.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <unordered_map>
#include <string>
#include <vector>

namespace {

// A convolution's shape, as the stock net's layer and its input and output shapes give it.
struct Shape
{
    int cin, cout, groups, kernel, stride, dilation, inH, inW, outH, outW;
    int padTop, padLeft, padBottom, padRight;
};

std::string classOf(const Shape& s)
{
    if (s.groups > 1)
        return s.groups == s.cin && s.groups == s.cout ? "depthwise" : "grouped";
    if (s.cin <= 4)
        return "stem";
    if (s.kernel == 1)
        return "1x1";
    if (s.dilation > 1)
        return "dilated 3x3";
    return s.stride == 1 ? "dense 3x3" : "dense 3x3 stride 2";
}

// oneDNN's time for @p s in @p type (f32, bf16 or u8 with s8 weights), median of @p runs after
// 3 warm-ups; < 0 where oneDNN has no implementation here. @p impl gets the implementation's name.
double onednnMs(const Shape& s, dnnl::memory::data_type type, int runs, std::string& impl)
{
    using dnnl::memory;
    try
    {
        dnnl::engine engine(dnnl::engine::kind::cpu, 0);
        dnnl::stream stream(engine);
        const memory::data_type weightsType = type == memory::data_type::u8 ? memory::data_type::s8 : type;
        const memory::desc src({1, s.cin, s.inH, s.inW}, type, memory::format_tag::any);
        const memory::desc weights = s.groups > 1
            ? memory::desc({s.groups, s.cout / s.groups, s.cin / s.groups, s.kernel, s.kernel}, weightsType, memory::format_tag::any)
            : memory::desc({s.cout, s.cin, s.kernel, s.kernel}, weightsType, memory::format_tag::any);
        const memory::desc bias({s.cout}, memory::data_type::f32, memory::format_tag::any);
        const memory::desc dst({1, s.cout, s.outH, s.outW}, type, memory::format_tag::any);
        const dnnl::convolution_forward::desc desc(
            dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_auto, src, weights, bias, dst,
            {s.stride, s.stride}, {s.dilation - 1, s.dilation - 1}, {s.padTop, s.padLeft}, {s.padBottom, s.padRight});
        const dnnl::convolution_forward::primitive_desc pd(desc, engine);
        impl = pd.impl_info_str();
        memory srcMem(pd.src_desc(), engine), weightsMem(pd.weights_desc(), engine), biasMem(pd.bias_desc(), engine),
            dstMem(pd.dst_desc(), engine);
        // Values in [0, 1) of each buffer's type: random bytes would make float denormals and NaNs,
        // which run far slower than the network's values.
        for (memory* m : {&srcMem, &weightsMem, &biasMem})
        {
            const memory::data_type t = m->get_desc().data_type();
            const size_t bytes = m->get_desc().get_size();
            void* p = m->get_data_handle();
            for (size_t i = 0; t == memory::data_type::f32 && i < bytes / 4; i++)
                static_cast<float*>(p)[i] = float((i * 2654435761u) % 1000) / 1000.f;
            for (size_t i = 0; t == memory::data_type::bf16 && i < bytes / 2; i++)
                static_cast<uint16_t*>(p)[i] = uint16_t(0x3c00 + (i * 2654435761u) % 0x300);  // 2^-7 .. 1
            for (size_t i = 0; (t == memory::data_type::u8 || t == memory::data_type::s8) && i < bytes; i++)
                static_cast<uint8_t*>(p)[i] = uint8_t((i * 2654435761u) % 100);
        }
        dnnl::convolution_forward conv(pd);
        const std::unordered_map<int, memory> args = {
            {DNNL_ARG_SRC, srcMem}, {DNNL_ARG_WEIGHTS, weightsMem}, {DNNL_ARG_BIAS, biasMem}, {DNNL_ARG_DST, dstMem}};
        return medianMs(runs, [&] {
            conv.execute(stream, args);
            stream.wait();
        });
    }
    catch (const dnnl::error&)
    {
        impl = "-";
        return -1;
    }
}

// The flags (cv::CommandLineParser keys; app::CommandLine also takes "--key value").
const char* kKeys =
    "{help h  | false | print this help }"
    "{model   |       | M-LSD ONNX model; required }"
    "{threads | 1     | cv::setNumThreads (set OMP_NUM_THREADS to the same for oneDNN) }"
    "{runs    | 21    | timed runs per median }"
    "{image   | /usr/share/doc/opencv-doc/examples/data/building.jpg | the network's input image }";

const char* kAbout = "onednn_layers: per convolution, the module's network against oneDNN's convolution on this CPU.";

} // namespace

int main(int argc, char** argv)
{
    app::toolName() = "onednn_layers";
    const app::CommandLine cl(argc, argv, kKeys, kAbout);
    const std::string model = cl.text("model");
    const int threads = int(cl.number("threads")), runs = int(cl.number("runs"));
    if (model.empty())
        app::die("--model is required (see --help)", 2);
    if (threads < 1 || runs < 1)
        app::die("--threads and --runs must be >= 1", 2);
    cv::setNumThreads(threads);
    const cv::Mat image = app::readImageOrDie(cl.text("image"));
    try
    {
        namespace detail = cv::mlsd::detail;
        detail::ModelInfo info;
        cv::dnn::Net ours = detail::loadModel(model, info, detail::fastConvolutionSettingsFor(cv::mlsd::LineSegmentDetector::Params()));
        cv::dnn::Net stock = detail::loadModel(model, info);
        cv::Mat blob;
        detail::makeInputBlob(image, info.inputSize, info.inputChannels, blob);
        // Two passes first: the nets were loaded, never run.
        layerMedians(ours, blob, info.outputName, 2);
        layerMedians(stock, blob, info.outputName, 2);
        std::map<std::string, double> oursMs, stockMs;
        for (const auto& layer : layerMedians(ours, blob, info.outputName, runs))
            oursMs[layer.first] = layer.second;
        for (const auto& layer : layerMedians(stock, blob, info.outputName, runs))
            stockMs[layer.first] = layer.second;

        std::vector<int> ids;
        std::vector<std::vector<cv::dnn::MatShape> > ins, outs;
        stock.getLayersShapes(cv::dnn::MatShape{1, info.inputChannels, info.inputSize.height, info.inputSize.width}, ids, ins, outs);
        std::printf("# %s, %d thread(s), median of %d runs; ms; oneDNN %d.%d.%d\n", model.c_str(), threads, runs,
                    dnnl::version()->major, dnnl::version()->minor, dnnl::version()->patch);
        std::printf("layer class cin cout k stride dilation out_h out_w ours stock onednn_f32 onednn_bf16 onednn_int8 impl_f32 impl_bf16 impl_int8\n");
        struct Sum { double ours = 0, stock = 0, f32 = 0, bf16 = 0, int8 = 0; int count = 0; bool bf16Missing = false, int8Missing = false; };
        std::map<std::string, Sum> sums;
        for (size_t i = 0; i < ids.size(); i++)
        {
            const cv::Ptr<cv::dnn::Layer> layer = stock.getLayer(ids[i]);
            const cv::dnn::BaseConvolutionLayer* conv = dynamic_cast<const cv::dnn::BaseConvolutionLayer*>(layer.get());
            if (!conv || layer->blobs.empty() || ins[i].empty() || ins[i][0].size() != 4 || outs[i].empty() || conv->kernel_size.size() != 2)
                continue;
            Shape s;
            s.cin = ins[i][0][1];
            s.inH = ins[i][0][2];
            s.inW = ins[i][0][3];
            s.cout = outs[i][0][1];
            s.outH = outs[i][0][2];
            s.outW = outs[i][0][3];
            s.groups = s.cin / layer->blobs[0].size[1];
            s.kernel = int(conv->kernel_size[0]);
            s.stride = int(conv->strides[0]);
            s.dilation = int(conv->dilations[0]);
            // The padding that gives cv::dnn's output size (SAME: the extra row and column at the end).
            const int padH = std::max(0, (s.outH - 1) * s.stride + s.dilation * (s.kernel - 1) + 1 - s.inH);
            const int padW = std::max(0, (s.outW - 1) * s.stride + s.dilation * (s.kernel - 1) + 1 - s.inW);
            s.padTop = conv->padMode.empty() ? int(conv->pads_begin[0]) : padH / 2;
            s.padLeft = conv->padMode.empty() ? int(conv->pads_begin[1]) : padW / 2;
            s.padBottom = padH - s.padTop;
            s.padRight = padW - s.padLeft;
            std::string implF32, implBf16, implInt8;
            const double f32 = onednnMs(s, dnnl::memory::data_type::f32, runs, implF32);
            const double bf16 = onednnMs(s, dnnl::memory::data_type::bf16, runs, implBf16);
            const double int8 = onednnMs(s, dnnl::memory::data_type::u8, runs, implInt8);
            const auto found = oursMs.find(layer->name);
            const double mine = found == oursMs.end() ? 0.0 : found->second, theirs = stockMs.at(layer->name);
            const std::string kind = classOf(s);
            std::printf("%s %s %d %d %d %d %d %d %d %.4f %.4f %.4f %.4f %.4f %s %s %s\n", layer->name.c_str(), kind.c_str(), s.cin,
                        s.cout, s.kernel, s.stride, s.dilation, s.outH, s.outW, mine, theirs, f32, bf16, int8, implF32.c_str(),
                        implBf16.c_str(), implInt8.c_str());
            for (const std::string& key : {kind, std::string("all")})
            {
                Sum& sum = sums[key];
                sum.ours += mine;
                sum.stock += theirs;
                sum.f32 += std::max(f32, 0.0);
                sum.bf16 += std::max(bf16, 0.0);
                sum.int8 += std::max(int8, 0.0);
                sum.bf16Missing = sum.bf16Missing || bf16 < 0;
                sum.int8Missing = sum.int8Missing || int8 < 0;
                sum.count++;
            }
        }
        std::printf("\n| class | layers | ours (ms) | cv::dnn (ms) | oneDNN FP32 | oneDNN BF16 | oneDNN INT8 |\n|---|---|---|---|---|---|---|\n");
        for (const auto& kv : sums)
            std::printf("| %s | %d | %.2f | %.2f | %.2f | %s%.2f | %s%.2f |\n", kv.first.c_str(), kv.second.count, kv.second.ours,
                        kv.second.stock, kv.second.f32, kv.second.bf16Missing ? "(some missing) " : "", kv.second.bf16,
                        kv.second.int8Missing ? "(some missing) " : "", kv.second.int8);
        double oursTotal = 0;
        for (const auto& kv : oursMs)
            oursTotal += kv.second;
        std::printf("\nours, every layer of the network: %.2f ms\n", oursTotal);
    }
    catch (const cv::Exception& e)
    {
        app::die(e.err);
    }
    return 0;
}
