"""Every seed of a set of finished runs, one row each: the gait the deterministic policy
plays, its margin over the oracle's optimum and when it first met the success criterion.

Run from the repository root with finished run folders, e.g.
``.venv/bin/python results/insects/seeds.py runs/insects_annealed/ppo_hexapod_annealed/*/seed_*``
(``make.sh`` writes ``seeds_annealed.md``). Rows are sorted by beta and seed; the last
lines count the successes per beta. Everything is read from each run's
``evaluation.json`` (written by ``creep train``); nothing is recomputed.
"""

from __future__ import annotations

import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

from tables import print_header, runs_or_usage


def _row(run: Path) -> tuple[float, int, bool, str]:
    ev: dict[str, Any] = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    points = ev["points"]
    beta = float(points[0]["beta"]) if len(points) == 1 else float("nan")
    steps = ev.get("steps_to_success")
    line = (
        f"| {beta:g} | {ev['seed']} | {', '.join(ev['sequences'])} | {ev['ratio_min']:.4f} "
        f"| {'yes' if ev['success'] else 'no'} "
        f"| {'-' if steps is None else f'{steps:,}'} | {ev['wall_time']:.0f} |"
    )
    return beta, int(ev["seed"]), bool(ev["success"]), line


def main(argv: list[str]) -> int:
    if not runs_or_usage(argv, "seeds.py"):
        return 2
    rows = sorted(_row(Path(a)) for a in argv)
    print_header(
        "seeds.py",
        ["beta", "seed", "sequence", "margin / optimum", "success", "env steps to 99%", "wall s"],
    )
    for *_, line in rows:
        print(line)
    wins: dict[float, list[bool]] = defaultdict(list)
    for beta, _, success, _ in rows:
        wins[beta].append(success)
    print()
    for beta in sorted(wins):
        print(f"- beta = {beta:g}: {sum(wins[beta])} of {len(wins[beta])} seeds succeed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
