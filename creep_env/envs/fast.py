"""One-pass evaluation of a decoded gait for the single environment's hot path.

``evaluate`` walks the sorted events of one cycle once and returns what the
environment's ``step`` needs: the minimum longitudinal margin, whether the gait is
creeping and singular, and the footfall sequence. It repeats the arithmetic of
``creep_env.margins.min_longitudinal_margin`` operation for operation (same event
times, same midpoints, same cross-section sums), so the margin is bit-identical to it,
and the flags follow ``GaitFormula.is_creeping`` / ``is_singular`` (same ``EVENT_TOL``
grouping). Plain Python floats: for 4-6 legs this beats building a ``GaitFormula`` and
calling the four functions separately by a factor of ~4 (tests check the agreement).

``OrderedEvaluator`` is the default step path: the same margin and flags for the gaits
of the ordered encoding, whose event order is known (creeping by construction, see
``docs/oracle.md`` section 2), at a fraction of the cost; see its docstring for why
the result is bit-identical to the general evaluator's.
"""

from __future__ import annotations

import itertools
import math

from creep_env.gait import EVENT_TOL, sequence_string
from creep_env.margins import crossing_pairs, static_margin

__all__ = ["Evaluator", "FastResult", "OrderedEvaluator", "evaluate"]

FastResult = tuple[float, float | None, bool, bool, str]
"""``(min longitudinal margin, min static margin or None, creeping, singular, sequence)``."""


class Evaluator:
    """``evaluate`` for one fixed ``delta`` (the geometry's), with its left-right pairs
    precomputed."""

    def __init__(self, delta: list[float], tol: float = EVENT_TOL) -> None:
        self.delta = list(delta)
        self.n = len(delta)
        self.pairs, self.axis = crossing_pairs(self.delta)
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


ORDERED_MIN_SWING = 1e-6
"""``OrderedEvaluator`` handles ``1 - beta >= ORDERED_MIN_SWING`` (swings far longer than
``EVENT_TOL`` and than rounding errors); closer to beta = 1 the general evaluator runs."""


class OrderedEvaluator:
    """Minimum longitudinal margin and singular flag of a gait of the ordered encoding.

    The ordered encoding's gaits are regular and creeping with touchdown gaps of at
    least one swing time ``1 - beta`` (``creep_env.envs.encodings``), so the cyclic event
    order is known (``docs/oracle.md`` section 2): leg 1 touches down at 0, then for
    k = 1..n-1 leg ``s_k`` lifts off at ``L_k = (p_k + beta) mod 1`` and touches down at
    ``p_k``, then leg 1 lifts off at ``beta``. Rounding can only swap a touchdown with the
    next lift-off when they (nearly) coincide, so the sorted event times are
    ``0, L_1, p_1, ...`` with each such pair in ``min``/``max`` order, and the swing
    phase of ``s_k`` is ``[max(p_{k-1}, L_k), min(p_k, L_{k+1})]`` (``L_n = beta``; leg 1's
    is ``[max(p_{n-1}, beta), 1]``).

    Same result as ``Evaluator`` bit for bit, because it repeats the general
    evaluator's arithmetic on the phases that can hold the minimum:

    * each swing phase (one foot up) is evaluated at its midpoint ``t0 + g/2`` with the
      feet at ``gamma - ((mid - phi) mod 1)`` and the value ``min(b, -a) - g/2``;
    * a phase with all n feet down never holds the minimum: its pattern contains the
      patterns of the swing phases on both sides, so its value exceeds theirs by at
      least one swing time ``1 - beta`` (far above rounding);
    * with Eq. 23's lateral positions every left-right edge crosses the axis at
      ``x_l/2 + x_r/2``, and rounding is monotone, so the cross-section is
      ``[min x_l/2 + min x_r/2, max x_l/2 + max x_r/2]``; with disjoint workspaces two
      same-side feet on the ground are at least one swing time apart along x, so the
      foremost foot down on a side is the lowest-numbered one and the rearmost the
      highest-numbered (four feet per phase, no search);
    * the gait is singular exactly when a touchdown and the next lift-off are within
      ``tol`` (the only events that can group), and creeping always.

    ``__call__`` returns None where these premises do not hold (``1 - beta <
    ORDERED_MIN_SWING``); the caller then uses ``Evaluator``. Tests check the equality
    on many thousands of random, singular and near-singular actions.
    """

    def __init__(self, delta: list[float], tol: float = EVENT_TOL) -> None:
        n = len(delta)
        h = delta[0]
        if not (h > 0.0 and all(d == (h if i % 2 == 0 else -h) for i, d in enumerate(delta))):
            raise ValueError("OrderedEvaluator needs Eq. 23's delta = (+h, -h, +h, -h, ...)")
        self.n = n
        self.tol = tol
        left = list(range(0, n, 2))
        right = list(range(1, n, 2))
        ext: list[tuple[int, int, int, int]] = []
        for up in range(n):
            lf = [i for i in left if i != up]
            rt = [i for i in right if i != up]
            ext.append((lf[0], lf[-1], rt[0], rt[-1]))
        self.extremes = ext
        """Per leg index up: (front left, rear left, front right, rear right) indices of
        the feet down during its swing."""

    def __call__(
        self,
        beta: float,
        gamma: list[float],
        phi: list[float],
        order: tuple[int, ...] | list[int],
        times: list[float],
    ) -> tuple[float, bool] | None:
        """``(min longitudinal margin, singular)`` of the ordered-encoding gait with leg
        indices ``order`` (legs 2..n in touchdown order, 0-based) touching down at
        ``times[1:]`` (``times[0] = 0``, leg 1), or None (see the class)."""
        if 1.0 - beta < ORDERED_MIN_SWING:
            return None
        n = self.n
        tol = self.tol
        ext = self.extremes
        best = math.inf
        singular = False
        prev_end = 0.0  # end of the previous swing phase (leg 1's, at 1 = 0)
        lift = (times[1] + beta) % 1.0
        for k in range(1, n + 1):
            if k < n:
                up = order[k - 1]
                p_prev = times[k - 1]
                t0 = lift if lift > p_prev else p_prev
                p_k = times[k]
                lift = (times[k + 1] + beta) % 1.0 if k + 1 < n else beta
                t1 = lift if lift < p_k else p_k
            else:
                up = 0
                p_prev = times[n - 1]
                t0 = beta if beta > p_prev else p_prev
                t1 = 1.0
            if t0 - prev_end <= tol:
                singular = True
            prev_end = t1
            g = t1 - t0
            hg = 0.5 * g
            mid = t0 + hg
            fl, rl, fr, rr = ext[up]
            u = mid - phi[fl]
            x_fl = gamma[fl] - (u if u >= 0.0 else u + 1.0)
            u = mid - phi[fr]
            x_fr = gamma[fr] - (u if u >= 0.0 else u + 1.0)
            u = mid - phi[rl]
            x_rl = gamma[rl] - (u if u >= 0.0 else u + 1.0)
            u = mid - phi[rr]
            x_rr = gamma[rr] - (u if u >= 0.0 else u + 1.0)
            b = 0.5 * x_fl + 0.5 * x_fr
            na = -(0.5 * x_rl + 0.5 * x_rr)
            value = (na if na < b else b) - hg
            if value < best:
                best = value
        return best, singular

    def quadruped_step(
        self, acts: list[float], constants: tuple[float, float, float, list[float], list[float]]
    ) -> tuple[list[float], list[float], tuple[int, ...], float, bool] | None:
        """``OrderedEncoding.decode_order`` followed by ``evaluate`` for n = 4, unrolled
        into one function (the default step path; same arithmetic in the same order).

        Args:
            acts: a cleaned action of the ordered encoding (11 floats in [-1, 1]).
            constants: ``OrderedEncoding.beta_constants(beta)``.

        Returns:
            ``(gamma, phi, order, min longitudinal margin, singular)``, or None where
            ``evaluate`` would be None.
        """
        beta, air, free, lo_beta, span_beta = constants
        if 1.0 - beta < ORDERED_MIN_SWING:
            return None
        # decode: legs 2..4 in ascending key order, ties to the lower leg
        k2, k3, k4 = acts[0], acts[1], acts[2]
        if k2 <= k3:
            if k3 <= k4:
                order: tuple[int, ...] = (1, 2, 3)
            elif k2 <= k4:
                order = (1, 3, 2)
            else:
                order = (3, 1, 2)
        elif k2 <= k4:
            order = (2, 1, 3)
        elif k3 <= k4:
            order = (2, 3, 1)
        else:
            order = (3, 2, 1)
        r0 = (acts[3] + 1.0) * 0.5
        r1 = (acts[4] + 1.0) * 0.5
        r2 = (acts[5] + 1.0) * 0.5
        total = r0 + r1 + r2 + (acts[6] + 1.0) * 0.5
        if total == 0.0:
            r0 = r1 = r2 = 0.25
        else:
            r0 /= total
            r1 /= total
            r2 /= total
        # touchdown times (< beta < 1 here: the decoder's clamp to 1 never applies)
        p1 = air + r0 * free
        p2 = p1 + (air + r1 * free)
        p3 = p2 + (air + r2 * free)
        phi = [0.0, 0.0, 0.0, 0.0]
        o1, o2, o3 = order
        phi[o1] = p1
        phi[o2] = p2
        phi[o3] = p3
        _, f1, f2, f3 = phi
        g0 = lo_beta[0] + span_beta[0] * ((acts[7] + 1.0) * 0.5)
        g1 = lo_beta[1] + span_beta[1] * ((acts[8] + 1.0) * 0.5)
        g2 = lo_beta[2] + span_beta[2] * ((acts[9] + 1.0) * 0.5)
        g3 = lo_beta[3] + span_beta[3] * ((acts[10] + 1.0) * 0.5)
        # evaluate: legs 0, 2 left, 1, 3 right
        tol = self.tol
        l1 = (p1 + beta) % 1.0
        l2 = (p2 + beta) % 1.0
        l3 = (p3 + beta) % 1.0
        # swing phases [start, end] of the legs at touchdown positions 1, 2, 3 and leg 1
        e1 = l2 if l2 < p1 else p1
        s2 = l2 if l2 > p1 else p1
        e2 = l3 if l3 < p2 else p2
        s3 = l3 if l3 > p2 else p2
        e3 = beta if beta < p3 else p3
        s4 = beta if beta > p3 else p3
        singular = l1 <= tol or s2 - e1 <= tol or s3 - e2 <= tol or s4 - e3 <= tol
        best = math.inf
        for up, t0, t1 in ((o1, l1, e1), (o2, s2, e2), (o3, s3, e3), (0, s4, 1.0)):
            hg = 0.5 * (t1 - t0)
            mid = t0 + hg
            # u = (mid - phi) mod 1: mid - phi if the leg was placed before mid, else + 1
            if up == 0:  # every other leg was placed before mid
                x1 = g1 - (mid - f1)
                x2 = g2 - (mid - f2)
                x3 = g3 - (mid - f3)
                b = 0.5 * x2 + 0.5 * x1
                na = -(0.5 * x2 + 0.5 * x3)
            else:
                x0 = g0 - mid  # leg 1, placed at 0
                if up == 1:
                    u = mid - f2
                    x2 = g2 - (u if u >= 0.0 else u + 1.0)
                    u = mid - f3
                    x3 = g3 - (u if u >= 0.0 else u + 1.0)
                    b = 0.5 * x0 + 0.5 * x3
                    na = -(0.5 * x2 + 0.5 * x3)
                elif up == 2:
                    u = mid - f1
                    x1 = g1 - (u if u >= 0.0 else u + 1.0)
                    u = mid - f3
                    x3 = g3 - (u if u >= 0.0 else u + 1.0)
                    b = 0.5 * x0 + 0.5 * x1
                    na = -(0.5 * x0 + 0.5 * x3)
                else:
                    u = mid - f1
                    x1 = g1 - (u if u >= 0.0 else u + 1.0)
                    u = mid - f2
                    x2 = g2 - (u if u >= 0.0 else u + 1.0)
                    b = 0.5 * x0 + 0.5 * x1
                    na = -(0.5 * x2 + 0.5 * x1)
            value = (na if na < b else b) - hg
            if value < best:
                best = value
        return [g0, g1, g2, g3], phi, order, best, singular
