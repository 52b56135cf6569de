"""What each run's deterministic policy played at one point of its learning curve, and
how the run ended: is the end already visible there?

Run from the repository root with the step and finished run folders, e.g.
``.venv/bin/python results/insects/at_step.py 98304 runs/insects_fifth/ppo_hexapod_512/*/seed_*/``
(``make.sh`` writes ``fifth_at_98304.md``). Everything is read from each run's
``progress.csv`` and ``evaluation.json``; nothing is recomputed. Per beta, the last lines
give the range of the margin at that step among the runs that ended in success and
among those that did not.
"""

from __future__ import annotations

import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

from tables import curve_row_at, print_header, runs_or_usage


def _row(run: Path, steps: int) -> tuple[float, int, bool, float, str]:
    ev: dict[str, Any] = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    at = curve_row_at(run, steps)
    beta = float(ev["points"][0]["beta"]) if len(ev["points"]) == 1 else float("nan")
    margin = float(at["margin_mean"])
    line = (
        f"| {beta:g} | {ev['seed']} | {at['sequences']} | {margin:.4f} "
        f"| {float(at['ratio_min']):.4f} | {', '.join(ev['sequences'])} "
        f"| {ev['ratio_min']:.4f} | {'yes' if ev['success'] else 'no'} |"
    )
    return beta, int(ev["seed"]), bool(ev["success"]), margin, line


def main(argv: list[str]) -> int:
    usage = "STEPS RUN_DIR [RUN_DIR ...]"
    if not runs_or_usage(argv[1:] if argv[:1] and argv[0].isdigit() else [], "at_step.py", usage):
        return 2
    steps = int(argv[0])
    rows = sorted(_row(Path(a), steps) for a in argv[1:])
    print_header(
        "at_step.py",
        [
            "beta",
            "seed",
            f"sequence at {steps:,}",
            "margin there",
            "margin / optimum there",
            "final sequence",
            "final margin / optimum",
            "success",
        ],
    )
    margins: dict[float, dict[bool, list[float]]] = defaultdict(lambda: defaultdict(list))
    for beta, _, ok, margin, line in rows:
        print(line)
        margins[beta][ok].append(margin)
    print()
    for beta, by in margins.items():
        parts = [
            f"{'successes' if ok else 'failures'} {min(ms):.4f}-{max(ms):.4f} ({len(ms)})"
            for ok, ms in sorted(by.items(), reverse=True)
        ]
        print(f"* beta = {beta:g}: margin at {steps:,} steps, " + "; ".join(parts))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
