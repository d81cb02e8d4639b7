"""SoL augmentation, target maps and losses on hand-made cases."""
import math

import numpy as np
import pytest
import torch

from training.losses import ABLATION, matching_loss, mlsd_loss, wbce
from training.targets import (JUNCTION, LINE, TP_CENTRE, TP_DEGREE, TP_DISP, TP_LENGTH, make_targets,
                              sol_split)


def test_sol_no_split_for_short_segments():
    # input 512: mu = 64, mu / 2 = 32 input px. 40 input px (20 map px): k = round(1.25) - 1 = 0.
    assert sol_split((0, 0, 20, 0), 512) == [(0.0, 0.0, 20.0, 0.0)]
    # 80 input px: k = round(2.5) - 1 = 2 (half up) -> split; 70 input px: round(2.19) - 1 = 1 -> none.
    assert len(sol_split((0, 0, 40, 0), 512)) == 2
    assert len(sol_split((0, 0, 35, 0), 512)) == 1


def test_sol_subparts_overlap_by_one_interval():
    # 128 input px (64 map px): k = round(4) - 1 = 3 subparts over 4 intervals of 16 map px.
    parts = sol_split((0, 0, 64, 0), 512)
    assert len(parts) == 3
    assert parts[0] == pytest.approx((0, 0, 32, 0))
    assert parts[1] == pytest.approx((16, 0, 48, 0))
    assert parts[2] == pytest.approx((32, 0, 64, 0))
    # Diagonal: the subparts stay on the segment.
    for x1, y1, x2, y2 in sol_split((10, 10, 70, 70), 512):
        assert x1 == pytest.approx(y1) and x2 == pytest.approx(y2)


def test_tp_targets_of_a_horizontal_segment():
    t, masks = make_targets([(10, 20, 30, 20)], (64, 64), 128)
    assert t[TP_CENTRE, 20, 20] == pytest.approx(1.0)
    assert t[TP_CENTRE].argmax() == 20 * 64 + 20
    assert tuple(t[TP_DISP, 20, 20]) == pytest.approx((-10, 0, 10, 0))
    assert tuple(t[TP_DISP, 21, 21]) == pytest.approx((-11, -1, 9, -1))  # 3x3 window, from its own cell
    assert masks["tp"].sum() == 9
    assert t[TP_LENGTH, 20, 20] == pytest.approx(20 / math.hypot(64, 64))
    assert t[TP_DEGREE, 20, 20] == pytest.approx(0.5)  # angle 0 -> 0 / (2 pi) + 0.5
    assert t[JUNCTION, 20, 10] == pytest.approx(1.0) and t[JUNCTION, 20, 30] == pytest.approx(1.0)
    assert t[LINE, 20, 10:31].sum() == 21 and t[LINE].sum() == 21


def test_wbce_balances_the_classes():
    target = torch.zeros(1, 8, 8)
    target[0, 2, 3] = 1.0
    good = torch.where(target > 0.5, torch.tensor(6.0), torch.tensor(-6.0))
    assert float(wbce(good, target)) < 0.01
    assert float(wbce(-good, target)) > 5.0
    # One positive among 64 weighs as much as the 63 negatives.
    only_pos_wrong = torch.where(target > 0.5, torch.tensor(-6.0), torch.tensor(-6.0))
    assert float(wbce(only_pos_wrong, target)) == pytest.approx(0.5 * 6.0, rel=0.01)


def _disp_pointing_at(line, shape, offset=(0.0, 0.0)):
    h, w = shape
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
    x1, y1, x2, y2 = line
    d = np.stack([x1 - xs + offset[0], y1 - ys + offset[1], x2 - xs + offset[0], y2 - ys + offset[1]])
    return torch.from_numpy(d)


def test_matching_loss_on_exact_offset_and_far_predictions():
    gt = torch.tensor([[4.0, 4.0, 12.0, 4.0]])
    loss, n = matching_loss(_disp_pointing_at((4, 4, 12, 4), (16, 16)), gt)
    assert n == 256 and float(loss) == pytest.approx(0.0, abs=1e-6)
    # 0.5 map px off in x at both ends: L1 start 0.5 + end 0.5 + midpoint 0.5.
    loss, n = matching_loss(_disp_pointing_at((4, 4, 12, 4), (16, 16), (0.5, 0.0)), gt)
    assert n == 256 and float(loss) == pytest.approx(1.5, abs=1e-5)
    # Swapped end points match too.
    loss, n = matching_loss(_disp_pointing_at((12, 4, 4, 4), (16, 16)), gt)
    assert n == 256 and float(loss) == pytest.approx(0.0, abs=1e-6)
    # 3 map px = 6 input px > gamma = 5: no match.
    loss, n = matching_loss(_disp_pointing_at((4, 4, 12, 4), (16, 16), (3.0, 0.0)), gt)
    assert n == 0 and float(loss) == 0.0


@pytest.mark.parametrize("row", sorted(ABLATION))
def test_ablation_rows_select_the_loss_terms(row):
    t, masks = make_targets([(10, 20, 40, 20)], (32, 64), 128)
    pred = torch.zeros(1, 16, 32, 64, requires_grad=True)
    total, parts = mlsd_loss(pred, torch.from_numpy(t)[None], {k: torch.from_numpy(v)[None] for k, v in masks.items()},
                             [torch.tensor([[10.0, 20.0, 40.0, 20.0]])], **ABLATION[row])
    total.backward()
    assert torch.isfinite(total)
    assert ("matching" in parts) == ABLATION[row]["matching"]
    assert ("junction" in parts) == ABLATION[row]["geometric"]
    assert ("sol_centre" in parts) == ABLATION[row]["sol"]
