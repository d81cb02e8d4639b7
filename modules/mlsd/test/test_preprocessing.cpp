// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The input blob against the official pred_lines() order (makeInputBlobOfficialOrder: BGR -> RGB
// on the full image, INTER_AREA resize, floats, a plane of ones). Any faster makeInputBlob
// (preprocessing.cpp) must give the same blob, bit for bit, for every image type and for
// shrinking by whole and fractional factors and for enlarging: the parity with the official
// lines rests on it.

#include "test_precomp.hpp"
#include "../src/mlsd_stages.hpp"
#include <opencv2/core/hal/intrin.hpp>  // CV_SIMD: whether the library's baseline has the area kernels

namespace opencv_test { namespace {

Mat officialBlob(const Mat& image8u, Size inputSize, int channels)
{
    Mat blob;
    cv::mlsd::detail::makeInputBlobOfficialOrder(image8u, inputSize, channels, blob);
    return blob;
}

TEST(Mlsd_Preprocessing, blob_matches_the_official_order_bit_for_bit)
{
    RNG rng(20261214);
    // Whole and fractional factors, small and photograph-sized (area_resize.cpp), enlarging.
    const Size images[] = {Size(868, 600), Size(640, 640), Size(960, 960), Size(1023, 767), Size(321, 319),
                           Size(100, 50), Size(7, 5), Size(4000, 3000), Size(1080, 1920), Size(2001, 1499),
                           Size(1600, 1280)};
    // And sizes no network takes, for the area resize's partial vectors and odd widths.
    const Size inputs[] = {Size(320, 320), Size(512, 512), Size(320, 224), Size(37, 23), Size(3, 2)};
    for (const Size& is : images)
        for (int cn : {1, 3, 4})
        {
            Mat image(is, CV_8UC(cn));
            rng.fill(image, RNG::UNIFORM, 0, 256);
            GaussianBlur(image, image, Size(3, 3), 0);  // some structure, not only noise
            for (const Size& in : inputs)
                for (int channels : {3, 4})
                {
                    Mat got;
                    cv::mlsd::detail::makeInputBlob(image, in, channels, got);
                    const Mat want = officialBlob(image, in, channels);
                    ASSERT_EQ(got.size, want.size);
                    EXPECT_EQ(cv::norm(got, want, NORM_INF), 0.0)
                        << is << " " << cn << " channels -> " << in << " x " << channels;
                }
        }
}

TEST(Mlsd_Preprocessing, other_depths_are_brought_to_8_bits_first)
{
    Mat image8u(123, 201, CV_8UC3);
    RNG(7).fill(image8u, RNG::UNIFORM, 0, 256);
    Mat image16u, image32f;
    image8u.convertTo(image16u, CV_16U, 257.0);
    image8u.convertTo(image32f, CV_32F, 1.0 / 255.0);
    Mat a, b, c;
    cv::mlsd::detail::makeInputBlob(image8u, Size(320, 320), 4, a);
    cv::mlsd::detail::makeInputBlob(image16u, Size(320, 320), 4, b);
    cv::mlsd::detail::makeInputBlob(image32f, Size(320, 320), 4, c);
    EXPECT_EQ(cv::norm(a, b, NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a, c, NORM_INF), 0.0);
}

// A photograph's resize (area_resize.cpp) splits its rows among threads and reads views: neither
// may change a value, and on the platforms that have it the fast path must be the one taken.
TEST(Mlsd_Preprocessing, photograph_resize_is_the_same_for_any_threads_and_views)
{
    Mat image(3100, 4100, CV_8UC3);
    RNG(20261216).fill(image, RNG::UNIFORM, 0, 256);
    const Mat view = image(Rect(37, 51, 4000, 3000));  // not continuous
    ASSERT_FALSE(view.isContinuous());
    const Mat want = officialBlob(view, Size(512, 512), 3);
    const int threads = getNumThreads();
    for (int n : {1, 3, 7})
    {
        setNumThreads(n);
        Mat got;
        cv::mlsd::detail::makeInputBlob(view, Size(512, 512), 3, got);
        EXPECT_EQ(cv::norm(got, want, NORM_INF), 0.0) << n << " threads";
    }
    setNumThreads(threads);
#if CV_SIMD
    // The linked OpenCV's rounding is known here, and every channel count takes the fast path.
    EXPECT_GE(cv::mlsd::detail::areaResizeRounding(), 0);
    Mat planes(3 * 512, 512, CV_32F);
    float* const p[3] = {planes.ptr<float>(0), planes.ptr<float>(512), planes.ptr<float>(1024)};
    for (int cn : {1, 3, 4})
    {
        Mat image(view.size(), CV_8UC(cn));
        randu(image, 0, 256);
        EXPECT_TRUE(cv::mlsd::detail::areaResizeToPlanes(image, Size(512, 512), p)) << cn << " channels";
    }
#endif
}

}} // namespace
