"""examples/cleanrl_ppo.py's parser: every ``Args`` field, typed by its annotation."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def example() -> Any:
    pytest.importorskip("torch")
    spec = importlib.util.spec_from_file_location(
        "cleanrl_ppo", ROOT / "examples" / "cleanrl_ppo.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cleanrl_ppo"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_defaults_are_the_dataclass_defaults(example: Any) -> None:
    assert example.parse_args([]) == example.Args()


@pytest.mark.parametrize(
    ("argv", "field", "value"),
    [
        (["--target-kl", "0.02"], "target_kl", 0.02),
        (["--target-kl", "none"], "target_kl", None),
        (["--target-kl", "0.02", "--target-kl", "None"], "target_kl", None),  # back to None
        (["--anneal-lr", "false"], "anneal_lr", False),
        (["--norm-adv", "No"], "norm_adv", False),
        (["--clip-vloss", "1"], "clip_vloss", True),
        (["--num-envs", "3"], "num_envs", 3),
        (["--gamma", "0.99"], "gamma", 0.99),
        (["--env-id", "creep_env:creep_env/CreepingGaitWalk-v0"], "env_id",
         "creep_env:creep_env/CreepingGaitWalk-v0"),
    ],
)  # fmt: skip
def test_each_kind_of_field_parses(example: Any, argv: list[str], field: str, value: Any) -> None:
    args = example.parse_args(argv)
    assert getattr(args, field) == value and type(getattr(args, field)) is type(value)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--target-kl", "x"], "invalid float or none value: 'x'"),
        (["--anneal-lr", "maybe"], "'maybe' is not a boolean"),
        (["--num-envs", "2.5"], "invalid int value"),
    ],
)
def test_bad_values_are_usage_errors(
    example: Any, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    with pytest.raises(SystemExit) as exc:
        example.parse_args(argv)
    assert exc.value.code == 2 and message in capsys.readouterr().err


def test_help_shows_every_field_with_its_docstring(
    example: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit):
        example.parse_args(["--help"])
    out = " ".join(capsys.readouterr().out.split())
    for f in dataclasses.fields(example.Args):
        assert "--" + f.name.replace("_", "-") in out
    assert "stop an update past this approximate KL (None: never) (default: None)" in out
    assert "--target-kl FLOAT|none" in out and "--anneal-lr true|false" in out
