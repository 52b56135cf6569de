"""The layout of configs/ and results/*/configs/: names match files, no two runs' names
collide, every sweep's configs exist, and configs/README.md lists what is at the top."""

from __future__ import annotations

import functools
import re
from pathlib import Path
from typing import Any

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
TOP = sorted((REPO / "configs").glob("*.yaml"))
BENCHMARK = sorted((REPO / "configs" / "benchmark").glob("*.yaml"))
STUDIES = sorted(REPO.glob("results/*/configs/*.yaml"))
MAX_TOP_LEVEL = 12  # issue 22: what a user should run, not every round's provenance


@functools.cache
def _read(path: Path) -> Any:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def _is_sweep(path: Path) -> bool:
    data = _read(path)
    return isinstance(data, dict) and "groups" in data


def _configs(paths: list[Path]) -> list[Path]:
    return [p for p in paths if not _is_sweep(p)]


def _sweeps(paths: list[Path]) -> list[Path]:
    return [p for p in paths if _is_sweep(p)]


def _rel(path: Path) -> str:
    return str(path.relative_to(REPO))


def test_the_layout_is_found() -> None:
    # guards the globs: an empty list would make every test below pass vacuously
    assert len(_configs(TOP)) >= 8 and _configs(BENCHMARK) and _configs(STUDIES)
    assert _sweeps(STUDIES) and _sweeps(BENCHMARK)


@pytest.mark.parametrize("path", _configs(TOP + BENCHMARK + STUDIES), ids=_rel)
def test_name_is_the_file_stem(path: Path) -> None:
    assert _read(path).get("name") == path.stem, f"{_rel(path)}: name must be {path.stem!r}"


@pytest.mark.parametrize(
    "paths", [TOP + STUDIES, BENCHMARK], ids=["configs+results", "configs/benchmark"]
)
def test_no_two_configs_share_a_name(paths: list[Path]) -> None:
    seen: dict[str, str] = {}
    for path in _configs(paths):
        name = _read(path)["name"]
        assert name not in seen, f"{_rel(path)} and {seen[name]} share the name {name!r}"
        seen[name] = _rel(path)


def test_no_sweep_at_the_top_level() -> None:
    assert not _sweeps(TOP), "sweeps live beside the make.sh that runs them"


@pytest.mark.parametrize("path", _sweeps(BENCHMARK + STUDIES), ids=_rel)
def test_every_sweep_config_exists(path: Path) -> None:
    known = {_rel(p) for p in _configs(TOP + BENCHMARK + STUDIES)}
    for i, group in enumerate(_read(path)["groups"]):
        cfg = group["config"]
        assert cfg in known, f"{_rel(path)}: groups[{i}] names {cfg}, not a config here"


@pytest.mark.parametrize("path", _configs(TOP + BENCHMARK + STUDIES), ids=_rel)
def test_every_config_loads(path: Path) -> None:
    from agents.config import load_config

    assert load_config(path).name == path.stem


@pytest.mark.parametrize("path", _sweeps(BENCHMARK + STUDIES), ids=_rel)
def test_every_sweep_expands(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from agents.sweep import expand, load_sweep

    monkeypatch.chdir(REPO)  # sweep files name configs from the repository root
    assert expand(load_sweep(path), check=False)


@pytest.mark.parametrize("path", _configs(TOP), ids=_rel)
def test_top_level_header_says_what_where(path: Path) -> None:
    header = re.match(r"(?:#.*\n)+", path.read_text(encoding="utf-8"))
    assert header, f"{_rel(path)}: starts without a header comment"
    text = header.group(0)
    assert "Achieves:" in text and "results/" in text, (
        f"{_rel(path)}: the header must say what it achieves and where its results are"
    )


def test_top_level_is_small_and_listed() -> None:
    assert len(TOP) <= MAX_TOP_LEVEL
    readme = (REPO / "configs" / "README.md").read_text(encoding="utf-8")
    listed = set(re.findall(r"^\| `([\w./]+)` \|", readme, flags=re.M))
    on_disk = {p.name for p in TOP} | {"benchmark/", "zoo/"}
    assert listed == on_disk, f"configs/README.md's table differs: {sorted(listed ^ on_disk)}"
