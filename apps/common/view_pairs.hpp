// Two views of one image under a known homography, as mlsd_eval --repeatability and the
// line_matching sample make them, and the distance by which both compare segments across them.
//
// The homography of pair k of image i is drawn from cv::RNG seeded by (seed, i, k) alone, so the
// pairs do not depend on the order of the work: each corner of the image moved by up to 20% of
// the side along each axis (perspective), then a rotation of up to 15 degrees and a scale of
// 0.8-1.2 about the centre, then the translation that puts the centre back on the centre. It acts
// on pixel-centre coordinates (cv::warpPerspective's: pixel (0, 0)'s centre is the origin); view 2
// is cv::warpPerspective(view 1, H), same size, bilinear, black outside.

#ifndef MLSD_VIEW_PAIRS_HPP
#define MLSD_VIEW_PAIRS_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace app {

inline cv::Point2d mapPoint(const cv::Matx33d& H, const cv::Point2d& p)
{
    const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
    return cv::Point2d(q[0] / q[2], q[1] / q[2]);
}

//! The homography of pair @p pair of image @p index (above), on pixel-centre coordinates.
inline cv::Matx33d randomHomography(cv::Size size, unsigned seed, int index, int pair)
{
    // One stream per (seed, image, pair); the odd multipliers spread neighbouring indices over the
    // 64-bit state, so that they do not start cv::RNG from neighbouring states.
    const uint64_t state = (uint64_t(seed) << 32 | uint32_t(index)) * 0x9E3779B97F4A7C15ull ^ (uint64_t(pair) + 1) * 0xBF58476D1CE4E5B9ull;
    cv::RNG rng(state ? state : 1);
    const double w = size.width - 1, h = size.height - 1;
    const std::vector<cv::Point2f> corners = {{0, 0}, {float(w), 0}, {float(w), float(h)}, {0, float(h)}};
    std::vector<cv::Point2f> moved;
    for (const cv::Point2f& p : corners)
    {
        const double dx = rng.uniform(-0.2, 0.2) * w, dy = rng.uniform(-0.2, 0.2) * h;
        moved.push_back(p + cv::Point2f(float(dx), float(dy)));
    }
    const cv::Matx33d perspective(cv::getPerspectiveTransform(corners, moved));
    const double angle = rng.uniform(-15.0, 15.0), scale = rng.uniform(0.8, 1.2);
    const cv::Point2d centre(w / 2, h / 2);
    const cv::Matx23d r(cv::getRotationMatrix2D(cv::Point2f(centre), angle, scale));
    const cv::Matx33d H = cv::Matx33d(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), 0, 0, 1) * perspective;
    const cv::Point2d c = mapPoint(H, centre);
    return cv::Matx33d(1, 0, centre.x - c.x, 0, 1, centre.y - c.y, 0, 0, 1) * H;
}

//! The structural distance of segments (p1, p2) and (q1, q2): the mean end-point distance under
//! the better pairing of the end points, a segment having no direction.
inline double structuralDistance(const cv::Point2d& p1, const cv::Point2d& p2, const cv::Point2d& q1, const cv::Point2d& q2)
{
    return std::min(cv::norm(p1 - q1) + cv::norm(p2 - q2), cv::norm(p1 - q2) + cv::norm(p2 - q1)) / 2;
}

//! px inside the outermost pixel centres of each view: the common region's erosion.
const double kCommonRegionMargin = 2.0;

//! Whether segment (p1, p2) of one view lies in the common region of the two views, eroded by
//! kCommonRegionMargin in each: both end points at least that far inside the outermost pixel
//! centres of its own view and, mapped by @p H into the other view (of the same size), of that
//! view too. A segment that either border cuts cannot be repeated: the other border cuts its
//! counterpart elsewhere. @p H acts on the points' coordinates, whose pixel centres lie at
//! +@p pixelCentre (0 for LSD's and cv::warpPerspective's, 0.5 for M-LSD's).
inline bool inCommonRegion(const cv::Point2d& p1, const cv::Point2d& p2, const cv::Matx33d& H, cv::Size size,
                           double pixelCentre)
{
    const double m = kCommonRegionMargin;
    auto inside = [&](const cv::Point2d& p) {
        return p.x - pixelCentre >= m && p.x - pixelCentre <= size.width - 1 - m &&
               p.y - pixelCentre >= m && p.y - pixelCentre <= size.height - 1 - m;
    };
    return inside(p1) && inside(p2) && inside(mapPoint(H, p1)) && inside(mapPoint(H, p2));
}

} // namespace app

#endif
