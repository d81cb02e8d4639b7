"""Training targets of M-LSD: TP maps, SoL augmentation, junction and line maps.

Map layout (16 channels, as the released models; 7..11 are what inference reads, the rest read off
the released model's maps):
    0 SoL centre   1 line (binary, rasterised segments)   2 junction (Gaussian at end points)
    3..6 SoL displacements                   7 TP centre   8..11 TP displacements
    12 TP length   13 TP degree              14 SoL length  15 SoL degree

Coordinates are output-map pixels (half the input), cell (x, y) at coordinate (x, y), as the
official decode: end point = cell + displacement. A segment's start is its left end (the lower one
when vertical), as the released models predict it (their start displacement x averages -12 map px
against our targets' -12 with this order, correlation 0.86; 0.12 with the annotation's order);
length and degree maps are targets of a sigmoid (losses.py), as the released maps read.
"""
import math

import cv2
import numpy as np

SOL_CENTRE, LINE, JUNCTION, SOL_DISP, TP_CENTRE, TP_DISP = 0, 1, 2, slice(3, 7), 7, slice(8, 12)
TP_LENGTH, TP_DEGREE, SOL_LENGTH, SOL_DEGREE = 12, 13, 14, 15


def sol_split(line, input_size, map_scale=0.5, mu_ratio=0.125):
    """SoL augmentation: a segment (map px) split into k overlapping subparts.

    k = round(r(l) / (mu / 2)) - 1 with r(l) the segment's length and mu = 0.125 * input size, both
    in input pixels. The segment is cut into k + 1 equal intervals by k internally dividing points
    l_1..l_k (l_0 = start, l_{k+1} = end), and subpart i runs from l_{i-1} to l_{i+1}: each spans
    two intervals and overlaps its neighbour by one. No split (the segment itself) when k <= 1.
    mu_ratio is the paper's 0.125; other values exist for fine-tuning (see training/README.md).
    """
    x1, y1, x2, y2 = map(float, line)
    length_in = math.hypot(x2 - x1, y2 - y1) / map_scale
    mu = mu_ratio * input_size
    k = int(math.floor(length_in / (mu / 2.0) + 0.5)) - 1  # round half up (Python's round() is half-even)
    if k <= 1:
        return [(x1, y1, x2, y2)]
    pts = [(x1 + (x2 - x1) * i / (k + 1), y1 + (y2 - y1) * i / (k + 1)) for i in range(k + 2)]
    return [(pts[i - 1][0], pts[i - 1][1], pts[i + 1][0], pts[i + 1][1]) for i in range(1, k + 1)]


def canonical(line):
    """(x1, y1, x2, y2) with the left end first (the upper one, smaller y, when vertical)."""
    x1, y1, x2, y2 = line
    return (x2, y2, x1, y1) if (x1, y1) > (x2, y2) else (x1, y1, x2, y2)


def _gaussian(shape, cx, cy, sigma):
    h, w = shape
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
    return np.exp(-((xs - cx) ** 2 + (ys - cy) ** 2) / (2 * sigma * sigma))


def _tp_maps(lines, shape, centre, disp, length, degree, mask, sigma):
    """Centre heat map (max of Gaussians at midpoints), and on the 3x3 window around each midpoint
    cell: displacements to both ends, length / map diagonal, degree / (2 pi) + 0.5."""
    h, w = shape
    diag = math.hypot(h, w)
    for line in lines:
        x1, y1, x2, y2 = canonical(line)
        cx, cy = (x1 + x2) / 2.0, (y1 + y2) / 2.0
        np.maximum(centre, _gaussian(shape, cx, cy, sigma), out=centre)
        ix, iy = int(round(cx)), int(round(cy))
        ang = math.atan2(y2 - y1, x2 - x1) / (2 * math.pi) + 0.5
        for yy in range(iy - 1, iy + 2):
            for xx in range(ix - 1, ix + 2):
                if 0 <= xx < w and 0 <= yy < h:
                    disp[:, yy, xx] = (x1 - xx, y1 - yy, x2 - xx, y2 - yy)
                    length[yy, xx] = math.hypot(x2 - x1, y2 - y1) / diag
                    degree[yy, xx] = ang
                    mask[yy, xx] = 1.0


def make_targets(lines, map_size, input_size, sol=True, sigma=1.0, mu_ratio=0.125):
    """lines: [N, 4] in map pixels. Returns (maps [16, h, w] float32, masks dict) where masks holds
    the cells on which displacement, length and degree are supervised ("tp", "sol")."""
    h, w = map_size
    t = np.zeros((16, h, w), np.float32)
    tp_mask = np.zeros((h, w), np.float32)
    sol_mask = np.zeros((h, w), np.float32)
    lines = [tuple(map(float, l)) for l in lines if math.hypot(l[2] - l[0], l[3] - l[1]) > 1e-6]
    _tp_maps(lines, (h, w), t[TP_CENTRE], t[TP_DISP], t[TP_LENGTH], t[TP_DEGREE], tp_mask, sigma)
    if sol:
        parts = [p for l in lines for p in sol_split(l, input_size, mu_ratio=mu_ratio)]
        _tp_maps(parts, (h, w), t[SOL_CENTRE], t[SOL_DISP], t[SOL_LENGTH], t[SOL_DEGREE], sol_mask, sigma)
    line_map = np.zeros((h, w), np.uint8)
    for x1, y1, x2, y2 in lines:
        np.maximum(t[JUNCTION], _gaussian((h, w), x1, y1, sigma), out=t[JUNCTION])
        np.maximum(t[JUNCTION], _gaussian((h, w), x2, y2, sigma), out=t[JUNCTION])
        cv2.line(line_map, (int(round(x1)), int(round(y1))), (int(round(x2)), int(round(y2))), 1, 1)
    t[LINE] = line_map
    return t, {"tp": tp_mask, "sol": sol_mask}
