"""``creep probe``, ``creep walk``, ``creep render``: output and one-line errors."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.cli import main
from creep_env.paper import eq78_gait
from creep_env.physics.cases import GAIT_1324

pytestmark = pytest.mark.physics


def _gait_file(tmp_path: Path, text: str, name: str = "gait.json") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_core_and_cli_work_without_mujoco() -> None:
    # the core package and ``creep --help`` must not need MuJoCo
    code = (
        "import sys; sys.modules['mujoco'] = None\n"
        "import creep_env, creep_env.envs\n"
        "from creep_env.cli import build_parser\n"
        "text = build_parser().format_help()\n"
        "assert all(c in text for c in ('probe', 'walk', 'render')), text\n"
        "assert 'creep_env.physics.model' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_probe_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _gait_file(tmp_path, eq78_gait(0.9).to_json())
    assert main(["probe", path, "--t", "0.45", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["stable"] is True
    assert rep["stance_legs"] == rep["contact_legs"] == [1, 3, 4]
    assert rep["margin_longitudinal"] == pytest.approx(0.2, abs=1e-3)
    assert rep["kinematic_static"] == pytest.approx(0.1414, abs=1e-4)


def test_probe_text_of_an_unstable_time(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _gait_file(tmp_path, GAIT_1324.to_json())
    assert main(["probe", path, "--t", "0.96"]) == 0
    out = capsys.readouterr().out
    assert "NOT stable" in out and "lost contact" in out


def test_walk_reports_tipping(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _gait_file(tmp_path, GAIT_1324.to_json())
    assert main(["walk", path, "--cycles", "1", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["tipped"] is True and rep["video"] is None
    assert rep["min_margin_longitudinal"] < 0.0


def test_walk_says_unstable_in_words_without_a_tip(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from creep_env.oracle import optimise_sequence

    gait = optimise_sequence("1432", 0.99).gait  # margin -0.01: rocks, does not fall
    assert gait is not None
    path = _gait_file(tmp_path, gait.to_json())
    assert main(["walk", path, "--cycles", "1"]) == 0
    out = capsys.readouterr().out
    assert "NOT statically stable" in out and "TIPPED" not in out


def test_walk_text_and_render_gif(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _gait_file(tmp_path, eq78_gait(0.9).to_json())
    assert main(["walk", path, "--cycles", "1"]) == 0
    out = capsys.readouterr().out
    assert "statically stable throughout" in out and "distance" in out
    gif = tmp_path / "crawl.gif"
    argv = ["render", path, "--out", str(gif), "--cycles", "0.25", "--width", "96"]
    try:
        status = main([*argv, "--height", "64", "--fps", "5"])
    finally:
        err = capsys.readouterr().err
    if status != 0 and "OpenGL" in err:
        pytest.skip(f"no headless OpenGL backend: {err.strip()}")
    assert status == 0, err
    assert gif.stat().st_size > 500


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["probe", "{gait}", "--t", "nan"], "--t nan is outside [0, 1]"),
        (["probe", "{gait}", "--t", "0.1", "--hold", "0"], "--hold"),
        (["walk", "{gait}", "--cycles", "-1"], "--cycles"),
        (["walk", "{gait}", "--stride", "0"], "--stride 0 is outside"),
        (["render", "{gait}", "--out", "{tmp}/x.avi"], ".mp4 or a .gif"),
        (["probe", "{missing}", "--t", "0.1"], "cannot read"),
        (["probe", "{hexapod}", "--t", "0.1", "--geometry", "{geometry}"], "legs"),
    ],
)
def test_bad_input_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    gait = _gait_file(tmp_path, eq78_gait(0.9).to_json())
    hexapod = _gait_file(
        tmp_path,
        json.dumps({"beta": 0.9, "gamma": [1] * 6, "delta": [0.25, -0.25] * 3, "phi": [0] * 6}),
        "hexapod.json",
    )
    geometry = _gait_file(
        tmp_path, json.dumps({"hip_x": [0.5, 0.5, -0.5, -0.5], "reach": 0.5}), "geometry.json"
    )
    values = {
        "gait": gait,
        "tmp": str(tmp_path),
        "missing": str(tmp_path / "nope.json"),
        "hexapod": hexapod,
        "geometry": geometry,
    }
    assert main([a.format(**values) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "internal error" not in err
