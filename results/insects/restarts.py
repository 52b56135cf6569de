"""The choice made by each restarts run (``restarts.candidates``): every candidate's
footfall sequence and margin at the selection step, which one was kept, and how the run
ended.

Run from the repository root with finished run folders, e.g.
``.venv/bin/python results/insects/restarts.py runs/insects_sixth/ppo_hexapod_restarts/*/seed_*/``
(``make.sh`` writes ``restarts_sixth.md``). Everything is read from the runs' files
(``selection.json``, each candidate's ``progress.csv``, ``evaluation.json``); nothing
is recomputed. The last lines count, per beta, the runs whose candidates played
different sequences at the selection step, how often the kept one ended in success, and
the candidates' sequences there. The margins are shown over the optimum for reading;
the selection compared the margins themselves (the same order at one beta).
"""

from __future__ import annotations

import json
import sys
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from tables import curve_row_at, print_header, runs_or_usage


def _row(run: Path) -> tuple[float, int, str, bool, bool, list[str]]:
    ev: dict[str, Any] = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    sel: dict[str, Any] = json.loads((run / "selection.json").read_text(encoding="utf-8"))
    beta = float(ev["points"][0]["beta"]) if len(ev["points"]) == 1 else float("nan")
    cells, seqs = [], []
    for c in sel["candidates"]:
        row = curve_row_at(run / "candidates" / f"seed_{c['seed']}", int(c["env_steps"]))
        seqs.append(row["sequences"])
        mark = "**" if c["seed"] == sel["kept_seed"] else ""
        cells.append(f"{mark}{row['sequences']} {float(row['ratio_min']):.3f}{mark}")
    differ = len(set(seqs)) > 1
    line = (
        f"| {beta:g} | {ev['seed']} | {' / '.join(cells)} | {', '.join(ev['sequences'])} "
        f"| {ev['ratio_min']:.4f} | {'yes' if ev['success'] else 'no'} |"
    )
    return beta, int(ev["seed"]), line, differ, bool(ev["success"]), seqs


def main(argv: list[str]) -> int:
    if not runs_or_usage(argv, "restarts.py"):
        return 2
    rows = sorted(_row(Path(a)) for a in argv)
    print_header(
        "restarts.py",
        [
            "beta",
            "seed",
            "candidates at the selection step: sequence, margin / optimum (kept in bold)",
            "final sequence",
            "margin / optimum",
            "success",
        ],
    )
    per_beta: dict[float, list[tuple[bool, bool]]] = defaultdict(list)
    played: dict[float, Counter[str]] = defaultdict(Counter)
    for beta, _, line, differ, ok, seqs in rows:
        print(line)
        per_beta[beta].append((differ, ok))
        played[beta].update(seqs)
    print()
    for beta, runs in per_beta.items():
        split = [ok for differ, ok in runs if differ]
        census = ", ".join(f"{s} x{n}" for s, n in played[beta].most_common())
        print(
            f"* beta = {beta:g}: {sum(ok for _, ok in runs)} of {len(runs)} succeed; in "
            f"{len(split)} the candidates played different sequences at the selection "
            f"step, and {sum(split)} of those succeed. The candidates played {census}."
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
