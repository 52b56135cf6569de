"""The minimum longitudinal margin as first written in plain Python (``margins`` before
the compiled engine): the reference the engine's phase route must equal bit for bit,
operation for operation (same event times, midpoints, pair sums and skipped phases)."""

from __future__ import annotations

import math

from creep_env.gait import EVENT_TOL, GaitFormula


def crossing_pairs(
    delta: tuple[float, ...] | list[float],
) -> tuple[list[tuple[int, int, float, float]], list[int]]:
    """Left-right foot pairs ``(i, j, w_i, w_j)`` (indices, left first) whose segment
    crosses the x axis at ``w_i x_i + w_j x_j``, and the indices of feet on the axis."""
    n = len(delta)
    pairs = [
        (i, j, -delta[j] / (delta[i] - delta[j]), delta[i] / (delta[i] - delta[j]))
        for i in range(n)
        if delta[i] > 0.0
        for j in range(n)
        if delta[j] < 0.0
    ]
    return pairs, [i for i in range(n) if delta[i] == 0.0]


def reference_min_longitudinal_margin(gait: GaitFormula, tol: float = EVENT_TOL) -> float:
    """Minimum over the cycle of the longitudinal stability margin (Eq. 6, Eq. 33).

    In a phase of length g whose cross-section at its midpoint is ``[a, b]`` the
    margin falls linearly towards both ends, so the phase's minimum is
    ``min(b, -a) - g / 2``.
    """
    phi, beta, gamma, delta = gait.phi, gait.beta, gait.gamma, gait.delta
    n = len(phi)
    times = sorted([*phi, *((p + b) % 1.0 for p, b in zip(phi, beta, strict=True))])
    m = len(times)
    pairs, axis = crossing_pairs(delta)
    best = math.inf
    for k in range(m):
        t0 = times[k]
        t1 = times[k + 1] if k + 1 < m else times[0] + 1.0
        g = t1 - t0
        if g <= tol:
            continue
        mid = t0 + 0.5 * g
        x = [0.0] * n
        down = [False] * n
        for i in range(n):
            u = (mid - phi[i]) % 1.0
            if u <= beta[i]:
                down[i] = True
                x[i] = gamma[i] - u
        a = math.inf
        b = -math.inf
        for i, j, wi, wj in pairs:
            if down[i] and down[j]:
                c = wi * x[i] + wj * x[j]
                if c < a:
                    a = c
                if c > b:
                    b = c
        if b == -math.inf:  # no foot down on one side: not straddling
            return -math.inf
        for i in axis:
            if down[i]:
                a = min(a, x[i])
                b = max(b, x[i])
        value = min(b, -a) - 0.5 * g
        if value < best:
            best = value
    return best
