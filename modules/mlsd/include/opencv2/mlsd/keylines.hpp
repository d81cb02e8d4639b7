// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_KEYLINES_HPP
#define OPENCV_MLSD_KEYLINES_HPP

// Header-only, and not included by opencv2/mlsd.hpp: the module itself never depends on
// line_descriptor (opencv_contrib); a program that includes this header links opencv_line_descriptor.
#include <opencv2/core.hpp>
#include <opencv2/line_descriptor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace cv {
namespace mlsd {

//! @addtogroup mlsd
//! @{

/** @brief Segments of LineSegmentDetector::detect() as line_descriptor's KeyLines, for
BinaryDescriptor::compute() (LBD descriptors) and BinaryDescriptorMatcher.

Each segment becomes one KeyLine of octave 0 whose fields are what line_descriptor's own
LSDDetector puts there for a segment of the full-resolution image, so that LBD describes ours as it
describes LSD's:
- the end points, in the order of @p lines (the detector's, which orients a segment by its gradient
  as LSD does, so that the LBD bands see the same side of the edge first), moved into LSD's pixel
  convention and kept on the image's pixels: `x - 0.5` and `y - 0.5` (this module puts a pixel's
  centre at +0.5, LSD and the LBD sampling at +0: opencv2/mlsd.hpp, "Coordinates"), then each
  clamped to `[0, W - 1]` x `[0, H - 1]`. The same point in `startPoint*`/`endPoint*` and in
  `sPointInOctave*`/`ePointInOctave*` (octave 0 is the image);
- `angle`: `atan2(end.y - start.y, end.x - start.x)`, radians in (-pi, pi];
- `lineLength`: the end points' distance, px; `pt`: their midpoint;
- `numOfPixels`: the pixels of the 8-connected raster line between the rounded end points
  (cv::LineIterator's count), the length in samples of LBD's support region;
- `size`: `(end.x - start.x) * (end.y - start.y)`, signed, as line_descriptor's detectors fill it;
- `response`: the segment's score where @p scores is given (detectWithScores(); the best first, as
  the list), else `lineLength / max(W, H)`, LSDDetector's;
- `class_id`: the index in @p lines (BinaryDescriptor::compute() indexes its lines by it);
  `octave`: 0.

@param lines segments (x1, y1, x2, y2) in image px as detect() returns them; may be empty.
@param imageSize size of the image they were found in (W x H), not empty.
@param keylines output: one KeyLine per segment, in the order of @p lines (any content is replaced).
@param scores optional: one score per segment (detectWithScores()), or empty.

Throws cv::Exception (StsBadArg) when @p scores is neither empty nor as long as @p lines, or
@p imageSize is empty.
 */
inline void toKeyLines(const std::vector<Vec4f>& lines, Size imageSize, std::vector<line_descriptor::KeyLine>& keylines,
                       const std::vector<float>& scores = std::vector<float>())
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, "toKeyLines: imageSize must not be empty");
    if (!scores.empty() && scores.size() != lines.size())
        CV_Error(Error::StsBadArg, "toKeyLines: scores must be empty or hold one score per segment");
    const float maxX = float(imageSize.width - 1), maxY = float(imageSize.height - 1);
    const float side = float(std::max(imageSize.width, imageSize.height));
    keylines.clear();
    keylines.reserve(lines.size());
    for (size_t i = 0; i < lines.size(); i++)
    {
        const Vec4f& l = lines[i];
        const Point2f s(std::min(std::max(l[0] - 0.5f, 0.f), maxX), std::min(std::max(l[1] - 0.5f, 0.f), maxY));
        const Point2f e(std::min(std::max(l[2] - 0.5f, 0.f), maxX), std::min(std::max(l[3] - 0.5f, 0.f), maxY));
        line_descriptor::KeyLine kl;
        kl.startPointX = kl.sPointInOctaveX = s.x;
        kl.startPointY = kl.sPointInOctaveY = s.y;
        kl.endPointX = kl.ePointInOctaveX = e.x;
        kl.endPointY = kl.ePointInOctaveY = e.y;
        kl.lineLength = float(norm(e - s));
        kl.angle = std::atan2(e.y - s.y, e.x - s.x);
        kl.pt = (s + e) * 0.5f;
        // Both end points lie inside the image, so LineIterator's 8-connected count is this.
        const Point a(cvRound(s.x), cvRound(s.y)), b(cvRound(e.x), cvRound(e.y));
        kl.numOfPixels = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)) + 1;
        kl.size = (e.x - s.x) * (e.y - s.y);
        kl.response = scores.empty() ? kl.lineLength / side : scores[i];
        kl.class_id = int(i);
        kl.octave = 0;
        keylines.push_back(kl);
    }
}

//! @}

} // namespace mlsd
} // namespace cv

#endif
