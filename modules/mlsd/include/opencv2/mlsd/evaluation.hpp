// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_EVALUATION_HPP
#define OPENCV_MLSD_EVALUATION_HPP

#include <opencv2/core.hpp>
#include <vector>

namespace cv {
namespace mlsd {

//! @addtogroup mlsd
//! @{

/** @brief Structural average precision (sAP) of line segments, as L-CNN (Zhou et al., ICCV 2019) defines it.

Add one image at a time, then compute(). For every image, predictions and ground truth are
rescaled to a 128 x 128 frame (x by 128 / width, y by 128 / height). The distance of a prediction
to a ground-truth segment is the smaller, over the two ways of pairing their end points, of the sum
of the two squared end-point distances. Predictions are taken in the order given (best first): one
is a true positive when its nearest ground-truth segment is closer than the threshold and not yet
matched by an earlier prediction; otherwise, including a second hit on a matched segment, a false
positive. Over the whole set, predictions are ranked by score (ties keep the order they were added
in), precision/recall are accumulated (recall over the total number of ground-truth segments) and
AP is the area under the VOC-style precision envelope (precision made monotone from the right).
*/
class CV_EXPORTS StructuralAP
{
public:
    /** @param thresholds squared-distance thresholds in the 128 x 128 frame (sAP^5, ^10, ^15 by default). */
    explicit StructuralAP(const std::vector<float>& thresholds = std::vector<float>{5.f, 10.f, 15.f});

    /** @brief Adds one image.
    @param predictions segments `(x1, y1, x2, y2)` in image pixels, in the order they are to be
           matched (best first).
    @param scores one score per prediction (higher is better), used to rank over the whole set.
    @param groundTruth ground-truth segments in image pixels.
    @param imageSize the image's size (sets the rescaling to 128 x 128).
    */
    void add(const std::vector<Vec4f>& predictions, const std::vector<float>& scores,
                     const std::vector<Vec4f>& groundTruth, Size imageSize);

    /** @brief The structural AP over all images added.
    @return AP for each threshold, in [0, 1] (0 when there is no ground truth). */
    std::vector<double> compute() const;

    /** @brief Precision and recall of all the predictions added, as they are (no score sweep):
    the operating point a detector's thresholds give.
    @param precision true positives over predictions, for each threshold, in [0, 1].
    @param recall true positives over ground-truth segments, for each threshold, in [0, 1]. */
    void operatingPoint(std::vector<double>& precision, std::vector<double>& recall) const;

    /** @brief How many images were added.
    @return the number of add() calls. */
    int imageCount() const { return images; }

private:
    std::vector<float> thresholds;
    std::vector<float> scores;                 //!< one per prediction added
    std::vector<std::vector<uchar> > truePos;  //!< [threshold][prediction]
    long long gtCount = 0;
    int images = 0;
};

/** @brief Pixel-tolerance F-score of rasterised segments ("F^H-tol").

A simplification of the heatmap F-score F^H of the wireframe literature, named apart so it is not
taken for it: both rasterise prediction and ground truth into maps of the image's size (1 px wide
lines), sweep a score threshold and report the best F-score; but F^H matches pixels one-to-one
(BSDS `correspondPixels`), while here a predicted pixel counts as correct when a ground-truth pixel
lies within the tolerance, and a ground-truth pixel as recalled when a predicted pixel does (so
several predicted pixels may share one ground-truth pixel, and the figure is a little higher than
F^H would be). Tolerance: 1% of the image diagonal.
*/
class CV_EXPORTS PixelFScore
{
public:
    /** @param scoreThresholds the thresholds swept (predictions with score >= t are drawn). */
    explicit PixelFScore(const std::vector<float>& scoreThresholds = defaultThresholds());

    /** @brief Adds one image.
    @param predictions predicted segments in image pixels.
    @param scores one score per prediction, in [0, 1].
    @param groundTruth ground-truth segments in image pixels.
    @param imageSize the image's size (the raster size). */
    void add(const std::vector<Vec4f>& predictions, const std::vector<float>& scores,
                     const std::vector<Vec4f>& groundTruth, Size imageSize);

    /** @brief The best F-score over the thresholds.
    @param bestThreshold if not null, receives the threshold that gave it.
    @return the F-score in [0, 1]. */
    double compute(float* bestThreshold = nullptr) const;

    /** @brief The default thresholds swept.
    @return 0, 0.01, 0.02, 0.05, 0.10, ..., 0.95 (scores are expected in [0, 1]). */
    static std::vector<float> defaultThresholds();

private:
    std::vector<float> thresholds;
    std::vector<double> tpPred, nPred, tpGt;  //!< per threshold
    double nGt = 0;
};

/** @brief How many segments lie along a better one (near duplicates): the rate that
LineSegmentDetector::Params' merging stage brings down.

A segment counts when an earlier one in @p lines (best first) has a direction within
@p angleDegrees of its own, both of its end points lie within @p distance of that one's line, and
their extents along that line overlap by at least @p overlap of the shorter one's length.
@param lines segments, best first, in one coordinate frame (image pixels, say).
@param angleDegrees direction tolerance, degrees.
@param distance end-point distance tolerance, in the units of @p lines.
@param overlap smallest overlap, as a fraction of the shorter segment's length.
@return the number of segments of @p lines that are near duplicates of an earlier one.
*/
CV_EXPORTS int countNearDuplicates(const std::vector<Vec4f>& lines, float angleDegrees = 3.f, float distance = 2.f,
                                   float overlap = 0.5f);

//! @}

}} // namespace cv::mlsd

#endif
