// libFuzzer target: cv::mlsd::decodeSegments and decodeSquares on arbitrary maps (NaN,
// infinities, huge values) and settings, with an image to validate against where the sizes allow. Segments must be finite, within the image when clipping
// is on, best first; squares have four corners and a score each.

#include "opencv2/mlsd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {
template <typename T> T take(const uint8_t*& p, size_t& n)
{
    T v{};
    if (n >= sizeof(T)) { std::memcpy(&v, p, sizeof(T)); p += sizeof(T); n -= sizeof(T); }
    return v;
}
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const uint8_t* p = data;
    size_t n = size;
    const int h = 1 + take<uint8_t>(p, n) % 48, w = 1 + take<uint8_t>(p, n) % 48;
    const int c = 12 + take<uint8_t>(p, n) % 5;
    cv::mlsd::LineSegmentDetector::Params params;
    params.scoreThreshold = take<float>(p, n);
    params.lengthThreshold = take<float>(p, n);
    params.topK = int(take<int16_t>(p, n));
    const uint8_t flags = take<uint8_t>(p, n);
    params.clipToImage = flags & 1;
    params.refineEndpoints = (flags & 2) != 0;
    params.mergeDistance = (flags & 4) ? float(take<uint8_t>(p, n)) : 0.f;
    params.validateSegments = (flags & 8) != 0;
    params.fitToImage = (flags & 16) != 0;
    const uint8_t angles = take<uint8_t>(p, n);
    params.validationAngle = 0.5f + float(angles % 90);
    params.mergeAngle = float(angles / 3 % 91);
    params.nfaThreshold = float(int8_t(take<uint8_t>(p, n)));
    const uint8_t pattern = take<uint8_t>(p, n);
    const cv::Size input(int(take<uint16_t>(p, n) % 2048) - 8, int(take<uint16_t>(p, n) % 2048) - 8);
    const cv::Size image(int(take<uint16_t>(p, n)) - 8, int(take<uint16_t>(p, n)) - 8);

    cv::Mat maps(std::vector<int>{1, c, h, w}, CV_32F, cv::Scalar(0));
    float* m = maps.ptr<float>();
    for (size_t i = 0; i < maps.total() && n >= sizeof(float); i++)
        m[i] = take<float>(p, n);

    std::vector<cv::Vec4f> lines;
    std::vector<float> scores;
    try
    {
        // An image to validate against: a bright line on a ramp, drawn from one byte.
        cv::Mat gray;
        if (image.width >= 1 && image.height >= 1 && image.width <= 600 && image.height <= 600 && (flags & 8))
        {
            gray.create(image, CV_8UC1);
            for (int y = 0; y < gray.rows; y++)
                for (int x = 0; x < gray.cols; x++)
                    gray.at<uchar>(y, x) = uchar((x * (pattern & 7) + y * (pattern >> 5) + (std::abs(x - y - pattern) < 2 ? 200 : 0)) & 255);
        }
        cv::mlsd::decodeSegments(maps, input, image, params, lines, scores, gray);
    }
    catch (const cv::Exception&)
    {
        return 0;
    }
    if (lines.size() != scores.size() || int(lines.size()) > params.topK)
        std::abort();
    cv::mlsd::SquareParams sp;
    sp.scoreThreshold = std::min(std::max(params.scoreThreshold, 0.f), 1.f);
    sp.topK = std::max(1, std::min(params.topK, 1000));
    sp.outsideRatio = float(flags >> 4) / 8.f;
    sp.insideRatio = float(flags & 15) / 8.f;
    std::vector<std::vector<cv::Point>> squares;
    std::vector<float> squareScores;
    try
    {
        cv::mlsd::decodeSquares(maps, input, image, sp, squares, squareScores);
    }
    catch (const cv::Exception&)
    {
        std::abort();  // the sizes were accepted by decodeSegments, the parameters are in range
    }
    if (squares.size() != squareScores.size())
        std::abort();
    for (const std::vector<cv::Point>& q : squares)
        if (q.size() != 4)
            std::abort();
    for (size_t i = 0; i < lines.size(); i++)
    {
        for (int k = 0; k < 4; k++)
        {
            if (!std::isfinite(lines[i][k]))
                std::abort();
            if (params.clipToImage && (lines[i][k] < 0.f || lines[i][k] > float(k % 2 ? image.height : image.width)))
                std::abort();
        }
        if (!(scores[i] > params.scoreThreshold) || (i && scores[i] > scores[i - 1]))
            std::abort();
    }
    return 0;
}
