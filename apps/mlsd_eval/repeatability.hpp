// mlsd_eval --repeatability: how repeatable and how well localised a line detector's segments are
// under a known change of view, the protocol by which SOLD2 (Pautrat et al., CVPR 2021) and
// DeepLSD (Pautrat et al., CVPR 2023) compare line detectors for SLAM. No ground truth is used:
// the reference is the same detector on the other view.
//
//   mlsd_eval --repeatability --images DIR [--gt valid.json] [--limit N] [--pairs K] [--seed S]
//             (--model M.onnx [--preset default|official|eval] [--precision P] | --method lsd|fld)
//             [--min-length L] [--identity] [--threads T]
//
// The pairs. Every .jpg, .jpeg and .png of DIR (by name; with --gt, the images its entries name,
// in its order), at most N. For image i and pair k a homography H is drawn from cv::RNG seeded by
// (S, i, k) alone, so the pairs do not depend on the order of the work: each corner of the image
// moved by up to 20% of the side along each axis (perspective), then a rotation of up to 15
// degrees and a scale of 0.8-1.2 about the centre, then the translation that puts the centre back
// on the centre (apps/common/view_pairs.hpp, which the line_matching sample shares). View 2 is
// cv::warpPerspective(view 1, H), same size, bilinear, black outside.
// Besides, one integer shift per image: view 2 = view 1 moved by (+7, -5) px (cv::warpAffine,
// black outside). That warp resamples nothing, so what changes is only where the content falls on
// the detector's own grids (LSD's 0.8 sub-sampling, M-LSD's resize to S x S, its half-resolution
// output map) and the strip the border takes.
// --identity replaces H by the identity and the shift by (0, 0): a self-check, every figure is
// then exact (Rep 1, Loc 0) for a deterministic detector.
//
// Coordinates. H acts on pixel-centre coordinates (warpPerspective's: pixel (0, 0)'s centre is the
// origin). M-LSD puts a pixel's centre at +0.5 (the image spans [0, W], mlsd.hpp); LSD at +0 (its
// +0.5 moves the 2x2 gradient's sample onto the pixel grid, "the coordinates origin is at the
// center of pixel (0,0)" in the original lsd.c); FLD at +0 (its points are pixel indices). Each
// detector's segments are moved by its own offset around H: with a scale or rotation, the wrong
// offset adds a fraction of a pixel of error that belongs to the benchmark, not to the detector.

// The valid region (the common region of the two views, eroded by 2 px in each). A segment
// counts when both its end points lie at least 2 px inside the outermost pixel centres of its own
// view and, mapped into the other view (by H, or back by H^-1), at least 2 px inside those of the
// other. A segment cut off by either view's border cannot be repeated: the other view's border
// cuts its counterpart elsewhere. (Testing only the other view, as this tool did until
// 2026-12-20, counted a segment that a view's own border cuts, and not its counterpart, which
// the other border cuts: that failed detectors whose segments run to the border, as M-LSD's are
// clipped to it; doc/accuracy.md has both.) The margin also drops the edges the black border
// draws in view 2: mapped back, they lie on view 1's border.
//
// The distances between segments a = (p1, p2) and b = (q1, q2), both in view 1's frame:
//   structural d_s = min((|p1-q1| + |p2-q2|) / 2, (|p1-q2| + |p2-q1|) / 2);
//   orthogonal d_o = mean distance of a's end points to the infinite line of b + the same of b's
//     to a's line (twice the mean offset), only where the shorter projected on the longer's line
//     overlaps it over >= 50% of the shorter's length; infinite otherwise. d_o ignores where a
//     segment ends, so it separates localisation across the line from the end points' drift.
//
// The figures, each over all pairs (sums of counts, then one ratio; not a mean of per-pair ratios):
//   Rep-t: the fraction of the valid segments whose nearest valid segment of the other view is
//     within t px (d_s; Rep-5-orth: d_o), view 1 -> view 2 and view 2 -> view 1, the two fractions
//     averaged. t = 3 and 5.
//   Loc-5: the mean of those nearest distances that are <= 5 px, both directions pooled (d_s and d_o).
//   lines/image: the mean number of valid segments of view 1 per pair.
//   shift-Rep-5: Rep-5 (d_s) over the integer shifts; shift-Rep-5-orth: the same by d_o (those
//     without a counterpart along their line at all are 1 - it; the rest were cut elsewhere).
// --min-length L drops segments shorter than L image px from every detector's output, before all
// of the above (each view's segments measured in that view).
//
// Stdout is one line:
//   repeatability: pairs <n> lines/image <v> Rep-3 <v> Rep-5 <v> Loc-5-struct <v> Loc-5-orth <v> Rep-5-orth <v> shift-Rep-5 <v> shift-Rep-5-orth <v>
// (ratios 3 decimals, px 2, lines/image 1; "nan" where nothing was counted). Progress on stderr.

#ifndef MLSD_EVAL_REPEATABILITY_HPP
#define MLSD_EVAL_REPEATABILITY_HPP

#include "command_line.hpp"

namespace repeatability {

//! The flags of the mode, in cv::CommandLineParser's key form, for mlsd_eval's key list.
extern const char* const kKeys;

//! Runs the mode on mlsd_eval's command line (--repeatability given); the exit status. Bad input
//! ends the program with a one-line message.
int run(const app::CommandLine& cl);

//! Ends the program with a one-line message when a flag of the mode is given without --repeatability.
void refuseOutsideMode(const app::CommandLine& cl);

} // namespace repeatability

#endif
