// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The register-blocked convolution kernel behind fast_convolution_layer.cpp (3x3, plain or dilated, and 1x1,
// stride 1), as a template of the vector width. It is compiled once per instruction set (fast_convolution_avx2.cpp, fast_convolution_avx512.cpp,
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

#ifndef OPENCV_MLSD_FAST_CONVOLUTION_KERNEL_HPP
#define OPENCV_MLSD_FAST_CONVOLUTION_KERNEL_HPP

#include "fast_convolution.hpp"

#include <cstring>

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {

// The vector types, spelled out per width: an attribute that depends on a template parameter
// would be dropped where the type is passed on as a template argument.
template <int VEC> struct Vec;
template <> struct Vec<8> { typedef float type __attribute__((vector_size(32))); };
template <> struct Vec<16> { typedef float type __attribute__((vector_size(64))); };

// VEC floats per vector, MR output channels x NR vectors of positions per tile: MR * NR
// accumulators stay in registers (AVX-512: 8 x 3 = 24 of its 32; AVX2: 6 x 2 = 12 of its 16, as
// 4 x 3 leaves the compiler no register to spare and spills). All input channels go through the
// accumulators in one pass: chunking them (partial sums kept in the output) was slower where the
// L2 holds a 128-channel tile's inputs and weights (doc/performance.md, "tried and dropped").
template <int VEC, int MR, int NR, int TAPS>
void runTiles(const Problem& p, int tileBegin, int tileEnd)
{
    typedef typename Vec<VEC>::type vf;
    const int tile = VEC * NR;
    const int blocks = (p.cout + MR - 1) / MR;
    const vf zero = {};
    const vf six = 6.0f - zero;
    for (int t = tileBegin; t < tileEnd; t++)
    {
        const size_t q = size_t(t) * tile;
        for (int b = 0; b < blocks; b++)
        {
            vf acc[MR][NR];
            for (int m = 0; m < MR; m++)
                for (int n = 0; n < NR; n++)
                    acc[m][n] = p.bias[b * MR + m] - zero;
            const float* w = p.weights + size_t(b) * p.cin * TAPS * MR;
            const float* in = p.input + q;
            for (int c = 0; c < p.cin; c++, in += p.planeStride, w += TAPS * MR)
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
            float* out = p.output + size_t(b) * MR * p.outStride + q;
            const float* res = p.residual ? p.residual + size_t(b) * MR * p.outStride + q : nullptr;
            for (int m = 0; m < MR && b * MR + m < p.cout; m++)
                for (int n = 0; n < NR; n++)
                {
                    vf v = acc[m][n];
                    if (p.activation != ACT_NONE)
                        v = v > zero ? v : zero;
                    if (p.activation == ACT_RELU6)
                        v = v < six ? v : six;
                    if (res)
                    {
                        vf s;
                        std::memcpy(&s, res + m * p.outStride + n * VEC, sizeof(vf));
                        v += s;
                    }
                    std::memcpy(out + m * p.outStride + n * VEC, &v, sizeof(vf));
                }
        }
    }
}

// Winograd F(4x4, 3x3) transforms (Lavin & Gray, 2016) for the 3x3 layers without dilation: 36
// products per 4x4 outputs instead of 144, the products being 36 independent GEMMs, U[xi]
// (cout x cin) times V[xi] (cin x tiles), that the 1x1 kernel above runs. Transforms go VEC
// tiles at a time along a tile row: the padded input rows are stored split into M = 4 phases
// (P_r[k] = padded column M k + r), so column j of tiles tx..tx+VEC-1 is the vector
// P_{j % M}[tx + j / M ..]; output rows are written in phases the same way and interleaved when
// copied out. (F(2x2, 3x3) was tried and dropped, doc/performance.md.)
//
// B^T = [4 0 -5 0 1 0; 0 -4 -4 1 1 0; 0 4 -4 -1 1 0; 0 -2 -1 2 1 0; 0 2 -1 -2 1 0; 0 4 0 -5 0 1],
// A^T = [1 1 1 1 1 0; 0 1 -1 2 -2 0; 0 1 1 4 4 0; 0 1 -1 8 -8 1].

template <typename V, int M> struct Winograd;

template <typename V> struct Winograd<V, 4>
{
    static void input(const V* d, V* v)
    {
        const V four = 4.0f - V{}, five = 5.0f - V{}, two = 2.0f - V{};
        v[0] = four * d[0] - five * d[2] + d[4];
        v[1] = d[3] + d[4] - four * (d[1] + d[2]);
        v[2] = d[4] - d[3] + four * (d[1] - d[2]);
        v[3] = d[4] - d[2] + two * (d[3] - d[1]);
        v[4] = d[4] - d[2] - two * (d[3] - d[1]);
        v[5] = four * d[1] - five * d[3] + d[5];
    }
    static void output(const V* x, V* y)
    {
        const V a = x[1] + x[2], b = x[1] - x[2], c = x[3] + x[4], e = x[3] - x[4];
        y[0] = x[0] + a + c;
        y[1] = b + (2.0f - V{}) * e;
        y[2] = a + (4.0f - V{}) * c;
        y[3] = b + (8.0f - V{}) * e + x[5];
    }
};

// One chunk, tile rows [ty0, ty0 + rows) x columns [tx0, tx0 + cw): V[xi][c][r * cw + tx] for all
// input channels.
template <int VEC, int M>
void winogradInput(const WinogradChunk& w)
{
    typedef typename Vec<VEC>::type vf;
    const int N = M + 2;
    for (int c = 0; c < w.cin; c++)
        for (int r = 0; r < w.rows; r++)
        {
            const float* base = w.padded + size_t(c) * w.planeStride + size_t(M * (w.ty0 + r)) * w.rowLen + w.tx0;
            float* v = w.V + size_t(c) * w.positions + size_t(r) * w.cw;
            for (int tx = 0; tx < w.cw; tx += VEC)
            {
                vf t[N][N];  // B^T d, column by column
                for (int j = 0; j < N; j++)
                {
                    vf col[N];
                    const float* p = base + size_t(j % M) * w.phaseOffset + tx + j / M;
                    for (int i = 0; i < N; i++)
                        std::memcpy(&col[i], p + size_t(i) * w.rowLen, sizeof(vf));
                    vf tc[N];
                    Winograd<vf, M>::input(col, tc);
                    for (int i = 0; i < N; i++)
                        t[i][j] = tc[i];
                }
                for (int i = 0; i < N; i++)  // (B^T d) B, row by row
                {
                    vf x[N];
                    Winograd<vf, M>::input(t[i], x);
                    for (int j = 0; j < N; j++)
                        std::memcpy(v + size_t(i * N + j) * w.cin * w.positions + tx, &x[j], sizeof(vf));
                }
            }
        }
}

// M[xi][o][r * cw + tx] -> the m x m outputs of those tiles, plus bias and activation, into output
// rows stored in m phases (outRowLen apart, phases outPhaseOffset apart).
template <int VEC, int M>
void winogradOutput(const WinogradChunk& w)
{
    typedef typename Vec<VEC>::type vf;
    const int N = M + 2;
    const vf zero = {};
    const vf six = 6.0f - zero;
    for (int o = 0; o < w.cout; o++)
    {
        const vf b = w.bias[o] - zero;
        for (int r = 0; r < w.rows; r++)
        {
            const float* m = w.M + size_t(o) * w.positions + size_t(r) * w.cw;
            float* out = w.out + size_t(o) * w.outPlaneStride + size_t(M * (w.ty0 + r)) * w.outRowLen + w.tx0;
            for (int tx = 0; tx < w.cw; tx += VEC)
            {
                vf t[M][N];  // A^T x, column by column
                for (int j = 0; j < N; j++)
                {
                    vf col[N], tc[M];
                    for (int i = 0; i < N; i++)
                        std::memcpy(&col[i], m + size_t(i * N + j) * w.cout * w.positions + tx, sizeof(vf));
                    Winograd<vf, M>::output(col, tc);
                    for (int i = 0; i < M; i++)
                        t[i][j] = tc[i];
                }
                for (int i = 0; i < M; i++)  // (A^T x) A, row by row
                {
                    vf y[M];
                    Winograd<vf, M>::output(t[i], y);
                    for (int j = 0; j < M; j++)
                    {
                        vf v = y[j] + b;
                        if (w.activation != ACT_NONE)
                            v = v > zero ? v : zero;
                        if (w.activation == ACT_RELU6)
                            v = v < six ? v : six;
                        std::memcpy(out + size_t(i) * w.outRowLen + size_t(j) * w.outPhaseOffset + tx, &v, sizeof(vf));
                    }
                }
            }
        }
    }
}

}}}} // namespace cv::mlsd::detail::fast_convolution

#endif
