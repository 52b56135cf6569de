"""`creep train` with the other stable-baselines3 algorithms (A2C, TD3, SAC): tiny runs
through the CLI, same run folder, evaluation and exact resume as PPO."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("yaml")

from creep_env.cli import main

TINY = """\
name: tiny_{algo}
algo: {algo}
seed: 0
total_steps: 384
env:
  beta: 0.9
  encoding: raw
  kwargs: {{reward: longitudinal_continued}}
ppo:
  n_envs: 16
  n_steps: 2
  net_arch: [16, 16]
offpolicy:
  n_envs: 4
  learning_rate: 1.0e-3
  buffer_size: 300_000
  learning_starts: 64
  batch_size: 32
  gradient_steps: -1
  gamma: 0.0
  net_arch: [16, 16]
log:
  eval_every: 128
  checkpoint_every: 192
  tensorboard: false
eval:
  figure: false
"""


def config(tmp_path: Path, algo: str) -> Path:
    """``TINY`` for ``algo``, without the section it does not read (refused)."""
    import yaml

    data = yaml.safe_load(TINY.format(algo=algo))
    del data["offpolicy" if algo in ("ppo", "a2c") else "ppo"]
    if algo == "a2c":  # as PPO: one step size, GAE and normalised advantages (not A2C's)
        data["ppo"] |= {"learning_rate": 3e-4, "gae_lambda": 0.95, "normalize_advantage": True}
    if algo == "td3":
        data["offpolicy"]["action_noise"] = 0.1
    p = tmp_path / f"{algo}.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return p


def gaits(run: Path) -> list[dict]:  # type: ignore[type-arg]
    ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    return [p["gait"] for p in ev["points"]]


@pytest.mark.train
@pytest.mark.parametrize(
    "algo",
    # a2c, td3 and sac (7-17 s each) run with the slow tests (make test)
    [
        pytest.param("a2c", marks=pytest.mark.slow),
        pytest.param("td3", marks=pytest.mark.slow),
        pytest.param("sac", marks=pytest.mark.slow),
    ],
)
def test_other_algorithms_train_evaluate_and_resume_exactly(tmp_path: Path, algo: str) -> None:
    cfg = config(tmp_path, algo)
    a, c = tmp_path / "a", tmp_path / "c"
    assert main(["train", "--config", str(cfg), "--out", str(a), "--quiet"]) == 0
    ev = json.loads((a / "evaluation.json").read_text(encoding="utf-8"))
    assert ev["algo"] == algo and ev["env_steps"] >= 384
    assert (a / "model.zip").is_file()
    if algo in ("td3", "sac"):
        assert list((a / "checkpoints").glob("step_*.buffer.pkl"))
    assert main(["evaluate", str(a), "--beta", "0.85", "--out", str(tmp_path / "ev")]) == 0

    # drop the end and the last checkpoint, resume from the first one
    assert main(["train", "--config", str(cfg), "--out", str(c), "--quiet"]) == 0
    assert gaits(c) == gaits(a)  # same seed, same gait
    for f in ("evaluation.json", "model.zip"):
        (c / f).unlink()
    ckpts = sorted((c / "checkpoints").glob("step_*.zip"), key=lambda p: int(p.stem[5:]))
    for f in (c / "checkpoints").glob(f"{ckpts[-1].stem}.*"):
        f.unlink()
    assert main(["train", "--resume", str(c), "--quiet"]) == 0
    assert gaits(c) == gaits(a)


def test_train_refuses_a_baseline_config(tmp_path: Path) -> None:
    cfg = config(tmp_path, "td3")
    out = str(tmp_path / "x")
    assert main(["train", "--config", str(cfg), "--set", "algo=cma", "--out", out]) == 2
