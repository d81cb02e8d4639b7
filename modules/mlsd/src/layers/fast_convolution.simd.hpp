// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution layer's vector kernels (3x3, plain or dilated, and 1x1, stride 1; the
// Winograd F(4x4, 3x3) transforms), in OpenCV's universal intrinsics. One source, compiled the
// way OpenCV compiles its own kernels: once for the baseline (SSE2/SSE3 on x86-64, NEON on
// aarch64), in fast_convolution_kernels.cpp, and once per dispatched instruction set (SSE4_1,
// AVX2, AVX512_SKX), each inside its own CV_CPU_OPTIMIZATION_NAMESPACE with its own flags
// (ocv_add_dispatched_file in the contrib build, cmake/mlsd_dispatch.cmake standalone).
// fast_convolution_kernels.cpp picks one at run time; fast_convolution_scalar.cpp is the plain
// C++ reference every one of them is tested against.
//
// The trick that keeps the direct kernel simple: each input plane is zero-padded by the dilation
// d on every side into rows of Wp = W + 2d, and the output is computed on the same flattened
// grid, at positions q = y * Wp + x for all q < H * Wp. Tap (ky, kx) of position q then reads the
// padded plane at q + ky * d * Wp + kx * d: one constant offset per tap, so a tile of consecutive
// positions is a few unaligned vector loads, whatever the row boundaries. The 2d columns of
// positions with x >= W are computed and thrown away (2% of the work at W = 256, 17% at 20).
// A 1x1 convolution (TAPS = 1) needs no padding: it reads and writes the planes as they are.

#include "fast_convolution.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! The kernels as built for this file's instruction set; all pointers null where it has no
//! fixed-width universal intrinsics (CV_SIMD 0: no SIMD, or a scalable one such as RVV).
Kernel simdKernel();

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

#if CV_SIMD

namespace {

#include "../simd_ops.hpp"

const int VEC = CV_SIMD_WIDTH / int(sizeof(float));  // floats per vector: 4, 8 or 16

// MR output channels x NR vectors of positions per tile: MR * NR accumulators stay in registers,
// with room left for the NR inputs and the broadcast weight. 32 registers (AVX-512, NEON):
// 8 x 3 = 24; 16 registers (AVX2, SSE): 6 x 2 = 12 (4 x 3 leaves the compiler no register to
// spare and spills). All input channels go through the accumulators in one pass: the L2 holds a
// 128-channel tile's inputs and weights, so chunking them (partial sums kept in the output) only
// adds traffic (doc/performance.md has the comparison).
#if CV_SIMD_WIDTH == 64 || CV_NEON
const int MR = 8, NR = 3;
#else
const int MR = 6, NR = 2;
#endif

inline v_float32 activate(v_float32 v, int activation, const v_float32& zero, const v_float32& six)
{
    if (activation != ACT_NONE)
        v = v_max(v, zero);
    if (activation == ACT_RELU6)
        v = v_min(v, six);
    return v;
}

template <int TAPS>
void runTiles(const Problem& p, int tileBegin, int tileEnd)
{
    const int tile = VEC * NR;
    const int blocks = (p.cout + MR - 1) / MR;
    const v_float32 zero = vx_setzero_f32(), six = vx_setall_f32(6.f);
    // 1x1: block by block over the range's tiles, so that each block writes its MR output planes
    // as long sequential runs (tile by tile, a wide layer would write all its planes a few bytes
    // at a time), the range's inputs staying in L2 for the next block. 3x3: tile by tile, every block reusing the tile's 9 taps of inputs from L1.
    const int range = tileEnd - tileBegin, outer = TAPS == 1 ? blocks : range, inner = TAPS == 1 ? range : blocks;
    for (int i = 0; i < outer; i++)
        for (int j = 0; j < inner; j++)
        {
            const int t = tileBegin + (TAPS == 1 ? j : i), b = TAPS == 1 ? i : j;
            const size_t q = size_t(t) * tile;
            v_float32 acc[MR][NR];
            for (int m = 0; m < MR; m++)
                for (int n = 0; n < NR; n++)
                    acc[m][n] = vx_setall_f32(p.bias[b * MR + m]);
            const float* w = p.weights + size_t(b) * p.cin * TAPS * MR;
            const float* in = p.input + q;
            for (int c = 0; c < p.cin; c++, in += p.planeStride, w += TAPS * MR)
            {
                for (int k = 0; k < TAPS; k++)
                {
                    const float* x = in + p.offsets[k];
                    v_float32 xv[NR];
                    for (int n = 0; n < NR; n++)
                        xv[n] = vx_load(x + n * VEC);
                    const float* wk = w + k * MR;
                    for (int m = 0; m < MR; m++)
                    {
                        const v_float32 wv = vx_setall_f32(wk[m]);
                        for (int n = 0; n < NR; n++)
                            acc[m][n] = v_fma(xv[n], wv, acc[m][n]);
                    }
                }
            }
            // Where each vector goes: the flattened positions themselves, or (outWidth > 0) its
            // place in the output planes when it lies within one row of them, else lane by lane.
            long at[NR];
            for (int n = 0; n < NR; n++)
            {
                const int q0 = int(q) + n * VEC;
                at[n] = p.outWidth ? vectorOutputIndex(q0, VEC, p.outWidth, p.rowLen, p.outRows) : q0;
            }
            for (int m = 0; m < MR && b * MR + m < p.cout; m++)
            {
                float* out = p.output + size_t(b * MR + m) * p.outStride;
                const float* res = p.residual ? p.residual + size_t(b * MR + m) * p.outStride : nullptr;
                for (int n = 0; n < NR; n++)
                {
                    v_float32 v = activate(acc[m][n], p.activation, zero, six);
                    if (at[n] >= 0)
                    {
                        if (res)
                            v = add(v, vx_load(res + at[n]));
                        v_store(out + at[n], v);
                        continue;
                    }
                    float lanes[VEC];
                    v_store(lanes, v);
                    storeLanes(lanes, VEC, int(q) + n * VEC, out, res, p.outWidth, p.rowLen, p.outRows);
                }
            }
        }
}

void run3(const Problem& p, int tileBegin, int tileEnd) { runTiles<9>(p, tileBegin, tileEnd); }
void run1(const Problem& p, int tileBegin, int tileEnd) { runTiles<1>(p, tileBegin, tileEnd); }

// Winograd F(4x4, 3x3) transforms (Lavin & Gray, 2016) for the 3x3 layers without dilation: 36
// products per 4x4 outputs instead of 144, the products being 36 independent GEMMs, U[xi]
// (cout x cin) times V[xi] (cin x tiles), that the 1x1 kernel above runs. Transforms go VEC
// tiles at a time along a tile row: the padded input rows are stored split into M = 4 phases
// (P_r[k] = padded column M k + r), so column j of tiles tx..tx+VEC-1 is the vector
// P_{j % M}[tx + j / M ..]; output rows are written in phases the same way and interleaved when
// copied out. (doc/performance.md compares it with F(2x2, 3x3).)
//
// B^T = [4 0 -5 0 1 0; 0 -4 -4 1 1 0; 0 4 -4 -1 1 0; 0 -2 -1 2 1 0; 0 2 -1 -2 1 0; 0 4 0 -5 0 1],
// A^T = [1 1 1 1 1 0; 0 1 -1 2 -2 0; 0 1 1 4 4 0; 0 1 -1 8 -8 1].
const int M = kWinogradM, N = kWinogradM + 2;

inline void inputTransform(const v_float32* d, v_float32* v)
{
    const v_float32 four = vx_setall_f32(4.f), mfour = vx_setall_f32(-4.f), mfive = vx_setall_f32(-5.f);
    const v_float32 two = vx_setall_f32(2.f), mtwo = vx_setall_f32(-2.f);
    v[0] = v_fma(four, d[0], v_fma(mfive, d[2], d[4]));
    v[1] = v_fma(mfour, add(d[1], d[2]), add(d[3], d[4]));
    v[2] = v_fma(four, sub(d[1], d[2]), sub(d[4], d[3]));
    v[3] = v_fma(two, sub(d[3], d[1]), sub(d[4], d[2]));
    v[4] = v_fma(mtwo, sub(d[3], d[1]), sub(d[4], d[2]));
    v[5] = v_fma(four, d[1], v_fma(mfive, d[3], d[5]));
}

inline void outputTransform(const v_float32* x, v_float32* y)
{
    const v_float32 a = add(x[1], x[2]), b = sub(x[1], x[2]), c = add(x[3], x[4]), e = sub(x[3], x[4]);
    y[0] = add(add(x[0], a), c);
    y[1] = v_fma(vx_setall_f32(2.f), e, b);
    y[2] = v_fma(vx_setall_f32(4.f), c, a);
    y[3] = add(v_fma(vx_setall_f32(8.f), e, b), x[5]);
}

// One chunk, tile rows [ty0, ty0 + rows) x columns [tx0, tx0 + tileCols): V[xi][c][r * tileCols + tx]
// for all input channels.
void winogradInput(const WinogradChunk& w)
{
    for (int c = 0; c < w.cin; c++)
        for (int r = 0; r < w.rows; r++)
        {
            const float* base = w.padded + size_t(c) * w.planeStride + size_t(M * (w.ty0 + r)) * w.rowLen + w.tx0;
            float* v = w.V + size_t(c) * w.positions + size_t(r) * w.tileCols;
            for (int tx = 0; tx < w.tileCols; tx += VEC)
            {
                v_float32 t[N][N];  // B^T d, column by column
                for (int j = 0; j < N; j++)
                {
                    v_float32 col[N], tc[N];
                    const float* p = base + size_t(j % M) * w.phaseOffset + tx + j / M;
                    for (int i = 0; i < N; i++)
                        col[i] = vx_load(p + size_t(i) * w.rowLen);
                    inputTransform(col, tc);
                    for (int i = 0; i < N; i++)
                        t[i][j] = tc[i];
                }
                for (int i = 0; i < N; i++)  // (B^T d) B, row by row
                {
                    v_float32 x[N];
                    inputTransform(t[i], x);
                    for (int j = 0; j < N; j++)
                        v_store(v + size_t(i * N + j) * w.cin * w.positions + tx, x[j]);
                }
            }
        }
}

// products[xi][o][r * tileCols + tx] -> the M x M outputs of those tiles, plus bias and
// activation, into output rows stored in M phases (outRowLen apart, phases outPhaseOffset apart).
void winogradOutput(const WinogradChunk& w)
{
    const v_float32 zero = vx_setzero_f32(), six = vx_setall_f32(6.f);
    for (int o = 0; o < w.cout; o++)
    {
        const v_float32 bias = vx_setall_f32(w.bias[o]);
        for (int r = 0; r < w.rows; r++)
        {
            const float* m = w.products + size_t(o) * w.positions + size_t(r) * w.tileCols;
            float* out = w.out + size_t(o) * w.outPlaneStride + size_t(M * (w.ty0 + r)) * w.outRowLen + w.tx0;
            for (int tx = 0; tx < w.tileCols; tx += VEC)
            {
                v_float32 t[M][N];  // A^T x, column by column
                for (int j = 0; j < N; j++)
                {
                    v_float32 col[N], tc[M];
                    for (int i = 0; i < N; i++)
                        col[i] = vx_load(m + size_t(i * N + j) * w.cout * w.positions + tx);
                    outputTransform(col, tc);
                    for (int i = 0; i < M; i++)
                        t[i][j] = tc[i];
                }
                for (int i = 0; i < M; i++)  // (A^T x) A, row by row
                {
                    v_float32 y[M];
                    outputTransform(t[i], y);
                    for (int j = 0; j < M; j++)
                        v_store(out + size_t(i) * w.outRowLen + size_t(j) * w.outPhaseOffset + tx,
                                activate(add(y[j], bias), w.activation, zero, six));
                }
            }
        }
    }
}

// The phases of the Winograd input and output rows: 4 columns apart, so VEC groups of 4 are one
// 4-way deinterleave (or interleave), the ends one float at a time.
static_assert(M == 4, "the phase split is written for F(4x4, 3x3)");

void winogradSplitRow(const float* src, int W, float* row, size_t phaseOffset)
{
    float* phase[M] = {row, row + phaseOffset, row + 2 * phaseOffset, row + 3 * phaseOffset};
    for (int ph = 1; ph < M && ph - 1 < W; ph++)  // group 0: columns -1 (zero), 0, 1, 2
        phase[ph][0] = src[ph - 1];
    int j = 1;
    for (; M * (j + VEC) <= W + 1; j += VEC)
    {
        v_float32 a, b, c, d;
        v_load_deinterleave(src + M * j - 1, a, b, c, d);
        v_store(phase[0] + j, a);
        v_store(phase[1] + j, b);
        v_store(phase[2] + j, c);
        v_store(phase[3] + j, d);
    }
    for (; M * j - 1 < W; j++)
        for (int ph = 0; ph < M && M * j + ph - 1 < W; ph++)
            phase[ph][j] = src[M * j + ph - 1];
}

void winogradMergeRow(const float* row, size_t phaseOffset, int W, const float* residual, float* dst)
{
    const float* phase[M] = {row, row + phaseOffset, row + 2 * phaseOffset, row + 3 * phaseOffset};
    int j = 0;
    for (; M * (j + VEC) <= W; j += VEC)
        v_store_interleave(dst + M * j, vx_load(phase[0] + j), vx_load(phase[1] + j), vx_load(phase[2] + j), vx_load(phase[3] + j));
    for (; M * j < W; j++)
        for (int ph = 0; ph < M && M * j + ph < W; ph++)
            dst[M * j + ph] = phase[ph][j];
    if (!residual)
        return;
    int x = 0;
    for (; x + VEC <= W; x += VEC)
        v_store(dst + x, add(vx_load(dst + x), vx_load(residual + x)));
    for (; x < W; x++)
        dst[x] += residual[x];
}

// Depthwise 3x3, VEC outputs at a time (the padded rows make every vector whole; stride 2 reads
// even and odd columns apart), the taps summed in depthwiseAt()'s order. The weights are
// broadcast once for all the rows; at stride 1 two output rows go together, sharing the loads
// of their two common input rows, each with its own chain of sums.
void depthwise(const DepthwiseRows& r)
{
    const v_float32 zero = vx_setzero_f32(), six = vx_setall_f32(6.f), bias = vx_setall_f32(r.bias);
    v_float32 w[9];
    for (int k = 0; k < 9; k++)
        w[k] = vx_setall_f32(r.weights[k]);
    const int pl = r.padLeft;
    // acc plus one input row's three taps (x0, x1, x2: the row at kx = 0, 1, 2) with the weights
    // of kernel row ky, in that order.
    const auto row3 = [&w](v_float32 acc, v_float32 x0, v_float32 x1, v_float32 x2, int ky) {
        acc = v_fma(x0, w[3 * ky], acc);
        acc = v_fma(x1, w[3 * ky + 1], acc);
        return v_fma(x2, w[3 * ky + 2], acc);
    };
    if (r.stride == 1)
    {
        int i = 0;
        for (; i + 2 <= r.count; i += 2)
        {
            const float* const* in = r.rows + i;
            float* out0 = r.out + size_t(i) * r.outWidth;
            float* out1 = out0 + r.outWidth;
            // Row i's last vector would spill into row i + 1, stored in the same loop: it is kept
            // and stored lane by lane at the end. Row i + 1's may spill into row i + 2's start,
            // which the next pair writes.
            v_float32 last0 = zero;
            int lastX = -1;
            for (int x = 0; x < r.outWidth; x += VEC)
            {
                const float* p0 = in[0] + x - pl;
                const float* p1 = in[1] + x - pl;
                const float* p2 = in[2] + x - pl;
                const float* p3 = in[3] + x - pl;
                v_float32 a0 = row3(bias, vx_load(p0), vx_load(p0 + 1), vx_load(p0 + 2), 0), a1;
                const v_float32 b0 = vx_load(p1), b1 = vx_load(p1 + 1), b2 = vx_load(p1 + 2);
                a0 = row3(a0, b0, b1, b2, 1);
                a1 = row3(bias, b0, b1, b2, 0);
                const v_float32 c0 = vx_load(p2), c1 = vx_load(p2 + 1), c2 = vx_load(p2 + 2);
                a0 = row3(a0, c0, c1, c2, 2);
                a1 = row3(a1, c0, c1, c2, 1);
                a1 = row3(a1, vx_load(p3), vx_load(p3 + 1), vx_load(p3 + 2), 2);
                v_store(out1 + x, activate(a1, r.activation, zero, six));
                if (x + VEC <= r.outWidth)
                    v_store(out0 + x, activate(a0, r.activation, zero, six));
                else
                {
                    last0 = activate(a0, r.activation, zero, six);
                    lastX = x;
                }
            }
            // Row i's last vector reaches past its width into row i + 1: stored lane by lane.
            if (lastX >= 0)
            {
                float lanes[VEC];
                v_store(lanes, last0);
                std::copy(lanes, lanes + (r.outWidth - lastX), out0 + lastX);
            }
        }
        for (; i < r.count; i++)
        {
            float* out = r.out + size_t(i) * r.outWidth;
            for (int x = 0; x < r.outWidth; x += VEC)
            {
                v_float32 acc = bias;
                for (int ky = 0; ky < 3; ky++)
                {
                    const float* row = r.rows[i + ky] + x - pl;
                    acc = row3(acc, vx_load(row), vx_load(row + 1), vx_load(row + 2), ky);
                }
                v_store(out + x, activate(acc, r.activation, zero, six));
            }
        }
        return;
    }
    for (int i = 0; i < r.count; i++)
    {
        float* out = r.out + size_t(i) * r.outWidth;
        for (int x = 0; x < r.outWidth; x += VEC)
        {
            v_float32 acc = bias;
            for (int ky = 0; ky < 3; ky++)
            {
                const float* row = r.rows[2 * i + ky] + 2 * x - pl;
                v_float32 even, odd, even2, odd2;
                v_load_deinterleave(row, even, odd);
                v_load_deinterleave(row + 2, even2, odd2);
                acc = row3(acc, even, odd, even2, ky);
            }
            v_store(out + x, activate(acc, r.activation, zero, six));
        }
    }
}

// The name of the instruction set this file is compiled for, as OpenCV names its dispatch modes.
const char* isaName()
{
#if CV_AVX512_SKX
    return "AVX512_SKX";
#elif CV_AVX2
    return "AVX2";
#elif CV_SSE4_1
    return "SSE4_1";
#elif CV_SSE3
    return "SSE3";
#elif CV_SSE2
    return "SSE2";
#elif CV_NEON
    return "NEON";
#else
    return "SIMD128";
#endif
}

} // namespace

Kernel simdKernel()
{
    return Kernel{isaName(), MR, VEC * NR, run3, run1, VEC, winogradInput, winogradOutput, depthwise, winogradSplitRow,
                  winogradMergeRow};
}

#else  // !CV_SIMD

Kernel simdKernel()
{
    return Kernel{"none", 0, 0, nullptr, nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr};
}

#endif  // CV_SIMD

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}}}} // namespace cv::mlsd::detail::fast_convolution
