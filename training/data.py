"""Data for training: the Wireframe dataset (L-CNN's JSON form), synthetic scenes, augmentations.

Every source yields (BGR uint8 image [S, S, 3], lines [N, 4] float32 in those S x S pixels): the
image already resized to the network's input, as the official pipeline feeds it (plain resize to
a square, INTER_AREA). Targets are made from that by `batch()`.

L-CNN's Wireframe JSON (`train.json`, `valid.json`) is a list of
    {"filename": "00031546.png", "height": 512, "width": 512, "lines": [[x1, y1, x2, y2], ...]}
with coordinates in the original image's pixels; images live in one folder beside it (`images/`
by default). The same format serves a user's own data: write one such file for your images.
"""
import json
import math
import os

import cv2
import numpy as np
import torch

from .decode import preprocess
from .synthetic import scene
from .targets import make_targets

# Defaults of the augmentations (each one is off when its figure is 0): as the M-LSD paper lists
# them (flips, shear, rotation, scaling), with the ranges of the official repository's ports.
AUGMENT = dict(hflip=0.5, vflip=0.5, rotate_deg=10.0, scale=(0.8, 1.2), shear=0.1, min_length=4.0)


def load_wireframe(json_path, image_dir=None):
    """Reads an L-CNN JSON file; returns a list of dicts with "path", "height", "width" and "lines"
    ([N, 4] float32, original pixels). Raises ValueError naming the first bad record."""
    with open(json_path) as f:
        records = json.load(f)
    if not isinstance(records, list):
        raise ValueError("%s: expected a list of records" % json_path)
    image_dir = image_dir or os.path.join(os.path.dirname(os.path.abspath(json_path)), "images")
    out = []
    for i, r in enumerate(records):
        try:
            lines = np.asarray(r["lines"], np.float32).reshape(-1, 4)
            out.append(dict(path=os.path.join(image_dir, r["filename"]), height=int(r["height"]),
                            width=int(r["width"]), lines=lines))
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError("%s: record %d: %s (needs filename, height, width, lines [[x1, y1, x2, y2], ...])"
                             % (json_path, i, e))
    return out


def clip_lines(lines, width, height):
    """Clips segments to the rectangle [0, width - 1] x [0, height - 1] (Liang-Barsky); segments
    wholly outside are dropped. Returns [M, 4] float32."""
    out = []
    xmax, ymax = width - 1.0, height - 1.0
    for x1, y1, x2, y2 in np.asarray(lines, np.float64).reshape(-1, 4):
        dx, dy = x2 - x1, y2 - y1
        t0, t1 = 0.0, 1.0
        ok = True
        for p, q in ((-dx, x1), (dx, xmax - x1), (-dy, y1), (dy, ymax - y1)):
            if p == 0:
                if q < 0:
                    ok = False
                    break
                continue
            t = q / p
            if p < 0:
                t0 = max(t0, t)
            else:
                t1 = min(t1, t)
            if t0 > t1:
                ok = False
                break
        if ok:
            out.append([x1 + t0 * dx, y1 + t0 * dy, x1 + t1 * dx, y1 + t1 * dy])
    return np.array(out, np.float32).reshape(-1, 4)


def augment(img, lines, rng, cfg=AUGMENT):
    """Random flips, then one affine warp (rotation, scaling, shear about the image centre). The
    lines move with the image; what leaves it is clipped, and what is left shorter than
    cfg["min_length"] pixels is dropped. Returns (image, lines) of the input's size."""
    h, w = img.shape[:2]
    lines = np.asarray(lines, np.float32).reshape(-1, 4).copy()
    if rng.random() < cfg.get("hflip", 0):
        img = img[:, ::-1]
        lines[:, [0, 2]] = (w - 1) - lines[:, [0, 2]]
    if rng.random() < cfg.get("vflip", 0):
        img = img[::-1]
        lines[:, [1, 3]] = (h - 1) - lines[:, [1, 3]]
    rot = math.radians(rng.uniform(-1, 1) * cfg.get("rotate_deg", 0))
    lo, hi = cfg.get("scale", (1.0, 1.0))
    s = rng.uniform(lo, hi)
    sh = rng.uniform(-1, 1) * cfg.get("shear", 0)
    if rot or s != 1.0 or sh:
        c, si = math.cos(rot), math.sin(rot)
        a = s * np.array([[c, -si], [si, c]]) @ np.array([[1.0, sh], [0.0, 1.0]])
        centre = np.array([(w - 1) / 2.0, (h - 1) / 2.0])
        m = np.hstack([a, (centre - a @ centre)[:, None]])
        img = cv2.warpAffine(np.ascontiguousarray(img), m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT_101)
        pts = lines.reshape(-1, 2) @ a.T + m[:, 2]
        lines = clip_lines(pts.reshape(-1, 4), w, h)
    keep = np.hypot(lines[:, 2] - lines[:, 0], lines[:, 3] - lines[:, 1]) >= cfg.get("min_length", 0)
    return np.ascontiguousarray(img), lines[keep]


class WireframeSource:
    """Images and lines of an L-CNN JSON file, resized to size x size, augmented when asked."""

    def __init__(self, json_path, size, image_dir=None, augment_cfg=None):
        self.records = load_wireframe(json_path, image_dir)
        if not self.records:
            raise ValueError("%s holds no images" % json_path)
        self.size = size
        self.augment_cfg = augment_cfg

    def __len__(self):
        return len(self.records)

    def get(self, i, rng=None):
        r = self.records[i]
        img = cv2.imread(r["path"], cv2.IMREAD_COLOR)
        if img is None:
            raise ValueError("cannot read image %s" % r["path"])
        h, w = img.shape[:2]  # the file's own size: the record's may be stale
        lines = r["lines"] * np.array([self.size / w, self.size / h] * 2, np.float32)
        img = cv2.resize(img, (self.size, self.size), interpolation=cv2.INTER_AREA)
        if self.augment_cfg and rng is not None:
            img, lines = augment(img, lines, rng, self.augment_cfg)
        return img, lines


class SyntheticSource:
    """`count` synthetic scenes, the same ones on every pass (scene i is drawn from seed + i)."""

    def __init__(self, count, size, seed=0, augment_cfg=None):
        self.count, self.size, self.seed, self.augment_cfg = count, size, seed, augment_cfg

    def __len__(self):
        return self.count

    def get(self, i, rng=None):
        img, lines = scene(np.random.default_rng(self.seed + i), self.size)
        if self.augment_cfg and rng is not None:
            img, lines = augment(img, lines, rng, self.augment_cfg)
        return img, lines


def batch(samples, size, sol=True, mu_ratio=0.125):
    """[(image, lines in input px)] -> (x [N, 4, S, S], targets [N, 16, S/2, S/2], masks, lines in map px)."""
    xs, ts, tp, sm, gts = [], [], [], [], []
    for img, lines in samples:
        map_lines = np.asarray(lines, np.float32).reshape(-1, 4) / 2.0  # maps are half the input
        t, masks = make_targets(map_lines, (size // 2, size // 2), size, sol=sol, mu_ratio=mu_ratio)
        xs.append(preprocess(img, size)[0]); ts.append(t); tp.append(masks["tp"]); sm.append(masks["sol"])
        gts.append(torch.from_numpy(map_lines))
    return (torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ts)),
            {"tp": torch.from_numpy(np.stack(tp)), "sol": torch.from_numpy(np.stack(sm))}, gts)
