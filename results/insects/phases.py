"""The footfall timing of each run's learned gait: touchdown phases in touchdown order
and the gaps between consecutive touchdowns (fractions of the cycle).

Run from the repository root with finished run folders, e.g.
``.venv/bin/python results/insects/phases.py runs/insects_sixth/ppo_hexapod_restarts/*/seed_*/``
(``make.sh`` writes ``phases_sixth.md``). Read from each run's ``evaluation.json`` (the
gait formula of its first evaluation beta); nothing is recomputed.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from tables import print_header, runs_or_usage


def _row(run: Path) -> tuple[float, int, str]:
    ev: dict[str, Any] = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    point = ev["points"][0]
    phi = [float(p) for p in point["gait"]["phi"]]
    order = sorted(range(len(phi)), key=lambda leg: phi[leg])
    gaps = [(phi[order[(k + 1) % len(order)]] - phi[order[k]]) % 1.0 for k in range(len(order))]
    line = (
        f"| {point['beta']:g} | {ev['seed']} | {point['sequence']} "
        f"| {' '.join(f'{phi[leg]:.3f}' for leg in order)} "
        f"| {' '.join(f'{g:.3f}' for g in gaps)} | {point['ratio']:.4f} |"
    )
    return float(point["beta"]), int(ev["seed"]), line


def main(argv: list[str]) -> int:
    if not runs_or_usage(argv, "phases.py"):
        return 2
    print_header(
        "phases.py",
        [
            "beta",
            "seed",
            "sequence",
            "touchdown phases, in order",
            "gaps to the next touchdown",
            "margin / optimum",
        ],
    )
    for _, _, line in sorted(_row(Path(a)) for a in argv):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
