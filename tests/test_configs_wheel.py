"""The built wheel alone, in a clean venv with the [train] extra: `creep demo` finds its
config by name outside a checkout (issue 23 item 4). Slow: it builds the wheel and
installs torch's dependents into a fresh venv (torch itself pinned to the local build)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
# what the build reads; copied so that the build's egg-info and build/ stay out of the tree
BUILD_INPUTS = ("pyproject.toml", "setup.py", "README.md", "creep_env", "agents", "configs")

pytestmark = pytest.mark.slow


def _run(cmd: list[str], cwd: Path, timeout: float) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["OMP_NUM_THREADS"] = "1"
    out = subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )
    assert out.returncode in (0, 1), f"{cmd[:3]} failed:\n{out.stdout[-2000:]}{out.stderr[-3000:]}"
    return out


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    src, dist = tmp_path_factory.mktemp("src"), tmp_path_factory.mktemp("dist")
    for name in BUILD_INPUTS:
        if (REPO / name).is_dir():
            shutil.copytree(REPO / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(REPO / name, src / name)
    out = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(dist), "."], src, 600)
    assert out.returncode == 0
    assert "deprecat" not in (out.stdout + out.stderr).lower()  # e.g. a TOML-table license
    (built,) = dist.glob("creep_env-*.whl")
    return built


def test_wheel_holds_the_configs_and_no_top_level_configs(wheel: Path) -> None:
    import zipfile

    names = zipfile.ZipFile(wheel).namelist()
    shipped = {n for n in names if n.startswith("creep_env/configs/")}
    expected = {
        f"creep_env/configs/{p.relative_to(REPO / 'configs')}"
        for p in (REPO / "configs").rglob("*")
        if p.is_file()
    }
    assert shipped == expected
    assert not [n for n in names if n.startswith(("configs/", "results/", "tests/"))]


def test_creep_demo_from_the_wheel_outside_a_checkout(wheel: Path, tmp_path: Path) -> None:
    torch = pytest.importorskip("torch")  # its exact local build, so pip fetches no other
    venv, elsewhere = tmp_path / "venv", tmp_path / "elsewhere"
    elsewhere.mkdir()
    _run([sys.executable, "-m", "venv", str(venv)], tmp_path, 300)
    pins = tmp_path / "torch-pin.txt"
    pins.write_text(f"torch=={torch.__version__}\n")
    pip = [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet"]
    cons = ["-c", str(REPO / "constraints.txt"), "-c", str(pins)]
    assert _run([*pip, *cons, f"{wheel}[train]"], tmp_path, 1800).returncode == 0
    where = _run(
        [str(venv / "bin" / "python"), "-c", "import creep_env; print(creep_env.__file__)"],
        elsewhere,
        120,
    )
    assert Path(where.stdout.strip()).is_relative_to(venv)  # the wheel, not the checkout
    demo = _run([str(venv / "bin" / "creep"), "demo", "--quiet", "--out", "demo"], elsewhere, 1800)
    assert demo.returncode == 0, demo.stdout[-2000:]
    assert "creep_env/configs/default.yaml" in demo.stdout
    assert "comparison with the analytic optimum" in demo.stdout
    assert (elsewhere / "demo" / "compare").is_dir()
