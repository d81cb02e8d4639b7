// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Parity with the official M-LSD pipeline: the four released models through cv::dnn on the
// shared images, against the segments the official pre-processing + ONNX Runtime + decode gave
// (reference/mlsd_official_reference.json, produced as its README says). Each model runs with
// every fast convolution kernel this build and CPU have (the scalar reference included) and with
// cv::dnn's own layers ("stock"). "int16" is the best kernel with Params::precision =
// PRECISION_INT16 (where the CPU has VNNI), "bf16" with PRECISION_BF16 (where it has AMX-BF16):
// lossy, so held to the reduced modes' own bar, 97% of the segments matched within 1 px each way
// over all images, and their rates printed. "int8" (PRECISION_INT8, VNNI) moves end points by
// more than 1 px by design (doc/performance.md, "Reduced precision: PRECISION_INT8"): its rates
// are printed, held only to a floor that catches a broken kernel; what a user sees, sAP and F,
// is checked by checks/precision_check.sh.

#include "test_precomp.hpp"
#include "../src/mlsd_stages.hpp"

#include <cstdio>

namespace opencv_test { namespace {

const float kEndpointTolerance = 1.0f;  // px, each end point, either order

// PRECISION_INT8's floor, % of the segments matched within 1 px each way: well below what it
// gives on the released models (doc/performance.md), far above what a broken kernel gives.
const double kInt8ParityFloor = 50.0;

// Whether @p set holds a segment with both end points within the tolerance of @p s.
bool hasMatch(const Vec4f& s, const std::vector<Vec4f>& set)
{
    for (const Vec4f& t : set)
    {
        const float same = std::max(std::hypot(s[0] - t[0], s[1] - t[1]), std::hypot(s[2] - t[2], s[3] - t[3]));
        const float swapped = std::max(std::hypot(s[0] - t[2], s[1] - t[3]), std::hypot(s[2] - t[0], s[3] - t[1]));
        if (std::min(same, swapped) <= kEndpointTolerance)
            return true;
    }
    return false;
}

int unmatched(const std::vector<Vec4f>& from, const std::vector<Vec4f>& to)
{
    int n = 0;
    for (const Vec4f& s : from)
        n += hasMatch(s, to) ? 0 : 1;
    return n;
}

std::vector<Vec4f> referenceLines(const FileNode& models, const std::string& key)
{
    std::vector<Vec4f> r;
    FileNode list = models[key];
    for (FileNodeIterator it = list.begin(); it != list.end(); ++it)
    {
        FileNode l = (*it)["line"];
        r.push_back(Vec4f(float(l[0]), float(l[1]), float(l[2]), float(l[3])));
    }
    return r;
}

// A model key ("320x320_tiny") and a kernel (Params::fastConvolutionKernel, or "stock").
typedef std::tuple<std::string, std::string> ParityCase;

std::vector<ParityCase> parityCases()
{
    std::vector<ParityCase> cases;
    std::vector<std::string> kernels = cv::mlsd::detail::fastConvolutionKernels();
    kernels.push_back("stock");
    for (const std::string& key : modelKeys())
    {
        for (const std::string& kernel : kernels)
            cases.push_back(ParityCase(key, kernel));
        if (cv::mlsd::detail::int16Available())
            cases.push_back(ParityCase(key, "int16"));
        if (cv::mlsd::detail::bf16Available())
            cases.push_back(ParityCase(key, "bf16"));
        if (cv::mlsd::detail::int8Available())
            cases.push_back(ParityCase(key, "int8"));
    }
    return cases;
}

std::string caseName(const testing::TestParamInfo<ParityCase>& info)
{
    return std::get<0>(info.param) + "_" + std::get<1>(info.param);
}

class Mlsd_Parity : public TestWithParam<ParityCase> {};

TEST_P(Mlsd_Parity, matches_official_pipeline_on_shared_images)
{
    const std::string key = std::get<0>(GetParam()), kernel = std::get<1>(GetParam());
    FileStorage fs(findDataFile("reference/mlsd_official_reference.json"), FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    FileNode decodeNode = fs["decode"];
    cv::mlsd::LineSegmentDetector::Params p = cv::mlsd::LineSegmentDetector::Params::official();
    p.topK = int(decodeNode["topk"]);
    p.scoreThreshold = float(decodeNode["score_thr"]);
    p.lengthThreshold = 2.f * float(decodeNode["dist_thr"]);  // map px -> input px
    p.fastConvolution = kernel != "stock";
    const bool reducedPrecision = kernel == "int16" || kernel == "bf16" || kernel == "int8";
    if (reducedPrecision)
        p.precision = kernel == "int16"  ? cv::mlsd::LineSegmentDetector::PRECISION_INT16
                      : kernel == "int8" ? cv::mlsd::LineSegmentDetector::PRECISION_INT8
                                         : cv::mlsd::LineSegmentDetector::PRECISION_BF16;
    else if (p.fastConvolution)
        p.fastConvolutionKernel = kernel;
    Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(findModel("mlsd_" + key + ".onnx"), p);

    FileNode images = fs["images"];
    int total = 0, totalMissing = 0, totalOurs = 0, totalExtra = 0;
    for (FileNodeIterator it = images.begin(); it != images.end(); ++it)
    {
        const std::string name = (*it).name();
        Mat img = imread(findDataFile("images/" + name), IMREAD_COLOR);
        ASSERT_FALSE(img.empty()) << name;
        ASSERT_EQ(img.cols, int((*it)["width"]));
        ASSERT_EQ(img.rows, int((*it)["height"]));
        std::vector<Vec4f> ref = referenceLines((*it)["models"], key), ours;
        lsd->detect(img, ours);
        const int missing = unmatched(ref, ours), extra = unmatched(ours, ref);
        // A pair passes with at most max(1, 2%) of its segments unmatched, each way.
        const int allowedMissing = std::max(1, int(0.02 * ref.size()));
        const int allowedExtra = std::max(1, int(0.02 * ours.size()));
        std::printf("[ parity ] %-14s %-10s %-17s reference %4zu  ours %4zu  reference unmatched %d (%.1f%%)  ours unmatched %d (%.1f%%)\n",
                    key.c_str(), kernel.c_str(), name.c_str(), ref.size(), ours.size(), missing, 100.0 * missing / std::max<size_t>(1, ref.size()),
                    extra, 100.0 * extra / std::max<size_t>(1, ours.size()));
        if (!reducedPrecision)
        {
            EXPECT_LE(missing, allowedMissing) << key << " " << name << ": reference segments without a match within 1 px";
            EXPECT_LE(extra, allowedExtra) << key << " " << name << ": segments of ours without a reference match within 1 px";
        }
        EXPECT_FALSE(ref.empty());
        total += int(ref.size());
        totalMissing += missing;
        totalOurs += int(ours.size());
        totalExtra += extra;
    }
    const double matchedRef = 100.0 * (total - totalMissing) / std::max(1, total);
    const double matchedOurs = 100.0 * (totalOurs - totalExtra) / std::max(1, totalOurs);
    std::printf("[ parity ] %-14s %-10s all images: %d reference segments, %d unmatched; within 1 px: reference %.1f%%, ours %.1f%%\n",
                key.c_str(), kernel.c_str(), total, totalMissing, matchedRef, matchedOurs);
    if (reducedPrecision)
    {
        const double bar = kernel == "int8" ? kInt8ParityFloor : 97.0;
        EXPECT_GE(matchedRef, bar) << key << " " << kernel << ": reference segments with a match of ours within 1 px";
        EXPECT_GE(matchedOurs, bar) << key << " " << kernel << ": segments of ours with a reference match within 1 px";
    }
}

INSTANTIATE_TEST_CASE_P(ReleasedModels, Mlsd_Parity, ValuesIn(parityCases()), caseName);

}} // namespace
