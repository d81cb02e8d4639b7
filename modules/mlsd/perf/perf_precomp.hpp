// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_PERF_PRECOMP_HPP
#define OPENCV_MLSD_PERF_PRECOMP_HPP

#include "opencv2/ts.hpp"
#include "opencv2/mlsd.hpp"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/filesystem.hpp>

#include <cstdlib>
#include <string>

namespace opencv_test {
using namespace perf;

//! A released model from $MLSD_MODELS_DIR (default models/, as the tests); skips when it is missing.
inline std::string mlsdModel(const std::string& name)
{
    const char* dir = std::getenv("MLSD_MODELS_DIR");
    const std::string path = std::string(dir && *dir ? dir : "models") + "/" + name;
    if (!cv::utils::fs::exists(path))
        throw ::perf::TestBase::PerfSkipTestException();
    return path;
}

//! A shared test image from $MLSD_TEST_DATA_PATH (default ../shared/testdata); skips when missing.
inline Mat mlsdImage(const std::string& name)
{
    const char* dir = std::getenv("MLSD_TEST_DATA_PATH");
    Mat img = imread(std::string(dir && *dir ? dir : "../shared/testdata") + "/images/" + name, IMREAD_COLOR);
    if (img.empty())
        throw ::perf::TestBase::PerfSkipTestException();
    return img;
}

} // namespace opencv_test

#endif
