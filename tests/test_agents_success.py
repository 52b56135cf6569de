"""Success is judged against the oracle's best sequence(s) and optimum for the
environment's legs and body (agents.evaluate): the crawl 1423 for the quadruped, the
wave gait 164253 for the default hexapod, every tied sequence on a body with ties."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("yaml")

from agents.config import config_from_dict
from agents.evaluate import (
    OracleSource,
    evaluate_points,
    make_task,
    markdown_points,
    oracle_best,
)
from creep_env.gait import GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.oracle import optimise_sequence

ROOT = Path(__file__).resolve().parents[1]


class FixedGaits:
    """A gait source returning the oracle's optimum of one given sequence at each beta."""

    def __init__(self, sequence: str) -> None:
        self.sequence = sequence

    def gaits(self, task: Any, betas: Sequence[float]) -> list[GaitFormula]:
        out = []
        for b in betas:
            gait = optimise_sequence(self.sequence, float(b), task.geometry).gait
            assert gait is not None
            out.append(gait)
        return out


def task_of(n_legs: int, beta: float) -> Any:
    return make_task(config_from_dict({"env": {"beta": beta, "n_legs": n_legs}}, "test"))


@pytest.mark.parametrize("beta", [0.8, 0.9, 0.95])
def test_quadruped_best_is_the_crawl_at_table_i(beta: float) -> None:
    best = oracle_best(4, LegGeometry.default(4), beta)
    assert best.sequences == ("1423",)
    assert best.margin == pytest.approx(beta - 0.75, abs=1e-9)


def test_hexapod_best_is_the_wave_gait_and_its_optimum() -> None:
    # results/hexapod: 164253 alone, 3 beta/4 + 3/4 on the default body
    for beta in (0.85, 0.9, 0.95):
        best = oracle_best(6, LegGeometry.default(6), beta)
        assert best.sequences == ("164253",)
        assert best.margin == pytest.approx(0.75 * beta + 0.75, abs=1e-9)


def test_ties_all_count_as_best() -> None:
    tight = LegGeometry.from_dict(
        json.loads((ROOT / "results/hexapod/geometry_tight.json").read_text(encoding="utf-8"))
    )
    best = oracle_best(6, tight, 0.9)
    assert sorted(best.sequences) == ["143625", "152634", "154326", "162345"]
    assert best.margin == pytest.approx(0.2, abs=1e-9)


def test_unbounded_without_a_body_has_no_best() -> None:
    best = oracle_best(6, None, 0.9)
    assert best.sequences == () and best.margin is None


def test_hexapod_runner_up_above_99_percent_is_not_a_success() -> None:
    # at beta = 0.95 the runner-up 142536 reaches 1.45 / 1.4625 = 0.9915 of the optimum:
    # the margin alone would call it a success, the sequence does not
    task = task_of(6, 0.95)
    (p,) = evaluate_points(FixedGaits("142536"), task, [0.95])
    assert p["ratio"] == pytest.approx(1.45 / 1.4625) and p["ratio"] > 0.99
    assert p["best_sequences"] == ["164253"] and p["success"] is False
    (q,) = evaluate_points(OracleSource(), task, [0.95])
    assert q["sequence"] == "164253" and q["success"] is True
    assert q["ratio"] == pytest.approx(1.0, abs=1e-12)
    md = markdown_points([p, q])
    assert "oracle's best sequence(s)" in md and "| 142536 |" in md and "| no |" in md


def test_quadruped_success_unchanged() -> None:
    task = task_of(4, 0.9)
    (crawl,) = evaluate_points(OracleSource(), task, [0.9])
    assert crawl["sequence"] == "1423" and crawl["success"] is True
    (other,) = evaluate_points(FixedGaits("1342"), task, [0.9])
    assert other["success"] is False and other["best_sequences"] == ["1423"]
    assert "beta - 3/4" in markdown_points([crawl, other])


def test_compare_of_hexapod_runs_judges_and_draws_against_the_oracle(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import agents.compare
    from creep_env.cli import main

    monkeypatch.setattr(agents.compare, "_CURVE_POINTS", 3)  # 360 LPs instead of 2040

    cfg = tmp_path / "hex.yaml"
    cfg.write_text(
        "name: hex\nalgo: oracle\nenv:\n  beta: 0.9\n  n_legs: 6\neval:\n  figure: false\n",
        encoding="utf-8",
    )
    run = tmp_path / "runs" / "oracle"
    assert main(["baseline", "oracle", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    assert ev["success"] and ev["sequences"] == ["164253"]
    assert ev["points"][0]["best_sequences"] == ["164253"]
    assert "oracle's best sequence(s)" in (run / "evaluation.md").read_text(encoding="utf-8")
    out = tmp_path / "cmp"
    assert main(["compare", str(tmp_path / "runs"), "--out", str(out)]) == 0
    md = (out / "compare.md").read_text(encoding="utf-8")
    assert "one of the oracle's best sequences for the run's legs and body" in md
    assert (out / "margin_vs_beta.png").stat().st_size > 1000
