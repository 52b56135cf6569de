"""Config loading and validation (agents.config): no torch needed, only PyYAML."""

from __future__ import annotations

from pathlib import Path

import pytest

yaml = pytest.importorskip("yaml")

from agents.config import (  # noqa: E402
    ConfigError,
    ExperimentConfig,
    config_from_dict,
    config_to_dict,
    dump_config,
    load_config,
    parse_override,
)

REPO = Path(__file__).resolve().parents[1]


def write(tmp_path: Path, text: str, name: str = "exp.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_defaults_load_from_an_empty_mapping_but_not_from_an_empty_file(tmp_path: Path) -> None:
    cfg = config_from_dict({})
    assert cfg == ExperimentConfig()
    assert cfg.eval_betas() == [0.9]
    with pytest.raises(ConfigError, match="empty config"):  # issue 10, D11
        load_config(write(tmp_path, ""))


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("learning_rate: 0.1\n", "learning_rate"),
        ("ppo:\n  learnin_rate: 0.1\n", "ppo.learnin_rate"),
        ("env:\n  bogus: 1\n", "env.bogus"),
    ],
)
def test_unknown_key_names_key_and_file(tmp_path: Path, text: str, key: str) -> None:
    p = write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_config(p)
    msg = str(err.value)
    assert f"'{key}'" in msg and str(p) in msg and "unknown key" in msg


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("total_steps: lots\n", "total_steps"),
        ("total_steps: 1.5\n", "total_steps"),
        ("ppo:\n  normalize_advantage: 1\n", "ppo.normalize_advantage"),
        ("ppo:\n  net_arch: 64\n", "ppo.net_arch"),
        ("ppo:\n  net_arch: [64, x]\n", "ppo.net_arch[1]"),
        ("env:\n  encoding: polar\n", "env.encoding"),
        ("env:\n  beta_range: [0.8]\n", "env.beta_range"),
        ("name: [a]\n", "name"),
    ],
)
def test_wrong_type_names_key_and_file(tmp_path: Path, text: str, key: str) -> None:
    p = write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_config(p)
    assert f"key '{key}'" in str(err.value) and str(p) in str(err.value)


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("total_steps: 0\n", "total_steps"),
        ("ppo:\n  learning_rate: -1e-3\n", "ppo.learning_rate"),
        ("ppo:\n  gamma: 1.5\n", "ppo.gamma"),
        ("eval:\n  success_fraction: 0\n", "eval.success_fraction"),
    ],
)
def test_out_of_range_names_key_and_file(tmp_path: Path, text: str, key: str) -> None:
    p = write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_config(p)
    assert f"key '{key}'" in str(err.value) and "out of range" in str(err.value)
    assert str(p) in str(err.value)


@pytest.mark.parametrize(
    ("text", "key", "why"),
    [
        ("env:\n  beta: 0.7\n", "env.beta", "creeping threshold"),
        ("env:\n  beta: 1.5\n", "env.beta", r"must be in \(0, 1\)"),
        ("env:\n  beta_range: [0.7, 0.9]\n", "env.beta_range", "creeping threshold"),
        ("env:\n  n_legs: 5\n", "env.n_legs", "even number"),
        ("eval:\n  betas: [0.9, 1.0]\n", "eval.betas", r"must be in \(0, 1\)"),
        ("eval:\n  betas: [0.7]\n", "eval.betas", "creeping threshold"),
        ("env:\n  n_legs: 6\neval:\n  betas: [0.8]\n", "eval.betas", "threshold 1 - 1/n = 0.833"),
    ],
)
def test_env_settings_are_checked_by_the_env_spec(
    tmp_path: Path, text: str, key: str, why: str
) -> None:
    p = write(tmp_path, text)
    with pytest.raises(ConfigError, match=why) as err:
        load_config(p)
    assert f"key '{key}'" in str(err.value) and str(p) in str(err.value)


def test_yaml_exponents_and_underscores_are_numbers(tmp_path: Path) -> None:
    # PyYAML reads 1e6 and 3e-4 as strings; the config accepts them on purpose.
    cfg = load_config(
        write(tmp_path, "total_steps: 1e6\nppo:\n  learning_rate: 3e-4\n  n_envs: 1_024\n")
    )
    assert cfg.total_steps == 1_000_000 and isinstance(cfg.total_steps, int)
    assert cfg.ppo.sb3["learning_rate"] == pytest.approx(3e-4)
    assert cfg.ppo.n_envs == 1024
    with pytest.raises(ConfigError, match="total_steps"):
        load_config(write(tmp_path, "total_steps: 1.5e3x\n", "b.yaml"))


def test_consistency_checks(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"ppo\.batch_size.*does not divide"):
        load_config(write(tmp_path, "ppo:\n  n_envs: 10\n  n_steps: 1\n  batch_size: 4\n"))
    with pytest.raises(ConfigError, match=r"exactly one of env\.beta and env\.beta_range"):
        load_config(write(tmp_path, "env:\n  beta: null\n", "c.yaml"))
    with pytest.raises(ConfigError, match=r"env\.beta_range.*empty or inverted"):
        load_config(write(tmp_path, "env:\n  beta_range: [0.9, 0.8]\n", "d.yaml"))
    with pytest.raises(ConfigError, match=r"needs a fixed env\.beta"):
        load_config(write(tmp_path, "algo: cma\nenv:\n  beta_range: [0.8, 0.9]\n", "e.yaml"))


def test_contextual_grid_and_overrides(tmp_path: Path) -> None:
    p = write(tmp_path, "env:\n  beta_range: [0.76, 0.98]\n")
    cfg = load_config(p, ["seed=3", "eval.n_grid=12", "ppo.net_arch=[32, 32]"])
    assert cfg.env.beta is None and cfg.contextual
    grid = cfg.eval_betas()
    assert len(grid) == 12 and grid[0] == 0.76 and grid[-1] == 0.98
    assert cfg.seed == 3 and cfg.ppo.sb3["net_arch"] == [32, 32]
    assert cfg.env_kwargs()["beta_range"] == (0.76, 0.98)
    with pytest.raises(ConfigError, match=r"--set.*ppo\.oops"):
        load_config(p, {"ppo.oops": 1})
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_override("seed")


def test_resolved_config_round_trips(tmp_path: Path) -> None:
    cfg = load_config(write(tmp_path, "env:\n  beta_range: [0.8, 0.9]\nseed: 7\n"))
    out = tmp_path / "resolved.yaml"
    dump_config(cfg, out)
    again = load_config(out)
    assert config_to_dict(again) == config_to_dict(cfg)


@pytest.mark.parametrize(
    "path",
    [  # sweep_experiment.yaml checks many LPs (~4 s): with the slow tests
        pytest.param(p, marks=pytest.mark.slow) if p.name == "sweep_experiment.yaml" else p
        for p in sorted((REPO / "configs").glob("*.yaml"))
    ],
    ids=lambda p: p.name,
)
def test_every_shipped_config_loads(path: Path) -> None:
    if path.name.startswith("sweep"):
        from agents.sweep import expand, load_sweep

        assert expand(load_sweep(path))
    else:
        load_config(path)


def test_every_config_key_is_documented() -> None:
    import dataclasses
    import typing

    docs = (REPO / "docs" / "agents.md").read_text(encoding="utf-8")

    def keys(cls: type, prefix: str = "") -> list[str]:
        out = []
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            if f.name == "sb3":  # the SB3 keywords passed through: one row per section
                out.append(f"{prefix}<SB3 keyword>")
            elif dataclasses.is_dataclass(hints[f.name]):
                out += keys(hints[f.name], f"{prefix}{f.name}.")
            else:
                out.append(f"{prefix}{f.name}")
        return out

    missing = [k for k in keys(ExperimentConfig) if f"| `{k}` |" not in docs]
    assert not missing, f"docs/agents.md lacks rows for {missing}"


def test_eval_betas_range_follows_the_number_of_legs() -> None:
    # 0.8 is a creeping duty factor of a quadruped (> 3/4), not of a hexapod (< 5/6)
    assert config_from_dict({"eval": {"betas": [0.8, 0.99]}}).eval.betas == [0.8, 0.99]
    cfg = config_from_dict({"env": {"n_legs": 6}, "eval": {"betas": [0.84]}})
    assert cfg.eval_betas() == [0.84]


def test_creeping_gait_exists_agrees_with_the_optimum() -> None:
    # check_runnable's cheap existence test (first positive sequence) = optimum > 0
    pytest.importorskip("gymnasium")
    from creep_env.envs.creeping_gait import GaitTask
    from creep_env.spec import TaskSpec

    for n, betas in ((4, (0.75, 0.8, 0.99)), (6, (0.8, 5 / 6, 0.84, 1.0))):
        task = GaitTask(TaskSpec(n_legs=n, encoding="raw", beta=0.5))
        for b in betas:
            opt = task.optimum(b)
            assert task.creeping_gait_exists(b) == (opt is not None and opt > 0.0), (n, b)
