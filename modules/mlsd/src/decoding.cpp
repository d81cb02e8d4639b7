// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Decoding: where a line is born. The official pred_lines() runs sigmoid + 3x3 max-pool NMS
// inside the graph and top-K + thresholds in NumPy; graph/importer_rewrites.cpp cuts the graph
// before the NMS so every layout ends in the raw maps, and the whole decode happens here.

#include "precomp.hpp"

namespace cv {
namespace mlsd {

namespace {

// Liang-Barsky clip of the segment to [0, w] x [0, h]; false when nothing is left. In double:
// end points near FLT_MAX apart would overflow float differences into inf and 0 * inf = NaN.
bool clipSegment(Vec4f& seg, double w, double h)
{
    const double x0 = seg[0], y0 = seg[1], dx = double(seg[2]) - seg[0], dy = double(seg[3]) - seg[1];
    double t0 = 0, t1 = 1;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {x0, w - x0, y0, h - y0};
    for (int i = 0; i < 4; i++)
    {
        if (p[i] == 0)
        {
            if (q[i] < 0)
                return false;  // parallel to this edge and outside it
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
    }
    if (t0 > t1)
        return false;
    auto clamp = [](double v, double hi) { return float(std::min(std::max(v, 0.0), hi)); };
    seg = Vec4f(clamp(x0 + t0 * dx, w), clamp(y0 + t0 * dy, h), clamp(x0 + t1 * dx, w), clamp(y0 + t1 * dy, h));
    return true;
}

// Neighbouring cells of a centre were trained (3x3 TP window) to point at the same end points;
// their predictions, weighted by their centre score, average out part of the regression noise.
// Each neighbour's end points are matched to the centre's (the two ends may come swapped).
Vec4f refineEnd(const Vec4f& m, int x, int y, int w, int h, const float* score,
                const float* dxs, const float* dys, const float* dxe, const float* dye)
{
    double acc[4] = {0, 0, 0, 0}, wsum = 0;
    for (int yy = std::max(y - 1, 0); yy <= std::min(y + 1, h - 1); yy++)
        for (int xx = std::max(x - 1, 0); xx <= std::min(x + 1, w - 1); xx++)
        {
            const int j = yy * w + xx;
            Vec4f n(xx + dxs[j], yy + dys[j], xx + dxe[j], yy + dye[j]);
            const float same = std::hypot(n[0] - m[0], n[1] - m[1]) + std::hypot(n[2] - m[2], n[3] - m[3]);
            const float swapped = std::hypot(n[2] - m[0], n[3] - m[1]) + std::hypot(n[0] - m[2], n[1] - m[3]);
            if (swapped < same)
                n = Vec4f(n[2], n[3], n[0], n[1]);
            // Only neighbours that describe the same segment take part.
            if (std::min(same, swapped) > 4.f)
                continue;
            const double wgt = score[j];
            for (int k = 0; k < 4; k++) acc[k] += wgt * n[k];
            wsum += wgt;
        }
    if (wsum <= 0)
        return m;
    return Vec4f(float(acc[0] / wsum), float(acc[1] / wsum), float(acc[2] / wsum), float(acc[3] / wsum));
}

// True when both end points of @p m lie within @p dist of those of a better segment (either order).
bool isDuplicate(const Vec4f& m, const std::vector<Vec4f>& kept, float dist)
{
    for (const Vec4f& k : kept)
    {
        const float same = std::max(std::hypot(m[0] - k[0], m[1] - k[1]), std::hypot(m[2] - k[2], m[3] - k[3]));
        const float swapped = std::max(std::hypot(m[0] - k[2], m[1] - k[3]), std::hypot(m[2] - k[0], m[3] - k[1]));
        if (std::min(same, swapped) < dist)
            return true;
    }
    return false;
}

// The decoding fields only: decodeSegments never reads the engine's (input size, backend, ...).
void checkDecodeParams(const LineSegmentDetector::Params& p)
{
    if (!(p.scoreThreshold >= 0.f && p.scoreThreshold <= 1.f))
        CV_Error(Error::StsOutOfRange, "mlsd: Params::scoreThreshold must be in [0, 1], got " + std::to_string(p.scoreThreshold));
    if (!(p.lengthThreshold >= 0.f) || std::isinf(p.lengthThreshold))
        CV_Error(Error::StsOutOfRange, "mlsd: Params::lengthThreshold must be finite and >= 0, got " + std::to_string(p.lengthThreshold));
    if (!(p.mergeDistance >= 0.f) || std::isinf(p.mergeDistance))
        CV_Error(Error::StsOutOfRange, "mlsd: Params::mergeDistance must be finite and >= 0, got " + std::to_string(p.mergeDistance));
    if (p.topK < 1 || p.topK > 100000)
        CV_Error(Error::StsOutOfRange, "mlsd: Params::topK must be in [1, 100000], got " + std::to_string(p.topK));
}

} // namespace

namespace detail {
void checkDetectorParams(const LineSegmentDetector::Params& p)
{
    checkDecodeParams(p);
    if (p.inputSize != Size() && (p.inputSize.width < 32 || p.inputSize.height < 32 || p.inputSize.width > 4096 ||
                                  p.inputSize.height > 4096 || p.inputSize.width % 32 || p.inputSize.height % 32))
        CV_Error(Error::StsOutOfRange, "mlsd: Params::inputSize must be empty (the model's) or multiples of 32 in [32, 4096], got " +
                                       std::to_string(p.inputSize.width) + "x" + std::to_string(p.inputSize.height));
}

Mat checkOutputMaps(InputArray _maps, const char* caller)
{
    Mat maps = _maps.getMat();
    if (maps.dims != 4 || maps.size[0] != 1 || maps.size[1] < 12 || maps.type() != CV_32F || maps.size[2] < 1 ||
        maps.size[3] < 1)
        CV_Error(Error::StsBadArg, std::string("mlsd: ") + caller + " expects a 1 x C x h x w CV_32F blob with C >= 12");
    return maps.isContinuous() ? maps : maps.clone();
}

std::vector<Centre> topCentres(const Mat& maps, int topK, std::vector<float>& score)
{
    const int h = maps.size[2], w = maps.size[3], n = h * w;
    const float* logits = maps.ptr<float>(0, kTpCentre);
    // Sigmoid first, then compare: the official NMS tests equality of sigmoid values, and two
    // logits can share one float sigmoid near saturation.
    score.resize(n);
    for (int i = 0; i < n; i++)
        score[i] = 1.f / (1.f + std::exp(-logits[i]));

    // 3x3 max-pool (borders excluded, as MaxPool's padding) and keep the cells equal to it.
    std::vector<Centre> cand;
    cand.reserve(1024);
    for (int y = 0; y < h; y++)
    {
        const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, h - 1);
        for (int x = 0; x < w; x++)
        {
            const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, w - 1);
            const float s = score[y * w + x];
            bool isMax = true;
            for (int yy = y0; yy <= y1 && isMax; yy++)
                for (int xx = x0; xx <= x1; xx++)
                    if (score[yy * w + xx] > s) { isMax = false; break; }
            // The official top-K runs over the suppressed map, where losers are 0 and can never
            // pass "score > threshold"; leaving them out changes nothing.
            if (isMax && s > 0.f && !std::isnan(s))
                cand.push_back(Centre{s, y * w + x});
        }
    }
    auto better = [](const Centre& a, const Centre& b) {
        return a.score > b.score || (a.score == b.score && a.index < b.index);
    };
    const size_t k = std::min(cand.size(), size_t(topK));
    std::partial_sort(cand.begin(), cand.begin() + k, cand.end(), better);
    cand.resize(k);
    return cand;
}

Size networkInputSize(Size modelSize, const LineSegmentDetector::Params& p, Size imageSize)
{
    Size s = p.inputSize == Size() ? modelSize : p.inputSize;
    if (!p.keepAspectRatio || imageSize.width <= 0 || imageSize.height <= 0)
        return s;
    // The longer side keeps its length, the shorter follows the image, in steps of 32 (the
    // encoder's total stride).
    const int side = std::max(s.width, s.height);
    const double r = double(imageSize.width) / imageSize.height;
    const int other = std::max(32, int(std::lround(side * std::min(r, 1.0 / r) / 32.0)) * 32);
    return r >= 1 ? Size(side, other) : Size(other, side);
}
} // namespace detail

void decodeSegments(InputArray _maps, Size inputSize, Size imageSize, const LineSegmentDetector::Params& params,
                    OutputArray _lines, OutputArray _scores)
{
    CV_TRACE_FUNCTION();
    checkDecodeParams(params);
    Mat maps = detail::checkOutputMaps(_maps, "decodeSegments");
    if (inputSize.width <= 0 || inputSize.height <= 0 || imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, "mlsd: decodeSegments needs positive input and image sizes");

    const int h = maps.size[2], w = maps.size[3];
    std::vector<float> score;
    const std::vector<detail::Centre> cand = detail::topCentres(maps, params.topK, score);

    // Map pixels -> network-input pixels -> image pixels, per axis.
    const float mapToInX = float(inputSize.width) / w, mapToInY = float(inputSize.height) / h;
    const float sx = mapToInX * float(imageSize.width) / inputSize.width;
    const float sy = mapToInY * float(imageSize.height) / inputSize.height;
    const float minLenMap = params.lengthThreshold / mapToInX;  // official: in map pixels
    const float* dxs = maps.ptr<float>(0, detail::kTpStartDx);
    const float* dys = maps.ptr<float>(0, detail::kTpStartDy);
    const float* dxe = maps.ptr<float>(0, detail::kTpEndDx);
    const float* dye = maps.ptr<float>(0, detail::kTpEndDy);

    std::vector<Vec4f> lines, kept;  // kept: in map pixels, for duplicate merging
    std::vector<float> scores;
    const float mergeMap = params.mergeDistance / mapToInX;
    for (const detail::Centre& c : cand)
    {
        if (!(c.score > params.scoreThreshold))
            continue;
        const int i = c.index, y = i / w, x = i % w;
        const float ex = dxs[i] - dxe[i], ey = dys[i] - dye[i];
        if (!(std::sqrt(ex * ex + ey * ey) > minLenMap))
            continue;
        Vec4f m(x + dxs[i], y + dys[i], x + dxe[i], y + dye[i]);
        if (params.refineEndpoints)
            m = refineEnd(m, x, y, w, h, score.data(), dxs, dys, dxe, dye);
        if (mergeMap > 0.f && isDuplicate(m, kept, mergeMap))
            continue;
        Vec4f s(m[0] * sx, m[1] * sy, m[2] * sx, m[3] * sy);
        auto finite = [](const Vec4f& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]); };
        // Maps from a broken model (or a fuzzer) can hold NaN and huge values: no such segment leaves.
        if (!finite(s))
            continue;
        if (params.clipToImage && (!clipSegment(s, imageSize.width, imageSize.height) || !finite(s)))
            continue;
        if (mergeMap > 0.f)
            kept.push_back(m);
        lines.push_back(s);
        scores.push_back(c.score);
    }

    if (_lines.needed())
    {
        Mat m(1, int(lines.size()), CV_32FC4, lines.empty() ? nullptr : lines.data());
        if (lines.empty())
            m = Mat(1, 0, CV_32FC4);
        // std::vector<Vec4i> (as cv::LineSegmentDetector accepts) gets rounded coordinates.
        if (_lines.fixedType() && _lines.type() == CV_32SC4)
            m.convertTo(_lines, CV_32S);
        else
            m.copyTo(_lines);
    }
    if (_scores.needed())
    {
        if (scores.empty())
            Mat(1, 0, CV_32F).copyTo(_scores);
        else
            Mat(1, int(scores.size()), CV_32F, scores.data()).copyTo(_scores);
    }
}

}} // namespace cv::mlsd
