// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The inverted-residual layer: one MobileNetV2 block of the encoder as one cv::dnn custom layer,
// 1x1 expand + ReLU6 -> depthwise 3x3 (stride 1 or 2) + ReLU6 -> 1x1 project (+ the block's input
// as residual). Run as three layers, the block writes its expanded tensor (6x the channels of
// its input, at the input's resolution, the largest tensors of the network) to memory and reads
// it twice; here each thread takes a band of output rows and walks down it a few rows at a
// time, so that only those rows of the expanded tensor and of the depthwise output exist, in
// buffers that stay in the cache. The 1x1 steps are the fast convolution kernel's run1 (the
// same products, in the same order, as the 1x1 layers it replaces), the depthwise step its
// depthwise rows (a step's rows of one channel per call); the graph side, which blocks become
// this layer, is graph/speed_rewrites.cpp (fuseInvertedResiduals).

#include "../precomp.hpp"
#include "fast_convolution.hpp"
#include "inverted_residual.hpp"

#include <opencv2/dnn/layer.details.hpp>
#include <opencv2/dnn/shape_utils.hpp>

#include <climits>
#include <cstring>
#include <mutex>

namespace cv {
namespace mlsd {
namespace detail {

namespace {

size_t roundUp(size_t x, size_t a) { return (x + a - 1) / a * a; }

// Floats of the expanded rows one step of a band computes: a few hundred KiB, which the L2 of
// the CPUs the module targets holds beside the depthwise rows and the weights.
const size_t kExpandedBudget = 64 * 1024;

class InvertedResidualLayer CV_FINAL : public dnn::Layer
{
public:
    explicit InvertedResidualLayer(const dnn::LayerParams& params) : Layer(params)
    {
        stride = params.get<int>("mlsd_stride", 1);
        residual = params.get<int>("mlsd_residual", 0) != 0;
        auto isConv = [&](int i, int k) {
            return blobs[i].dims == 4 && blobs[i].type() == CV_32F && blobs[i].size[2] == k && blobs[i].size[3] == k &&
                   blobs[i].isContinuous();
        };
        auto isBias = [&](int i, int n) { return blobs[i].type() == CV_32F && int(blobs[i].total()) == n && blobs[i].isContinuous(); };
        const bool ok = blobs.size() == 6 && isConv(0, 1) && isConv(2, 3) && isConv(4, 1) &&
                        blobs[2].size[0] == blobs[0].size[0] && blobs[2].size[1] == 1 && blobs[4].size[1] == blobs[0].size[0] &&
                        isBias(1, blobs[0].size[0]) && isBias(3, blobs[0].size[0]) && isBias(5, blobs[4].size[0]) &&
                        (stride == 1 || stride == 2) && (!residual || (stride == 1 && blobs[4].size[0] == blobs[0].size[1]));
        if (!ok)
            CV_Error(Error::StsBadArg, "mlsd: MlsdInvertedResidual '" + name + "' needs float weights and biases of a 1x1 expand, "
                                       "a depthwise 3x3 and a 1x1 project, stride 1 or 2 (a residual only at stride 1 with "
                                       "as many outputs as inputs)");
        cin = blobs[0].size[1];
        expanded = blobs[0].size[0];
        cout = blobs[4].size[0];
    }

    static Ptr<dnn::Layer> create(dnn::LayerParams& params) { return makePtr<InvertedResidualLayer>(params); }

    // The weights of both 1x1 steps packed for the kernel's run1; until then the layer refuses to
    // run, as the fast convolution layer does.
    void configure(const FastConvolutionSettings& settings)
    {
        CV_Assert(settings.kernel);
        if (hasRun)
            CV_Error(Error::StsError, "mlsd: MlsdInvertedResidual '" + name + "' has run already: configure a freshly imported net");
        if (!settings.kernel->run1 || !settings.kernel->depthwise)
            CV_Error(Error::StsBadArg, std::string("mlsd: the fast convolution kernel '") + settings.kernel->name +
                                       "' has no depthwise step for MlsdInvertedResidual '" + name + "'");
        kernel = *settings.kernel;
        fast_convolution::packDirectWeights(blobs[0].ptr<float>(), blobs[1].ptr<float>(), expanded, cin, 1, kernel.mr, expandWeights, expandBias);
        fast_convolution::packDirectWeights(blobs[4].ptr<float>(), blobs[5].ptr<float>(), cout, expanded, 1, kernel.mr, projectWeights, projectBias);
        configured = true;
    }

    bool getMemoryShapes(const std::vector<dnn::MatShape>& inputs, const int /*requiredOutputs*/,
                         std::vector<dnn::MatShape>& outputs, std::vector<dnn::MatShape>& /*internals*/) const CV_OVERRIDE
    {
        if (inputs.size() != 1 || inputs[0].size() != 4 || inputs[0][1] != cin)
            CV_Error(Error::StsBadArg, "mlsd: MlsdInvertedResidual '" + name + "' expects one NCHW input with " + std::to_string(cin) + " channels");
        if (int64(expanded) * (inputs[0][3] + 8) * 8 > int64(INT_MAX) / 4)
            CV_Error(Error::StsNoMem, "mlsd: MlsdInvertedResidual '" + name + "': the input is too wide for its buffers");
        outputs.assign(1, inputs[0]);
        outputs[0][1] = cout;
        outputs[0][2] = (inputs[0][2] + stride - 1) / stride;
        outputs[0][3] = (inputs[0][3] + stride - 1) / stride;
        return false;
    }

    void forward(InputArrayOfArrays inputsArr, OutputArrayOfArrays outputsArr, OutputArrayOfArrays /*internalsArr*/) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        if (!configured)
            CV_Error(Error::StsError, "mlsd: MlsdInvertedResidual '" + name + "' has no kernel: its net was imported without "
                                      "cv::mlsd::detail::configureFastConvolutions() (the module's loader calls it)");
        hasRun = true;
        std::vector<Mat> inputs, outputs;
        inputsArr.getMatVector(inputs);
        outputsArr.getMatVector(outputs);
        const Mat& src = inputs[0];
        Mat& dst = outputs[0];
        const Shape g = shape(src.size[2], src.size[3]);
        // Bands of output rows, one per thread: each computes the expanded rows it reads, so a
        // band's first rows repeat one or two of the band above; more bands would only repeat more.
        const int bands = std::max(1, std::min(g.Ho, getNumThreads()));
        for (int n = 0; n < src.size[0]; n++)
        {
            const float* in = src.ptr<float>(n);
            float* out = dst.ptr<float>(n);
            parallel_for_(Range(0, bands), [&](const Range& r) {
                for (int b = r.start; b < r.end; b++)
                    runBand(g, in, out, g.Ho * b / bands, g.Ho * (b + 1) / bands);
            }, bands);
        }
    }

    int64 getFLOPS(const std::vector<dnn::MatShape>& inputs, const std::vector<dnn::MatShape>& outputs) const CV_OVERRIDE
    {
        const int64 in = int64(inputs[0][2]) * inputs[0][3], out = int64(outputs[0][2]) * outputs[0][3];
        return 2 * (in * cin * expanded + out * expanded * 9 + out * expanded * cout);
    }

private:
    struct Shape
    {
        int H, W, Ho, Wo;
        int padTop, padLeft;  // SAME padding: (stride 1) one on each side, (stride 2, even sizes) none before, one after
        int rowsPerStep;      // output rows per step of a band
        int expandedRows;     // expanded rows one step reads at most
        size_t expandedPlane, depthwisePlane;  // floats per channel in the step buffers
        size_t paddedRow;     // a row as the depthwise step reads it: a zero before, zeros after
    };

    Shape shape(int H, int W) const
    {
        Shape g;
        g.H = H;
        g.W = W;
        g.Ho = (H + stride - 1) / stride;
        g.Wo = (W + stride - 1) / stride;
        g.padTop = std::max((g.Ho - 1) * stride + 3 - H, 0) / 2;
        g.padLeft = std::max((g.Wo - 1) * stride + 3 - W, 0) / 2;
        const size_t perRow = size_t(expanded) * W * stride;
        g.rowsPerStep = int(std::max<size_t>(1, std::min<size_t>(size_t(g.Ho), kExpandedBudget / std::max<size_t>(perRow, 1))));
        g.expandedRows = stride * (g.rowsPerStep - 1) + 3;
        g.expandedPlane = roundUp(size_t(g.expandedRows) * W, 16);
        // The depthwise rows are written in whole vectors (of at most 16 floats): the last one of a step
        // reaches past its rows.
        g.depthwisePlane = roundUp(size_t(g.rowsPerStep) * g.Wo + 16, size_t(kernel.tileSize));
        g.paddedRow = roundUp(size_t(W) + 1 + fast_convolution::kDepthwiseSlack, 16);
        return g;
    }

    // Output rows [y0, y1) of one image, a step of rowsPerStep rows at a time: the expanded rows
    // the step reads (those it shares with the step before kept, moved to the buffer's start),
    // the depthwise rows, then the projection written into the output planes.
    void runBand(const Shape& g, const float* in, float* out, int y0, int y1) const
    {
        if (y0 >= y1)
            return;
        const int T = kernel.tileSize;
        // Per thread, kept between calls (as the fast convolution layer's Winograd buffers).
        static thread_local std::vector<float> buf;
        const size_t need = size_t(expanded) * (g.expandedPlane + g.depthwisePlane) + size_t(cin + expanded) * T +
                            size_t(g.expandedRows + 1) * g.paddedRow;
        if (buf.size() < need)
            buf.assign(need, 0.f);
        float* E = buf.data();
        float* D = E + size_t(expanded) * g.expandedPlane;
        float* tailIn = D + size_t(expanded) * g.depthwisePlane;
        float* tailOut = tailIn + size_t(cin) * T;
        // One channel's expanded rows, padded as the depthwise step reads them, and a row of zeros
        // for the rows above and below the image.
        float* padded = tailOut + size_t(expanded) * T;
        const float* zeroRow = padded + size_t(g.expandedRows) * g.paddedRow + 1;
        std::fill(padded, padded + size_t(g.expandedRows + 1) * g.paddedRow, 0.f);

        fast_convolution::Problem ex = fast_convolution::directProblem(cin, expandWeights.data(), expandBias.data(), expanded,
                                                                       fast_convolution::ACT_RELU6);
        ex.planeStride = size_t(g.H) * g.W;
        ex.outStride = g.expandedPlane;

        fast_convolution::Problem pr = fast_convolution::directProblem(expanded, projectWeights.data(), projectBias.data(), cout,
                                                                       fast_convolution::ACT_NONE);
        pr.input = D;
        pr.planeStride = g.depthwisePlane;
        pr.outStride = size_t(g.Ho) * g.Wo;
        pr.outWidth = pr.rowLen = g.Wo;

        fast_convolution::DepthwiseRows dw;
        dw.width = g.W;
        dw.stride = stride;
        dw.padLeft = g.padLeft;
        dw.activation = fast_convolution::ACT_RELU6;
        dw.outWidth = g.Wo;
        static thread_local std::vector<const float*> rowPointers;
        rowPointers.resize(size_t(stride) * (g.rowsPerStep - 1) + 3);
        dw.rows = rowPointers.data();
        const float* dwWeights = blobs[2].ptr<float>();
        const float* dwBias = blobs[3].ptr<float>();

        int have0 = 0, have1 = 0;  // image rows [have0, have1) are in E, from its first row
        for (int ya = y0; ya < y1; ya += g.rowsPerStep)
        {
            const int yb = std::min(y1, ya + g.rowsPerStep);
            const int need0 = std::max(0, stride * ya - g.padTop), need1 = std::min(g.H, stride * (yb - 1) - g.padTop + 3);
            int from = need0;
            if (have1 > need0 && have0 <= need0)
            {
                const size_t keep = size_t(have1 - need0) * g.W, skip = size_t(need0 - have0) * g.W;
                if (skip)
                    for (int c = 0; c < expanded; c++)
                        std::memmove(E + c * g.expandedPlane, E + c * g.expandedPlane + skip, keep * sizeof(float));
                from = have1;
            }
            expandRows(g, in, E, need0, from, need1, ex, tailIn, tailOut);
            have0 = need0;
            have1 = need1;

            dw.count = yb - ya;
            for (int c = 0; c < expanded; c++)
            {
                dw.weights = dwWeights + size_t(c) * 9;
                dw.bias = dwBias[c];
                const float* plane = E + c * g.expandedPlane;
                for (int r = 0; r < have1 - have0; r++)  // the pads stay zero: only [0, W) is written
                    std::copy(plane + size_t(r) * g.W, plane + size_t(r + 1) * g.W, padded + size_t(r) * g.paddedRow + 1);
                // The input rows of output rows [ya, yb): stride (yb - ya - 1) + 3 from stride ya - padTop.
                for (int k = 0; k < stride * (yb - ya - 1) + 3; k++)
                {
                    const int iy = stride * ya + k - g.padTop;
                    rowPointers[k] = iy >= 0 && iy < g.H ? padded + size_t(iy - have0) * g.paddedRow + 1 : zeroRow;
                }
                dw.out = D + c * g.depthwisePlane;
                kernel.depthwise(dw);
            }

            pr.output = out + size_t(ya) * g.Wo;
            pr.residual = residual ? in + size_t(ya) * g.W : nullptr;
            pr.outRows = yb - ya;
            kernel.run1(pr, 0, int((size_t(yb - ya) * g.Wo + T - 1) / T));
        }
    }

    // Expanded image rows [from, to) into E, whose first row is image row @p first: whole tiles
    // straight from the input planes, the positions past them through zero-padded tail buffers
    // (a tile there would read past the last input plane).
    void expandRows(const Shape& g, const float* in, float* E, int first, int from, int to, fast_convolution::Problem ex,
                    float* tailIn, float* tailOut) const
    {
        if (from >= to)
            return;
        const int T = kernel.tileSize;
        const size_t n = size_t(to - from) * g.W, full = n / T, rem = n - full * T;
        ex.input = in + size_t(from) * g.W;
        ex.output = E + size_t(from - first) * g.W;
        kernel.run1(ex, 0, int(full));
        if (rem == 0)
            return;
        std::fill(tailIn, tailIn + size_t(cin) * T, 0.f);
        for (int c = 0; c < cin; c++)
            std::copy(ex.input + c * ex.planeStride + full * T, ex.input + c * ex.planeStride + n, tailIn + size_t(c) * T);
        fast_convolution::Problem t = ex;
        t.input = tailIn;
        t.output = tailOut;
        t.planeStride = t.outStride = size_t(T);
        kernel.run1(t, 0, 1);
        for (int o = 0; o < expanded; o++)
            std::copy(tailOut + size_t(o) * T, tailOut + size_t(o) * T + rem, ex.output + o * ex.outStride + full * T);
    }

    bool configured = false, hasRun = false, residual = false;
    int stride = 1, cin = 0, expanded = 0, cout = 0;
    fast_convolution::Kernel kernel = {"none", 0, 0, nullptr, nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr};
    std::vector<float> expandWeights, expandBias, projectWeights, projectBias;
};

} // namespace

void registerInvertedResidualLayer()
{
    static std::once_flag registered;
    std::call_once(registered, [] { dnn::LayerFactory::registerLayer(kInvertedResidualOp, InvertedResidualLayer::create); });
}

bool configureInvertedResidualLayer(dnn::Layer& layer, const FastConvolutionSettings& settings)
{
    if (layer.type != kInvertedResidualOp)
        return false;
    InvertedResidualLayer* block = dynamic_cast<InvertedResidualLayer*>(&layer);
    if (!block)
        CV_Error(Error::StsBadArg, "mlsd: layer '" + layer.name + "' has the op type " + kInvertedResidualOp +
                                   " but is not the module's inverted-residual layer");
    block->configure(settings);
    return true;
}

}}} // namespace cv::mlsd::detail
