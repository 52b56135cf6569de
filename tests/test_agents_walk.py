"""``agents.walk``: the walking env's PPO path, evaluation keys, config loading."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from agents.walk import evaluate_policy, load_walk_config, main

REPO = Path(__file__).resolve().parents[1]


def test_config_loads_and_rejects_unknown_keys(tmp_path: Path) -> None:
    cfg = load_walk_config(REPO / "configs" / "walk" / "ppo_walk.yaml")
    assert cfg["env"]["start"] == "center" and cfg["ppo"]["n_steps"] > 0
    bad = tmp_path / "bad.yaml"
    bad.write_text("total_step: 5\n", encoding="utf-8")
    with pytest.raises(ValueError, match="unknown key"):
        load_walk_config(bad)


def test_evaluation_keys_of_a_constant_policy() -> None:
    ev = evaluate_policy(lambda _o: np.ones(2, np.float32), {"beta": 0.95, "start": "center"}, 2)
    assert {"sequences", "ratio_min", "success", "optimum", "episodes"} <= set(ev)
    assert len(ev["episodes"]) == 3 and ev["scored_starts"] == "center"
    # full strokes from the centre: every foot in phase, the machine falls
    assert ev["episodes"][0]["fell"] and not ev["success"]
    assert ev["ratio_min"] == pytest.approx(-1.0 / 0.4625)


@pytest.mark.train
def test_train_writes_the_run_folder(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    cfg = tmp_path / "c.yaml"
    cfg.write_text(
        "total_steps: 2048\nn_envs: 8\neval_every: 1024\nenv: {beta: 0.9, start: center}\n"
        "ppo: {n_steps: 128, batch_size: 256, n_epochs: 1}\n",
        encoding="utf-8",
    )
    out = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--seed", "0", "--out", str(out)]) == 0
    ev = json.loads((out / "evaluation.json").read_text(encoding="utf-8"))
    assert {"sequences", "ratio_min", "success", "seed", "beta"} <= set(ev)
    assert (out / "curve.csv").read_text(encoding="utf-8").startswith("steps,seconds")
    assert main(["evaluate", str(out)]) == 0


def test_random_baseline_falls() -> None:
    assert main(["random", "--beta", "0.85", "--episodes", "20"]) == 0
