"""``creep replay``: the walking env's return next to the formula's exact margin."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from creep_env.cli import main
from creep_env.gait import GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.oracle import rank_sequences
from creep_env.paper import eq78_gait


def _write(tmp_path: Path, gait_json: str) -> str:
    path = tmp_path / "gait.json"
    path.write_text(gait_json, encoding="utf-8")
    return str(path)


def test_replay_json_keys_and_agreement(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for r in rank_sequences(4, 0.85, LegGeometry.default(4)):
        assert r.gait is not None
        path = _write(tmp_path, r.gait.to_json())
        assert main(["replay", path, "--json", "--cycles", "4"]) == 0
        rep = json.loads(capsys.readouterr().out)
        assert {"return", "margin_longitudinal", "sequence", "periodic"} <= set(rep)
        assert rep["return"] == pytest.approx(rep["margin_longitudinal"], abs=1e-9)
        assert rep["sequence"] == r.sequence and rep["periodic"] is True


def test_replay_eq78_at_the_longest_stroke(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    beta_env = 0.9
    stride = 3 - beta_env
    gait = eq78_gait(1 - (1 - beta_env) / stride)
    path = _write(tmp_path, gait.to_json())
    assert main(["replay", path, "--stride", str(stride), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["return"] == pytest.approx((3 * beta_env - 1) / 4, abs=1e-9)
    assert main(["replay", path, "--stride", str(stride)]) == 0
    out = capsys.readouterr().out
    assert "1423" in out and "periodic=yes" in out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--cycles", "x"], "not an integer"),
        (["--cycles", "0"], "--cycles 0 is outside [1, 5,000]"),
        (["--stride", "5", "--geometry", "default"], "does not fit"),
        (["--geometry", "/nonexistent/g.json"], "g.json"),
        (["--stride", "nan"], "--stride nan is outside"),
    ],
)
def test_replay_bad_input_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    path = _write(tmp_path, eq78_gait(0.9).to_json())
    assert main(["replay", path, *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize("stride", [1.0, 1.5])
def test_replay_walks_every_table_gait(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], stride: float
) -> None:
    """Every gait ``creep table --json`` prints (all six sequences, three betas) walks in
    the env, its workspaces widened where needed, and its return is the exact margin."""
    assert main(["table", "--json", "--beta", "0.8", "0.9", "0.95"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert len(rows) == 18
    n_widened = 0
    for row in rows:
        path = _write(tmp_path, json.dumps(row["gait"]))
        assert main(["replay", path, "--json", "--stride", str(stride)]) == 0
        rep = json.loads(capsys.readouterr().out)
        assert rep["return"] == pytest.approx(stride * row["oracle_margin"], abs=1e-9)
        assert rep["sequence"] == row["sequence"] and rep["periodic"] and not rep["fell"]
        geo = LegGeometry.from_dict(rep["geometry"])
        gait = GaitFormula.from_dict(row["gait"])
        for leg in range(1, 5):  # every stroke inside its (widened) workspace
            lo, hi = geo.workspace(leg)
            top = stride * gait.gamma[leg - 1]
            assert lo - 1e-12 <= top - stride * gait.beta[0] and top <= hi + 1e-12
            was = LegGeometry.default(4).workspace(leg)
            assert (str(leg) in rep["widened"]) == (geo.workspace(leg) != was)
        n_widened += bool(rep["widened"])
    assert n_widened >= 12  # 1342, 1432, 1324, 1234 at each beta do not fit [0, 2] / [-2, 0]


def test_replay_says_which_workspaces_it_widened(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ranked = {r.sequence: r for r in rank_sequences(4, 0.8, None)}
    gait = ranked["1324"].gait
    assert gait is not None
    path = _write(tmp_path, gait.to_json())
    assert main(["replay", path]) == 0
    out = capsys.readouterr().out
    assert out.startswith("workspaces widened to fit the gait")
    assert "leg 1: [0, 2] -> [-0.2, 2]" in out and "leg 3" not in out
    assert main(["replay", path, "--geometry", "default"]) == 2
    assert "leg 1's stroke [-0.2, 0.6] does not fit its workspace [0, 2]" in capsys.readouterr().err
    geo = tmp_path / "geo.json"
    geo.write_text(json.dumps({"hip_x": [0.9, 0.9, -0.8, -0.8], "reach": 1.2}), encoding="utf-8")
    assert main(["replay", path, "--geometry", str(geo), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["widened"] == {} and rep["return"] == pytest.approx(-0.2, abs=1e-9)


def test_replay_takes_the_gait_s_half_width(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, eq78_gait(0.9, delta=0.4).to_json())
    assert main(["replay", path]) == 0
    out = capsys.readouterr().out
    assert "half width 0.25 -> 0.4" in out and "widened" not in out
    assert main(["replay", path, "--geometry", "default"]) == 2
    assert "delta must be the geometry's lateral offsets" in capsys.readouterr().err


def test_replay_refuses_an_interfering_gait_in_overlapping_workspaces(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Leg 3 placed where leg 1 still stands passes it (Eq. 50-51): with widened,
    overlapping workspaces the env would not stop that, so the replay refuses it."""
    crawl = eq78_gait(0.8).to_dict()
    crawl["gamma"][2] = crawl["gamma"][0]
    path = _write(tmp_path, json.dumps(crawl))
    assert main(["replay", path]) == 2
    err = capsys.readouterr().err
    assert "the gait interferes (Eq. 50-51" in err and err.count("\n") == 1
