"""Config, CLI, checkpoints and resume of training.train; fine-tuning the released tiny weights."""
import json
import os

import pytest
import torch

from training import train as T
from training.export import main as export_main
from training.official import load_official_onnx

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SYNTHETIC = os.path.join(REPO, "training", "configs", "synthetic.json")
QUICK = ["size=64", "batch=4", "data.synthetic_train=16", "data.synthetic_valid=4", "progress=false",
         "warmup_epochs=1", "cosine_start=2", "validate_every=1"]


def test_the_paper_schedule_is_the_default_and_configs_override_it(tmp_path):
    cfg = T.load_config(os.path.join(REPO, "training", "configs", "wireframe_tiny512.json"))
    assert (cfg["lr"], cfg["warmup_epochs"], cfg["cosine_start"], cfg["epochs"], cfg["batch"]) == (0.01, 5, 70, 150, 64)
    assert cfg["sol_mu_ratio"] == 0.125 and cfg["ablation"] == "M4"
    cfg = T.load_config(SYNTHETIC, ["epochs=3", "data.kind=synthetic", "augment.rotate_deg=0", "init=x.onnx"])
    assert cfg["epochs"] == 3 and cfg["augment"]["rotate_deg"] == 0 and cfg["init"] == "x.onnx"
    assert cfg["augment"]["hflip"] == 0.5  # untouched keys of a section stay
    with pytest.raises(ValueError, match="unknown key"):
        T.load_config(SYNTHETIC, ["epoch=3"])
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"sizee": 3}))
    with pytest.raises(ValueError, match="unknown key"):
        T.load_config(str(bad))


def test_learning_rate_warms_up_holds_then_decays_to_zero():
    lr = [T.learning_rate(s, 150, 0.01, 5, 70) for s in range(150)]
    assert lr[0] == pytest.approx(0.002) and lr[4] == pytest.approx(0.01)
    assert lr[5] == lr[69] == 0.01
    assert lr[110] == pytest.approx(0.005, rel=0.05) and lr[149] < 1e-5


def test_cli_trains_writes_checkpoints_that_export(tmp_path):
    out = tmp_path / "run"
    rc = T.main(["--config", SYNTHETIC, "--set", "epochs=2", "out_dir=%s" % out] + QUICK)
    assert rc == 0
    ck = torch.load(out / "last.pt")
    assert ck["state"]["epoch"] == 2 and ck["state"]["step"] == 8
    assert [h["epoch"] for h in ck["state"]["history"]] == [1, 2] and "sap10" in ck["state"]["history"][-1]
    assert (out / "best.pt").exists()
    assert export_main([str(out / "last.pt"), str(tmp_path / "m.onnx")]) == 0


def test_cli_rejects_a_missing_dataset_with_a_message(tmp_path, capsys):
    rc = T.main(["--config", SYNTHETIC, "--set", "data.kind=wireframe", "data.train=%s/none.json" % tmp_path,
                 "out_dir=%s" % tmp_path])
    assert rc == 2 and "not found" in capsys.readouterr().err


def test_resume_continues_exactly_where_training_stopped(tmp_path):
    torch.set_num_threads(1)  # bitwise-repeatable reductions
    try:
        straight = T.fit(T.load_config(SYNTHETIC, QUICK + ["epochs=3", "out_dir=%s" % (tmp_path / "a")]), log=lambda *_: None)
        T.fit(T.load_config(SYNTHETIC, QUICK + ["epochs=1", "out_dir=%s" % (tmp_path / "b")]), log=lambda *_: None)
        resumed = T.fit(T.load_config(SYNTHETIC, QUICK + ["epochs=3", "out_dir=%s" % (tmp_path / "b")]),
                        resume=str(tmp_path / "b" / "last.pt"), log=lambda *_: None)
    finally:
        torch.set_num_threads(2)
    assert resumed["state"]["epoch"] == 3 and len(resumed["state"]["history"]) == 3
    a, b = straight["model"].state_dict(), resumed["model"].state_dict()
    diff = max(float((a[k].float() - b[k].float()).abs().max()) for k in a)
    assert diff < 1e-5, diff


def test_fine_tuning_the_official_tiny_weights_does_not_destroy_them(models_dir):
    """A short M4 fine-tune on synthetic scenes (frozen BN, lr 1e-4): held-out sAP^10 must not fall.
    The released weights learnt SoL subparts of mu = 64 px (0.125 x 512): at 256 px, mu_ratio 0.25."""
    torch.manual_seed(0)
    model, _ = load_official_onnx(os.path.join(models_dir, "mlsd_320x320_tiny.onnx"))
    before = T.evaluate_synthetic(model, seed=4321, n=16, size=256)
    T.train(model, steps=40, batch_size=4, size=256, lr=1e-4, ablation="M4", seed=5, log=lambda *_: None,
            freeze_bn=True, sol_mu_ratio=0.25)
    after = T.evaluate_synthetic(model, seed=4321, n=16, size=256)
    print("official tiny fine-tune: held-out synthetic sAP10 %.1f -> %.1f" % (before, after))
    assert before > 40.0  # the released weights do find synthetic lines
    assert after >= before
