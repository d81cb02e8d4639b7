// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Evaluation metrics: structural AP (L-CNN's definition) and a pixel-tolerance F-score.

#include "precomp.hpp"
#include "opencv2/mlsd/evaluation.hpp"

#include <numeric>

namespace cv {
namespace mlsd {

namespace {

const float kFrame = 128.f;  // L-CNN rescales every image to 128 x 128 before matching

void checkSizes(const std::vector<Vec4f>& predictions, const std::vector<float>& scores, Size imageSize)
{
    if (predictions.size() != scores.size())
        CV_Error(Error::StsBadArg, "mlsd: evaluation needs one score per prediction (" + std::to_string(predictions.size()) +
                                   " predictions, " + std::to_string(scores.size()) + " scores)");
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, "mlsd: evaluation needs a positive image size");
}

// VOC AP: area under the precision envelope, recall from 0 to 1.
double averagePrecision(const std::vector<double>& recall, const std::vector<double>& precision)
{
    std::vector<double> r(1, 0.0), p(1, 0.0);
    r.insert(r.end(), recall.begin(), recall.end());
    p.insert(p.end(), precision.begin(), precision.end());
    r.push_back(1.0);
    p.push_back(0.0);
    for (size_t i = p.size() - 1; i > 0; i--)
        p[i - 1] = std::max(p[i - 1], p[i]);
    double ap = 0;
    for (size_t i = 0; i + 1 < r.size(); i++)
        if (r[i + 1] != r[i])
            ap += (r[i + 1] - r[i]) * p[i + 1];
    return ap;
}

} // namespace

StructuralAP::StructuralAP(const std::vector<float>& thr) : thresholds(thr), truePos(thr.size())
{
    if (thr.empty())
        CV_Error(Error::StsBadArg, "mlsd: StructuralAP needs at least one threshold");
}

void StructuralAP::add(const std::vector<Vec4f>& predictions, const std::vector<float>& predScores,
                       const std::vector<Vec4f>& groundTruth, Size imageSize)
{
    checkSizes(predictions, predScores, imageSize);
    const float sx = kFrame / imageSize.width, sy = kFrame / imageSize.height;
    auto rescale = [&](const Vec4f& s) { return Vec4f(s[0] * sx, s[1] * sy, s[2] * sx, s[3] * sy); };
    std::vector<Vec4f> gt(groundTruth.size());
    std::transform(groundTruth.begin(), groundTruth.end(), gt.begin(), rescale);

    // Nearest ground-truth segment of each prediction, by the end-point pairing distance.
    std::vector<int> nearest(predictions.size(), -1);
    std::vector<float> dist(predictions.size(), std::numeric_limits<float>::infinity());
    for (size_t i = 0; i < predictions.size(); i++)
    {
        const Vec4f p = rescale(predictions[i]);
        for (size_t j = 0; j < gt.size(); j++)
        {
            const Vec4f& g = gt[j];
            auto sq = [](float a, float b, float c, float d) { return (a - c) * (a - c) + (b - d) * (b - d); };
            const float same = sq(p[0], p[1], g[0], g[1]) + sq(p[2], p[3], g[2], g[3]);
            const float swapped = sq(p[0], p[1], g[2], g[3]) + sq(p[2], p[3], g[0], g[1]);
            const float d = std::min(same, swapped);
            if (d < dist[i]) { dist[i] = d; nearest[i] = int(j); }
        }
    }
    for (size_t t = 0; t < thresholds.size(); t++)
    {
        std::vector<uchar> hit(gt.size(), 0);
        for (size_t i = 0; i < predictions.size(); i++)
        {
            const bool tp = nearest[i] >= 0 && dist[i] < thresholds[t] && !hit[nearest[i]];
            if (tp) hit[nearest[i]] = 1;
            truePos[t].push_back(tp ? 1 : 0);
        }
    }
    scores.insert(scores.end(), predScores.begin(), predScores.end());
    gtCount += (long long)gt.size();
    images++;
}

void StructuralAP::operatingPoint(std::vector<double>& precision, std::vector<double>& recall) const
{
    precision.assign(thresholds.size(), 0.0);
    recall.assign(thresholds.size(), 0.0);
    for (size_t t = 0; t < thresholds.size(); t++)
    {
        const double tp = double(std::accumulate(truePos[t].begin(), truePos[t].end(), 0));
        if (!truePos[t].empty())
            precision[t] = tp / double(truePos[t].size());
        if (gtCount > 0)
            recall[t] = tp / double(gtCount);
    }
}

int countNearDuplicates(const std::vector<Vec4f>& lines, float angleDegrees, float distance, float overlap)
{
    int n = 0;
    for (size_t i = 1; i < lines.size(); i++)
        for (size_t j = 0; j < i; j++)
            if (detail::isNearDuplicate(lines[i], lines[j], angleDegrees, distance, overlap))
            {
                n++;
                break;
            }
    return n;
}

std::vector<double> StructuralAP::compute() const
{
    std::vector<double> result(thresholds.size(), 0.0);
    if (gtCount == 0)
        return result;
    std::vector<size_t> order(scores.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
    for (size_t t = 0; t < thresholds.size(); t++)
    {
        std::vector<double> recall, precision;
        recall.reserve(order.size());
        precision.reserve(order.size());
        double tp = 0, fp = 0;
        for (size_t k : order)
        {
            if (truePos[t][k]) tp++; else fp++;
            recall.push_back(tp / double(gtCount));
            precision.push_back(tp / std::max(tp + fp, 1e-9));
        }
        result[t] = averagePrecision(recall, precision);
    }
    return result;
}

PixelFScore::PixelFScore(const std::vector<float>& thr)
    : thresholds(thr), tpPred(thr.size(), 0.0), nPred(thr.size(), 0.0), tpGt(thr.size(), 0.0)
{
    if (thr.empty())
        CV_Error(Error::StsBadArg, "mlsd: PixelFScore needs at least one threshold");
}

std::vector<float> PixelFScore::defaultThresholds()
{
    std::vector<float> t = {0.f, 0.01f, 0.02f};
    for (int i = 1; i <= 19; i++)
        t.push_back(0.05f * i);
    return t;
}

void PixelFScore::add(const std::vector<Vec4f>& predictions, const std::vector<float>& predScores,
                      const std::vector<Vec4f>& groundTruth, Size imageSize)
{
    checkSizes(predictions, predScores, imageSize);
    if (double(imageSize.area()) > 64e6)
        CV_Error(Error::StsBadArg, "mlsd: PixelFScore image size too large to rasterise");
    auto draw = [&](const Vec4f& s, Mat& m) {
        // Sub-pixel end points, drawn on the pixel grid (coordinates span [0, W] x [0, H]).
        const int shift = 4;
        const float f = float(1 << shift);
        line(m, Point(cvRound((s[0] - 0.5f) * f), cvRound((s[1] - 0.5f) * f)),
             Point(cvRound((s[2] - 0.5f) * f), cvRound((s[3] - 0.5f) * f)), Scalar(255), 1, LINE_8, shift);
    };
    Mat gtMap(imageSize, CV_8U, Scalar(0));
    for (const Vec4f& s : groundTruth) draw(s, gtMap);
    const double tol = 0.01 * std::sqrt(double(imageSize.width) * imageSize.width + double(imageSize.height) * imageSize.height);
    Mat gtDist;  // distance of every pixel to the nearest ground-truth pixel
    distanceTransform(255 - gtMap, gtDist, DIST_L2, DIST_MASK_PRECISE);
    const Mat gtNear = gtDist <= tol;
    nGt += countNonZero(gtMap);

    for (size_t t = 0; t < thresholds.size(); t++)
    {
        Mat pred(imageSize, CV_8U, Scalar(0));
        for (size_t i = 0; i < predictions.size(); i++)
            if (predScores[i] >= thresholds[t]) draw(predictions[i], pred);
        const int np = countNonZero(pred);
        nPred[t] += np;
        if (np == 0)
            continue;
        tpPred[t] += countNonZero(pred & gtNear);
        Mat predDist;
        distanceTransform(255 - pred, predDist, DIST_L2, DIST_MASK_PRECISE);
        tpGt[t] += countNonZero(gtMap & (predDist <= tol));
    }
}

double PixelFScore::compute(float* bestThreshold) const
{
    double best = 0;
    float bestT = thresholds[0];
    for (size_t t = 0; t < thresholds.size(); t++)
    {
        const double p = nPred[t] > 0 ? tpPred[t] / nPred[t] : 0.0, r = nGt > 0 ? tpGt[t] / nGt : 0.0;
        const double f = p + r > 0 ? 2 * p * r / (p + r) : 0.0;
        if (f > best) { best = f; bestT = thresholds[t]; }
    }
    if (bestThreshold) *bestThreshold = bestT;
    return best;
}

}} // namespace cv::mlsd
