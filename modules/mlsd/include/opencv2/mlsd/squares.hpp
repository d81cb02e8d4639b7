// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_SQUARES_HPP
#define OPENCV_MLSD_SQUARES_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace mlsd {

//! @addtogroup mlsd
//! @{

/** @brief Settings of the squares mode ("squares"), the official pipeline's `pred_squares`.

The squares mode is a heuristic of the official M-LSD release (navervision/mlsd `utils.py`, the
"squares" of its demo), not part of the paper: its authors tuned the weights below on their own
photos of documents and screens. It runs on the output map's grid (256 x 256 for the 512 models):
1. centres as in the line mode, kept when their score is > #scoreThreshold and their segment is
   longer than 20 output-map px (fixed, as the official function);
2. segments merged in a Hough space (distance to the map's origin quantised by 1 px, angle by 2
   degrees; 5 x 5 max suppression; each surviving cell becomes the bounding box diagonal of the
   segments of its 5 x 5 neighbourhood);
3. intersections of every pair of merged lines (truncated to integers), kept as corner candidates
   when the lines meet at 60..120 degrees and the intersection lies near their ends (#outsideRatio,
   #insideRatio), then classed by the directions of the two lines as a top-left (0), top-right (1),
   bottom-right (2) or bottom-left (3) corner;
4. every chain 0-1-2-3 of corners that consecutive corners share a line with is a square,
   scored `wOverlap * overlap + wDegree * degree + wArea * area - wCenter * centre + wLength * length`:
   how much of its sides the lines cover (normalised by the best), how equal its opposite angles and
   its opposite sides are, its area over the map's, and a centre term that is, as in the official
   code, the same for every square of an image (it shifts the scores, never the ranking).
*/
struct CV_EXPORTS_W_SIMPLE SquareParams
{
    //! The official defaults (`pred_squares`' `params`), each square listed once (#distinctSquares).
    CV_WRAP SquareParams();

    /** Centre score threshold (official `score`, 0.06): lower than the line mode's 0.10, since a
        square needs every side. Range [0, 1]. */
    CV_PROP_RW float scoreThreshold;
    /** How many centres, best first, are considered (the official graph's 200). Range [1, 100000]. */
    CV_PROP_RW int topK;
    /** An intersection beyond a line's end is kept when it lies within this fraction of the line's
        length of that end (official `outside_ratio`, 0.28). Range [0, inf). */
    CV_PROP_RW float outsideRatio;
    /** An intersection inside a line is kept when it lies within this fraction of the line's
        length of its nearer end (official `inside_ratio`, 0.45). Range [0, inf). */
    CV_PROP_RW float insideRatio;
    /** Weight of the line-coverage term (official `w_overlap`, 0). */
    CV_PROP_RW float wOverlap;
    /** Weight of the opposite-angle term (official `w_degree`, 1.95). */
    CV_PROP_RW float wDegree;
    /** Weight of the opposite-side-length term (official `w_length`, 0). */
    CV_PROP_RW float wLength;
    /** Weight of the area term, area over the map's area (official `w_area`, 1.86). */
    CV_PROP_RW float wArea;
    /** Weight of the centre term (official `w_center`, 0.14). */
    CV_PROP_RW float wCenter;
    /** List each quadrilateral once (default true): the official list repeats a square once per
        chain of corner candidates that gives the same four corners (corners found on several
        pairs of lines), so that its first entries are often one square. A repeat is a later
        entry whose four returned corners equal an earlier one's; the first, best-scored, stays.
        official() switches it off. */
    CV_PROP_RW bool distinctSquares;

    /** @brief The official `pred_squares` output exactly, repeats included.
        @return the defaults with #distinctSquares false. */
    static SquareParams official();

    /** @brief Reads the fields present in @p fn (names as the members); absent ones keep their value.
        @param fn a map node; an empty node changes nothing. */
    void read(const FileNode& fn);
    /** @brief Writes all fields, under the members' names.
        @param fs storage open for writing, positioned inside a map. */
    void write(FileStorage& fs) const;
};

/** @brief The squares mode on M-LSD output maps: the official `pred_squares` after its network.

LineSegmentDetector::detectSquares() is this after the network; use this one with maps from
another runtime. The arithmetic follows the official function where it changes the result:
intersections and the returned corners are truncated toward zero to integers, ties between equal
Hough counts go to the lower cell, equal scores keep the official order (the later candidate
first). For safety on hostile maps at most 100000 squares are scored (the official code
has no bound; the shared photos give at most ~24000).

@param maps `1 x C x h x w` CV_32F blob, C >= 12, channel order as the official models.
@param inputSize the network's input size S (width, height); map pixels are S / w input pixels.
@param imageSize size of the image the results are reported for.
@param params thresholds and weights.
@param squares the squares, best first, each 4 corners `CV_32SC2` in image pixels in the
       official order top-left, top-right, bottom-right, bottom-left (e.g.
       `std::vector<std::vector<Point>>`, ready for cv::polylines).
@param scores `1xN CV_32F`, each square's score (higher is better; may be negative).
@param lines `1xM CV_32FC4`, the merged lines the corners come from, in image pixels.
@param corners `1xK CV_32SC2`, every corner candidate (steps 3 above), in image pixels.
*/
CV_EXPORTS_W void decodeSquares(InputArray maps, Size inputSize, Size imageSize, const SquareParams& params,
                                OutputArrayOfArrays squares, OutputArray scores = noArray(),
                                OutputArray lines = noArray(), OutputArray corners = noArray());

//! @}

}} // namespace cv::mlsd

#endif
