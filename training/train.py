"""Training M-LSD: the paper's schedule from a config file, periodic validation, checkpoints, resume.

    python3 -m training.train --config training/configs/wireframe_tiny512.json
    python3 -m training.train --config training/configs/synthetic.json --set epochs=3 batch=8
    python3 -m training.train --config CFG --resume runs/x/last.pt      # continues where it stopped

The config is JSON (see DEFAULTS for every key); `--set key=value` overrides one (dotted keys
reach into "data" and "augment": `--set data.train=my.json augment.rotate_deg=0`). The learning
rate follows the paper per step: linear warm-up over `warmup_epochs`, constant, then cosine decay
from `cosine_start` to 0 at `epochs`. Checkpoints (`last.pt` every epoch, `best.pt` on the best
validation sAP^10) hold model, optimizer and schedule position; `training.export` reads them.
"""
import argparse
import copy
import functools
import json
import math
import os
import sys
import time

import numpy as np
import torch

from .data import AUGMENT, SyntheticSource, WireframeSource, batch
from .decode import decode_official, preprocess
from .losses import ABLATION, mlsd_loss
from .metrics import sap
from .model import MLSD
from .official import load_official_onnx
from .synthetic import scene

# The paper's figures (Adam, lr 0.01, warm-up 5 epochs, cosine decay from epoch 70 to 150, batch 64).
PAPER_SCHEDULE = dict(lr=0.01, warmup_epochs=5, cosine_start=70, epochs=150, batch=64)

DEFAULTS = dict(
    variant="tiny",            # "tiny" (M-LSD-tiny) or "large" (M-LSD)
    size=512,                  # input size; maps are size / 2
    ablation="M4",             # M1..M4, the paper's ablation rows (losses.ABLATION)
    sol_mu_ratio=0.125,        # SoL's mu / input size (the paper's 0.125)
    weight_decay=0.0,
    init=None,                 # an official ONNX (or a checkpoint) to fine-tune from
    freeze_bn=None,            # keep BatchNorm in eval mode; None: yes when `init` is set
    data=dict(kind="wireframe", train="data/wireframe/train.json", valid="data/wireframe/valid.json",
              images=None,     # image folder; default: images/ beside each JSON file
              synthetic_train=2000, synthetic_valid=32),
    augment=dict(AUGMENT),     # set to null to train without augmentation
    valid_limit=0,             # validate on the first N images only (0: all)
    validate_every=5,          # epochs
    max_steps_per_epoch=0,     # 0: whole training set each epoch
    out_dir="runs/mlsd",
    device="auto",             # "auto" (CUDA when present), "cpu", "cuda", "cuda:1", ...
    threads=0,                 # torch CPU threads; 0: all cores
    workers=0,                 # DataLoader worker processes
    seed=0,
    progress=True,
    **PAPER_SCHEDULE)


def learning_rate(step, total, base, warmup, cosine_start):
    """Linear warm-up over `warmup` steps, constant until `cosine_start`, cosine to 0 at `total`."""
    if step < warmup:
        return base * (step + 1) / warmup
    if step < cosine_start:
        return base
    t = (step - cosine_start) / max(1, total - cosine_start)
    return base * 0.5 * (1 + math.cos(math.pi * min(1.0, t)))


# ---------------------------------------------------------------------------------------- config

def _parse_value(text):
    try:
        return json.loads(text)
    except ValueError:
        return text  # a bare string: a path, a variant name


def load_config(path=None, overrides=()):
    """DEFAULTS, then the JSON file at path, then "key=value" overrides (dotted keys for nested)."""
    cfg = copy.deepcopy(DEFAULTS)
    if path:
        with open(path) as f:
            user = json.load(f)
        for k, v in user.items():
            if k not in cfg:
                raise ValueError("%s: unknown key %r (known: %s)" % (path, k, ", ".join(sorted(cfg))))
            cfg[k] = ({**cfg[k], **v} if isinstance(cfg[k], dict) and isinstance(v, dict) else v)
    for o in overrides:
        key, sep, value = o.partition("=")
        if not sep:
            raise ValueError("--set takes key=value, got %r" % o)
        *outer, last = key.split(".")
        d = cfg
        for k in outer:
            if not isinstance(d.get(k), dict):
                raise ValueError("--set %s: %r is not a section" % (o, k))
            d = d[k]
        if last not in d and not outer:
            raise ValueError("--set %s: unknown key %r" % (o, last))
        d[last] = _parse_value(value)
    if cfg["variant"] not in ("tiny", "large"):
        raise ValueError("variant must be tiny or large")
    if cfg["ablation"] not in ABLATION:
        raise ValueError("ablation must be one of %s" % ", ".join(sorted(ABLATION)))
    if cfg["size"] % 32:
        raise ValueError("size must be a multiple of 32 (the encoder's stride)")
    return cfg


def pick_device(name):
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


def make_sources(cfg):
    d, size = cfg["data"], cfg["size"]
    if d["kind"] == "synthetic":
        return (SyntheticSource(d["synthetic_train"], size, seed=cfg["seed"], augment_cfg=cfg["augment"]),
                SyntheticSource(d["synthetic_valid"], size, seed=10 ** 6 + cfg["seed"]))
    if d["kind"] == "wireframe":
        for k in ("train", "valid"):
            if not os.path.exists(d[k]):
                raise ValueError("data.%s: %s not found (L-CNN's Wireframe JSON; see training/README.md)" % (k, d[k]))
        return (WireframeSource(d["train"], size, d["images"], augment_cfg=cfg["augment"]),
                WireframeSource(d["valid"], size, d["images"]))
    raise ValueError("data.kind must be wireframe or synthetic, got %r" % d["kind"])


class _Samples(torch.utils.data.Dataset):
    """One source as a Dataset; augmentation randomness drawn from (seed, epoch, index), so that a
    run and its resumption see the same samples, whatever the number of workers."""

    def __init__(self, source, seed):
        self.source, self.seed, self.epoch = source, seed, 0

    def __len__(self):
        return len(self.source)

    def __getitem__(self, i):
        return self.source.get(i, np.random.default_rng((self.seed, self.epoch, i)))


# ---------------------------------------------------------------------------------------- pieces

class Progress:
    """A one-line progress bar on a terminal, a line every 10% elsewhere (logs, CI)."""

    def __init__(self, total, label, enabled=True, stream=sys.stderr):
        self.total, self.label, self.enabled, self.stream = total, label, enabled, stream
        self.tty = enabled and stream.isatty()
        self.t0, self.last_decile = time.time(), -1

    def update(self, done, text=""):
        if not self.enabled:
            return
        frac = done / max(1, self.total)
        rate = done / max(1e-9, time.time() - self.t0)
        line = "%s [%-30s] %d/%d %s %.2f it/s" % (self.label, "#" * int(30 * frac), done, self.total, text, rate)
        if self.tty:
            self.stream.write("\r" + line + ("\n" if done == self.total else ""))
            self.stream.flush()
        elif int(frac * 10) > self.last_decile:
            self.last_decile = int(frac * 10)
            print(line, file=self.stream, flush=True)


def freeze_batchnorm(model):
    """BatchNorm in eval mode (running statistics, no update): fine-tuning the released weights,
    whose BN is folded into the convolutions, must not renormalise them with batch statistics."""
    for m in model.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            m.eval()


def evaluate(model, source, size, device, limit=0):
    """sAP^10 (x 100) of the model on a source, with the evaluation decode (top-K 1000, score > 0,
    no length threshold); lines compared in the input's pixels (sAP rescales to 128 x 128)."""
    was_training = model.training
    model.eval()
    preds, gts, sizes = [], [], []
    n = len(source) if not limit else min(limit, len(source))
    with torch.no_grad():
        for i in range(n):
            img, lines = source.get(i)
            maps = model(torch.from_numpy(preprocess(img, size)).to(device)).float().cpu().numpy()
            preds.append(decode_official(maps, size, (size, size), topk=1000, score_thr=0.0, dist_thr=0.0))
            gts.append(lines)
            sizes.append((size, size))
    model.train(was_training)
    return 100.0 * sap(preds, gts, sizes, 10.0)


def evaluate_synthetic(model, seed, n=16, size=128):
    """sAP^10 on n held-out synthetic scenes (scene i drawn from seed + i)."""
    return evaluate(model, SyntheticSource(n, size, seed=seed), size, next(model.parameters()).device)


def _step(model, opt, samples, flags, device):
    x, t, masks, gts = samples
    x, t = x.to(device, non_blocking=True), t.to(device, non_blocking=True)
    masks = {k: v.to(device) for k, v in masks.items()}
    gts = [g.to(device) for g in gts]
    loss, parts = mlsd_loss(model(x), t, masks, gts, **flags)
    opt.zero_grad()
    loss.backward()
    opt.step()
    return float(loss), parts


def train(model, steps, batch_size, size, lr, ablation="M4", seed=0, log=print, freeze_bn=False, sol_mu_ratio=0.125):
    """A fixed number of steps on freshly drawn synthetic scenes (the smoke test's loop): warm-up
    over the first 5%, cosine decay over the second half. Returns the loss per step."""
    flags = ABLATION[ablation]
    rng = np.random.default_rng(seed)
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    device = next(model.parameters()).device
    history = []
    for step in range(steps):
        for g in opt.param_groups:
            g["lr"] = learning_rate(step, steps, lr, max(1, steps // 20), int(steps * 0.5))
        model.train()
        if freeze_bn:
            freeze_batchnorm(model)
        samples = batch([scene(rng, size) for _ in range(batch_size)], size, sol=flags["sol"], mu_ratio=sol_mu_ratio)
        loss, parts = _step(model, opt, samples, flags, device)
        history.append(loss)
        if step % max(1, steps // 10) == 0 or step == steps - 1:
            log("step %4d/%d  loss %.4f  (%s)" % (step + 1, steps, loss,
                ", ".join("%s %.3f" % (k, float(v)) for k, v in parts.items())))
    return history


def build_model(cfg):
    if cfg["init"]:
        if cfg["init"].endswith(".onnx"):
            model, _ = load_official_onnx(cfg["init"])
        else:
            ck = torch.load(cfg["init"], map_location="cpu")
            model = MLSD(ck["variant"], ck.get("in_channels", 4))
            model.load_state_dict(ck["model"])
        if model.variant != cfg["variant"]:
            raise ValueError("init %s is M-LSD %s, the config says %s" % (cfg["init"], model.variant, cfg["variant"]))
        return model
    return MLSD(cfg["variant"])


def fit(cfg, resume=None, log=print):
    """Trains as the config says; returns a dict with the history (loss per epoch, validations)."""
    if cfg["threads"]:
        torch.set_num_threads(cfg["threads"])
    torch.manual_seed(cfg["seed"])
    device = pick_device(cfg["device"])
    flags = ABLATION[cfg["ablation"]]
    size = cfg["size"]
    train_src, valid_src = make_sources(cfg)
    model = build_model(cfg).to(device)
    freeze_bn = cfg["freeze_bn"] if cfg["freeze_bn"] is not None else bool(cfg["init"])
    opt = torch.optim.Adam(model.parameters(), lr=cfg["lr"], weight_decay=cfg["weight_decay"])
    state = dict(epoch=0, step=0, best=-1.0, history=[])
    if resume:
        ck = torch.load(resume, map_location=device)
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["optimizer"])
        state = ck["state"]
        log("resumed from %s at epoch %d (step %d)" % (resume, state["epoch"], state["step"]))
    samples = _Samples(train_src, cfg["seed"])
    drop_last = len(samples) >= cfg["batch"]  # full batches only, unless the set is smaller than one
    n_batches = len(samples) // cfg["batch"] if drop_last else 1
    per_epoch = n_batches if not cfg["max_steps_per_epoch"] else min(n_batches, cfg["max_steps_per_epoch"])
    total = per_epoch * cfg["epochs"]
    os.makedirs(cfg["out_dir"], exist_ok=True)
    log("M-LSD %s %dx%d, %s, %d training / %d validation images, %d steps per epoch, %d epochs, device %s"
        % (cfg["variant"], size, size, cfg["ablation"], len(train_src), len(valid_src), per_epoch, cfg["epochs"], device))

    def save(name, epoch_sap=None):
        torch.save({"variant": model.variant, "in_channels": 4, "size": size, "model": model.state_dict(),
                    "optimizer": opt.state_dict(), "state": state, "config": cfg, "sap10": epoch_sap},
                   os.path.join(cfg["out_dir"], name))

    for epoch in range(state["epoch"], cfg["epochs"]):
        # Shuffle by epoch (not a running generator): resuming at epoch e sees the same order.
        order = np.random.default_rng((cfg["seed"], epoch)).permutation(len(samples))
        samples.epoch = epoch
        loader = torch.utils.data.DataLoader(
            torch.utils.data.Subset(samples, order.tolist()), batch_size=cfg["batch"], shuffle=False,
            num_workers=cfg["workers"], drop_last=drop_last, pin_memory=device.type == "cuda",
            collate_fn=functools.partial(batch, size=size, sol=flags["sol"], mu_ratio=cfg["sol_mu_ratio"]))
        bar = Progress(per_epoch, "epoch %d/%d" % (epoch + 1, cfg["epochs"]), cfg["progress"])
        losses = []
        model.train()
        if freeze_bn:
            freeze_batchnorm(model)
        for i, b in enumerate(loader):
            if i >= per_epoch:
                break
            # The schedule in epochs, applied per step.
            lr = learning_rate(state["step"], total, cfg["lr"], cfg["warmup_epochs"] * per_epoch,
                               cfg["cosine_start"] * per_epoch)
            for g in opt.param_groups:
                g["lr"] = lr
            loss, _ = _step(model, opt, b, flags, device)
            if not math.isfinite(loss):
                raise FloatingPointError("loss is %s at epoch %d step %d" % (loss, epoch + 1, i + 1))
            losses.append(loss)
            state["step"] += 1
            bar.update(i + 1, "loss %.4f lr %.2e" % (loss, lr))
        state["epoch"] = epoch + 1
        record = dict(epoch=epoch + 1, loss=float(np.mean(losses)) if losses else float("nan"))
        epoch_sap = None
        if (epoch + 1) % max(1, cfg["validate_every"]) == 0 or epoch + 1 == cfg["epochs"]:
            epoch_sap = evaluate(model, valid_src, size, device, cfg["valid_limit"])
            record["sap10"] = epoch_sap
            if freeze_bn:
                freeze_batchnorm(model)
        state["history"].append(record)
        log("epoch %d/%d  loss %.4f%s" % (epoch + 1, cfg["epochs"], record["loss"],
                                          "  valid sAP10 %.1f" % epoch_sap if epoch_sap is not None else ""))
        if epoch_sap is not None and epoch_sap > state["best"]:
            state["best"] = epoch_sap
            save("best.pt", epoch_sap)
        save("last.pt", epoch_sap)
    return dict(state=state, model=model)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Train M-LSD (see training/README.md)")
    ap.add_argument("--config", help="JSON config (keys: training.train.DEFAULTS)")
    ap.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE", help="override config keys")
    ap.add_argument("--resume", help="checkpoint (last.pt) to continue from")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config, args.set)
        result = fit(cfg, args.resume)
    except (ValueError, OSError, FloatingPointError) as e:
        print("train: %s" % e, file=sys.stderr)
        return 2
    state = result["state"]
    print("best_sap10: %.1f last_loss: %.4f checkpoints: %s" % (
        state["best"], state["history"][-1]["loss"] if state["history"] else float("nan"), cfg["out_dir"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
