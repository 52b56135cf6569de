"""`make results` still regenerates everything: every results make.sh parses, is run by
results/make.sh, and every script, config and sweep it names exists (the runs take
hours, so the paths are what a fast test can check)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
MAKES = [REPO / "results" / "make.sh", *sorted(REPO.glob("results/*/make.sh"))]
ASSIGN = re.compile(r"^([A-Z])=(\S+)", re.M)
INPUT = re.compile(r"(?:\$\{?[A-Z]\}?|results|configs|benchmarks)/[\w./=-]+\.(?:yaml|py|sh)\b")


def _rel(path: Path) -> str:
    return str(path.relative_to(REPO))


def _inputs(make: Path) -> list[str]:
    """The scripts, configs and sweeps a make.sh names, its one-letter variables expanded."""
    text = make.read_text(encoding="utf-8")
    env: dict[str, str] = {}
    for name, value in ASSIGN.findall(text):
        env[name] = re.sub(r"\$\{?([A-Z])\}?", lambda m: env.get(m.group(1), m.group(0)), value)
    out = []
    for token in INPUT.findall(text):
        out.append(re.sub(r"\$\{?([A-Z])\}?", lambda m: env.get(m.group(1), m.group(0)), token))
    return out


@pytest.mark.parametrize("make", MAKES, ids=_rel)
def test_make_sh_parses(make: Path) -> None:
    sh = shutil.which("sh")
    assert sh is not None
    out = subprocess.run([sh, "-n", str(make)], capture_output=True, text=True, check=False)
    assert out.returncode == 0, f"{_rel(make)}: {out.stderr}"


@pytest.mark.parametrize("make", MAKES, ids=_rel)
def test_every_named_input_exists(make: Path) -> None:
    named = _inputs(make)
    assert named, f"{_rel(make)}: names no script or config (the pattern is stale)"
    missing = [p for p in named if "$" in p or not (REPO / p).is_file()]
    assert not missing, f"{_rel(make)} names what is not there: {missing}"


def test_results_make_runs_every_study() -> None:
    top = (REPO / "results" / "make.sh").read_text(encoding="utf-8")
    for make in MAKES[1:]:
        assert f"sh {_rel(make)}" in top, f"results/make.sh does not run {_rel(make)}"
