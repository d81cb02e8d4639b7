// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#include "test_precomp.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>

#ifndef MLSD_TEST_DATA_DEFAULT
#define MLSD_TEST_DATA_DEFAULT "../shared/testdata"
#endif
#ifndef MLSD_MODELS_DEFAULT
#define MLSD_MODELS_DEFAULT "models"
#endif

namespace opencv_test {

namespace {
std::string envOr(const char* name, const char* def)
{
    const char* v = std::getenv(name);
    return (v && *v) ? std::string(v) : std::string(def);
}

bool dataRequired()
{
    const std::string v = envOr("OPENCV_TEST_REQUIRE_DATA", "");
    return !v.empty() && v != "0" && v != "OFF" && v != "off" && v != "false";
}

// As cvtest::findDataFile: a missing file skips the test, or fails it with
// OPENCV_TEST_REQUIRE_DATA=1 (CI sets it, so that missing data can never pass unnoticed).
std::string existing(const std::string& path, const std::string& hint)
{
    std::ifstream f(path);
    if (f.good())
        return path;
    const std::string msg = "missing test file " + path + " (" + hint + ")";
    if (dataRequired())
    {
        ADD_FAILURE() << msg << "; OPENCV_TEST_REQUIRE_DATA is set";
        throw std::runtime_error(msg);
    }
#if defined(__OPENCV_TESTS)
    throw ::cvtest::SkipTestException(msg);
#else
    // GTEST_SKIP() without its return: the skip is recorded, and an AssertionException (which
    // GoogleTest catches silently, as "reported already") leaves the test body from any depth.
    GTEST_MESSAGE_AT_(__FILE__, __LINE__, msg.c_str(), ::testing::TestPartResult::kSkip);
    throw ::testing::AssertionException(
        ::testing::TestPartResult(::testing::TestPartResult::kSkip, __FILE__, __LINE__, msg.c_str()));
#endif
}
} // namespace

std::string findDataFile(const std::string& relative)
{
    return existing(envOr("MLSD_TEST_DATA_PATH", MLSD_TEST_DATA_DEFAULT) + "/" + relative,
                    "set MLSD_TEST_DATA_PATH to the shared testdata folder");
}

std::string findModel(const std::string& name)
{
    return existing(envOr("MLSD_MODELS_DIR", MLSD_MODELS_DEFAULT) + "/" + name,
                    "run scripts/fetch_models.sh or set MLSD_MODELS_DIR");
}

std::vector<std::string> modelKeys()
{
    return {"320x320_tiny", "320x320_large", "512x512_tiny", "512x512_large"};
}

std::string readBytes(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::string tempFile(const std::string& suffix)
{
    // OpenCV's own unique temporary name (honours OPENCV_TEMP_PATH / TMPDIR, any platform).
    return cv::tempfile(suffix.c_str());
}

} // namespace opencv_test

#if defined(__OPENCV_TESTS)
CV_TEST_MAIN("")
#else
int main(int argc, char** argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
#endif
