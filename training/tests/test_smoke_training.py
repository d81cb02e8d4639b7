"""Smoke training on synthetic scenes (about 3 minutes on 2 CPU cores): the loss falls and sAP^10
on held-out scenes rises clearly above the untrained network's."""
import numpy as np
import torch

from training.model import MLSD
from training.train import evaluate_synthetic, train


def test_training_from_scratch_learns_synthetic_lines():
    torch.manual_seed(0)
    model = MLSD("tiny")
    before = evaluate_synthetic(model, seed=1234, size=64)
    history = train(model, steps=2000, batch_size=8, size=64, lr=3e-3, ablation="M4", seed=0, log=lambda *_: None)
    after = evaluate_synthetic(model, seed=1234, size=64)
    first, last = np.mean(history[:200]), np.mean(history[-200:])
    print("loss %.3f -> %.3f, held-out sAP10 %.1f -> %.1f" % (first, last, before, after))
    assert last < 0.8 * first
    assert after >= before + 3.0
