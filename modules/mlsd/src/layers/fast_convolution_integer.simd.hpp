// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution's integer kernels (Params::precision = PRECISION_INT16 and PRECISION_INT8):
// the 3x3 direct convolution of fast_convolution.simd.hpp on quantised data, through AVX-512
// VNNI's dot products into 32-bit lanes: vpdpwssd (INT16: 2 pairs of signed 16-bit integers per
// lane, 32 multiply-adds per instruction against FP32's 16) and vpdpbusd (INT8: 4 unsigned 8-bit
// inputs times 4 signed 8-bit weights per lane, 64 per instruction), at the same instruction rate
// on the CPUs measured (doc/performance.md, "Reduced precision"). OpenCV's universal intrinsics
// have no such fused dot-product-accumulate (v_dotprod adds after a separate multiply, at half
// the rate), so this file is written in AVX-512 intrinsics and built only for OpenCV's AVX512_ICL
// dispatch mode, the first with VNNI; elsewhere it compiles to kernels with null entries and the
// layers stay FP32.
//
// Data layout: the input's channels go 2 (INT16, "a pair") or 4 (INT8, "a quad") at a time into
// one 32-bit word, the first channel in the low bits, each quantised to round(x / scale) (s16, or
// u8 of an input that is never negative: no zero point, so the padding's 0 is the quantised 0),
// on the same zero-padded flattened grid as the FP32 kernel (positions q = y * Wp + x, one
// constant offset per tap). Weights are s16 or s8 with one scale per output channel, packed per
// block of MR output channels, per word and tap, MR words side by side, broadcast one by one.
// The int32 sums go back to floats with one scale and one bias per output channel. The layer
// bounds both scales so that no sum can overflow 32 bits (fast_convolution_layer.cpp,
// packInteger). The two precisions differ in the dot-product instruction and the word's layout
// only: one kernel, one quantisation and one epilogue, instantiated twice.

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

//! The INT16 and INT8 kernels as built for this file's instruction set; null entries without VNNI.
IntegerKernel int16Kernel();
IntegerKernel int8Kernel();

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

#if CV_AVX_512VNNI && CV_AVX512_SKX

namespace {

// MR output channels x NR vectors of 16 positions per tile, as the FP32 AVX-512 kernel: 24
// accumulators, 3 inputs, the broadcast weight comes from memory.
const int MR = 8, NR = 3, VEC = 16;

// The int32 sums of one output channel's NR vectors to floats: scale, bias, activation, the
// residual, stored where at[n] says (as the FP32 kernel: -1 lane by lane, else its place).
inline void storeRow(const IntegerProblem& p, int o, int q, const long* at, __m512i s0, __m512i s1, __m512i s2)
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

// acc += the products of a's and b's 16-bit pairs (vpdpwssd), or of a's unsigned and b's signed
// 8-bit quads (vpdpbusd). With _mm512_dpwssd_epi32 GCC 12 copies each accumulator between
// registers and stores it to the stack at every instruction (4x the instructions, slower than
// FP32); the instruction as inline assembly on an accumulator held in a named variable (the 24
// below: an array of them ends up in memory) compiles to itself.
struct Pairs
{
    static void dotAdd(__m512i& acc, __m512i a, __m512i b)
    {
#if defined(__GNUC__)
        __asm__("vpdpwssd %2, %1, %0" : "+v"(acc) : "v"(a), "v"(b));
#else
        acc = _mm512_dpwssd_epi32(acc, a, b);
#endif
    }
};

struct Quads
{
    //! @p a the unsigned inputs, @p b the signed weights.
    static void dotAdd(__m512i& acc, __m512i a, __m512i b)
    {
#if defined(__GNUC__)
        __asm__("vpdpbusd %2, %1, %0" : "+v"(acc) : "v"(a), "v"(b));
#else
        acc = _mm512_dpbusd_epi32(acc, a, b);
#endif
    }
};

#define MLSD_INTEGER_ROWS(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7)
#define MLSD_INTEGER_DECLARE(m) __m512i a##m##0 = _mm512_setzero_si512(), a##m##1 = a##m##0, a##m##2 = a##m##0;
#define MLSD_INTEGER_ACCUMULATE(m)                   \
    {                                                \
        const __m512i wv = _mm512_set1_epi32(wk[m]); \
        Dot::dotAdd(a##m##0, x0, wv);                \
        Dot::dotAdd(a##m##1, x1, wv);                \
        Dot::dotAdd(a##m##2, x2, wv);                \
    }
#define MLSD_INTEGER_STORE(m) storeRow(p, b * MR + m, int(q), at, a##m##0, a##m##1, a##m##2);

template <class Dot>
void run3(const IntegerProblem& p, int tileBegin, int tileEnd)
{
    static_assert(MR == 8 && NR == 3, "the macros above spell out 8 x 3 accumulators");
    const int tile = VEC * NR;
    const int blocks = (p.cout + MR - 1) / MR;
    for (int t = tileBegin; t < tileEnd; t++)
    {
        const size_t q = size_t(t) * tile;
        for (int b = 0; b < blocks; b++)
        {
            MLSD_INTEGER_ROWS(MLSD_INTEGER_DECLARE)
            const int32_t* w = p.weights + size_t(b) * p.words * 9 * MR;
            const uint32_t* in = p.input + q;
            for (int c = 0; c < p.words; c++, in += p.planeStride, w += 9 * MR)
            {
                for (int k = 0; k < 9; k++)
                {
                    const uint32_t* x = in + p.offsets[k];
                    const __m512i x0 = _mm512_loadu_si512(x), x1 = _mm512_loadu_si512(x + VEC), x2 = _mm512_loadu_si512(x + 2 * VEC);
                    const int32_t* wk = w + k * MR;
                    MLSD_INTEGER_ROWS(MLSD_INTEGER_ACCUMULATE)
                }
            }
            long at[NR];
            for (int n = 0; n < NR; n++)
                at[n] = vectorOutputIndex(int(q) + n * VEC, VEC, p.outWidth, p.rowLen, p.outRows);
            MLSD_INTEGER_ROWS(MLSD_INTEGER_STORE)
        }
    }
}

#undef MLSD_INTEGER_ROWS
#undef MLSD_INTEGER_DECLARE
#undef MLSD_INTEGER_ACCUMULATE
#undef MLSD_INTEGER_STORE

// Words [wordBegin, wordEnd) of j.input into j.output: PerWord channels per 32-bit word, the
// first in the low bits, each round(x / scale) saturated to [j.low, j.high]; the padding and a
// channel past cin hold 0. An x below 0 sets *j.negative (where given): INT8 has no room for it.
template <int PerWord>
void quantize(const QuantizeJob& j, int wordBegin, int wordEnd)
{
    const int bits = 32 / PerWord;
    const __m512 inv = _mm512_set1_ps(j.invScale);
    const __m512i hi = _mm512_set1_epi32(j.high), lo = _mm512_set1_epi32(j.low), field = _mm512_set1_epi32(int((1u << bits) - 1));
    const int H = j.height, W = j.width, d = j.dilation;
    const __m512 zero = _mm512_setzero_ps();
    __mmask16 negative = 0;
    for (int wd = wordBegin; wd < wordEnd; wd++)
    {
        uint32_t* plane = j.output + size_t(wd) * j.planeStride;
        // Zeros where no input goes: d rows above (and d columns of the first row), then after
        // each row its right padding and the next row's left, then the rest of the plane.
        std::fill(plane, plane + size_t(d) * j.paddedWidth + d, 0u);
        for (int y = 0; y < H; y++)
            std::fill(plane + size_t(y + d) * j.paddedWidth + d + W, plane + size_t(y + d + 1) * j.paddedWidth + d, 0u);
        std::fill(plane + size_t(H + d) * j.paddedWidth + d, plane + j.planeStride, 0u);
        const float* ch[PerWord];
        for (int i = 0; i < PerWord; i++)
            ch[i] = PerWord * wd + i < j.cin ? j.input + size_t(PerWord * wd + i) * H * W : nullptr;
        for (int y = 0; y < H; y++)
        {
            uint32_t* row = plane + size_t(y + d) * j.paddedWidth + d;
            for (int x = 0; x < W; x += VEC)
            {
                const __mmask16 mask = W - x >= VEC ? __mmask16(0xFFFF) : __mmask16((1u << (W - x)) - 1);
                __m512i word = _mm512_setzero_si512();
                for (int i = 0; i < PerWord; i++)
                {
                    if (!ch[i])
                        continue;
                    const __m512 f = _mm512_maskz_loadu_ps(mask, ch[i] + size_t(y) * W + x);
                    negative |= _mm512_cmp_ps_mask(f, zero, _CMP_LT_OQ);
                    __m512i v = _mm512_cvtps_epi32(_mm512_mul_ps(f, inv));
                    v = _mm512_and_si512(_mm512_min_epi32(_mm512_max_epi32(v, lo), hi), field);
                    word = _mm512_or_si512(word, _mm512_slli_epi32(v, bits * i));
                }
                _mm512_mask_storeu_epi32(row + x, mask, word);
            }
        }
    }
    if (negative && j.negative)
        j.negative->store(1, std::memory_order_relaxed);
}

// The smallest and largest x of x[0, n) (0 and 0 where there is none but NaNs); NaNs do not count.
void range(const float* x, size_t n, float& lo, float& hi)
{
    size_t i = 0;
    while (i < n && x[i] != x[i])
        i++;
    // Both extremes start at the first number, so that the masked tail below can keep them.
    __m512 mn = _mm512_set1_ps(i < n ? x[i] : 0.f), mx = mn;
    // max(a, b) and min(a, b) return b where either is NaN: a NaN input, as a, never replaces
    // an extreme.
    for (; i + VEC <= n; i += VEC)
    {
        const __m512 v = _mm512_loadu_ps(x + i);
        mn = _mm512_min_ps(v, mn);
        mx = _mm512_max_ps(v, mx);
    }
    if (i < n)
    {
        const __mmask16 m = __mmask16((1u << (n - i)) - 1);
        mn = _mm512_mask_min_ps(mn, m, _mm512_maskz_loadu_ps(m, x + i), mn);
        mx = _mm512_mask_max_ps(mx, m, _mm512_maskz_loadu_ps(m, x + i), mx);
    }
    // Not _mm512_reduce_max_ps: GCC 12's version warns of an uninitialised register.
    float a[VEC], b[VEC];
    _mm512_storeu_ps(a, mn);
    _mm512_storeu_ps(b, mx);
    lo = *std::min_element(a, a + VEC);
    hi = *std::max_element(b, b + VEC);
}

} // namespace

IntegerKernel int16Kernel()
{
    return IntegerKernel{"AVX512_VNNI", MR, VEC * NR, 2, run3<Pairs>, quantize<2>, range};
}

IntegerKernel int8Kernel()
{
    return IntegerKernel{"AVX512_VNNI", MR, VEC * NR, 4, run3<Quads>, quantize<4>, range};
}

#else  // no VNNI in this build

IntegerKernel int16Kernel()
{
    return IntegerKernel{"none", 0, 0, 0, nullptr, nullptr, nullptr};
}

IntegerKernel int8Kernel()
{
    return int16Kernel();
}

#endif

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}}}} // namespace cv::mlsd::detail::fast_convolution
