"""One-pass evaluation of a decoded gait for the single environment's hot path.

``evaluate`` walks the sorted events of one cycle once and returns what the
environment's ``step`` needs: the minimum longitudinal margin, whether the gait is
creeping and singular, and the footfall sequence. It repeats the arithmetic of
``creep_env.margins.min_longitudinal_margin`` operation for operation (same event
times, same midpoints, same cross-section sums), so the margin is bit-identical to it,
and the flags follow ``GaitFormula.is_creeping`` / ``is_singular`` (same ``EVENT_TOL``
grouping). Plain Python floats: for 4-6 legs this beats building a ``GaitFormula`` and
calling the four functions separately by a factor of ~4 (tests check the agreement).
"""

from __future__ import annotations

import itertools
import math

from creep_env.gait import EVENT_TOL, sequence_string
from creep_env.margins import static_margin

__all__ = ["Evaluator", "FastResult", "evaluate"]

FastResult = tuple[float, float | None, bool, bool, str]
"""``(min longitudinal margin, min static margin or None, creeping, singular, sequence)``."""

Pair = tuple[int, int, float, float]


def _pairs(delta: list[float]) -> tuple[list[Pair], list[int]]:
    n = len(delta)
    pairs = [
        (i, j, -delta[j] / (delta[i] - delta[j]), delta[i] / (delta[i] - delta[j]))
        for i in range(n)
        if delta[i] > 0.0
        for j in range(n)
        if delta[j] < 0.0
    ]
    return pairs, [i for i in range(n) if delta[i] == 0.0]


class Evaluator:
    """``evaluate`` for one fixed ``delta`` (the geometry's), with its left-right pairs
    precomputed."""

    def __init__(self, delta: list[float], tol: float = EVENT_TOL) -> None:
        self.delta = list(delta)
        self.n = len(delta)
        self.pairs, self.axis = _pairs(self.delta)
        self.tol = tol

    def __call__(
        self, beta: float, gamma: list[float], phi: list[float], static: bool = False
    ) -> FastResult:
        """Margins, flags and sequence of the regular gait ``(beta, gamma, delta, phi)``."""
        n = self.n
        tol = self.tol
        delta = self.delta
        pairs = self.pairs
        axis = self.axis
        lifts = [(p + beta) % 1.0 for p in phi]
        events = sorted(
            [(p, 0, i) for i, p in enumerate(phi)] + [(t, 1, i) for i, t in enumerate(lifts)]
        )
        times = [e[0] for e in events]
        m = 2 * n
        best = math.inf
        best_static = math.inf
        max_up = 0
        for k in range(m):
            t0 = times[k]
            t1 = times[k + 1] if k + 1 < m else times[0] + 1.0
            g = t1 - t0
            if g <= tol:
                continue
            mid = t0 + 0.5 * g
            us = [(mid - p) % 1.0 for p in phi]
            down = [u <= beta for u in us]
            n_up = n - sum(down)
            if n_up > max_up:
                max_up = n_up
            if static:
                mid2 = 0.5 * (t0 + t1)
                feet = [
                    (gamma[i] - (mid2 - phi[i]) % 1.0, delta[i])
                    for i in range(n)
                    if (mid2 - phi[i]) % 1.0 <= beta
                ]
                for shift in (t0 - mid2, t1 - mid2):
                    sm = static_margin([(xx - shift, yy) for xx, yy in feet])
                    if sm < best_static:
                        best_static = sm
            if best == -math.inf:
                continue
            x = [gg - u for gg, u in zip(gamma, us, strict=True)]
            cs = [wi * x[i] + wj * x[j] for i, j, wi, wj in pairs if down[i] and down[j]]
            if not cs:
                best = -math.inf
                continue
            a = min(cs)
            b = max(cs)
            for i in axis:
                if down[i]:
                    a = min(a, x[i])
                    b = max(b, x[i])
            value = min(b, -a) - 0.5 * g
            if value < best:
                best = value
        # singular: two legs' events in one instant (GaitFormula.event_groups)
        singular = False
        group = {events[0][2]}
        first_group: set[int] | None = None
        for prev, cur in itertools.pairwise(events):
            if cur[0] - prev[0] <= tol:
                group.add(cur[2])
            else:
                if first_group is None:
                    first_group = group
                elif len(group) > 1:
                    singular = True
                group = {cur[2]}
        if first_group is None:
            singular = len(group) > 1
        elif events[0][0] + 1.0 - events[-1][0] <= tol:
            singular = singular or len(first_group | group) > 1
        else:
            singular = singular or len(first_group) > 1 or len(group) > 1
        legs = sorted(range(1, n + 1), key=lambda leg: (phi[leg - 1], leg))
        seq = sequence_string(legs)
        return best, best_static if static else None, max_up <= 1, singular, seq


def evaluate(
    beta: float,
    gamma: list[float],
    delta: list[float],
    phi: list[float],
    static: bool = False,
    tol: float = EVENT_TOL,
) -> FastResult:
    """Margins, flags and sequence of the regular gait ``(beta, gamma, delta, phi)``.

    With ``static`` the minimum static margin (Def. 4) is computed too, exactly as
    ``creep_env.margins.min_static_margin`` does (same points, same ``static_margin``).
    """
    return Evaluator(delta, tol)(beta, gamma, phi, static)
