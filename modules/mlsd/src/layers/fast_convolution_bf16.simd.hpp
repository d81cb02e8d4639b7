// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The fast convolution's BF16 kernel (Params::precision = PRECISION_BF16): the stride-1 3x3 and
// 1x1 convolutions as matrix products on AMX tiles (tdpbf16ps: a 16 x 32 bfloat16 tile times a
// 32 x 16 one, added to a 16 x 16 tile of floats, 8192 multiply-adds per instruction against an
// AVX-512 FMA's 16). bfloat16 keeps 8 significant bits, too few for M-LSD's maps (line parity
// falls below the reduced modes' 97%), so each input and weight is split into two bfloat16,
// x = x_hi + x_lo, and the three products that matter are summed: x_hi w_hi + x_lo w_hi +
// x_hi w_lo, in FP32 (what is left out, x_lo w_lo, and the splits' own rounding are ~2^-16 of
// each product). OpenCV's universal intrinsics and dispatch modes know nothing of AMX: the tile
// instructions are inline assembly, in the AVX512_SKX build, which every AMX CPU runs, where the
// build found an assembler that knows them (MLSD_HAVE_AMX_ASM: binutils 2.34 and LLVM 11 on) on
// x86-64 Linux; the caller offers the kernel only where the CPU has AMX-BF16 and the process has
// been granted the tile state (fast_convolution_kernels.cpp). Elsewhere it compiles to a kernel
// with null entries.
//
// Data layout: the input is position-major per group of 32 channels, on the zero-padded
// flattened grid of the other kernels (positions q = y * Wp + x, one constant offset per tap):
// group g holds, per position, its 32 channels as 16 words of 2 bfloat16 (the even channel in
// the low half), 64 bytes. So 16 consecutive positions of a group are one 16 x 32 tile, loaded
// from 1 KB in a row, and a 3x3 layer reads 3 rows per group as streams. The weights are tiles of
// 32 input channels x 16 output channels in the pair layout tdpbf16ps reads (row j: channels 2j,
// 2j + 1 for each of the 16 outputs). The product tiles are positions x output channels; each is
// transposed in registers on its way to the output planes.

#include "fast_convolution.hpp"

#include <opencv2/core/cvdef.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#if CV_AVX512_SKX
#include <immintrin.h>
#endif

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! The BF16 kernel as built for this file's instruction set; null entries elsewhere (see above).
Bf16Kernel bf16Kernel();

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

#if CV_AVX512_SKX && defined(MLSD_HAVE_AMX_ASM) && defined(__x86_64__) && defined(__linux__) && (defined(__GNUC__) || defined(__clang__))

namespace {

const int VEC = 16;        // floats in a vector; rows and columns of a product tile
const int TILE = 2 * VEC;  // positions a kernel tile covers: two tiles of rows

// The tile registers: the sums in tmm0..3 as [position half 0, 1] x [output block 0, 1], the two
// input tiles in tmm4, tmm5, the two weight tiles in tmm6, tmm7; each 16 rows of 64 bytes. The
// instructions are written out with a "memory" clobber (the compiler's own wrappers have none,
// and the tiles read and write memory behind its back).
struct alignas(64) TileConfig
{
    uint8_t palette, startRow, reserved[14];
    uint16_t colBytes[16];
    uint8_t rows[16];
};

inline void loadTileConfig()
{
    TileConfig cfg;
    std::memset(&cfg, 0, sizeof(cfg));
    cfg.palette = 1;
    for (int t = 0; t < 8; t++)
    {
        cfg.colBytes[t] = 64;
        cfg.rows[t] = 16;
    }
    __asm__ volatile("ldtilecfg %0" ::"m"(cfg) : "memory");
}

inline void releaseTiles() { __asm__ volatile("tilerelease" ::: "memory"); }

#define MLSD_TILE_LOAD(t, base, stride) \
    __asm__ volatile("tileloadd (%0,%1,1), %%tmm" #t ::"r"(base), "r"(intptr_t(stride)) : "memory")
#define MLSD_TILE_STORE(t, base, stride) \
    __asm__ volatile("tilestored %%tmm" #t ", (%0,%1,1)" ::"r"(base), "r"(intptr_t(stride)) : "memory")
#define MLSD_TILE_ZERO(t) __asm__ volatile("tilezero %%tmm" #t ::: "memory")
// tmm c += tmm a (rows x 32 bf16) times tmm b (16 pairs x 16 columns); AT&T order b, a, c.
#define MLSD_TILE_DOT(c, a, b) __asm__ volatile("tdpbf16ps %%tmm" #b ", %%tmm" #a ", %%tmm" #c ::: "memory")
// The four products of the two input tiles and the two weight tiles.
#define MLSD_TILE_DOTS()       \
    MLSD_TILE_DOT(0, 4, 6);    \
    MLSD_TILE_DOT(1, 4, 7);    \
    MLSD_TILE_DOT(2, 5, 6);    \
    MLSD_TILE_DOT(3, 5, 7)

// r[i] (row i of a 16 x 16 matrix of 32-bit lanes) becomes column i.
inline void transpose16(__m512 r[16])
{
    __m512 t[16];
    for (int i = 0; i < 16; i += 2)
    {
        t[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);      // rows i, i+1 interleaved, lanes 0,1 of each 4
        t[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);  // lanes 2,3 of each 4
    }
    for (int i = 0; i < 16; i += 4)
    {
        r[i] = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(t[i]), _mm512_castps_pd(t[i + 2])));
        r[i + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(t[i]), _mm512_castps_pd(t[i + 2])));
        r[i + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(t[i + 1]), _mm512_castps_pd(t[i + 3])));
        r[i + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(t[i + 1]), _mm512_castps_pd(t[i + 3])));
    }
    // Now r[4a + b], 128-bit block k, holds column 4k + b of rows 4a .. 4a + 3.
    for (int b = 0; b < 4; b++)
    {
        const __m512 x0 = r[b], x1 = r[4 + b], x2 = r[8 + b], x3 = r[12 + b];
        const __m512 lo01 = _mm512_shuffle_f32x4(x0, x1, 0x44), hi01 = _mm512_shuffle_f32x4(x0, x1, 0xEE);  // blocks 0,1 | 2,3
        const __m512 lo23 = _mm512_shuffle_f32x4(x2, x3, 0x44), hi23 = _mm512_shuffle_f32x4(x2, x3, 0xEE);
        t[b] = _mm512_shuffle_f32x4(lo01, lo23, 0x88);       // block 0 of x0, x1, x2, x3: column b
        t[4 + b] = _mm512_shuffle_f32x4(lo01, lo23, 0xDD);   // block 1: column 4 + b
        t[8 + b] = _mm512_shuffle_f32x4(hi01, hi23, 0x88);   // block 2: column 8 + b
        t[12 + b] = _mm512_shuffle_f32x4(hi01, hi23, 0xDD);  // block 3: column 12 + b
    }
    for (int i = 0; i < 16; i++)
        r[i] = t[i];
}

// One product tile (16 positions from q x 16 output channels from o0, rows of VEC floats) to
// the output planes: transposed, then bias, activation, residual, stored where the positions go
// (as the other kernels: one vector within a row, else lane by lane).
inline void storeTile(const Bf16Problem& p, const float* sums, int o0, int q)
{
    __m512 v[VEC];
    for (int i = 0; i < VEC; i++)
        v[i] = _mm512_load_ps(sums + i * VEC);
    transpose16(v);
    const long at = vectorOutputIndex(q, VEC, p.outWidth, p.rowLen, p.outRows);
    const int rows = std::min(VEC, p.cout - o0);
    for (int r = 0; r < rows; r++)
    {
        const int o = o0 + r;
        __m512 x = _mm512_add_ps(v[r], _mm512_set1_ps(p.bias[o]));
        if (p.activation != ACT_NONE)
            x = _mm512_max_ps(x, _mm512_setzero_ps());
        if (p.activation == ACT_RELU6)
            x = _mm512_min_ps(x, _mm512_set1_ps(6.f));
        float* out = p.output + size_t(o) * p.outStride;
        const float* res = p.residual ? p.residual + size_t(o) * p.outStride : nullptr;
        if (at >= 0)
        {
            if (res)
                x = _mm512_add_ps(x, _mm512_loadu_ps(res + at));
            _mm512_storeu_ps(out + at, x);
            continue;
        }
        float lanes[VEC];
        _mm512_storeu_ps(lanes, x);
        storeLanes(lanes, VEC, q, out, res, p.outWidth, p.rowLen, p.outRows);
    }
}

void run(const Bf16Problem& p, int tileBegin, int tileEnd)
{
    // The tile state is per thread: configured here, on the thread that runs the tiles.
    loadTileConfig();
    alignas(64) float sums[4][VEC * VEC];
    const int blockPairs = (p.cout + 2 * VEC - 1) / (2 * VEC);
    const size_t weightTile = size_t(VEC) * 2 * VEC;  // bf16 values of one 32 x 16 weight tile
    const size_t blockWeights = size_t(p.groups) * p.taps * weightTile;
    const intptr_t rowBytes = 64;  // of every tile: 16 words, 32 bf16 or 16 floats
    // Output block pairs outside, tiles inside: each output plane is written in one run of
    // positions per pair, and the pair's weights stay in cache across the run.
    for (int b = 0; b < blockPairs; b++)
    {
        const size_t w0 = size_t(2 * b) * blockWeights, w1 = w0 + blockWeights;
        for (int t = tileBegin; t < tileEnd; t++)
        {
            const int q = t * TILE;
            MLSD_TILE_ZERO(0);
            MLSD_TILE_ZERO(1);
            MLSD_TILE_ZERO(2);
            MLSD_TILE_ZERO(3);
            for (int g = 0; g < p.groups; g++)
            {
                const size_t in = size_t(g) * p.groupStride;
                for (int k = 0; k < p.taps; k++)
                {
                    const size_t x = in + size_t(q + p.offsets[k]) * VEC, wk = (size_t(g) * p.taps + k) * weightTile;
                    // x_hi w_hi
                    MLSD_TILE_LOAD(4, p.input + x, rowBytes);
                    MLSD_TILE_LOAD(5, p.input + x + VEC * VEC, rowBytes);
                    MLSD_TILE_LOAD(6, p.weights + w0 + wk, rowBytes);
                    MLSD_TILE_LOAD(7, p.weights + w1 + wk, rowBytes);
                    MLSD_TILE_DOTS();
                    // x_lo w_hi
                    MLSD_TILE_LOAD(4, p.inputLow + x, rowBytes);
                    MLSD_TILE_LOAD(5, p.inputLow + x + VEC * VEC, rowBytes);
                    MLSD_TILE_DOTS();
                    // x_hi w_lo
                    MLSD_TILE_LOAD(4, p.input + x, rowBytes);
                    MLSD_TILE_LOAD(5, p.input + x + VEC * VEC, rowBytes);
                    MLSD_TILE_LOAD(6, p.weightsLow + w0 + wk, rowBytes);
                    MLSD_TILE_LOAD(7, p.weightsLow + w1 + wk, rowBytes);
                    MLSD_TILE_DOTS();
                }
            }
            MLSD_TILE_STORE(0, sums[0], rowBytes);
            MLSD_TILE_STORE(1, sums[1], rowBytes);
            MLSD_TILE_STORE(2, sums[2], rowBytes);
            MLSD_TILE_STORE(3, sums[3], rowBytes);
            const int o0 = 2 * b * VEC;
            storeTile(p, sums[0], o0, q);
            storeTile(p, sums[2], o0, q + VEC);
            if (o0 + VEC < p.cout)
            {
                storeTile(p, sums[1], o0 + VEC, q);
                storeTile(p, sums[3], o0 + VEC, q + VEC);
            }
        }
    }
    releaseTiles();
}

#undef MLSD_TILE_LOAD
#undef MLSD_TILE_STORE
#undef MLSD_TILE_ZERO
#undef MLSD_TILE_DOT
#undef MLSD_TILE_DOTS

// 16 floats to bfloat16, rounded to nearest even, in the high half of each 32-bit lane (the low
// half zero); a NaN stays a (quiet) NaN.
inline __m512i roundToBf16(__m512 f)
{
    const __m512i u = _mm512_castps_si512(f);
    const __m512i lsb = _mm512_and_si512(_mm512_srli_epi32(u, 16), _mm512_set1_epi32(1));
    const __m512i rounded = _mm512_add_epi32(u, _mm512_add_epi32(lsb, _mm512_set1_epi32(0x7FFF)));
    const __mmask16 nan = _mm512_cmp_ps_mask(f, f, _CMP_UNORD_Q);
    return _mm512_and_si512(_mm512_mask_or_epi32(rounded, nan, u, _mm512_set1_epi32(0x00400000)),
                            _mm512_set1_epi32(int(0xFFFF0000u)));
}

// Jobs [jobBegin, jobEnd) of j: job g * (height + 1) + y converts row y of group g (its 32
// channels, as bf16 pairs, into its padded row, zeros in the row's padding columns and for the
// channels past cin), job g * (height + 1) + height zeroes the group's padding rows and slack.
// What bf16 leaves out of each value (x - x_hi, exact in FP32) goes to outputLow alike; zero where
// x_hi is not finite (an infinity keeps its sign in x_hi, and x - x_hi would be NaN).
void convert(const Bf16ConvertJob& j, int jobBegin, int jobEnd)
{
    const int H = j.height, W = j.width, d = j.pad, Wp = j.paddedWidth;
    const __m512i exponent = _mm512_set1_epi32(0x7F800000);
    for (int job = jobBegin; job < jobEnd; job++)
    {
        const int g = job / (H + 1), y = job % (H + 1);
        uint32_t* const parts[2] = {j.output + size_t(g) * j.groupStride, j.outputLow + size_t(g) * j.groupStride};
        if (y == H)
        {
            for (uint32_t* base : parts)
            {
                std::fill(base, base + (size_t(d) * Wp + d) * VEC, 0u);
                std::fill(base + (size_t(H + d) * Wp + d) * VEC, base + j.groupStride, 0u);
            }
            continue;
        }
        // The padding between this row's data and the next row's: its right and the next's left.
        const size_t rowStart = size_t(y + d) * Wp + d;
        for (uint32_t* base : parts)
            std::fill(base + (rowStart + W) * VEC, base + (rowStart + W + 2 * d) * VEC, 0u);
        const float* ch[2 * VEC];
        for (int c = 0; c < 2 * VEC; c++)
        {
            const int channel = g * 2 * VEC + c;
            ch[c] = channel < j.cin ? j.input + (size_t(channel) * H + y) * W : nullptr;
        }
        for (int x = 0; x < W; x += VEC)
        {
            const int n = std::min(VEC, W - x);
            const __mmask16 mask = n == VEC ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1);
            __m512 hi[VEC], lo[VEC];
            for (int pr = 0; pr < VEC; pr++)
            {
                __m512i h[2], l[2];
                for (int i = 0; i < 2; i++)
                {
                    const __m512 f = ch[2 * pr + i] ? _mm512_maskz_loadu_ps(mask, ch[2 * pr + i] + x) : _mm512_setzero_ps();
                    h[i] = roundToBf16(f);
                    const __mmask16 finite = _mm512_cmpneq_epi32_mask(_mm512_and_si512(h[i], exponent), exponent);
                    l[i] = _mm512_maskz_mov_epi32(finite, roundToBf16(_mm512_sub_ps(f, _mm512_castsi512_ps(h[i]))));
                }
                hi[pr] = _mm512_castsi512_ps(_mm512_or_si512(_mm512_srli_epi32(h[0], 16), h[1]));
                lo[pr] = _mm512_castsi512_ps(_mm512_or_si512(_mm512_srli_epi32(l[0], 16), l[1]));
            }
            // hi[pair][position] -> per position its 16 pairs.
            transpose16(hi);
            transpose16(lo);
            for (int i = 0; i < n; i++)
            {
                _mm512_storeu_ps(reinterpret_cast<float*>(parts[0] + (rowStart + x + i) * VEC), hi[i]);
                _mm512_storeu_ps(reinterpret_cast<float*>(parts[1] + (rowStart + x + i) * VEC), lo[i]);
            }
        }
    }
}

} // namespace

Bf16Kernel bf16Kernel()
{
    return Bf16Kernel{"AMX_BF16", TILE, 2 * VEC, run, convert};
}

#else  // no AVX-512 or no AMX assembler on x86-64 Linux in this build

Bf16Kernel bf16Kernel()
{
    return Bf16Kernel{"none", 0, 0, nullptr, nullptr};
}

#endif

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}}}} // namespace cv::mlsd::detail::fast_convolution
