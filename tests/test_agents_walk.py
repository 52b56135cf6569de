"""The walking env through ``creep train`` / ``evaluate`` / ``compare`` (``agents.walk``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from agents.config import WALK_ENV_ID, ConfigError, config_from_dict, load_config
from agents.walk import evaluate_policy, random_baseline
from creep_env.cli import main

REPO = Path(__file__).resolve().parents[1]

TINY_WALK = {
    "name": "tiny_walk",
    "algo": "ppo",
    "total_steps": 1024,
    "env": {"id": WALK_ENV_ID, "beta": 0.9, "kwargs": {"start": "center", "window": 3.0}},
    "ppo": {"n_envs": 8, "n_steps": 32, "batch_size": 64, "n_epochs": 1, "net_arch": [16]},
    "log": {"eval_every": 256, "checkpoint_every": 512, "tensorboard": False},
    "eval": {"success_fraction": 0.95, "figure": False},
}


def test_the_walking_config_loads() -> None:
    cfg = load_config(REPO / "configs" / "ppo_walk.yaml")
    assert cfg.walking and cfg.env.id == WALK_ENV_ID
    kw = cfg.env_kwargs()
    assert kw["start"] == "center" and "encoding" not in kw and kw["beta"] == 0.9


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"beta": 1.0}, "env.beta"),
        ({"kwargs": {"warmup": -1.0}}, "env.kwargs"),
        ({"kwargs": {"encoding": "raw"}}, "env.kwargs"),
        ({"beta_range": [0.8, 0.9], "beta": None}, "env.beta_range"),
        ({"encoding": "raw"}, "env.encoding"),
    ],
)
def test_walking_settings_are_checked_by_the_walk_spec(change: dict, key: str) -> None:
    data = {**TINY_WALK, "env": {**TINY_WALK["env"], **change}}
    with pytest.raises(ConfigError, match=f"key '{key}'"):
        config_from_dict(data, "tiny.yaml")


def test_evaluation_keys_of_a_constant_policy() -> None:
    ev = evaluate_policy(lambda _o: np.ones(2, np.float32), {"beta": 0.95, "start": "center"}, 2)
    assert {"sequences", "ratio_min", "success", "optimum", "points", "episodes"} <= set(ev)
    assert len(ev["episodes"]) == 3 and ev["scored_starts"] == "center"
    # full strokes from the centre: every foot in phase, the machine falls
    assert ev["episodes"][0]["fell"] and not ev["success"]
    assert ev["ratio_min"] == pytest.approx(-1.0 / 0.4625)
    assert ev["points"][0]["margin"] is None and ev["points"][0]["beta"] == 0.95


def test_creep_baseline_refuses_a_walking_config(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tmp_path / "walk.yaml"
    cfg.write_text(yaml.safe_dump(TINY_WALK), encoding="utf-8")
    assert main(["baseline", "random", "--config", str(cfg), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "results/walk/baselines.py" in err


def test_random_baseline_falls() -> None:
    res = random_baseline(0.85, 20, "random")
    assert res["survived"] == 0 and res["best_return"] == -1.0


@pytest.mark.train
def test_creep_train_evaluate_compare_and_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("stable_baselines3")
    cfg = tmp_path / "walk.yaml"
    cfg.write_text(yaml.safe_dump(TINY_WALK), encoding="utf-8")
    a, c = tmp_path / "a", tmp_path / "c"
    assert main(["train", "--config", str(cfg), "--out", str(a), "--quiet"]) == 0
    ev = json.loads((a / "evaluation.json").read_text(encoding="utf-8"))
    assert "encoding" not in yaml.safe_load((a / "config.yaml").read_text())["env"]
    assert "encoding" not in ev["config"]["env"]
    assert {"sequences", "ratio_min", "success", "points", "episodes", "env_steps"} <= set(ev)
    assert ev["env_steps"] == 1024 and len(ev["episodes"]) == 17
    header = (a / "progress.csv").read_text(encoding="utf-8").splitlines()[0]
    assert "ratio_min" in header and "sequences" in header

    # an interrupted run resumes from its checkpoint and ends as the uninterrupted one
    assert main(["train", "--config", str(cfg), "--out", str(c), "--quiet"]) == 0
    for f in ("evaluation.json", "model.zip"):
        (c / f).unlink()
    for f in (c / "checkpoints").glob("step_1024.*"):
        f.unlink()
    assert main(["train", "--resume", str(c), "--quiet"]) == 0
    ev_c = json.loads((c / "evaluation.json").read_text(encoding="utf-8"))
    assert ev_c["episodes"] == ev["episodes"]

    capsys.readouterr()
    assert main(["evaluate", str(a), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["episodes"] == ev["episodes"] and data["ratio_min"] == ev["ratio_min"]
    assert main(["compare", str(a), str(c), "--out", str(tmp_path / "cmp")]) == 0
    assert "tiny_walk" in capsys.readouterr().out
