"""The octopod oracle (5040 creeping sequences) and the progress of long rankings."""

from __future__ import annotations

import io

import pytest

from creep_env.cli import core
from creep_env.geometry import LegGeometry
from creep_env.oracle import rank_sequences


def test_rank_progress_reports_every_lp_and_ranks_the_same() -> None:
    calls: list[tuple[int, int]] = []
    geo = LegGeometry.default(4)
    ranked = rank_sequences(4, 0.9, geo, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(k, 6) for k in range(1, 7)]
    assert [r.sequence for r in ranked] == [r.sequence for r in rank_sequences(4, 0.9, geo)]
    assert [r.margin for r in ranked] == [r.margin for r in rank_sequences(4, 0.9, geo)]


def test_table_shows_progress_on_a_terminal_only(monkeypatch: pytest.MonkeyPatch) -> None:
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(core, "_PROGRESS_MIN_LPS", 6)
    tty = Tty()
    monkeypatch.setattr("sys.stderr", tty)
    core.table_report(4, [0.9], None)
    assert tty.getvalue().endswith("creep table: beta=0.9: 6/6 LPs\n")
    pipe = io.StringIO()
    monkeypatch.setattr("sys.stderr", pipe)
    core.table_report(4, [0.9], None)
    assert pipe.getvalue() == ""


@pytest.mark.slow
def test_octopod_best_sequences_and_margin() -> None:
    """results/insects/octopod.md at beta = 0.9: 17542863 and the wave gait 18642753 tie
    at 2.7 strides on the default body; every one of the 5040 LPs is certified."""
    ranked = rank_sequences(8, 0.9, LegGeometry.default(8))
    assert len(ranked) == 5040 and all(r.status == "optimal" for r in ranked)
    assert all(r.certificate_ok() for r in ranked)
    top = ranked[0].margin
    assert top is not None and top == pytest.approx(2.7, abs=1e-9)
    best = sorted(r.sequence for r in ranked if r.margin is not None and top - r.margin <= 1e-9)
    assert best == ["17542863", "18642753"]
