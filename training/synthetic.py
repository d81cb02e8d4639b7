"""Synthetic scenes with exact line ground truth, so that training runs without a dataset.

Each scene: a smooth random background, a few filled quadrilaterals (their edges are the segments,
as wireframe annotations are) and some free segments, with noise. Ground truth is the list of
visible edges in image pixels.
"""
import math

import cv2
import numpy as np


def scene(rng, size=128, shapes=3, free=3):
    """Returns (BGR uint8 image [size, size, 3], lines [N, 4] float32 in image pixels)."""
    s = size
    ys, xs = np.mgrid[0:s, 0:s].astype(np.float32) / s
    base = rng.uniform(40, 200)
    bg = base + rng.uniform(-40, 40) * xs + rng.uniform(-40, 40) * ys
    img = np.repeat(bg[:, :, None], 3, 2) + rng.uniform(-15, 15, 3)
    img = np.clip(img, 0, 255).astype(np.uint8)
    lines = []
    for _ in range(shapes):
        cx, cy = rng.uniform(0.2, 0.8, 2) * s
        r = rng.uniform(0.12, 0.3) * s
        a0 = rng.uniform(0, 2 * math.pi)
        angles = np.sort(a0 + np.array([0, 1, 2, 3]) * math.pi / 2 + rng.uniform(-0.35, 0.35, 4))
        pts = np.stack([cx + r * np.cos(angles), cy + r * np.sin(angles)], 1)
        colour = tuple(int(c) for c in rng.uniform(0, 255, 3))
        cv2.fillConvexPoly(img, np.round(pts * 16).astype(np.int32), colour, cv2.LINE_AA, 4)
        for i in range(4):
            p, q = pts[i], pts[(i + 1) % 4]
            lines.append([p[0], p[1], q[0], q[1]])
    for _ in range(free):
        p = rng.uniform(0.05, 0.95, 2) * s
        ang = rng.uniform(0, math.pi)
        ln = rng.uniform(0.2, 0.6) * s
        q = np.clip(p + ln * np.array([math.cos(ang), math.sin(ang)]), 1, s - 2)
        colour = tuple(int(c) for c in rng.uniform(0, 255, 3))
        cv2.line(img, tuple(np.round(p * 16).astype(int)), tuple(np.round(q * 16).astype(int)), colour, 2, cv2.LINE_AA, 4)
        lines.append([p[0], p[1], q[0], q[1]])
    img = np.clip(img.astype(np.float32) + rng.normal(0, 4, img.shape), 0, 255).astype(np.uint8)
    lines = np.array(lines, np.float32)
    lines[:, [0, 2]] = np.clip(lines[:, [0, 2]], 0, s - 1)
    lines[:, [1, 3]] = np.clip(lines[:, [1, 3]], 0, s - 1)
    keep = np.hypot(lines[:, 2] - lines[:, 0], lines[:, 3] - lines[:, 1]) > 4
    return img, lines[keep]
