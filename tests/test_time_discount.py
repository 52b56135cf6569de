"""The semi-Markov discount ``ppo.discount_per_time`` (``agents.time_discount``) and the
late exploration schedule ``ppo.log_std_anneal_start`` of `creep train`."""

from __future__ import annotations

import io
import json
import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import yaml
from train_configs import tiny_yaml

from agents.config import WALK_ENV_ID, load_config
from agents.time_discount import TimeDiscountRolloutBuffer, time_discounted_gae
from creep_env.cli import main

TINY_WALK = {
    "name": "tiny_walk",
    "algo": "ppo",
    "total_steps": 1024,
    "env": {"id": WALK_ENV_ID, "beta": 0.9, "kwargs": {"start": "center", "window": 3.0}},
    "ppo": {
        "n_envs": 8,
        "n_steps": 32,
        "batch_size": 64,
        "n_epochs": 1,
        "net_arch": [16],
        "gamma": 0.9,
        "discount_per_time": True,
        "log_std_init": -0.5,
        "log_std_final": -4.0,
        "log_std_anneal_start": 0.5,
        "lr_schedule": "std",
        "learning_rate": 1e-3,
    },
    "log": {"eval_every": 256, "checkpoint_every": 256, "tensorboard": False},
    "eval": {"success_fraction": 0.95, "figure": False},
}


def random_rollout(rng: np.random.Generator, steps: int, envs: int) -> dict[str, np.ndarray]:
    return {
        "rewards": rng.normal(size=(steps, envs)).astype(np.float32),
        "values": rng.normal(size=(steps, envs)).astype(np.float32),
        "episode_starts": (rng.uniform(size=(steps, envs)) < 0.2).astype(np.float32),
        "last_values": rng.normal(size=envs).astype(np.float32),
        "dones": rng.uniform(size=envs) < 0.3,
    }


def test_unit_times_give_sb3s_own_gae() -> None:
    import torch
    from gymnasium import spaces
    from stable_baselines3.common.buffers import RolloutBuffer

    rng = np.random.default_rng(0)
    r = random_rollout(rng, 16, 3)
    box = spaces.Box(-1, 1, (2,), np.float32)
    buf = RolloutBuffer(16, box, box, gamma=0.97, gae_lambda=0.9, n_envs=3)
    buf.rewards, buf.values, buf.episode_starts = r["rewards"], r["values"], r["episode_starts"]
    buf.compute_returns_and_advantage(torch.as_tensor(r["last_values"]), r["dones"])
    ours = time_discounted_gae(
        r["rewards"], r["values"], r["episode_starts"], np.ones((16, 3)),
        r["last_values"], r["dones"], 0.97, 0.9,
    )  # fmt: skip
    np.testing.assert_allclose(ours, buf.advantages, rtol=1e-5, atol=1e-5)


def test_lambda_one_is_the_return_discounted_by_time() -> None:
    """With lambda = 1 and no bootstrap, the advantage plus the value is the sum of the
    episode's later rewards, each discounted by gamma to the power of the time to it."""
    rng = np.random.default_rng(1)
    n = 12
    rewards = rng.normal(size=(n, 1))
    values = rng.normal(size=(n, 1))
    dt = rng.choice([0.0, 0.3, 1.7], size=(n, 1))
    starts = np.zeros((n, 1))
    starts[5] = 1.0  # a new episode at step 5: steps 0-4 end with step 4
    gamma = 0.8
    adv = time_discounted_gae(rewards, values, starts, dt, np.zeros(1), np.ones(1, bool), gamma, 1)
    times = np.concatenate([[0.0], np.cumsum(dt[:, 0])])
    for t in range(n):
        end = 5 if t < 5 else n
        expect = sum(gamma ** (times[k] - times[t]) * rewards[k, 0] for k in range(t, end))
        assert adv[t, 0] + values[t, 0] == pytest.approx(expect, rel=1e-12, abs=1e-12)


def test_the_buffer_refuses_a_rollout_without_times() -> None:
    import torch
    from gymnasium import spaces

    box = spaces.Box(-1, 1, (2,), np.float32)
    buf = TimeDiscountRolloutBuffer(2, box, box, gamma=0.9, n_envs=2)
    buf.record_dt(np.array([0.5, 0.0]))
    with pytest.raises(ValueError, match="dt"):
        buf.record_dt(np.array([-1.0, 0.0]))
    with pytest.raises(RuntimeError, match="discount_per_time"):
        buf.compute_returns_and_advantage(torch.zeros(2), np.zeros(2, bool))


def test_the_walking_adapter_reports_the_time_between_decisions() -> None:
    from creep_env.envs.walk_sb3 import CreepingGaitWalkSB3VecEnv

    venv = CreepingGaitWalkSB3VecEnv(num_envs=4, beta=0.9)
    venv.seed(3)
    venv.reset()
    rng = np.random.default_rng(3)
    elapsed, ends, zeros = np.zeros(4), 0, 0
    for _ in range(400):
        _, _, dones, infos = venv.step(rng.uniform(-1, 1, (4, 2)).astype(np.float32))
        dt = np.array([info["dt"] for info in infos])
        assert np.all(dt >= 0.0)
        zeros += int(np.sum(dt == 0.0))
        elapsed += dt
        for k in np.flatnonzero(dones):  # the times sum to the episode's length
            assert elapsed[k] == pytest.approx(venv.venv.state.fin[1][k], abs=1e-9)
            elapsed[k], ends = 0.0, ends + 1
    assert ends > 0 and zeros > 0  # the start's decisions come at one instant


def test_config_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from agents.extensions.exploration import scheduled_log_std

    p = tmp_path / "walk.yaml"
    p.write_text(yaml.safe_dump(TINY_WALK), encoding="utf-8")
    cfg = load_config(p)
    assert scheduled_log_std(cfg, 256) is None  # learned during the first half
    assert scheduled_log_std(cfg, 512) == -0.5  # then from log_std_init, or
    assert scheduled_log_std(cfg, 768, np.array([-1.0, -2.0])).tolist() == [-2.5, -3.0]
    assert scheduled_log_std(cfg, 5000, -1.0) == -4.0

    from agents.extensions import Clock
    from agents.extensions.exploration import ExplorationSchedule, LateStdLR

    schedule = ExplorationSchedule(cfg, Clock(cfg.total_steps))
    lr = LateStdLR(1e-3, cfg, schedule)
    assert lr(1.0) == lr(0.5) == lr(0.0) == 1e-3  # the schedule has not started yet
    schedule.load_state_dict({"anneal_from": [-1.0, -2.0]})  # geometric mean of the stds: e^-1.5
    assert lr(0.75) == 1e-3
    assert lr(0.25) == pytest.approx(1e-3 * math.exp((-4.0 + 1.5) * 0.5))
    assert lr(0.0) == pytest.approx(1e-3 * math.exp(-4.0 + 1.5))

    bad = [
        (tmp_path / "a.yaml", tiny_yaml({"ppo.discount_per_time": True}), "discount_per_time"),
        (tmp_path / "b.yaml", tiny_yaml({"ppo.log_std_anneal_start": 0.5}), "anneal_start"),
        (tmp_path / "c.yaml", tiny_yaml({"ppo.log_std_anneal_start": 1.0}), "anneal_start"),
    ]
    for path, text, key in bad:
        path.write_text(text, encoding="utf-8")
        assert main(["train", "--config", str(path), "--out", str(tmp_path / "r")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and key in err and "Traceback" not in err


def log_std(model_zip: Path) -> list[float]:
    import torch

    with zipfile.ZipFile(model_zip) as z:
        state = torch.load(io.BytesIO(z.read("policy.pth")), weights_only=False)
    return [float(x) for x in state["log_std"]]


@pytest.mark.train
def test_training_with_both_resumes_exactly(tmp_path: Path) -> None:
    cfg = tmp_path / "walk.yaml"
    cfg.write_text(yaml.safe_dump(TINY_WALK), encoding="utf-8")
    a, c = tmp_path / "a", tmp_path / "c"
    assert main(["train", "--config", str(cfg), "--out", str(a), "--quiet"]) == 0
    # learned until step 512 (the schedule's origin, saved at that checkpoint), then
    # annealed: the last rollout starts at 768 = half way from 512 to 1024
    origin = np.array(log_std(a / "checkpoints" / "step_512.zip"))
    assert not np.allclose(origin, -0.5)  # it was learned
    expect = origin + (-4.0 - origin) * 0.5
    assert log_std(a / "model.zip") == pytest.approx(expect.tolist(), abs=1e-6)
    # the step size followed the std down from there (the last update at the end)
    from stable_baselines3 import PPO

    model = PPO.load(str(a / "model.zip"), device="cpu")
    lr_end = model.policy.optimizer.param_groups[0]["lr"]
    assert lr_end == pytest.approx(1e-3 * math.exp(-4.0 - float(np.mean(origin))), rel=1e-6)

    # resumed after the schedule started: it must know its origin
    assert main(["train", "--config", str(cfg), "--out", str(c), "--quiet"]) == 0
    for f in ("evaluation.json", "model.zip"):
        (c / f).unlink()
    assert main(["train", "--resume", str(c), "--quiet"]) == 0
    ev_a = json.loads((a / "evaluation.json").read_text(encoding="utf-8"))
    ev_c = json.loads((c / "evaluation.json").read_text(encoding="utf-8"))
    assert ev_c["episodes"] == ev_a["episodes"]
    assert log_std(c / "model.zip") == log_std(a / "model.zip")
