"""Training loop (synthetic scenes for now; see README for what is still open).

    python3 -m training.train --synthetic --steps 300 --size 128 --variant tiny --out ckpt.pt
        [--init models/mlsd_320x320_tiny.onnx] [--ablation M1|M2|M3|M4] [--lr 1e-3] [--batch 8]

Schedule as the paper (Adam; linear warm-up, then cosine decay), in steps rather than epochs:
PAPER_SCHEDULE holds the paper's epoch figures (lr 0.01, warm-up 5, cosine 70 -> 150, batch 64).
"""
import argparse
import math
import sys
import time

import numpy as np
import torch

from .decode import decode_official, preprocess
from .losses import ABLATION, mlsd_loss
from .metrics import sap
from .model import MLSD
from .official import load_official_onnx
from .synthetic import scene
from .targets import make_targets

PAPER_SCHEDULE = dict(lr=0.01, warmup_epochs=5, cosine_start=70, epochs=150, batch=64)


def learning_rate(step, total, base, warmup, cosine_start):
    """Linear warm-up over `warmup` steps, constant until `cosine_start`, cosine to 0 at `total`."""
    if step < warmup:
        return base * (step + 1) / warmup
    if step < cosine_start:
        return base
    t = (step - cosine_start) / max(1, total - cosine_start)
    return base * 0.5 * (1 + math.cos(math.pi * min(1.0, t)))


def synthetic_batch(rng, n, size, sol=True):
    xs, ts, tp, sm, gts = [], [], [], [], []
    for _ in range(n):
        img, lines = scene(rng, size)
        x = preprocess(img, size)[0]
        map_lines = lines / 2.0  # image = input here; maps are half size
        t, masks = make_targets(map_lines, (size // 2, size // 2), size, sol=sol)
        xs.append(x); ts.append(t); tp.append(masks["tp"]); sm.append(masks["sol"])
        gts.append(torch.from_numpy(map_lines))
    return (torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ts)),
            {"tp": torch.from_numpy(np.stack(tp)), "sol": torch.from_numpy(np.stack(sm))}, gts)


def evaluate_synthetic(model, seed, n=16, size=128):
    """sAP^10 on n held-out synthetic scenes, with the evaluation decode (top-K 1000, score > 0)."""
    rng = np.random.default_rng(seed)
    preds, gts, sizes = [], [], []
    model.eval()
    with torch.no_grad():
        for _ in range(n):
            img, lines = scene(rng, size)
            maps = model(torch.from_numpy(preprocess(img, size))).numpy()
            preds.append(decode_official(maps, size, (size, size), topk=1000, score_thr=0.0, dist_thr=0.0))
            gts.append(lines)
            sizes.append((size, size))
    return 100.0 * sap(preds, gts, sizes, 10.0)


def train(model, steps, batch, size, lr, ablation="M4", seed=0, log=print):
    flags = ABLATION[ablation]
    rng = np.random.default_rng(seed)
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    history = []
    for step in range(steps):
        for g in opt.param_groups:
            g["lr"] = learning_rate(step, steps, lr, max(1, steps // 20), int(steps * 0.5))
        x, t, masks, gts = synthetic_batch(rng, batch, size, sol=flags["sol"])
        model.train()
        pred = model(x)
        loss, parts = mlsd_loss(pred, t, masks, gts, **flags)
        opt.zero_grad()
        loss.backward()
        opt.step()
        history.append(float(loss))
        if step % max(1, steps // 10) == 0 or step == steps - 1:
            log("step %4d/%d  loss %.4f  (%s)" % (step + 1, steps, float(loss),
                ", ".join("%s %.3f" % (k, float(v)) for k, v in parts.items())))
    return history


def main(argv=None):
    ap = argparse.ArgumentParser(description="Train M-LSD")
    ap.add_argument("--synthetic", action="store_true", help="train on synthetic scenes (no dataset needed)")
    ap.add_argument("--variant", default="tiny", choices=["tiny", "large"])
    ap.add_argument("--init", help="start from an official ONNX (fine-tuning)")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--ablation", default="M4", choices=sorted(ABLATION))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", help="checkpoint to write")
    args = ap.parse_args(argv)
    if not args.synthetic:
        print("train: only --synthetic is implemented so far (see training/README.md)", file=sys.stderr)
        return 2
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    model = load_official_onnx(args.init)[0] if args.init else MLSD(args.variant)
    before = evaluate_synthetic(model, seed=1234, size=args.size)
    t0 = time.time()
    hist = train(model, args.steps, args.batch, args.size, args.lr, args.ablation)
    after = evaluate_synthetic(model, seed=1234, size=args.size)
    k = max(1, len(hist) // 10)
    print("loss first %.4f last %.4f (means of %d steps), %.0f s" % (np.mean(hist[:k]), np.mean(hist[-k:]), k, time.time() - t0))
    if args.out:
        torch.save({"variant": model.variant, "in_channels": 4, "size": args.size, "model": model.state_dict()}, args.out)
    print("sap10_before: %.1f sap10_after: %.1f" % (before, after))
    return 0


if __name__ == "__main__":
    sys.exit(main())
