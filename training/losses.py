"""M-LSD losses: L_total = L_TP + L_SoL + L_Geo, with switches for the paper's ablation rows.

    M1: TP only          M2: + matching loss
    M3: + geometric loss (junction and line maps, length and degree)     M4: + SoL
"""
import torch
import torch.nn.functional as F

from .targets import (JUNCTION, LINE, SOL_CENTRE, SOL_DEGREE, SOL_DISP, SOL_LENGTH, TP_CENTRE, TP_DEGREE,
                      TP_DISP, TP_LENGTH)

ABLATION = {"M1": dict(matching=False, geometric=False, sol=False),
            "M2": dict(matching=True, geometric=False, sol=False),
            "M3": dict(matching=True, geometric=True, sol=False),
            "M4": dict(matching=True, geometric=True, sol=True)}


def wbce(logits, target, positive=0.5):
    """Weighted binary cross-entropy: positives (target > positive) and negatives weighted so that
    each class contributes half, whatever their counts."""
    pos = (target > positive).float()
    n_pos = pos.sum().clamp(min=1.0)
    n_neg = (1 - pos).sum().clamp(min=1.0)
    weight = pos * (0.5 / n_pos) + (1 - pos) * (0.5 / n_neg)
    return (F.binary_cross_entropy_with_logits(logits, target, reduction="none") * weight).sum() / logits.shape[0]


def masked_smooth_l1(pred, target, mask):
    """Smooth L1 over the cells where mask is 1 (mask [N, h, w], pred/target [N, C, h, w] or [N, h, w])."""
    if pred.dim() == 4:
        mask = mask.unsqueeze(1).expand_as(pred)
    n = mask.sum().clamp(min=1.0)
    return (F.smooth_l1_loss(pred, target, reduction="none") * mask).sum() / n


def matching_loss(disp, gt_lines, gamma=5.0, map_scale=2.0):
    """Matching loss for one image: every cell's predicted segment (cell + start / end
    displacement) is matched to a ground-truth segment when both end points lie within gamma input
    pixels (either order); L1 on start, end and midpoint against the matched segment, averaged over
    the matches. disp: [4, h, w] (map px); gt_lines: [M, 4] tensor (map px). Returns (loss, matches)."""
    if gt_lines.numel() == 0:
        return disp.sum() * 0.0, 0
    h, w = disp.shape[1:]
    ys, xs = torch.meshgrid(torch.arange(h, device=disp.device, dtype=disp.dtype),
                            torch.arange(w, device=disp.device, dtype=disp.dtype), indexing="ij")
    pred = torch.stack([xs + disp[0], ys + disp[1], xs + disp[2], ys + disp[3]], -1).reshape(-1, 4)  # [P, 4]
    g = gt_lines.to(disp)
    g_swapped = g[:, [2, 3, 0, 1]]
    thr = gamma / map_scale  # gamma is in input pixels, maps are map pixels

    def ends_dist(a, b):  # [P, M]: the larger of the two end-point distances
        d1 = torch.cdist(a[:, :2], b[:, :2])
        d2 = torch.cdist(a[:, 2:], b[:, 2:])
        return torch.maximum(d1, d2)

    with torch.no_grad():
        d_same, d_swap = ends_dist(pred, g), ends_dist(pred, g_swapped)
        d = torch.minimum(d_same, d_swap)
        best, j = d.min(1)
        matched = best < thr
        swapped = d_swap.gather(1, j[:, None]).squeeze(1) < d_same.gather(1, j[:, None]).squeeze(1)
    if not matched.any():
        return disp.sum() * 0.0, 0
    p = pred[matched]
    target = torch.where(swapped[matched, None], g_swapped[j[matched]], g[j[matched]])
    mid_p = (p[:, :2] + p[:, 2:]) / 2
    mid_t = (target[:, :2] + target[:, 2:]) / 2
    loss = (p - target).abs().sum(1) + (mid_p - mid_t).abs().sum(1)
    return loss.mean(), int(matched.sum())


def mlsd_loss(pred, target, masks, gt_lines, matching=True, geometric=True, sol=True, gamma=5.0):
    """pred, target: [N, 16, h, w]; masks: {"tp": [N, h, w], "sol": [N, h, w]}; gt_lines: list of
    [M_i, 4] tensors in map px. Returns (total, dict of the parts)."""
    parts = {}
    parts["tp_centre"] = wbce(pred[:, TP_CENTRE], target[:, TP_CENTRE])
    parts["tp_disp"] = masked_smooth_l1(pred[:, TP_DISP], target[:, TP_DISP], masks["tp"])
    if matching:
        losses = [matching_loss(pred[i, TP_DISP], gt_lines[i], gamma)[0] for i in range(pred.shape[0])]
        parts["matching"] = torch.stack(losses).mean()
    if geometric:
        parts["junction"] = wbce(pred[:, JUNCTION], target[:, JUNCTION])
        parts["line"] = wbce(pred[:, LINE], target[:, LINE])
        # Length and degree through a sigmoid: the released maps read so (sigmoid of their length
        # map averages 0.18 against targets of 0.21, of their degree map 0.49 against 0.49).
        parts["tp_length"] = masked_smooth_l1(pred[:, TP_LENGTH].sigmoid(), target[:, TP_LENGTH], masks["tp"])
        parts["tp_degree"] = masked_smooth_l1(pred[:, TP_DEGREE].sigmoid(), target[:, TP_DEGREE], masks["tp"])
    if sol:
        parts["sol_centre"] = wbce(pred[:, SOL_CENTRE], target[:, SOL_CENTRE])
        parts["sol_disp"] = masked_smooth_l1(pred[:, SOL_DISP], target[:, SOL_DISP], masks["sol"])
        if geometric:
            parts["sol_length"] = masked_smooth_l1(pred[:, SOL_LENGTH].sigmoid(), target[:, SOL_LENGTH], masks["sol"])
            parts["sol_degree"] = masked_smooth_l1(pred[:, SOL_DEGREE].sigmoid(), target[:, SOL_DEGREE], masks["sol"])
    return sum(parts.values()), parts
