"""Configs by name (creep_env.config_files): a path is a path, a name finds the maintained
config in the checkout or in the installed package, anything else is one line naming
the known names."""

from __future__ import annotations

from pathlib import Path

import pytest

from creep_env import config_files
from creep_env.config_files import (
    ConfigNotFoundError,
    config_dir,
    config_names,
    find_config,
    resolve_config,
)

REPO = Path(__file__).resolve().parents[1]


def test_the_checkout_configs_are_found() -> None:
    assert config_dir() == REPO / "configs"
    names = config_names()
    assert {"default", "ppo_ordered", "ppo_walk", "benchmark/ppo", "benchmark/sweep"} <= set(names)
    assert not any(n.startswith("sweep") for n in names)  # sweeps live in results/


@pytest.mark.parametrize(
    "ref", ["ppo_ordered", "ppo_ordered.yaml", "configs/ppo_ordered.yaml", Path("ppo_ordered")]
)
def test_a_name_finds_the_file_from_any_folder(
    ref: str | Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # outside the checkout: no configs/ here
    assert find_config(ref) == REPO / "configs" / "ppo_ordered.yaml"


def test_benchmark_names_and_an_existing_path(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert find_config("benchmark/ppo") == REPO / "configs" / "benchmark" / "ppo.yaml"
    assert find_config("configs/zoo/td3.yml") == REPO / "configs" / "zoo" / "td3.yml"
    mine = tmp_path / "ppo_ordered.yaml"  # a file of the user's shadows the shipped name
    mine.write_text("name: ppo_ordered\n")
    assert find_config("ppo_ordered.yaml") == Path("ppo_ordered.yaml")
    assert find_config(mine) == mine


@pytest.mark.parametrize(
    "ref", ["nope", "../pyproject.toml", "configs/../pyproject.toml", "", "/no/such"]
)
def test_unknown_is_one_line_listing_the_names(
    ref: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # "../x" must not escape the configs folder to the repo
    assert find_config(ref) is None
    with pytest.raises(ConfigNotFoundError, match="no such file, nor a config name") as err:
        resolve_config(ref)
    message = str(err.value)
    assert "\n" not in message and "default, " in message and "benchmark/ppo" in message


def test_installed_package_data_comes_first(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the layout of an installed wheel: creep_env/configs beside the modules
    package = tmp_path / "site-packages" / "creep_env"
    (package / "configs" / "benchmark").mkdir(parents=True)
    (package / "configs" / "default.yaml").write_text("name: default\n")
    (package / "configs" / "benchmark" / "ppo.yaml").write_text("name: ppo\n")
    monkeypatch.setattr(config_files, "_PACKAGE", package)
    assert config_dir() == package / "configs"
    assert config_names() == ["default", "benchmark/ppo"]
    monkeypatch.chdir(tmp_path)
    assert find_config("configs/default.yaml") == package / "configs" / "default.yaml"


def test_no_configs_anywhere(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # installed without package data and not in a checkout: a clear line, not a crash
    monkeypatch.setattr(config_files, "_PACKAGE", tmp_path / "creep_env")
    assert config_dir() is None and config_names() == []
    with pytest.raises(ConfigNotFoundError, match="no maintained configs found"):
        resolve_config("default")


def test_cli_names_the_known_configs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("stable_baselines3")
    from creep_env.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["train", "--config", "ppo_orderd"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("creep train: error: --config ppo_orderd: no such file")
    assert "ppo_ordered" in err and len(err.splitlines()) == 1
    assert main(["sweep", "benchmark/nope", "--dry-run"]) == 2
    assert "cannot read benchmark/nope" in capsys.readouterr().err


def test_cli_sweep_finds_a_shipped_sweep_by_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("yaml")
    from agents.sweep import load_sweep

    monkeypatch.chdir(tmp_path)  # its groups name configs/benchmark/*.yaml: shipped files
    sweep = load_sweep(resolve_config("benchmark/sweep"))
    assert sweep.groups and all(Path(g["config"]).is_file() for g in sweep.groups)
    assert {Path(g["config"]).parent for g in sweep.groups} == {REPO / "configs" / "benchmark"}
