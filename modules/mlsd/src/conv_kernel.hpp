// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The register-blocked convolution kernel behind conv_layer.cpp (3x3, plain or dilated, and 1x1,
// stride 1), as a template of the vector width. It is compiled once per instruction set (conv_avx2.cpp, conv_avx512.cpp,
// each with its own -m flags) and picked at run time, so it uses GCC/Clang vector extensions on
// plain pointers and includes no OpenCV header: inline OpenCV code built with AVX-512 flags could
// otherwise be linked into code that runs on CPUs without them.
//
// The trick that keeps the kernel simple: each input plane is zero-padded by the dilation d on
// every side into rows of Wp = W + 2d, and the output is computed on the same flattened grid, at
// positions q = y * Wp + x for all q < H * Wp. Tap (ky, kx) of position q then reads the padded
// plane at q + ky * d * Wp + kx * d: one constant offset per tap, so a tile of consecutive
// positions is a few unaligned vector loads, whatever the row boundaries. The 2d columns of
// positions with x >= W are computed and thrown away (2% of the work at W = 256, 17% at 20).
// A 1x1 convolution (TAPS = 1) needs no padding: it reads and writes the planes as they are.

#ifndef OPENCV_MLSD_CONV_KERNEL_HPP
#define OPENCV_MLSD_CONV_KERNEL_HPP

#include "conv_problem.hpp"

#include <cstring>

namespace cv {
namespace mlsd {
namespace detail {
namespace fastconv {

// VEC floats per vector, MR output channels x NR vectors of positions per tile: MR * NR
// accumulators stay in registers (AVX-512: 8 x 3 = 24 of its 32; AVX2: 6 x 2 = 12 of its 16, as
// 4 x 3 leaves the compiler no register to spare and runs 5x slower, measured). Input channels go in
// chunks of p.cinBlock, partial sums kept in the output: one chunk's weights for one channel block
// (cinBlock * 9 * MR floats, 9 KiB at 32 x 8) and its input rows then stay in L1 while the tile's
// channel blocks run, instead of all weights (590 KiB for 128 -> 128) streaming through L2 per tile.
template <int VEC, int MR, int NR, int TAPS>
void runTiles(const Problem& p, int tileBegin, int tileEnd)
{
    typedef float vf __attribute__((vector_size(VEC * sizeof(float))));
    const int tile = VEC * NR;
    const int blocks = (p.cout + MR - 1) / MR;
    const vf zero = {};
    const vf six = 6.0f - zero;
    for (int t = tileBegin; t < tileEnd; t++)
    {
        const size_t q = size_t(t) * tile;
        for (int c0 = 0; c0 < p.cin; c0 += p.cinBlock)
        {
            const int c1 = c0 + p.cinBlock < p.cin ? c0 + p.cinBlock : p.cin;
            const bool first = c0 == 0, last = c1 == p.cin;
            for (int b = 0; b < blocks; b++)
            {
                float* out = p.output + size_t(b) * MR * p.outStride + q;
                vf acc[MR][NR];
                for (int m = 0; m < MR; m++)
                    for (int n = 0; n < NR; n++)
                    {
                        if (first)
                            acc[m][n] = p.bias[b * MR + m] - zero;
                        else
                            std::memcpy(&acc[m][n], out + m * p.outStride + n * VEC, sizeof(vf));
                    }
                const float* w = p.weights + (size_t(b) * p.cin + c0) * TAPS * MR;
                const float* in = p.input + size_t(c0) * p.planeStride + q;
                for (int c = c0; c < c1; c++, in += p.planeStride, w += TAPS * MR)
                {
                    for (int k = 0; k < TAPS; k++)
                    {
                        const float* x = in + p.offsets[k];
                        vf xv[NR];
                        for (int n = 0; n < NR; n++)
                            std::memcpy(&xv[n], x + n * VEC, sizeof(vf));  // unaligned load
                        const float* wk = w + k * MR;
                        for (int m = 0; m < MR; m++)
                        {
                            const vf wv = wk[m] - zero;  // broadcast; "x - 0" folds to x, "0 + x" does not (x = -0)
                            for (int n = 0; n < NR; n++)
                                acc[m][n] += xv[n] * wv;
                        }
                    }
                }
                for (int m = 0; m < MR && b * MR + m < p.cout; m++)
                    for (int n = 0; n < NR; n++)
                    {
                        vf v = acc[m][n];
                        if (last && p.activation != ACT_NONE)
                            v = v > zero ? v : zero;
                        if (last && p.activation == ACT_RELU6)
                            v = v < six ? v : six;
                        std::memcpy(out + m * p.outStride + n * VEC, &v, sizeof(vf));
                    }
            }
        }
    }
}

// Winograd F(2x2, 3x3) transforms (Lavin & Gray, 2016) for the 3x3 layers without dilation: 16
// products per 2x2 outputs instead of 36, the products being 16 independent GEMMs (one per
// transformed tap xi, U[xi] (cout x cin) times V[xi] (cin x tiles)) that the 1x1 kernel above
// runs. Transforms go VEC tiles at a time along a tile row: the padded input is stored with even
// and odd columns apart (E[k] = padded column 2k, O[k] = 2k + 1), so the 4 columns of tiles
// tx..tx+VEC-1 are the vectors E[tx..], O[tx..], E[tx+1..], O[tx+1..]; the output rows are
// written the same way and interleaved when copied out.
//
//   B^T = [1 0 -1 0; 0 1 1 0; 0 -1 1 0; 0 1 0 -1],  A^T = [1 1 1 0; 0 1 -1 -1].

// One chunk, tile rows [ty0, ty0 + rows) x columns [tx0, tx0 + cw): V[xi][c][r * cw + tx] for all
// input channels.
template <int VEC>
void winogradInput(const WinogradChunk& w)
{
    typedef float vf __attribute__((vector_size(VEC * sizeof(float))));
    for (int c = 0; c < w.cin; c++)
        for (int r = 0; r < w.rows; r++)
        {
            const float* base = w.padded + size_t(c) * w.planeStride + size_t(2 * (w.ty0 + r)) * w.rowLen;
            float* v = w.V + size_t(c) * w.positions + size_t(r) * w.cw;
            for (int tx = 0; tx < w.cw; tx += VEC)
            {
                vf d[4][4];
                for (int i = 0; i < 4; i++)
                {
                    const float* row = base + size_t(i) * w.rowLen + w.tx0;
                    std::memcpy(&d[i][0], row + tx, sizeof(vf));
                    std::memcpy(&d[i][1], row + w.oddOffset + tx, sizeof(vf));
                    std::memcpy(&d[i][2], row + tx + 1, sizeof(vf));
                    std::memcpy(&d[i][3], row + w.oddOffset + tx + 1, sizeof(vf));
                }
                vf t[4][4];
                for (int j = 0; j < 4; j++)
                {
                    t[0][j] = d[0][j] - d[2][j];
                    t[1][j] = d[1][j] + d[2][j];
                    t[2][j] = d[2][j] - d[1][j];
                    t[3][j] = d[1][j] - d[3][j];
                }
                for (int i = 0; i < 4; i++)
                {
                    const vf x[4] = {t[i][0] - t[i][2], t[i][1] + t[i][2], t[i][2] - t[i][1], t[i][1] - t[i][3]};
                    for (int j = 0; j < 4; j++)
                        std::memcpy(v + size_t(i * 4 + j) * w.cin * w.positions + tx, &x[j], sizeof(vf));
                }
            }
        }
}

// M[xi][o][r * cw + tx] -> the 2x2 outputs of those tiles, plus bias and activation, into
// output rows stored even columns then odd ones (outRowLen apart, odd ones at oddOffset).
template <int VEC>
void winogradOutput(const WinogradChunk& w)
{
    typedef float vf __attribute__((vector_size(VEC * sizeof(float))));
    const vf zero = {};
    const vf six = 6.0f - zero;
    for (int o = 0; o < w.cout; o++)
    {
        const vf b = w.bias[o] - zero;
        for (int r = 0; r < w.rows; r++)
        {
            const float* m = w.M + size_t(o) * w.positions + size_t(r) * w.cw;
            float* out0 = w.out + size_t(o) * w.outPlaneStride + size_t(2 * (w.ty0 + r)) * w.outRowLen + w.tx0;
            float* out1 = out0 + w.outRowLen;
            for (int tx = 0; tx < w.cw; tx += VEC)
            {
                vf x[16];
                for (int k = 0; k < 16; k++)
                    std::memcpy(&x[k], m + size_t(k) * w.cout * w.positions + tx, sizeof(vf));
                vf t[2][4];
                for (int j = 0; j < 4; j++)
                {
                    t[0][j] = x[j] + x[4 + j] + x[8 + j];
                    t[1][j] = x[4 + j] - x[8 + j] - x[12 + j];
                }
                vf y[2][2];
                for (int i = 0; i < 2; i++)
                {
                    y[i][0] = t[i][0] + t[i][1] + t[i][2] + b;
                    y[i][1] = t[i][1] - t[i][2] - t[i][3] + b;
                    for (int j = 0; j < 2; j++)
                    {
                        if (w.activation != ACT_NONE)
                            y[i][j] = y[i][j] > zero ? y[i][j] : zero;
                        if (w.activation == ACT_RELU6)
                            y[i][j] = y[i][j] < six ? y[i][j] : six;
                    }
                }
                std::memcpy(out0 + tx, &y[0][0], sizeof(vf));
                std::memcpy(out0 + w.outOddOffset + tx, &y[0][1], sizeof(vf));
                std::memcpy(out1 + tx, &y[1][0], sizeof(vf));
                std::memcpy(out1 + w.outOddOffset + tx, &y[1][1], sizeof(vf));
            }
        }
    }
}

}}}} // namespace cv::mlsd::detail::fastconv

#endif
