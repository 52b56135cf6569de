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

A2C = "stable_baselines3.A2C"
REFUSED = r"does not|not a keyword|it is for|is for algo|set by the run|not one of"


def _write(tmp_path: Path, changes: dict[str, Any]) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(tiny_yaml(changes), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("changes", "needle"),
    [
        ({"algo": "a2c", "ppo.batch_size": None}, "'ppo.n_epochs': not a keyword of " + A2C),
        ({"algo": "a2c", "ppo.n_epochs": None}, "'ppo.batch_size': not a keyword of " + A2C),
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
        (
            {"ppo": None, "algo": "td3", "offpolicy.activation": "relu"},
            "did you mean 'activation_fn'?",
        ),
        ({"ppo.seed": 3}, "'ppo.seed': set by the run (the top-level seed)"),
        ({"ppo.activation_fn": "sigmoid"}, "'ppo.activation_fn': 'sigmoid' is not one of"),
        ({"baseline.cma_popsize": 8}, "algo: ppo does not read the baseline section"),
    ],
)
def test_inapplicable_keys_are_one_line_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, Any], needle: str
) -> None:
    path = _write(tmp_path, changes)
    with pytest.raises(ConfigError, match=REFUSED):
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


def test_sb3_keywords_pass_through_with_sb3_defaults() -> None:
    from agents.config import sb3_value
    from agents.extensions import Clock
    from agents.models import sb3_kwargs

    data = {"name": "x", "algo": "a2c", "env": {"beta": 0.9}}
    data["ppo"] = {"n_steps": "1e1", "net_arch": [8], "activation_fn": "relu", "use_sde": True}
    cfg = config_from_dict(data)
    assert cfg.ppo.sb3 == {"n_steps": 10, "net_arch": [8], "activation_fn": "relu", "use_sde": True}
    assert sb3_value(cfg, "learning_rate") == 7e-4  # A2C's own default, not PPO's
    assert sb3_value(cfg, "gae_lambda") == 1.0
    kwargs = sb3_kwargs(cfg, Clock(horizon=100), action_dim=2)
    assert kwargs["n_steps"] == 10 and kwargs["use_sde"] is True and "net_arch" not in kwargs
    assert kwargs["policy_kwargs"]["net_arch"] == [8]
    assert kwargs["policy_kwargs"]["activation_fn"].__name__ == "ReLU"
    assert kwargs["learning_rate"](1.0) == 7e-4  # on the run's clock
    assert config_to_dict(cfg)["ppo"]["n_steps"] == 10  # recorded as given


@pytest.mark.parametrize(
    ("block", "needle"),
    [
        ({"net_arch": [64, 0]}, "'ppo.net_arch': 0 is out of range"),
        ({"gamma": 1.5}, "'ppo.gamma': 1.5 is out of range"),
        ({"ortho_init": 1}, "'ppo.ortho_init': expected bool"),
        ({"n_steps": 2.5}, "'ppo.n_steps': expected int"),
    ],
)
def test_sb3_values_are_typed_by_sb3_defaults(block: dict[str, Any], needle: str) -> None:
    with pytest.raises(ConfigError) as err:
        config_from_dict({"name": "x", "env": {"beta": 0.9}, "ppo": block})
    assert needle in str(err.value)


def test_old_run_folders_translate_to_sb3_names() -> None:
    from agents.config import translate_legacy

    sections = {"ppo": {"activation": "relu"}, "baseline": {}, "restarts": {}}
    off = {"activation": "tanh", "ent_coef": None, "action_noise": 0.1, "buffer_size": 8}
    data = {"algo": "sac", **sections, "offpolicy": off}
    out = translate_legacy(data)
    assert out["offpolicy"] == {"activation_fn": "tanh", "buffer_size": 8} and "ppo" not in out
    ppo = translate_legacy({**data, "algo": "ppo"})["ppo"]
    assert ppo == {"activation_fn": "relu"}
