// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Line maps: segments -> the conditioning image of ControlNet's "mlsd" models, drawn and sized as
// its annotator (lllyasviel/ControlNet annotator/mlsd and annotator/util.py resize_image) does.

#include "precomp.hpp"

namespace cv {
namespace mlsd {

void drawLineMap(Size size, InputArray _lines, OutputArray _map, int thickness)
{
    CV_TRACE_FUNCTION();
    if (size.width <= 0 || size.height <= 0)
        CV_Error(Error::StsBadArg, "mlsd: drawLineMap needs a positive size, got " + std::to_string(size.width) + "x" +
                                   std::to_string(size.height));
    if (thickness < 1 || thickness > 255)
        CV_Error(Error::StsOutOfRange, "mlsd: drawLineMap thickness must be in [1, 255], got " + std::to_string(thickness));
    Mat lines;
    if (!_lines.empty())
    {
        Mat in = _lines.getMat();
        if (in.depth() != CV_32F && in.depth() != CV_32S)
            CV_Error(Error::StsBadArg, "mlsd: drawLineMap expects CV_32F or CV_32S segments (x1, y1, x2, y2)");
        if (in.total() * in.channels() % 4 != 0)
            CV_Error(Error::StsBadArg, "mlsd: drawLineMap expects 4 values per segment");
        in.reshape(1, int(in.total() * in.channels() / 4)).convertTo(lines, CV_64F);
    }
    _map.create(size, CV_8UC1);
    Mat map = _map.getMat();
    map.setTo(Scalar::all(0));
    for (int k = 0; k < lines.rows; k++)
    {
        const double* v = lines.ptr<double>(k);
        // Python's int(): truncation toward zero. Non-finite or absurd values (a broken model)
        // draw nothing rather than wrap around.
        bool ok = true;
        for (int c = 0; c < 4; c++)
            ok &= std::abs(v[c]) < 1e9;
        if (!ok)
            continue;
        line(map, Point(int(v[0]), int(v[1])), Point(int(v[2]), int(v[3])), Scalar::all(255), thickness, LINE_8);
    }
}

Size controlNetInputSize(Size imageSize, int resolution)
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, "mlsd: controlNetInputSize needs a positive image size");
    if (resolution < 64 || resolution > 4096)
        CV_Error(Error::StsOutOfRange, "mlsd: controlNetInputSize resolution must be in [64, 4096], got " + std::to_string(resolution));
    const double k = double(resolution) / std::min(imageSize.width, imageSize.height);
    // np.round: halves to even, as nearbyint in the default rounding mode.
    auto side = [k](int v) { return std::max(64, int(std::nearbyint(v * k / 64.0)) * 64); };
    return Size(side(imageSize.width), side(imageSize.height));
}

}} // namespace cv::mlsd
