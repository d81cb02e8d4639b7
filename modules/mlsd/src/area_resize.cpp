// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// cv::resize(INTER_AREA) of an 8-bit image shrunk by fractional factors (a photograph to the
// network input), bit for bit, written straight into the blob's RGB float planes: OpenCV's
// tables, rebuilt here with the same arithmetic, the output rows split among threads, and the
// row kernels of area_resize.simd.hpp (the build for this CPU) doing the sums.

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
        t.first.push_back(int(t.source.size()));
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
    t.first.push_back(int(t.source.size()));
    return t;
}

// What the row kernels rely on: every output has a tap, and the sources never go back.
bool walkable(const Taps& t)
{
    for (size_t i = 0; i + 1 < t.first.size(); i++)
        if (t.first[i + 1] <= t.first[i])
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
    if (checkHardwareSupport(CV_CPU_AVX2))
        return area_resize::opt_AVX2::resizeRows;
#endif
    return area_resize::cpu_baseline::resizeRows;
}

}  // namespace

bool areaResizeToPlanes(const Mat& image, Size dsize, float* const planes[3])
{
    CV_TRACE_FUNCTION();
    CV_Assert(image.depth() == CV_8U && image.dims == 2);
    const int cn = image.channels();
    if (cn != 1 && cn != 3 && cn != 4)
        return false;
    // The scales as cv::resize computes them; it takes this path only when shrinking, and a
    // faster one (a different formula) for whole factors.
    const double sx = 1. / (double(dsize.width) / image.cols), sy = 1. / (double(dsize.height) / image.rows);
    if (sx < 1 || sy < 1)
        return false;
    if (std::abs(sx - saturate_cast<int>(sx)) < DBL_EPSILON && std::abs(sy - saturate_cast<int>(sy)) < DBL_EPSILON)
        return false;
    const Taps xt = areaTaps(image.cols, dsize.width, sx), yt = areaTaps(image.rows, dsize.height, sy);
    if (!walkable(xt) || !walkable(yt))
        return false;
    // The baseline answers for every build: a platform without it has no dispatched ones either.
    if (!area_resize::cpu_baseline::available())
        return false;
    static const ResizeRows resizeRows = bestResizeRows();
    const area_resize::Job job{&image, dsize, &xt, &yt, {planes[0], planes[1], planes[2]}};
    parallel_for_(Range(0, dsize.height), [&](const Range& rows) { resizeRows(job, rows); },
                  std::min(dsize.height, std::max(1, getNumThreads())));
    return true;
}

}}} // namespace cv::mlsd::detail
