// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Pre-processing, as the official pred_lines(): BGR -> RGB, cv::resize to the network input
// with INTER_AREA (on 8-bit data, so rounding matches), a fourth channel of ones, floats 0..255.
// The network itself scales by 1/127.5 and subtracts 1. The blob is written NCHW, the layout
// the normalised graph takes (graph/importer_rewrites.cpp), so no transpose is needed.
// The resize works on each channel alone, so the colour order is swapped after it, on the small
// image, with the same result; a photograph shrunk by fractional factors goes through
// area_resize.cpp, which writes the planes itself.

#include "precomp.hpp"

namespace cv {
namespace mlsd {
namespace detail {

Size networkInputSize(Size modelSize, const LineSegmentDetector::Params& p, Size imageSize)
{
    Size s = p.inputSize == Size() ? modelSize : p.inputSize;
    if (!p.keepAspectRatio || imageSize.width <= 0 || imageSize.height <= 0)
        return s;
    // The longer side keeps its length, the shorter follows the image, in steps of 32 (the
    // encoder's total stride).
    const int side = std::max(s.width, s.height);
    const double r = double(imageSize.width) / imageSize.height;
    const int shorter = std::max(32, int(std::lround(side * std::min(r, 1.0 / r) / 32.0)) * 32);
    return r >= 1 ? Size(side, shorter) : Size(shorter, side);
}

void makeInputBlob(InputArray _image, Size inputSize, int channels, Mat& blob)
{
    CV_TRACE_FUNCTION();
    if (_image.empty())
        CV_Error(Error::StsBadArg, "mlsd: the input image is empty");
    const int depth = _image.depth(), cn = _image.channels();
    if (_image.dims() > 2 || (cn != 1 && cn != 3 && cn != 4) ||
        (depth != CV_8U && depth != CV_16U && depth != CV_32F && depth != CV_64F))
        CV_Error(Error::StsBadArg, "mlsd: unsupported image type " + typeToString(_image.type()) +
                                   " (or more than 2 dimensions); expected 1 (gray), 3 (BGR) or 4 (BGRA) channels "
                                   "of 8U, 16U, 32F or 64F");
    CV_Assert(channels == 3 || channels == 4);

    Mat image = _image.getMat();
    // The network was trained on 8-bit images: other depths are brought to 8 bits first, so that
    // every type goes through the same (official) resize. 16U spans 0..65535, floats 0..1.
    if (depth != CV_8U)
    {
        if (depth != CV_16U && !checkRange(image))
            CV_Error(Error::StsBadArg, "mlsd: the input image holds NaN or infinite values");
        Mat u8;
        image.convertTo(u8, CV_8U, depth == CV_16U ? 1.0 / 257.0 : 255.0);
        image = u8;
    }

    const int H = inputSize.height, W = inputSize.width;
    blob.create(4, std::vector<int>{1, channels, H, W}.data(), CV_32F);
    float* const planes[3] = {blob.ptr<float>(0, 0), blob.ptr<float>(0, 1), blob.ptr<float>(0, 2)};
    if (!areaResizeToPlanes(image, inputSize, planes))
    {
        Mat resized;
        resize(image, resized, inputSize, 0, 0, INTER_AREA);
        // Gray is replicated, BGRA loses its alpha: each gives what its BGR equivalent gives.
        std::vector<Mat> u8;
        split(resized, u8);
        for (int c = 0; c < 3; c++)
            u8[resized.channels() == 1 ? 0 : 2 - c].convertTo(Mat(H, W, CV_32F, planes[c]), CV_32F);
    }
    if (channels == 4)
        Mat(H, W, CV_32F, blob.ptr<float>(0, 3)).setTo(Scalar::all(1.0));
}

void makeInputBlobOfficialOrder(const Mat& image8u, Size inputSize, int channels, Mat& blob)
{
    CV_Assert(image8u.depth() == CV_8U && (channels == 3 || channels == 4));
    static const int codes[] = {-1, COLOR_GRAY2RGB, -1, COLOR_BGR2RGB, COLOR_BGRA2RGB};
    Mat rgb, resized;
    cvtColor(image8u, rgb, codes[image8u.channels()]);
    resize(rgb, resized, inputSize, 0, 0, INTER_AREA);
    blob.create(4, std::vector<int>{1, channels, inputSize.height, inputSize.width}.data(), CV_32F);
    std::vector<Mat> u8;
    split(resized, u8);
    for (int c = 0; c < 3; c++)
        u8[c].convertTo(Mat(inputSize, CV_32F, blob.ptr<float>(0, c)), CV_32F);
    if (channels == 4)
        Mat(inputSize, CV_32F, blob.ptr<float>(0, 3)).setTo(Scalar::all(1.0));
}

}}} // namespace cv::mlsd::detail
