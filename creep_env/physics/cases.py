"""Test cases for the physics: random (gait, time) pairs for Theorem 1, and a gait that tips.

Used by the tests and by `benchmarks/bench_physics.py`; plain numpy, no MuJoCo.
"""

from __future__ import annotations

import numpy as np

from creep_env.gait import GaitFormula
from creep_env.margins import static_margin

__all__ = ["GAIT_1324", "random_pairs"]

GAIT_1324 = GaitFormula(
    0.9, [0.95, 0.95, -0.05, -0.05], [0.25, -0.25, 0.25, -0.25], [0.0, 0.5, 0.25, 0.75]
)
"""Sequence 1324 at beta = 0.9 (best margin beta - 1 < 0, Table I): touchdowns 1, 3, 2, 4
with equal gaps 1/4 = (1 - beta) + slack, strokes centred in front [0, 1] and hind
[-1, 0] (inside ``LegGeometry.default(4)``); its minimum longitudinal margin is -0.175
strides."""


def random_pairs(n: int, seed: int, gap: float = 0.02) -> list[tuple[GaitFormula, float, float]]:
    """``n`` random quadruped ``(gait, t, kinematic static margin)`` with the margin at
    least ``gap`` strides from zero: duty factors 0.5-1, feet anywhere in front [0, 1],
    hind [-1, 0] (inside the default workspaces), lateral offsets 0.15-0.35, random phases
    and times (any support pattern: 2, 3 or 4 feet, stable or not)."""
    rng = np.random.default_rng(seed)
    out: list[tuple[GaitFormula, float, float]] = []
    while len(out) < n:
        beta = float(rng.uniform(0.5, 1.0))
        front = rng.uniform(beta, 1.0, 2)
        hind = rng.uniform(beta - 1.0, 0.0, 2)
        half = float(rng.uniform(0.15, 0.35))
        phi = [0.0, *(float(p) for p in rng.uniform(0.0, 1.0, 3))]
        gait = GaitFormula(
            beta, [front[0], front[1], hind[0], hind[1]], [half, -half, half, -half], phi
        )
        t = float(rng.uniform(0.0, 1.0))
        margin = static_margin(list(gait.foot_positions(t).values()))
        if abs(margin) >= gap:
            out.append((gait, t, margin))
    return out
