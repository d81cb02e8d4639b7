// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution's 16-bit integer kernels (Params::precision = PRECISION_INT16): the 3x3
// direct convolution of fast_convolution.simd.hpp on quantised data, through AVX-512 VNNI's
// vpdpwssd, which multiplies 2 pairs of signed 16-bit integers and adds both products to a 32-bit
// lane: 32 multiply-adds per instruction against FP32's 16, at the same instruction rate on the
// CPUs measured (doc/performance.md, "Reduced precision", with why not 8-bit data or BF16).
// OpenCV's universal intrinsics have no such fused dot-product-accumulate (v_dotprod adds after a
// separate multiply, at half the rate), so this file is written in AVX-512 intrinsics and built
// only for OpenCV's AVX512_ICL dispatch mode, the first with VNNI; elsewhere it compiles to a
// kernel with null entries and the layers stay FP32.
//
// Data layout: the input's channels go 2 at a time into one 32-bit lane ("a pair"), each
// quantised to s16 = round(x / scale), on the same zero-padded flattened grid as the FP32 kernel
// (positions q = y * Wp + x, one constant offset per tap). Weights are s16 with one scale per
// output channel, packed per block of MR output channels, per pair and tap, MR 32-bit words side
// by side, broadcast one by one. The int32 sums go back to floats with one scale and one bias per
// output channel. The layer bounds both scales so that no sum can overflow 32 bits
// (fast_convolution_layer.cpp, packInt16).

#include "fast_convolution.hpp"

#include <opencv2/core/cvdef.h>

#include <algorithm>
#if CV_AVX_512VNNI
#include <immintrin.h>
#endif

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! The INT16 kernel as built for this file's instruction set; null entries without VNNI.
Int16Kernel int16Kernel();

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

#if CV_AVX_512VNNI && CV_AVX512_SKX

namespace {

// MR output channels x NR vectors of 16 positions per tile, as the FP32 AVX-512 kernel: 24
// accumulators, 3 inputs, the broadcast weight comes from memory.
const int MR = 8, NR = 3, VEC = 16;

// The int32 sums of one output channel's NR vectors to floats: scale, bias, activation, the
// residual, stored where at[n] says (as the FP32 kernel: -1 lane by lane, else its place).
inline void storeRow(const Int16Problem& p, int o, int q, const long* at, __m512i s0, __m512i s1, __m512i s2)
{
    if (o >= p.cout)
        return;
    const __m512 s = _mm512_set1_ps(p.scale[o]), b = _mm512_set1_ps(p.bias[o]);
    const __m512i sums[NR] = {s0, s1, s2};
    float* out = p.output + size_t(o) * p.outStride;
    const float* res = p.residual ? p.residual + size_t(o) * p.outStride : nullptr;
    for (int n = 0; n < NR; n++)
    {
        __m512 v = _mm512_fmadd_ps(_mm512_cvtepi32_ps(sums[n]), s, b);
        if (p.activation != ACT_NONE)
            v = _mm512_max_ps(v, _mm512_setzero_ps());
        if (p.activation == ACT_RELU6)
            v = _mm512_min_ps(v, _mm512_set1_ps(6.f));
        if (at[n] >= 0)
        {
            if (res)
                v = _mm512_add_ps(v, _mm512_loadu_ps(res + at[n]));
            _mm512_storeu_ps(out + at[n], v);
            continue;
        }
        float lanes[VEC];
        _mm512_storeu_ps(lanes, v);
        storeLanes(lanes, VEC, q + n * VEC, out, res, p.outWidth, p.rowLen, p.outRows);
    }
}

// acc += the pairwise products of a and b (vpdpwssd). With _mm512_dpwssd_epi32 GCC 12 copies
// each accumulator between registers and stores it to the stack at every instruction (4x the
// instructions, slower than FP32); the instruction as inline assembly on an accumulator held in
// a named variable (the 24 below: an array of them ends up in memory) compiles to itself.
inline void dotAdd(__m512i& acc, __m512i a, __m512i b)
{
#if defined(__GNUC__)
    __asm__("vpdpwssd %2, %1, %0" : "+v"(acc) : "v"(a), "v"(b));
#else
    acc = _mm512_dpwssd_epi32(acc, a, b);
#endif
}

#define MLSD_INT16_ROWS(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7)
#define MLSD_INT16_DECLARE(m) __m512i a##m##0 = _mm512_setzero_si512(), a##m##1 = a##m##0, a##m##2 = a##m##0;
#define MLSD_INT16_ACCUMULATE(m)                                   \
    {                                                              \
        const __m512i wv = _mm512_set1_epi32(wk[m]);               \
        dotAdd(a##m##0, x0, wv);                                   \
        dotAdd(a##m##1, x1, wv);                                   \
        dotAdd(a##m##2, x2, wv);                                   \
    }
#define MLSD_INT16_STORE(m) storeRow(p, b * MR + m, int(q), at, a##m##0, a##m##1, a##m##2);

void run3(const Int16Problem& p, int tileBegin, int tileEnd)
{
    static_assert(MR == 8 && NR == 3, "the macros above spell out 8 x 3 accumulators");
    const int tile = VEC * NR;
    const int blocks = (p.cout + MR - 1) / MR;
    for (int t = tileBegin; t < tileEnd; t++)
    {
        const size_t q = size_t(t) * tile;
        for (int b = 0; b < blocks; b++)
        {
            MLSD_INT16_ROWS(MLSD_INT16_DECLARE)
            const int32_t* w = p.weights + size_t(b) * p.pairs * 9 * MR;
            const uint32_t* in = p.input + q;
            for (int c = 0; c < p.pairs; c++, in += p.planeStride, w += 9 * MR)
            {
                for (int k = 0; k < 9; k++)
                {
                    const uint32_t* x = in + p.offsets[k];
                    const __m512i x0 = _mm512_loadu_si512(x), x1 = _mm512_loadu_si512(x + VEC), x2 = _mm512_loadu_si512(x + 2 * VEC);
                    const int32_t* wk = w + k * MR;
                    MLSD_INT16_ROWS(MLSD_INT16_ACCUMULATE)
                }
            }
            long at[NR];
            for (int n = 0; n < NR; n++)
                at[n] = vectorOutputIndex(int(q) + n * VEC, VEC, p.outWidth, p.rowLen, p.outRows);
            MLSD_INT16_ROWS(MLSD_INT16_STORE)
        }
    }
}

#undef MLSD_INT16_ROWS
#undef MLSD_INT16_DECLARE
#undef MLSD_INT16_ACCUMULATE
#undef MLSD_INT16_STORE

// Pairs [pairBegin, pairEnd) of j.input into j.output: 2 channels per 32-bit lane, the first in
// the low half, each round(x / scale) saturated to +-j.limit; the padding and a channel past cin
// hold 0.
void quantize(const QuantizeJob& j, int pairBegin, int pairEnd)
{
    const __m512 inv = _mm512_set1_ps(j.invScale);
    const __m512i hi = _mm512_set1_epi32(j.limit), lo = _mm512_set1_epi32(-j.limit), low16 = _mm512_set1_epi32(0xFFFF);
    const int H = j.height, W = j.width, d = j.dilation;
    for (int pr = pairBegin; pr < pairEnd; pr++)
    {
        uint32_t* plane = j.output + size_t(pr) * j.planeStride;
        // Zeros where no input goes: d rows above (and d columns of the first row), then after
        // each row its right padding and the next row's left, then the rest of the plane.
        std::fill(plane, plane + size_t(d) * j.paddedWidth + d, 0u);
        for (int y = 0; y < H; y++)
            std::fill(plane + size_t(y + d) * j.paddedWidth + d + W, plane + size_t(y + d + 1) * j.paddedWidth + d, 0u);
        std::fill(plane + size_t(H + d) * j.paddedWidth + d, plane + j.planeStride, 0u);
        const float* ch[2];
        for (int i = 0; i < 2; i++)
            ch[i] = 2 * pr + i < j.cin ? j.input + size_t(2 * pr + i) * H * W : nullptr;
        for (int y = 0; y < H; y++)
        {
            uint32_t* row = plane + size_t(y + d) * j.paddedWidth + d;
            for (int x = 0; x < W; x += VEC)
            {
                const __mmask16 mask = W - x >= VEC ? __mmask16(0xFFFF) : __mmask16((1u << (W - x)) - 1);
                __m512i word = _mm512_setzero_si512();
                for (int i = 0; i < 2; i++)
                {
                    if (!ch[i])
                        continue;
                    const __m512 f = _mm512_maskz_loadu_ps(mask, ch[i] + size_t(y) * W + x);
                    __m512i v = _mm512_cvtps_epi32(_mm512_mul_ps(f, inv));
                    v = _mm512_and_si512(_mm512_min_epi32(_mm512_max_epi32(v, lo), hi), low16);
                    word = _mm512_or_si512(word, _mm512_slli_epi32(v, 16 * i));
                }
                _mm512_mask_storeu_epi32(row + x, mask, word);
            }
        }
    }
}

// The largest |x| of x[0, n); NaNs do not count.
float absMax(const float* x, size_t n)
{
    __m512 m = _mm512_setzero_ps();
    size_t i = 0;
    // max(a, b) returns b where either is NaN: a NaN input, as a, never replaces the maximum.
    for (; i + VEC <= n; i += VEC)
        m = _mm512_max_ps(_mm512_abs_ps(_mm512_loadu_ps(x + i)), m);
    if (i < n)
        m = _mm512_max_ps(_mm512_abs_ps(_mm512_maskz_loadu_ps(__mmask16((1u << (n - i)) - 1), x + i)), m);
    // Not _mm512_reduce_max_ps: GCC 12's version warns of an uninitialised register.
    float lanes[VEC];
    _mm512_storeu_ps(lanes, m);
    return *std::max_element(lanes, lanes + VEC);
}

} // namespace

Int16Kernel int16Kernel()
{
    return Int16Kernel{"AVX512_VNNI", MR, VEC * NR, run3, quantize, absMax};
}

#else  // no VNNI in this build

Int16Kernel int16Kernel()
{
    return Int16Kernel{"none", 0, 0, nullptr, nullptr, nullptr};
}

#endif

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}}}} // namespace cv::mlsd::detail::fast_convolution
