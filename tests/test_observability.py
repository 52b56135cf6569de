"""What a user watches (issue 23 item 2): the learning-curve metrics reach SB3's
logger and TensorBoard for PPO, A2C, SAC, TD3 and the baselines, next to SB3's own
``rollout/ep_rew_mean``; a resumed run's TensorBoard has each (tag, step) once; a
``creep train`` whose stderr is not a terminal prints one plain line per evaluation."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("tensorboard")

from train_configs import tiny_yaml

from creep_env.cli import main


def _scalars(tb: Path) -> dict[str, list[int]]:
    """Every scalar tag of the TensorBoard folder ``tb`` and its steps."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    (run,) = [p for p in tb.iterdir() if p.is_dir()]
    acc = EventAccumulator(str(run))
    acc.Reload()
    return {tag: [e.step for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def _config(tmp_path: Path, algo: str) -> Path:
    changes: dict[str, Any] = {"algo": algo, "log.tensorboard": True}
    if algo in ("sac", "td3"):
        changes |= {"ppo": None, "total_steps": 256}
        off = {"n_envs": 4, "learning_starts": 64, "gamma": 0.0, "gradient_steps": -1}
        changes |= {"offpolicy": {**off, "buffer_size": 300_000, "net_arch": [16]}}
    if algo == "a2c":
        changes |= {"ppo.batch_size": None, "ppo.n_epochs": None}
    if algo == "random":
        changes |= {"ppo": None}
    path = tmp_path / f"{algo}.yaml"
    path.write_text(tiny_yaml(changes), encoding="utf-8")
    return path


@pytest.mark.train
@pytest.mark.parametrize("algo", ["ppo", "sac", pytest.param("a2c", marks=pytest.mark.slow),
                                  pytest.param("td3", marks=pytest.mark.slow)])  # fmt: skip
def test_curve_metrics_reach_tensorboard(tmp_path: Path, algo: str) -> None:
    run = tmp_path / "run"
    assert main(["train", "--config", str(_config(tmp_path, algo)), "--out", str(run),
                 "--quiet"]) == 0  # fmt: skip
    tags = _scalars(run / "tb")
    assert {"curve/ratio_min", "curve/margin_mean", "curve/success"} <= tags.keys()
    assert "rollout/ep_rew_mean" in tags  # the adapters' Monitor-style info["episode"]
    assert tags["curve/ratio_min"][0] == 0


def test_baselines_log_the_same_metrics(tmp_path: Path) -> None:
    run = tmp_path / "run"
    args = ["baseline", "random", "--config", str(_config(tmp_path, "random"))]
    assert main([*args, "--out", str(run), "--quiet"]) == 0
    assert "curve/ratio_min" in _scalars(run / "tb")


@pytest.mark.train
def test_a_resumed_run_has_each_point_once(tmp_path: Path) -> None:
    from agents.config import load_config
    from agents.runs import lock_run
    from agents.train import learn, train

    cfg = load_config(_config(tmp_path, "ppo"))
    run = tmp_path / "run"
    with lock_run(run):  # a run killed after its checkpoint at 256: rows at 320 and 384
        learn(cfg, run, quiet=True, stop_at=384)
    (run / "checkpoints" / "step_384.json").unlink()  # its last checkpoint torn
    train(cfg, run, resume=True, quiet=True)
    steps = _scalars(run / "tb")["curve/ratio_min"]
    assert steps == sorted(set(steps)) and steps[-1] == cfg.total_steps


def test_plain_progress_lines_without_a_terminal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "run"
    assert main(["train", "--config", str(_config(tmp_path, "ppo")), "--out", str(run)]) == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if "env steps" in ln]
    assert len(lines) == 5  # rows at 0, 128, 256, 384, 512
    assert lines[-1].startswith("tiny: 512 env steps,") and "margin / optimum" in lines[-1]


def test_wandb_is_skipped_with_a_note_without_the_package(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "wandb", None)  # not installed, whatever the venv
    path = _config(tmp_path, "ppo")
    run = tmp_path / "run"
    args = ["train", "--config", str(path), "--out", str(run), "--quiet"]
    assert main([*args, "--set", "log.wandb={project: creep}"]) == 0
    err = capsys.readouterr().err
    assert "log.wandb is set but wandb is not installed; skipped" in err
    assert (run / "evaluation.json").exists()


def test_wandb_gets_the_run_and_its_callback(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """wandb's own client is not installed here: a stand-in records what it is given."""
    import sys
    import types

    from stable_baselines3.common.callbacks import BaseCallback

    calls: dict[str, Any] = {}

    class Session:
        def finish(self) -> None:
            calls["finished"] = True

    class WandbCallback(BaseCallback):
        def _on_step(self) -> bool:
            calls["steps"] = self.num_timesteps
            return True

    def init(**kwargs: Any) -> Session:
        calls["init"] = kwargs
        return Session()

    sb3 = types.SimpleNamespace(WandbCallback=WandbCallback)
    monkeypatch.setitem(sys.modules, "wandb", types.SimpleNamespace(init=init))
    monkeypatch.setitem(sys.modules, "wandb.integration", types.SimpleNamespace(sb3=sb3))
    monkeypatch.setitem(sys.modules, "wandb.integration.sb3", sb3)
    path = _config(tmp_path, "ppo")
    args = ["train", "--config", str(path), "--out", str(tmp_path / "run"), "--quiet"]
    assert main([*args, "--set", "log.wandb={project: creep, mode: offline}"]) == 0
    assert calls["init"]["project"] == "creep" and calls["init"]["sync_tensorboard"]
    assert calls["init"]["config"]["name"] == "tiny" and calls["finished"]
    assert calls["steps"] == 512


def test_the_score_is_logged_where_a_scored_id_has_the_run_settings(tmp_path: Path) -> None:
    """``curve/score`` is the normalised score of ``creep_env.scores`` at the curve's
    margin, logged only where a registered fixed-beta id has the run's settings."""
    from agents.config import load_config
    from agents.scoring import curve_scorer, scored_id
    from creep_env.scores import score

    at_09 = load_config(_config(tmp_path, "random"), {"env.beta": 0.9})
    assert scored_id(at_09) == "creep_env/CreepingGait-v0"
    scorer = curve_scorer(at_09)
    assert scorer is not None
    assert scorer({"margin_mean": 0.1}) == score("creep_env/CreepingGait-v0", 0.1)
    assert scored_id(load_config(_config(tmp_path, "random"))) is None  # beta 0.85: no id
    contextual = {"env.beta": None, "env.beta_range": [0.76, 0.98]}
    assert scored_id(load_config(_config(tmp_path, "ppo"), contextual)) is None
    raw = load_config(_config(tmp_path, "random"), {"env.beta": 0.9, "env.encoding": "raw"})
    assert scored_id(raw) == "creep_env/CreepingGaitRaw-v0"

    run = tmp_path / "run"
    args = ["baseline", "random", "--config", str(_config(tmp_path, "random"))]
    assert main([*args, "--set", "env.beta=0.9", "--out", str(run), "--quiet"]) == 0
    assert "curve/score" in _scalars(run / "tb")
