// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_TEST_PRECOMP_HPP
#define OPENCV_MLSD_TEST_PRECOMP_HPP

#include "opencv2/mlsd.hpp"
#include <opencv2/imgcodecs.hpp>

#if defined(__OPENCV_TESTS)
// Inside an OpenCV source tree (ocv_add_accuracy_tests defines __OPENCV_TESTS): OpenCV's own
// test framework, with the GoogleTest it bundles.
#include "opencv2/ts.hpp"
// OpenCV's bundled GoogleTest predates GTEST_SKIP; its framework skips by exception.
#define MLSD_SKIP(msg) throw ::cvtest::SkipTestException(msg)
#else
// Standalone: plain GoogleTest, with the namespace OpenCV's tests live in.
#include <gtest/gtest.h>
namespace opencv_test {
using namespace cv;
using namespace testing;
}
#define MLSD_SKIP(msg) GTEST_SKIP() << (msg)
#endif

#include <string>
#include <vector>

namespace opencv_test {

//! Path of @p relative inside the test data folder: $MLSD_TEST_DATA_PATH, else the folder the
//! build was configured with (<repo>/../shared/testdata). When it is missing the test is skipped
//! with a message, or fails where OPENCV_TEST_REQUIRE_DATA=1 (as cvtest::findDataFile).
std::string findDataFile(const std::string& relative);

//! Path of a released model (e.g. "mlsd_320x320_tiny.onnx"): $MLSD_MODELS_DIR, else the build's
//! models folder (filled by scripts/fetch_models.sh); missing: as findDataFile.
std::string findModel(const std::string& name);

//! The four released models, as the reference file names them ("320x320_tiny", ...).
std::vector<std::string> modelKeys();

//! The whole file at @p path as bytes ("" when it cannot be read).
std::string readBytes(const std::string& path);

//! A fresh temporary file path (removed by the caller or left in the temp folder).
std::string tempFile(const std::string& suffix);

} // namespace opencv_test

#endif
