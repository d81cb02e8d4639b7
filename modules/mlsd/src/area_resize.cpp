// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// cv::resize(INTER_AREA) of an 8-bit image shrunk by fractional factors (a photograph to the
// network input), bit for bit, written straight into the blob's RGB float planes: OpenCV's
// tables, rebuilt here with the same arithmetic, the output rows split among threads, and the
// row kernels of area_resize.simd.hpp (the build for this CPU) doing the sums with the rounding
// the linked OpenCV uses. That rounding is a property of how OpenCV was compiled (an x86 build
// with OpenCV's default baseline rounds products and sums apart; GCC fuses them on AArch64): it
// is read once from OpenCV's build information, and where it is not known, cv::resize does the
// work. The preprocessing test compares the two wherever the tests run.

#include "precomp.hpp"
#include "area_resize.hpp"

// The baseline build first; the declarations header leaves OpenCV's namespace macros undefined.
#include "area_resize.simd.hpp"
#include "area_resize.simd_declarations.hpp"

namespace cv {
namespace mlsd {
namespace detail {

namespace {

using area_resize::Taps;

// OpenCV's computeResizeAreaTab (imgproc/src/resize.cpp), one channel.
Taps areaTaps(int ssize, int dsize, double scale)
{
    Taps t;
    for (int d = 0; d < dsize; d++)
    {
        t.offset.push_back(int(t.source.size()));
        const double f1 = d * scale, f2 = f1 + scale, cell = std::min(scale, ssize - f1);
        const int s2 = std::min(cvFloor(f2), ssize - 1), s1 = std::min(cvCeil(f1), s2);
        auto tap = [&t](int s, double w) {
            t.source.push_back(s);
            t.weight.push_back(float(w));
        };
        if (s1 - f1 > 1e-3)
            tap(s1 - 1, (s1 - f1) / cell);
        for (int s = s1; s < s2; s++)
            tap(s, 1.0 / cell);
        if (f2 - s2 > 1e-3)
            tap(s2, std::min(std::min(f2 - s2, 1.), cell) / cell);
    }
    t.offset.push_back(int(t.source.size()));
    return t;
}

// What the row kernels rely on: every output has a tap, and the sources never go back.
bool tapsOrderedAndNonEmpty(const Taps& t)
{
    for (size_t i = 0; i + 1 < t.offset.size(); i++)
        if (t.offset[i + 1] <= t.offset[i])
            return false;
    return std::is_sorted(t.source.begin(), t.source.end());
}

typedef void (*ResizeRows)(const area_resize::Job&, const Range&);

ResizeRows bestResizeRows()
{
    // A mode in OpenCV's baseline (CV_CPU_FORCE_*) has no dispatched build: the baseline one is it.
#if CV_TRY_AVX512_SKX && !CV_CPU_FORCE_AVX512_SKX
    if (checkHardwareSupport(CV_CPU_AVX512_SKX))
        return area_resize::opt_AVX512_SKX::resizeRows;
#endif
#if CV_TRY_AVX2 && !CV_CPU_FORCE_AVX2
    // FMA3 is not asked for: on x86 the kernels never fuse (linkedOpenCVRounding()).
    if (checkHardwareSupport(CV_CPU_AVX2))
        return area_resize::opt_AVX2::resizeRows;
#endif
    return area_resize::cpu_baseline::resizeRows;
}

// Every build gives the same values, so the choice need not follow a later setUseOptimized().
ResizeRows resizeRowsHere()
{
    static const ResizeRows f = bestResizeRows();
    return f;
}

bool plan(const Mat& image, Size dsize, Taps& xt, Taps& yt)
{
    if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)
        return false;
    // The scales as cv::resize computes them; it takes this path only when shrinking, and a
    // faster one (a different formula) for whole factors.
    const double sx = 1. / (double(dsize.width) / image.cols), sy = 1. / (double(dsize.height) / image.rows);
    if (sx < 1 || sy < 1)
        return false;
    if (std::abs(sx - saturate_cast<int>(sx)) < DBL_EPSILON && std::abs(sy - saturate_cast<int>(sy)) < DBL_EPSILON)
        return false;
    xt = areaTaps(image.cols, dsize.width, sx);
    yt = areaTaps(image.rows, dsize.height, sy);
    return tapsOrderedAndNonEmpty(xt) && tapsOrderedAndNonEmpty(yt);
}

// The rounding of the linked OpenCV's area sums (see the top of this file): 0 a product rounded
// before the sum, 1 the two fused, -1 not known. Read from OpenCV's build
// information, since no probe image tells the roundings apart reliably (they differ in a few
// values per million): an x86-64 build whose baseline has no FMA cannot fuse; GCC fuses on
// AArch64, where FMA is baseline and contraction its default. Any other build (an x86 baseline
// with FMA3 or AVX2, another compiler, another processor) keeps cv::resize.
int linkedOpenCVRounding()
{
    if (!area_resize::cpu_baseline::available())
        return -1;
    const std::string info = getBuildInformation();
    auto line = [&info](const char* key) {
        const size_t at = info.find(key);
        return at == std::string::npos ? std::string() : info.substr(at, info.find('\n', at) - at);
    };
    const std::string baseline = line("Baseline:"), compiler = line("C++ Compiler:");
    if (baseline.empty() || compiler.empty())
        return -1;
#if defined(__x86_64__) || defined(_M_X64)
    return baseline.find("FMA3") == std::string::npos && baseline.find("AVX2") == std::string::npos &&
                   baseline.find("AVX512") == std::string::npos
               ? 0
               : -1;
#elif defined(__aarch64__)
    const bool gcc = compiler.find("clang") == std::string::npos && compiler.find("Clang") == std::string::npos &&
                     compiler.find("icpx") == std::string::npos;
    return gcc ? 1 : -1;
#else
    return -1;
#endif
}

}  // namespace

int areaResizeRounding()
{
    static const int r = linkedOpenCVRounding();
    return r;
}

bool areaResizeToPlanes(const Mat& image, Size dsize, float* const planes[3])
{
    CV_TRACE_FUNCTION();
    CV_Assert(image.depth() == CV_8U && image.dims == 2);
    const int rounding = areaResizeRounding();
    // Unknown rounding, or cv::resize would hand this case to IPP (inexact results allowed).
    if (rounding < 0 || ipp::useIPP_NotExact())
        return false;
    Taps xt, yt;
    if (!plan(image, dsize, xt, yt))
        return false;
    const area_resize::Job job{&image, dsize, &xt, &yt, {planes[0], planes[1], planes[2]}, rounding == 1};
    const ResizeRows resizeRows = resizeRowsHere();
    parallel_for_(Range(0, dsize.height), [&](const Range& rows) { resizeRows(job, rows); },
                  std::min(dsize.height, std::max(1, getNumThreads())));
    return true;
}

}}} // namespace cv::mlsd::detail
