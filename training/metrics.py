"""Structural AP (L-CNN's definition), as the C++ cv::mlsd::StructuralAP computes it."""
import numpy as np


def sap(predictions, ground_truth, sizes, threshold=10.0):
    """predictions: list of (lines [N, 4], scores [N]) per image, best first; ground_truth: list of
    [M, 4]; sizes: list of (width, height). Lines in image pixels, rescaled to 128 x 128."""
    tps, scores, n_gt = [], [], 0
    for (lines, sc), gt, (w, h) in zip(predictions, ground_truth, sizes):
        f = np.array([128.0 / w, 128.0 / h, 128.0 / w, 128.0 / h], np.float32)
        p, g = np.asarray(lines, np.float32).reshape(-1, 4) * f, np.asarray(gt, np.float32).reshape(-1, 4) * f
        n_gt += len(g)
        hit = np.zeros(len(g), bool)
        for k in range(len(p)):
            tp = False
            if len(g):
                d1 = ((p[k, :2] - g[:, :2]) ** 2).sum(1) + ((p[k, 2:] - g[:, 2:]) ** 2).sum(1)
                d2 = ((p[k, :2] - g[:, 2:]) ** 2).sum(1) + ((p[k, 2:] - g[:, :2]) ** 2).sum(1)
                d = np.minimum(d1, d2)
                j = int(np.argmin(d))
                if d[j] < threshold and not hit[j]:
                    hit[j] = tp = True
            tps.append(tp)
        scores.extend(list(sc))
    if n_gt == 0 or not tps:
        return 0.0
    order = np.argsort(-np.asarray(scores), kind="stable")
    tp = np.asarray(tps, np.float64)[order]
    ctp, cfp = np.cumsum(tp), np.cumsum(1 - tp)
    recall = np.concatenate([[0], ctp / n_gt, [1]])
    precision = np.concatenate([[0], ctp / np.maximum(ctp + cfp, 1e-9), [0]])
    for i in range(len(precision) - 1, 0, -1):
        precision[i - 1] = max(precision[i - 1], precision[i])
    i = np.where(recall[1:] != recall[:-1])[0]
    return float(np.sum((recall[i + 1] - recall[i]) * precision[i + 1]))
