// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Pre-processing, as the official pred_lines(): BGR -> RGB, cv::resize to the network input
// with INTER_AREA (on 8-bit data, so rounding matches), a fourth channel of ones, floats 0..255.
// The network itself scales by 1/127.5 and subtracts 1. The blob is written NCHW, the layout
// the normalised graph takes (graph_normalization.cpp), so no transpose is needed.

#include "precomp.hpp"

namespace cv {
namespace mlsd {
namespace detail {

void makeInputBlob(InputArray _image, Size inputSize, int channels, Mat& blob)
{
    CV_TRACE_FUNCTION();
    if (_image.empty())
        CV_Error(Error::StsBadArg, "mlsd: the input image is empty");
    const int type = _image.type();
    if (_image.dims() > 2 || (type != CV_8UC1 && type != CV_8UC3 && type != CV_8UC4))
        CV_Error(Error::StsBadArg, "mlsd: unsupported image type " + typeToString(type) +
                                   " (or more than 2 dimensions); expected CV_8UC1 (gray), CV_8UC3 (BGR) or CV_8UC4 (BGRA)");
    CV_Assert(channels == 3 || channels == 4);

    Mat image = _image.getMat(), rgb, resized;
    // Gray is replicated, BGRA loses its alpha: each gives what its BGR equivalent gives.
    static const int codes[] = {-1, COLOR_GRAY2RGB, -1, COLOR_BGR2RGB, COLOR_BGRA2RGB};
    cvtColor(image, rgb, codes[image.channels()]);
    resize(rgb, resized, inputSize, 0, 0, INTER_AREA);

    const int H = inputSize.height, W = inputSize.width;
    blob.create(4, std::vector<int>{1, channels, H, W}.data(), CV_32F);
    std::vector<Mat> planes(3);
    for (int c = 0; c < 3; c++)
        planes[c] = Mat(H, W, CV_32F, blob.ptr<float>(0, c));
    // split + convert straight into the blob's planes (their data is the blob's).
    std::vector<Mat> u8;
    split(resized, u8);
    for (int c = 0; c < 3; c++)
        u8[c].convertTo(planes[c], CV_32F);
    if (channels == 4)
        Mat(H, W, CV_32F, blob.ptr<float>(0, 3)).setTo(Scalar::all(1.0));
}

}}} // namespace cv::mlsd::detail
