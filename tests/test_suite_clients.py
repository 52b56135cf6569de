"""Id-only clients: the CleanRL-style example on every id, rl_zoo3's own train entry
point with configs/zoo/ on every id and algorithm (slow), RecordVideo (video extra)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import yaml

from creep_env.envs import MUJOCO_ENV_ID, SCORED_IDS, WALK_ENV_ID

ROOT = Path(__file__).resolve().parents[1]
ZOO = ROOT / "configs" / "zoo"


def _load_example() -> Any:
    spec = importlib.util.spec_from_file_location(
        "cleanrl_ppo", ROOT / "examples" / "cleanrl_ppo.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cleanrl_ppo"] = mod
    spec.loader.exec_module(mod)
    return mod


def _ready(env_id: str) -> bool:
    return env_id != MUJOCO_ENV_ID or importlib.util.find_spec("mujoco") is not None


@pytest.mark.parametrize(
    "env_id",
    [pytest.param(i, marks=pytest.mark.slow) if i == MUJOCO_ENV_ID else i for i in SCORED_IDS],
)
def test_cleanrl_example_runs_unchanged_on_every_id(env_id: str) -> None:
    if not _ready(env_id):
        pytest.skip("mujoco not installed")
    pytest.importorskip("torch")
    mod = _load_example()
    steps = 64 if env_id == WALK_ENV_ID else 16  # walking episodes last several steps
    out = mod.main(
        [
            "--env-id", f"creep_env:{env_id}", "--total-timesteps", str(steps), "--num-envs", "2",
            "--num-steps", "4", "--update-epochs", "1", "--num-minibatches", "2",
            "--eval-episodes", "4", "--seed", "3",
        ]
    )  # fmt: skip
    assert out["env_steps"] == steps
    assert np.isfinite(out["eval_score"]) and np.isfinite(out["eval_return"])
    assert out["train_score"] is not None and np.isfinite(out["train_score"])


def test_cleanrl_example_is_seeded() -> None:
    pytest.importorskip("torch")
    mod = _load_example()
    argv = ["--total-timesteps", "32", "--num-envs", "4", "--num-steps", "4",
            "--update-epochs", "2", "--eval-episodes", "8", "--seed", "5"]  # fmt: skip
    assert mod.main(argv)["eval_return"] == mod.main(argv)["eval_return"]


def test_zoo_files_cover_every_id() -> None:
    for algo in ("ppo", "sac", "td3"):
        data = yaml.safe_load((ZOO / f"{algo}.yml").read_text())
        assert set(data) == set(SCORED_IDS), algo
        for env_id, hp in data.items():
            assert isinstance(hp["n_timesteps"], float)
            assert hp["gamma"] == (0.99 if env_id == WALK_ENV_ID else 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
@pytest.mark.parametrize("env_id", SCORED_IDS)
def test_rl_zoo3_train_entry_point(
    algo: str, env_id: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    if not _ready(env_id):
        pytest.skip("mujoco not installed")
    train_mod = pytest.importorskip("rl_zoo3.train")
    argv = ["rl_zoo3.train", "--algo", algo, "--env", env_id, "--gym-packages", "creep_env",
            "--conf-file", str(ZOO / f"{algo}.yml"), "--seed", "0", "-n", "64",
            "-f", str(tmp_path), "--eval-freq", "-1", "--num-threads", "1"]  # fmt: skip
    if algo != "ppo":
        argv += ["--hyperparams", "learning_starts:32"]
    monkeypatch.setattr(sys, "argv", argv)
    train_mod.train()
    name = env_id.replace("/", "-")
    run = tmp_path / algo / f"{name}_1"
    assert (run / f"{name}.zip").is_file()
    # rl_zoo3 writes the hyperparameters it used as a (python-tagged) list of pairs
    saved = yaml.load((run / name / "config.yml").read_text(), Loader=yaml.UnsafeLoader)
    assert dict(saved)["gamma"] == (0.99 if env_id == WALK_ENV_ID else 0.0)


@pytest.mark.slow  # ~6 s
def test_record_video_with_the_video_extra(tmp_path: Path) -> None:
    pytest.importorskip("moviepy")
    env = gym.make("creep_env:creep_env/CreepingGait-v0", render_mode="rgb_array")
    env = gym.wrappers.RecordVideo(env, str(tmp_path / "videos"), episode_trigger=lambda k: True)
    env.reset(seed=0)
    for _ in range(3):
        env.step(env.action_space.sample())
        env.reset()
    env.close()
    assert list((tmp_path / "videos").glob("*.mp4"))
