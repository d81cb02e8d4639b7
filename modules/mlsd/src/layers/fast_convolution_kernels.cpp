// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Which fast convolution kernels this build has and this CPU runs, best first. The vector
// kernels are one source, fast_convolution.simd.hpp: its baseline build is included here, its
// dispatched builds (SSE4_1, AVX2, AVX512_SKX where the compiler and OpenCV's dispatch list have
// them) are declared by the generated fast_convolution.simd_declarations.hpp, as OpenCV's own
// dispatched kernels are. A dispatched build is offered only on a CPU that has its instruction
// set (cv::checkHardwareSupport); the scalar reference always is, last. The integer kernels,
// INT16 and INT8 (fast_convolution_integer.simd.hpp), have one build, AVX512_ICL, the first
// dispatch mode with VNNI; the BF16 one (fast_convolution_bf16.simd.hpp) one build, AVX512_SKX,
// offered where the CPU has AMX-BF16 and Linux grants the process the tile state (amxUsable: no dispatch mode names AMX).

#include "../precomp.hpp"
#include "fast_convolution.hpp"

// The baseline builds first: each declarations header leaves OpenCV's namespace macros undefined.
#include "fast_convolution.simd.hpp"
#include "fast_convolution_integer.simd.hpp"
#include "fast_convolution_bf16.simd.hpp"
#include "layers/fast_convolution.simd_declarations.hpp"
#include "layers/fast_convolution_integer.simd_declarations.hpp"
#include "layers/fast_convolution_bf16.simd_declarations.hpp"

#include <cctype>
#include <cstdlib>
#if defined(__x86_64__) && defined(__linux__) && (defined(__GNUC__) || defined(__clang__)) && defined(MLSD_HAVE_AMX_ASM) && \
    (CV_TRY_AVX512_SKX || CV_AVX512_SKX)
#include <cpuid.h>
#include <sys/syscall.h>
#include <unistd.h>
#define MLSD_HAVE_AMX_CHECK 1
#endif

namespace cv {
namespace mlsd {
namespace detail {
namespace fast_convolution {

namespace {

std::vector<Kernel> listKernels()
{
    std::vector<Kernel> k;
    // A mode in OpenCV's baseline (CV_CPU_FORCE_*) has no dispatched build: the baseline one is it.
#if CV_TRY_AVX512_SKX && !CV_CPU_FORCE_AVX512_SKX
    if (checkHardwareSupport(CV_CPU_AVX512_SKX))
        k.push_back(opt_AVX512_SKX::simdKernel());
#endif
#if CV_TRY_AVX2 && !CV_CPU_FORCE_AVX2
    if (checkHardwareSupport(CV_CPU_AVX2) && checkHardwareSupport(CV_CPU_FMA3))
        k.push_back(opt_AVX2::simdKernel());
#endif
#if CV_TRY_SSE4_1 && !CV_CPU_FORCE_SSE4_1
    if (checkHardwareSupport(CV_CPU_SSE4_1))
        k.push_back(opt_SSE4_1::simdKernel());
#endif
    const Kernel baseline = cpu_baseline::simdKernel();
    if (baseline.run3)
        k.push_back(baseline);
    k.push_back(scalarKernel());
    return k;
}

bool sameName(const std::string& a, const char* b)
{
    const std::string s(b);
    if (a.size() != s.size())
        return false;
    for (size_t i = 0; i < a.size(); i++)
        if (std::tolower((unsigned char)a[i]) != std::tolower((unsigned char)s[i]))
            return false;
    return true;
}

// The integer kernels by precision: INT16 and INT8 are one kernel table, built once per
// instruction set, which differ in the word's layout only.
IntegerKernel findIntegerKernel(bool int8)
{
#if CV_TRY_AVX512_ICL && !CV_CPU_FORCE_AVX512_ICL
    if (checkHardwareSupport(CV_CPU_AVX512_ICL))
        return int8 ? opt_AVX512_ICL::int8Kernel() : opt_AVX512_ICL::int16Kernel();
#endif
    // A kernel where the baseline has VNNI, else null entries.
    return int8 ? cpu_baseline::int8Kernel() : cpu_baseline::int16Kernel();
}

#ifdef MLSD_HAVE_AMX_CHECK
// The CPU has AMX-TILE and AMX-BF16, the OS saves the tile state (XCR0 bits 17 and 18), and
// Linux (5.16 on) grants this process the tile data: without that request the first tile
// instruction faults.
bool amxUsable()
{
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & (1u << 27)))  // OSXSAVE: xgetbv is there
        return false;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d) || !(d & (1u << 24)) || !(d & (1u << 22)))  // AMX-TILE, AMX-BF16
        return false;
    unsigned lo = 0, hi = 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    if (((lo >> 17) & 3u) != 3u)
        return false;
    const long archRequestPermission = 0x1023, tileData = 18;  // ARCH_REQ_XCOMP_PERM, XFEATURE_XTILEDATA
    return syscall(SYS_arch_prctl, archRequestPermission, tileData) == 0;
}
#endif

// OPENCV_MLSD_CPU_DISABLE (a list separated by commas, spaces or semicolons, as OpenCV's OPENCV_CPU_DISABLE)
// names the features this module detects itself, outside OpenCV's dispatch: "AMX". With it a CPU
// that has AMX runs as one without it, so that the refusal and its tests can be run anywhere.
bool disabledByEnvironment(const char* feature)
{
    const char* list = std::getenv("OPENCV_MLSD_CPU_DISABLE");
    if (!list)
        return false;
    std::string token;
    for (const char* c = list;; c++)
    {
        if (*c && *c != ',' && *c != ' ' && *c != ';')
        {
            token += *c;
            continue;
        }
        if (!token.empty() && sameName(token, feature))
            return true;
        token.clear();
        if (!*c)
            return false;
    }
}

Bf16Kernel findBf16Kernel()
{
    if (disabledByEnvironment("AMX"))
        return Bf16Kernel{"none", 0, 0, nullptr, nullptr};
#if defined(MLSD_HAVE_AMX_CHECK) && CV_TRY_AVX512_SKX && !CV_CPU_FORCE_AVX512_SKX
    if (checkHardwareSupport(CV_CPU_AVX512_SKX) && amxUsable())
        return opt_AVX512_SKX::bf16Kernel();
#elif defined(MLSD_HAVE_AMX_CHECK) && CV_AVX512_SKX
    if (amxUsable())
        return cpu_baseline::bf16Kernel();
#endif
    return Bf16Kernel{"none", 0, 0, nullptr, nullptr};
}

} // namespace

Bf16Kernel availableBf16Kernel()
{
    static const Bf16Kernel k = findBf16Kernel();
    return k;
}

IntegerKernel availableIntegerKernel(int precision)
{
    static const IntegerKernel int16 = findIntegerKernel(false), int8 = findIntegerKernel(true);
    CV_Assert(precision == LineSegmentDetector::PRECISION_INT16 || precision == LineSegmentDetector::PRECISION_INT8);
    return precision == LineSegmentDetector::PRECISION_INT8 ? int8 : int16;
}

const std::vector<Kernel>& availableKernels()
{
    static const std::vector<Kernel> k = listKernels();
    return k;
}

} // namespace fast_convolution

namespace {

// The kernel Params::fastConvolutionKernel names; the one place a name becomes a kernel.
const fast_convolution::Kernel* kernelNamed(const std::string& name)
{
    const std::vector<fast_convolution::Kernel>& kernels = fast_convolution::availableKernels();
    if (name.empty() || fast_convolution::sameName(name, "auto"))
        return kernels.size() > 1 ? &kernels[0] : nullptr;  // only the scalar reference: cv::dnn's layers
    std::string known;
    for (const fast_convolution::Kernel& k : kernels)
    {
        if (fast_convolution::sameName(name, k.name))
            return &k;
        known += std::string(known.empty() ? "" : ", ") + k.name;
    }
    CV_Error(Error::StsNotImplemented, "mlsd: fast convolution kernel '" + name + "' is not available here (this build and CPU have: " +
                                       known + ")");
}

} // namespace

std::vector<std::string> fastConvolutionKernels()
{
    std::vector<std::string> names;
    for (const fast_convolution::Kernel& k : fast_convolution::availableKernels())
        names.push_back(k.name);
    return names;
}

std::string FastConvolutionSettings::kernelName() const
{
    return kernel ? std::string(kernel->name) : std::string();
}

bool int16Available()
{
    return fast_convolution::availableIntegerKernel(LineSegmentDetector::PRECISION_INT16).run3 != nullptr;
}

bool int8Available()
{
    return fast_convolution::availableIntegerKernel(LineSegmentDetector::PRECISION_INT8).run3 != nullptr;
}

bool bf16Available()
{
    return fast_convolution::availableBf16Kernel().run != nullptr;
}

FastConvolutionSettings fastConvolutionSettingsFor(const LineSegmentDetector::Params& p)
{
    FastConvolutionSettings settings;
    // The layer is a CPU layer of cv::dnn's own backend; elsewhere cv::dnn's layers run.
    if (p.fastConvolution && p.target == dnn::DNN_TARGET_CPU &&
        (p.backend == dnn::DNN_BACKEND_OPENCV || p.backend == dnn::DNN_BACKEND_DEFAULT))
        settings.kernel = kernelNamed(p.fastConvolutionKernel);  // throws for a kernel not here
    settings.precision = p.precision;
    if (p.precision == LineSegmentDetector::PRECISION_FP32)
        return settings;
    const bool int16 = p.precision == LineSegmentDetector::PRECISION_INT16, int8 = p.precision == LineSegmentDetector::PRECISION_INT8;
    if (!int16 && !int8 && p.precision != LineSegmentDetector::PRECISION_BF16)
        CV_Error(Error::StsOutOfRange, "mlsd: Params::precision must be PRECISION_FP32 (0), PRECISION_INT16 (1), PRECISION_BF16 (2) "
                                       "or PRECISION_INT8 (3), got " + std::to_string(p.precision));
    const std::string name = int16 ? "PRECISION_INT16" : int8 ? "PRECISION_INT8" : "PRECISION_BF16";
    if (!settings.kernel)
        CV_Error(Error::StsNotImplemented, "mlsd: " + name + " runs in the fast convolution layers: it needs fastConvolution on, "
                                           "the OpenCV backend and the CPU target");
    if ((int16 && !int16Available()) || (int8 && !int8Available()))
        CV_Error(Error::StsNotImplemented, "mlsd: " + name + " needs AVX-512 VNNI (OpenCV's AVX512_ICL dispatch mode), which this "
                                           "build or CPU lacks");
    if (p.precision == LineSegmentDetector::PRECISION_BF16 && !bf16Available())
        CV_Error(Error::StsNotImplemented, "mlsd: PRECISION_BF16 needs Intel AMX-BF16 (granted to the process by Linux 5.16 or later) "
                                           "and an x86-64 build with AVX-512, which this build, CPU or OS lacks (or OPENCV_MLSD_CPU_DISABLE hides)");
    return settings;
}

} // namespace detail

std::vector<String> getFastConvolutionKernels()
{
    return detail::fastConvolutionKernels();
}

}} // namespace cv::mlsd
