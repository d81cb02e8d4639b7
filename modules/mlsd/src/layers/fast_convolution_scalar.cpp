// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution's reference kernel: the same direct convolution as the vector kernels
// (fast_convolution.simd.hpp), on the same padded planes, packed weights and tiles, in plain C++
// loops. Every vector kernel is tested against it (test_fast_convolution.cpp), and it runs
// where it is asked for (Params::fastConvolutionKernel = "scalar"); it is never picked by
// itself, as cv::dnn's own convolution is faster. It has no Winograd transforms: the layer runs
// its 3x3 layers direct with it.

#include "fast_convolution.hpp"

#include <algorithm>

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {

namespace {

const int kTile = 16;  // positions per tile

template <int TAPS>
void runTiles(const Problem& p, int tileBegin, int tileEnd)
{
    for (int t = tileBegin; t < tileEnd; t++)
    {
        const size_t q = size_t(t) * kTile;
        for (int o = 0; o < p.cout; o++)
        {
            float acc[kTile];
            std::fill(acc, acc + kTile, p.bias[o]);
            // Weights packed with one output channel per block: [cout][cin][taps].
            const float* w = p.weights + size_t(o) * p.cin * TAPS;
            for (int c = 0; c < p.cin; c++)
            {
                const float* plane = p.input + size_t(c) * p.planeStride + q;
                for (int k = 0; k < TAPS; k++)
                {
                    const float wk = w[c * TAPS + k];
                    const float* x = plane + p.offsets[k];
                    for (int i = 0; i < kTile; i++)
                        acc[i] += wk * x[i];
                }
            }
            float* out = p.output + size_t(o) * p.outStride;
            const float* res = p.residual ? p.residual + size_t(o) * p.outStride : nullptr;
            for (int i = 0; i < kTile; i++)
            {
                float v = acc[i];
                if (p.activation != ACT_NONE)
                    v = std::max(v, 0.f);
                if (p.activation == ACT_RELU6)
                    v = std::min(v, 6.f);
                const long k = p.outWidth ? outputIndex(int(q) + i, p.outWidth, p.rowLen, p.outRows) : long(q) + i;
                if (k >= 0)
                    out[k] = res ? v + res[k] : v;
            }
        }
    }
}

void run3(const Problem& p, int tileBegin, int tileEnd) { runTiles<9>(p, tileBegin, tileEnd); }
void run1(const Problem& p, int tileBegin, int tileEnd) { runTiles<1>(p, tileBegin, tileEnd); }

void depthwise(const DepthwiseRows& r)
{
    for (int i = 0; i < r.count; i++)
        for (int x = 0; x < r.outWidth; x++)
            r.out[size_t(i) * r.outWidth + x] = depthwiseAt(r, i, x);
}

} // namespace

Kernel scalarKernel()
{
    return Kernel{"scalar", 1, kTile, run3, run1, 1, nullptr, nullptr, depthwise, nullptr, nullptr};
}

}}}} // namespace cv::mlsd::detail::fast_convolution
