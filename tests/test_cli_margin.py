"""`creep margin`: text and JSON output, and one-line errors for bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from creep_env.cli import main

EQ78 = {
    "beta": 0.9,
    "gamma": [0.9, 0.9, 0.0, 0.0],
    "delta": [0.25, -0.25, 0.25, -0.25],
    "phi": [0.0, 0.5, 0.9, 0.4],
}


def _write(tmp_path: Path, data: object) -> str:
    path = tmp_path / "gait.json"
    path.write_text(json.dumps(data))
    return str(path)


def test_margin_json_reports_eq78(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["margin", _write(tmp_path, EQ78), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["sequence"] == "1423"
    assert rep["gait_name"] == "crawl"
    assert rep["creeping"] is True
    assert rep["singular"] is True
    assert rep["interference"] is False
    assert rep["margin_longitudinal"] == pytest.approx(0.15, abs=1e-12)
    # the triangle {1, 2, 3} at its start: COG 0.15 ahead of the rear edge 2-3, which
    # runs at 45 degrees (0.5 strides along x over 0.5 across), so 0.15 / sqrt(2)
    assert rep["margin_static"] == pytest.approx(0.15 / 2**0.5, abs=1e-12)
    assert min(p["longitudinal_start"] for p in rep["phases"]) == pytest.approx(0.15, abs=1e-12)
    assert all(isinstance(t, float) for t in rep["critical_times"])


def test_margin_text(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["margin", _write(tmp_path, EQ78)]) == 0
    out = capsys.readouterr().out
    assert "1423 (crawl)" in out
    assert "+0.150000" in out


def test_margin_non_straddling_reports_minus_inf(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    gait = dict(EQ78, phi=[0.0, 0.5, 0.95, 0.4])  # legs 1 and 3 both up for 0.05 cycles
    assert main(["margin", _write(tmp_path, gait), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["margin_longitudinal"] == "-inf"
    assert rep["creeping"] is False


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        (
            {"beta": 1.5, "gamma": [0, 0, 0, 0], "delta": [1, -1, 1, -1], "phi": [0, 0, 0, 0]},
            "beta[0]",
        ),
        (dict(EQ78, phi=[0.1, 0.5, 0.9, 0.4]), "phi[0]"),
        (dict(EQ78, gamma=[0.9, 0.9, 0.0]), "gamma"),
        (dict(EQ78, speed=1), "unknown key"),
        ([1, 2, 3], "JSON object"),
    ],
)
def test_margin_bad_input_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], data: object, fragment: str
) -> None:
    assert main(["margin", _write(tmp_path, data)]) == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert err.count("\n") == 1
    assert "Traceback" not in err


def test_margin_missing_file_and_bad_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["margin", str(tmp_path / "nope.json")]) == 2
    assert "cannot read" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text("{beta: 0.9")
    assert main(["margin", str(bad)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_margin_console_script_reads_stdin() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "creep_env.cli", "margin", "-", "--json"],
        input=json.dumps(EQ78),
        capture_output=True,
        text=True,
        check=True,
    )
    assert json.loads(proc.stdout)["sequence"] == "1423"
