"""A key that the chosen algorithm does not read is refused, never ignored (issue 22
item 3): SB3 keywords are checked against the SB3 class's signature, our own keys
against the algorithms they apply to; run folders record only what was used."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from agents.config import ConfigError, applies, config_from_dict, config_to_dict, load_config
from creep_env.cli import main


def _write(tmp_path: Path, changes: dict[str, Any]) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(tiny_yaml(changes), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("changes", "needle"),
    [
        ({"algo": "a2c", "ppo.batch_size": None}, "ppo.n_epochs': does not apply to algo: a2c"),
        ({"algo": "a2c", "ppo.n_epochs": None}, "ppo.batch_size': does not apply to algo: a2c"),
        ({"algo": "sac"}, "algo: sac does not read the ppo section"),
        (
            {
                "ppo.vf_learning_rate": 1e-3,
                "algo": "a2c",
                "ppo.batch_size": None,
                "ppo.n_epochs": None,
            },
            "ppo.vf_learning_rate': a separate value-net step size is for algo: ppo",
        ),
        (
            {"ppo": None, "algo": "td3", "offpolicy.ent_coef": 0.1},
            "not a keyword of stable_baselines3.TD3",
        ),
        (
            {"ppo": None, "algo": "sac", "offpolicy.policy_delay": 2},
            "not a keyword of stable_baselines3.SAC",
        ),
        ({"ppo": None, "algo": "sac", "offpolicy.action_noise": 0.1}, "it is for td3"),
        ({"baseline.cma_popsize": 8}, "algo: ppo does not read the baseline section"),
    ],
)
def test_inapplicable_keys_are_one_line_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, Any], needle: str
) -> None:
    path = _write(tmp_path, changes)
    with pytest.raises(ConfigError, match=r"does not|not a keyword|it is for|is for algo"):
        load_config(path)
    assert main(["train", "--config", str(path), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err


def test_a_baseline_may_reuse_another_algorithms_config(tmp_path: Path) -> None:
    path = _write(tmp_path, {})
    cfg = load_config(path, {"algo": "random", "baseline.batch_size": 8})
    assert cfg.algo == "random" and cfg.baseline.batch_size == 8
    with pytest.raises(ConfigError, match=r"baseline\.cma_popsize"):
        load_config(path, {"algo": "random", "baseline.cma_popsize": 8})


def test_run_folders_record_the_sections_used() -> None:
    data = {"name": "x", "algo": "a2c", "env": {"beta": 0.9}, "ppo": {"n_steps": 2}}
    out = config_to_dict(config_from_dict(data))
    assert "offpolicy" not in out and "baseline" not in out
    assert "n_epochs" not in out["ppo"] and out["ppo"]["n_steps"] == 2
    assert config_to_dict(config_from_dict(out)) == out  # re-loadable as it is
    assert applies("ppo", "ppo.n_epochs") and not applies("a2c", "ppo.clip_range")
    assert applies("sac", "offpolicy.ent_coef") and not applies("td3", "offpolicy.use_sde")


def test_removed_options_read_only_at_their_neutral_value() -> None:
    data = {"name": "x", "env": {"beta": 0.9}, "ppo": {"scale_obs": False, "reward_scale": 1.0}}
    assert config_from_dict(data).ppo.n_envs == 64
    with pytest.raises(ConfigError, match=r"ppo\.scale_obs.*removed"):
        config_from_dict({**data, "ppo": {"scale_obs": True}})


@pytest.mark.parametrize(
    ("changes", "needle"),
    [
        ({"env.id": "creep_env/CreepingGaitMujoco-v0"}, "creep train runs ppo on the batched"),
        ({"ppo.n_steps": 10**9, "ppo.batch_size": 16}, "key 'ppo.n_steps': the buffer"),
        (
            {"ppo": None, "algo": "sac", "offpolicy.buffer_size": 10**11},
            "key 'offpolicy.buffer_size': the buffer of algo: sac would take",
        ),
    ],
)
def test_run_time_limits_fail_before_the_folder_exists(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, Any], needle: str
) -> None:
    pytest.importorskip("gymnasium")
    path = _write(tmp_path, changes)
    run = tmp_path / "r"
    assert main(["train", "--config", str(path), "--out", str(run), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and not run.exists()
