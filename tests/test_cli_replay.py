"""``creep replay``: the walking env's return next to the formula's exact margin."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from creep_env.cli import main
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
        (["--stride", "5"], "does not fit"),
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
