"""Data: L-CNN JSON loading, line clipping, augmentations that keep the lines on the image content."""
import json
import math

import cv2
import numpy as np
import pytest

from training.data import AUGMENT, WireframeSource, augment, clip_lines, load_wireframe
from training.targets import canonical


def _line_image(size=128):
    img = np.zeros((size, size, 3), np.uint8)
    lines = np.array([[20, 30, 100, 40], [60, 10, 70, 110], [10, 120, 118, 64]], np.float32)
    for x1, y1, x2, y2 in lines:
        cv2.line(img, (int(x1), int(y1)), (int(x2), int(y2)), (255, 255, 255), 3)
    return img, lines


def _mean_on_lines(img, lines):
    g = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY).astype(np.float32)
    vals = []
    for x1, y1, x2, y2 in lines:
        for t in np.linspace(0.05, 0.95, 20):
            vals.append(g[int(round(y1 + t * (y2 - y1))), int(round(x1 + t * (x2 - x1)))])
    return float(np.mean(vals))


def test_clip_lines_keeps_the_inside_part_and_drops_what_is_outside():
    out = clip_lines([[-10, 5, 10, 5], [5, 5, 20, 20], [30, 30, 40, 40]], 16, 16)
    assert out.shape == (2, 4)
    assert out[0] == pytest.approx([0, 5, 10, 5])
    assert out[1] == pytest.approx([5, 5, 15, 15])


def test_flips_move_the_lines_exactly():
    img, lines = _line_image()
    rng = np.random.default_rng(0)
    out, moved = augment(img, lines, rng, dict(hflip=1.0, vflip=1.0, min_length=0))
    assert np.array_equal(out, img[::-1, ::-1])
    assert moved == pytest.approx(127 - lines)


@pytest.mark.parametrize("seed", range(6))
def test_affine_augmentation_keeps_lines_on_the_image_content(seed):
    img, lines = _line_image()
    cfg = dict(AUGMENT, rotate_deg=30.0, scale=(0.7, 1.4), shear=0.2)
    out, moved = augment(img, lines, np.random.default_rng(seed), cfg)
    assert out.shape == img.shape and len(moved) >= 1
    assert (moved >= 0).all() and (moved[:, [0, 2]] <= 127).all() and (moved[:, [1, 3]] <= 127).all()
    # The moved lines lie on the warped drawing: bright along them (the drawing is 255 on 0).
    assert _mean_on_lines(out, moved) > 150, moved
    # ... and not merely anywhere bright: shifted by 10 px they are not.
    assert _mean_on_lines(out, np.clip(moved + [10, 10, 10, 10], 0, 127)) < 100


def test_canonical_order_puts_the_left_end_first():
    assert canonical((10, 0, 0, 0)) == (0, 0, 10, 0)
    assert canonical((5, 9, 5, 1)) == (5, 1, 5, 9)
    assert canonical((0, 3, 4, 1)) == (0, 3, 4, 1)


def test_wireframe_json_loads_and_scales_lines_to_the_input(tmp_path):
    img, lines = _line_image(128)
    (tmp_path / "images").mkdir()
    big = cv2.resize(img, (256, 192))  # a non-square original: lines scale per axis
    cv2.imwrite(str(tmp_path / "images" / "a.png"), big)
    gt = lines * np.array([2.0, 1.5, 2.0, 1.5], np.float32)
    with open(tmp_path / "train.json", "w") as f:
        json.dump([{"filename": "a.png", "height": 192, "width": 256, "lines": gt.tolist()}], f)
    src = WireframeSource(str(tmp_path / "train.json"), 64)
    out, got = src.get(0)
    assert out.shape == (64, 64, 3)
    assert got == pytest.approx(gt * np.array([64 / 256, 64 / 192] * 2), abs=1e-4)


def test_wireframe_json_with_a_bad_record_names_it(tmp_path):
    with open(tmp_path / "bad.json", "w") as f:
        json.dump([{"filename": "a.png", "height": 1, "width": 1, "lines": [[0, 0, 1, 1]]}, {"filename": "b.png"}], f)
    with pytest.raises(ValueError, match="record 1"):
        load_wireframe(str(tmp_path / "bad.json"))
