"""What lies between a learned gait and the optimum: the margin along the straight path in
phase space from a run's steady cycle to Eq. 78's crawl. Written to ``barrier.json``.

For each run folder the centre-start episode's steady cycle (``evaluation.json``, its
``gait``: a regular gait formula at the longest stroke, the placements of Eq. 78) is
moved to Eq. 78's phases at the same duty factor in ``--points`` equal steps, each leg
along the shorter way round the cycle, and the exact absolute margin (stride times
``min_longitudinal_margin``, which ``creep replay`` ties to the env's return) is
computed at every step, floored at -1 like the return (a fall: some pattern does not
straddle the x axis). A path that falls to the floor is a barrier between the two gaits
for a policy that moves its timing gradually (a search along this path only; other
paths may be lower or higher).

Run: ``python results/walk/barrier.py runs/walk_tuned/b85_s1 [...] > results/walk/barrier.json``.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from creep_env.gait import GaitFormula
from creep_env.margins import min_longitudinal_margin
from creep_env.paper import eq78_gait

FLOOR = -1.0


def margin(gait: GaitFormula, stride: float) -> float:
    m = stride * min_longitudinal_margin(gait)
    return max(m, FLOOR) if math.isfinite(m) else FLOOR


def path(run: Path, points: int) -> dict[str, Any]:
    ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    e = ev["episodes"][0]
    g, stride = e["gait"], float(e["period"])
    duty = float(g["beta"][0])
    target = eq78_gait(duty)
    start = np.array(g["phi"])
    shift = (np.array(target.phi) - start + 0.5) % 1.0 - 0.5  # the shorter way round
    margins = []
    for s in np.linspace(0.0, 1.0, points):
        phi = (start + s * shift) % 1.0
        gait = GaitFormula(g["beta"], g["gamma"], g["delta"], [0.0, *phi[1:].tolist()])
        margins.append(margin(gait, stride))
    low = int(np.argmin(margins))
    return {
        "run": run.name,
        "beta": ev["beta"],
        "learned_phases": [round(p, 4) for p in g["phi"]],
        "eq78_phases": [round(p, 4) for p in target.phi],
        "learned_margin": margins[0],
        "eq78_margin": margins[-1],
        "path_min": margins[low],
        "path_min_at": round(low / (points - 1), 3),
        "falls_on_path": sum(m <= FLOOR for m in margins),
        "points": points,
        "margins": [round(m, 6) for m in margins],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--points", type=int, default=101)
    args = parser.parse_args()
    runs = [r for r in args.runs if (r / "evaluation.json").exists()]  # finished runs
    out = [path(r, args.points) for r in runs if _gait(r) is not None]
    print(json.dumps(out, indent=1))


def _gait(run: Path) -> Any:
    """The centre-start episode's steady cycle (None for a fall)."""
    return json.loads((run / "evaluation.json").read_text(encoding="utf-8"))["episodes"][0]["gait"]


if __name__ == "__main__":
    main()
