"""The extension seam (``agents.extensions``): each home-made technique resumes
exactly (a run stopped by ``learn(stop_at=...)`` and resumed equals the uninterrupted
run, to the last digit), its state round-trips, and the option table in
docs/agents.md is the generated one."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from train_configs import tiny_yaml

from agents.config import load_config

REPO = Path(__file__).resolve().parent.parent

EXTENSION_CONFIGS: dict[str, dict[str, Any]] = {
    "exploration_late": {
        "ppo.log_std_final": -4.0,
        "ppo.log_std_anneal_start": 0.3,
        "ppo.lr_schedule": "std",
    },
    "exploration_whole_run": {"ppo.log_std_final": -4.0, "ppo.lr_schedule": "linear"},
    "value_lr": {
        "ppo.log_std_final": -4.0,
        "ppo.lr_schedule": "std",
        "ppo.vf_learning_rate": 2.0e-3,
    },
    "bounded_mean": {"ppo.bounded_mean": True, "env.n_legs": 6, "env.beta": 0.9},
}
"""The per-time discount needs the walking env: tests/test_time_discount.py resumes it."""


def _curve(run: Path) -> list[dict[str, str]]:
    with open(run / "progress.csv", newline="", encoding="utf-8") as fh:
        return [{k: v for k, v in r.items() if k != "wall_time"} for r in csv.DictReader(fh)]


def _params(run: Path) -> dict[str, np.ndarray]:
    from stable_baselines3 import PPO

    model = PPO.load(str(run / "model.zip"), device="cpu")
    return {k: v.detach().numpy().copy() for k, v in model.policy.state_dict().items()}


@pytest.mark.train
@pytest.mark.parametrize("name", sorted(EXTENSION_CONFIGS))
def test_stop_and_resume_equals_the_uninterrupted_run(tmp_path: Path, name: str) -> None:
    from agents.runs import lock_run
    from agents.train import learn, train

    path = tmp_path / "c.yaml"
    path.write_text(tiny_yaml({"log.checkpoint_every": 0, **EXTENSION_CONFIGS[name]}))
    cfg = load_config(path)
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    train(cfg, whole, quiet=True)
    with lock_run(cut):
        stopped = learn(cfg, cut, quiet=True, stop_at=256)  # at a curve row, no checkpoint due
    assert stopped.last_row is not None and stopped.last_row["env_steps"] == 256
    assert stopped.model.num_timesteps == 256
    train(cfg, cut, resume=True, quiet=True)
    assert _curve(cut) == _curve(whole)
    a, b = _params(whole), _params(cut)
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    ev = [json.loads((r / "evaluation.json").read_text()) for r in (whole, cut)]
    assert [p["margin"] for p in ev[0]["points"]] == [p["margin"] for p in ev[1]["points"]]


def test_exploration_state_round_trips(tmp_path: Path) -> None:
    from agents.extensions import Clock, build_extensions

    path = tmp_path / "c.yaml"
    path.write_text(tiny_yaml(EXTENSION_CONFIGS["value_lr"] | {"ppo.log_std_anneal_start": 0.5}))
    exts = build_extensions(load_config(path), Clock(512))
    assert [e.name for e in exts] == ["exploration", "value_lr"]
    exploration = exts[0]
    exploration.load_state_dict({"anneal_from": [-1.0, -2.0]})
    state = exploration.state_dict()
    other = build_extensions(load_config(path), Clock(512))[0]
    other.load_state_dict(state)
    assert other.state_dict()["anneal_from"].tolist() == [-1.0, -2.0]


def test_docs_option_table_is_generated() -> None:
    from agents.extensions import option_table

    text = (REPO / "docs" / "agents.md").read_text(encoding="utf-8")
    assert option_table() in text, "run: python -m agents.extensions --markdown"
