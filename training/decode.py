"""Pre-processing and decoding exactly as the official pipeline (and the C++ module)."""
import cv2
import numpy as np


def preprocess(bgr, size, ones=True):
    """BGR uint8 image -> float32 [1, 4, S, S] (RGB + ones, 0..255), INTER_AREA resize."""
    rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    x = cv2.resize(rgb, (size, size), interpolation=cv2.INTER_AREA).astype(np.float32).transpose(2, 0, 1)
    if ones:
        x = np.concatenate([x, np.ones((1, size, size), np.float32)], 0)
    return x[None]


def decode_official(maps, size, image_size, topk=200, score_thr=0.10, dist_thr=20.0):
    """16 maps [1, 16, h, w] -> (segments [N, 4] in image pixels, scores [N]): sigmoid centre (7),
    3x3 max suppression, top-K (ties by lower index), score and length (map px) thresholds."""
    h, w = maps.shape[2:]
    centre = (1.0 / (1.0 + np.exp(-maps[0, 7].astype(np.float32)))).astype(np.float32)
    pooled = cv2.dilate(centre, np.ones((3, 3), np.uint8), borderType=cv2.BORDER_CONSTANT, borderValue=-1)
    score = np.where(centre == pooled, centre, 0).ravel()
    order = np.lexsort((np.arange(score.size), -score))[:topk]
    disp = maps[0, 8:12]
    lines, scores = [], []
    W, H = image_size
    for i in order:
        s = score[i]
        if not s > score_thr:
            continue
        y, x = divmod(int(i), w)
        dxs, dys, dxe, dye = disp[:, y, x]
        if not np.hypot(dxs - dxe, dys - dye) > dist_thr:
            continue
        f = size / w
        lines.append([(x + dxs) * f * W / size, (y + dys) * f * H / size, (x + dxe) * f * W / size, (y + dye) * f * H / size])
        scores.append(s)
    return np.array(lines, np.float32).reshape(-1, 4), np.array(scores, np.float32)
