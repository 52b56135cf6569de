"""The exploration schedule ``ppo.log_std_final`` of `creep train`: the policy's log
std is frozen and moved linearly from ``log_std_init`` to ``log_std_final`` over the
run; a resumed run continues exactly as the uninterrupted one."""

from __future__ import annotations

import io
import json
import math
import zipfile
from pathlib import Path

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from creep_env.cli import main


def schedule_config(tmp_path: Path, **changes: object) -> Path:
    p = tmp_path / "tiny.yaml"
    settings = {
        "env.encoding": "raw",
        "env.kwargs": {"reward": "longitudinal_continued", "phase_actions": "wrap"},
        "ppo.log_std_init": -1.0,
        "ppo.log_std_final": -5.0,
        **changes,
    }
    text = tiny_yaml({k: v for k, v in settings.items() if v is not None})
    p.write_text(text, encoding="utf-8")
    return p


def test_schedule_values_and_config_checks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from agents.config import load_config
    from agents.extensions.exploration import scheduled_log_std

    cfg = load_config(schedule_config(tmp_path))
    assert scheduled_log_std(cfg, 0) == -1.0
    assert scheduled_log_std(cfg, 256) == pytest.approx(-3.0)
    assert scheduled_log_std(cfg, 512) == -5.0
    assert scheduled_log_std(cfg, 10_000) == -5.0  # held at the end
    learned = load_config(schedule_config(tmp_path, **{"ppo.log_std_final": None}))
    assert scheduled_log_std(learned, 256) is None

    bad = schedule_config(tmp_path, **{"ppo.use_sde": True})
    assert main(["train", "--config", str(bad), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ppo.log_std_final" in err and "Traceback" not in err


def log_std(model_zip: Path) -> list[float]:
    import torch

    with zipfile.ZipFile(model_zip) as z:
        state = torch.load(io.BytesIO(z.read("policy.pth")), weights_only=False)
    return [float(x) for x in state["log_std"]]


def gaits(run: Path) -> list[dict]:  # type: ignore[type-arg]
    data = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    return [p["gait"] for p in data["points"]]


def assert_resume_is_exact(cfg: Path, c: Path, a: Path) -> None:
    """Train ``cfg`` (seed 1) into ``c``, cut it back to its step-256 checkpoint,
    resume it: it must end as the uninterrupted run ``a`` (same gaits, same log std)."""
    assert main(["train", "--config", str(cfg), "--seed", "1", "--out", str(c), "--quiet"]) == 0
    for f in ("evaluation.json", "model.zip"):
        (c / f).unlink()
    for f in (c / "checkpoints").glob("step_512.*"):
        f.unlink()
    assert main(["train", "--resume", str(c), "--quiet"]) == 0
    assert gaits(c) == gaits(a)
    assert log_std(c / "model.zip") == log_std(a / "model.zip")


@pytest.mark.train
def test_log_std_follows_the_schedule_and_resume_is_exact(tmp_path: Path) -> None:
    cfg = schedule_config(tmp_path)
    a = tmp_path / "a"
    assert main(["train", "--config", str(cfg), "--seed", "1", "--out", str(a), "--quiet"]) == 0
    # 64 steps per rollout: the last rollout starts at 448 of 512 steps
    expected = -1.0 + (-5.0 + 1.0) * 448 / 512
    assert log_std(a / "model.zip") == pytest.approx([expected] * 7, abs=1e-6)
    assert log_std(a / "checkpoints" / "step_256.zip") == pytest.approx([-3.0] * 7, abs=1e-6)

    assert_resume_is_exact(cfg, tmp_path / "c", a)


def test_lr_schedule_std_follows_the_exploration_std(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from agents.config import load_config
    from agents.extensions import Clock
    from agents.extensions.exploration import ExplorationSchedule

    cfg = load_config(
        schedule_config(tmp_path, **{"ppo.lr_schedule": "std", "ppo.learning_rate": 1e-3})
    )
    clock = Clock(cfg.total_steps)
    lr = ExplorationSchedule(cfg, clock).learning_rate()
    for fraction in (0.0, 0.5, 1.0):  # of the horizon, on the run's clock
        clock.steps = int(fraction * cfg.total_steps)
        std_ratio = math.exp(-4.0 * fraction)  # std / initial std, log std -1 -> -5
        assert lr(0.123) == pytest.approx(1e-3 * std_ratio)  # SB3's own progress is ignored

    bad = schedule_config(tmp_path, **{"ppo.lr_schedule": "std", "ppo.log_std_final": None})
    assert main(["train", "--config", str(bad), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ppo.lr_schedule" in err and "Traceback" not in err


@pytest.mark.train
def test_vf_learning_rate_has_its_own_group_loads_and_resumes(tmp_path: Path) -> None:
    from stable_baselines3 import PPO

    from agents.value_lr import value_parameters

    changes = {
        "ppo.lr_schedule": "std",
        "ppo.learning_rate": 1e-3,
        "ppo.vf_learning_rate": 2e-3,
        "ppo.vf_lr_schedule": "constant",
    }
    cfg = schedule_config(tmp_path, **changes)
    a = tmp_path / "a"
    assert main(["train", "--config", str(cfg), "--seed", "1", "--out", str(a), "--quiet"]) == 0
    model = PPO.load(str(a / "model.zip"), device="cpu")  # as `creep evaluate` loads it
    policy_group, value_group = model.policy.optimizer.param_groups
    assert {id(p) for p in value_group["params"]} == {id(p) for p in value_parameters(model.policy)}
    # the last update ran at the end (progress remaining 0): the value net's constant
    # step, the policy's proportional to the std (log std -1 -> -5)
    assert value_group["lr"] == pytest.approx(2e-3)
    assert policy_group["lr"] == pytest.approx(1e-3 * math.exp(-4.0))

    assert_resume_is_exact(cfg, tmp_path / "c", a)
    bad = schedule_config(tmp_path, **{**changes, "algo": "a2c"})
    assert main(["train", "--config", str(bad), "--out", str(tmp_path / "r"), "--quiet"]) == 2
