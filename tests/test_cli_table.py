"""`creep table`: Table I beside the oracle, text and JSON, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from creep_env.cli import main
from creep_env.gait import GaitFormula
from creep_env.margins import min_longitudinal_margin
from creep_env.paper import TABLE_I


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, object]:
    assert main(["table", *argv, "--json"]) == 0
    data: dict[str, object] = json.loads(capsys.readouterr().out)
    return data


def test_default_text_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["table"]) == 0
    out = capsys.readouterr().out
    rows = [
        line.split()
        for line in out.splitlines()
        if line[:5].strip() in ("0.8", "0.85", "0.9", "0.95")
    ]
    assert len(rows) == 24
    for beta in ("0.8", "0.85", "0.9", "0.95"):
        first = next(r for r in rows if r[0] == beta)
        assert first[1:4] == ["1", "1423", "crawl"]
        assert first[-1] == "best" and "crawl," in first
    assert all("ok" in r for r in rows)
    assert "Table I" in out and "beta - 3/4" in out and "3/2 beta - 5/4" in out


def test_default_json_table(capsys: pytest.CaptureFixture[str]) -> None:
    rep = run_json(capsys)
    assert rep["n_legs"] == 4 and rep["geometry"] is None and rep["n_sequences"] == 6
    assert rep["betas"] == [0.8, 0.85, 0.9, 0.95]
    rows = rep["rows"]
    assert isinstance(rows, list) and len(rows) == 24
    keys = {
        "beta", "rank", "sequence", "name", "crawl", "best", "table_i", "closed_form_margin",
        "status", "oracle_margin", "difference", "certificate_ok", "message", "gait",
    }  # fmt: skip
    for row in rows:
        assert set(row) == keys
        assert row["status"] == "optimal" and row["certificate_ok"] is True
        assert str(TABLE_I[row["sequence"]]) == row["table_i"]
        assert abs(row["difference"]) < 1e-9
        assert row["best"] == (row["sequence"] == "1423") == row["crawl"]
        gait = GaitFormula.from_dict(row["gait"])
        assert min_longitudinal_margin(gait) == pytest.approx(row["oracle_margin"], abs=1e-9)


def test_infeasible_beta_is_a_row_not_a_crash(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["table", "--beta", "0.7", "0.9"]) == 0
    out = capsys.readouterr().out
    bad = [line for line in out.splitlines() if line.startswith("  0.7 ")]
    assert len(bad) == 6 and all("needs beta >= 0.75" in line for line in bad)
    rep = run_json(capsys, "--beta", "0.7")
    rows = rep["rows"]
    assert isinstance(rows, list)
    assert all(r["status"] == "infeasible" and r["oracle_margin"] is None for r in rows)
    assert all(r["closed_form_margin"] is None and not r["best"] for r in rows)


def test_hexapod_json_ranks_all_120(capsys: pytest.CaptureFixture[str]) -> None:
    rep = run_json(capsys, "--legs", "6", "--beta", "0.9")
    assert rep["geometry"] is not None and rep["n_sequences"] == 120
    rows = rep["rows"]
    assert isinstance(rows, list) and len(rows) == 120
    assert [r["rank"] for r in rows] == list(range(1, 121))
    assert rows[0]["sequence"] == "164253" and rows[0]["best"]
    assert sum(r["best"] for r in rows) == 1
    assert all(r["table_i"] is None and r["certificate_ok"] for r in rows)


def test_hexapod_text_shows_top(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["table", "--legs", "6", "--beta", "0.85", "0.95", "--top", "4"]) == 0
    out = capsys.readouterr().out
    assert out.count("116 more sequences") == 2
    assert "Table I" not in out


def test_hexapod_without_geometry_is_unbounded(capsys: pytest.CaptureFixture[str]) -> None:
    rep = run_json(capsys, "--legs", "6", "--geometry", "none", "--beta", "0.9")
    rows = rep["rows"]
    assert isinstance(rows, list)
    assert all(r["status"] == "unbounded" and r["oracle_margin"] is None for r in rows)
    assert "no upper bound" in rows[0]["message"]


def test_geometry_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "geo.json"
    path.write_text(json.dumps({"hip_x": [1, 1, -1, -1], "reach": 1, "half_width": 0.3}))
    rep = run_json(capsys, "--geometry", str(path), "--beta", "0.95")
    assert rep["n_legs"] == 4 and rep["geometry"] == {
        "hip_x": [1.0, 1.0, -1.0, -1.0],
        "reach": [1.0, 1.0, 1.0, 1.0],
        "half_width": 0.3,
    }
    rows = rep["rows"]
    assert isinstance(rows, list)
    assert all(abs(r["difference"]) < 1e-9 for r in rows)  # a long enough body: Table I
    assert rows[0]["gait"]["delta"] == [0.3, -0.3, 0.3, -0.3]


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--beta", "abc"], "not a number"),
        (["--beta", "1.5"], "outside (0, 1]"),
        (["--beta", "0"], "outside (0, 1]"),
        (["--beta", "nan"], "outside (0, 1]"),
        (["--legs", "5"], "even number of legs"),
        (["--legs", "2"], "even number of legs"),
        (["--legs", "six"], "not an integer"),
        (["--legs", "10"], "stops at 8 legs"),
        (["--legs", "1000000"], "stops at 8 legs"),
        (["--geometry", "/nonexistent/geo.json"], "cannot read"),
        (["--top", "-1"], "--top"),
    ],
)
def test_bad_input_one_line(
    argv: list[str], match: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["table", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("creep table: error: ")
    assert match in err and "Traceback" not in err and "internal error" not in err


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("{not json", "not valid JSON"),
        ("[1, 2]", "JSON object"),
        ('{"reach": 0.5}', "missing key(s) hip_x"),
        ('{"hip_x": [1, 1, -1, -1], "reach": 0.5, "colour": 1}', "unknown key"),
        ('{"hip_x": [1, 1, -1, -1], "reach": -0.5}', "reach must be > 0"),
        ('{"hip_x": ["a", 1, -1, -1], "reach": 0.5}', "bad geometry"),
        ('{"hip_x": null, "reach": 0.5}', "bad geometry"),
        ('{"hip_x": [1, 1, 0, 0, -1, -1], "reach": 0.5}', "6 legs"),
    ],
)
def test_bad_geometry_file(
    tmp_path: Path, content: str, match: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "geo.json"
    path.write_text(content)
    argv = ["table", "--geometry", str(path)]
    if "6 legs" in match:
        argv += ["--legs", "4"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err and "internal error" not in err


def test_entry_point_exit_status() -> None:
    ok = subprocess.run(
        [sys.executable, "-m", "creep_env.cli", "table", "--beta", "0.9"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert ok.returncode == 0 and "1423" in ok.stdout and ok.stderr == ""
    bad = subprocess.run(
        [sys.executable, "-m", "creep_env.cli", "table", "--beta", "x"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1


def test_geometry_below_table_i_is_explained(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """One-stride workspaces cut 1342/1243 above beta = 5/6; the row says why."""
    short = tmp_path / "short.json"
    short.write_text(json.dumps({"hip_x": [0.5, 0.5, -0.5, -0.5], "reach": 0.5}))
    assert main(["table", "--geometry", str(short), "--beta", "0.8", "0.9"]) == 0
    lines = capsys.readouterr().out.splitlines()
    noted = [line.split()[2] for line in lines if "below Table I" in line]
    assert noted == ["1342", "1243"]  # at beta = 0.9 only
    assert all(line.split()[0] == "0.9" for line in lines if "below Table I" in line)


def test_default_geometry_is_table_i(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["table", "--geometry", "default", "--beta", "0.8", "0.9"]) == 0
    assert "below Table I" not in capsys.readouterr().out
