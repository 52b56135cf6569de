"""Test cases for the physics: random (gait, time) pairs for Theorem 1, and a gait that tips.

Used by the tests and by `benchmarks/bench_physics.py`; plain numpy, no MuJoCo.
"""

from __future__ import annotations

import numpy as np

from creep_env.gait import GaitFormula
from creep_env.margins import static_margin

__all__ = ["GAIT_1324", "random_pairs", "uneven_pairs"]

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


def uneven_pairs(
    n: int, seed: int, gap: float = 0.0, irregular: float = 0.3
) -> list[tuple[GaitFormula, float, float]]:
    """``n`` random quadruped ``(gait, t, kinematic static margin)``, the margin at least
    ``gap`` strides from zero, with *uneven* lateral offsets: each foot's distance from
    the body's axis drawn on its own from [0.05, 0.5] strides (edges of the support
    pattern then cross the x axis at shallow angles, which magnifies errors of the
    longitudinal margin). Duty factors 0.5-1; a fraction ``irregular`` of the gaits
    draws one duty factor per leg; strokes anywhere in front [0, 1], hind [-1, 0];
    random phases and times."""
    rng = np.random.default_rng(seed)
    out: list[tuple[GaitFormula, float, float]] = []
    while len(out) < n:
        if rng.uniform() < irregular:
            betas = [float(b) for b in rng.uniform(0.5, 1.0, 4)]
        else:
            betas = [float(rng.uniform(0.5, 1.0))] * 4
        gamma = [
            float(rng.uniform(b, 1.0)) if i < 2 else float(rng.uniform(b - 1.0, 0.0))
            for i, b in enumerate(betas)
        ]
        side = [1.0, -1.0, 1.0, -1.0]
        delta = [s * float(rng.uniform(0.05, 0.5)) for s in side]
        phi = [0.0, *(float(p) for p in rng.uniform(0.0, 1.0, 3))]
        gait = GaitFormula(betas, gamma, delta, phi)
        t = float(rng.uniform(0.0, 1.0))
        margin = static_margin(list(gait.foot_positions(t).values()))
        if abs(margin) >= gap:
            out.append((gait, t, margin))
    return out
