// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#include "test_precomp.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <unistd.h>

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

std::string existing(const std::string& path, const std::string& hint)
{
    std::ifstream f(path);
    if (!f.good())
    {
        ADD_FAILURE() << "missing test file " << path << " (" << hint << ")";
        throw std::runtime_error("missing test file " + path);
    }
    return path;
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
    static int counter = 0;
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp && *tmp ? tmp : "/tmp") + "/mlsd_test_" + std::to_string(getpid()) + "_" +
           std::to_string(counter++) + suffix;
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
