"""The extreme-feet reduction that the engine's ``_phases_sides`` relies on: with one
lateral offset per side (Eq. 23) the cross-section of a pattern comes from the extreme
feet of each side, bit for bit the loop over every left-right pair of
``margins.longitudinal_margin``. Checked here on two plain-numpy forms of it (test-only
code: the library computes it in ``creep_env.engine``)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from creep_env.margins import longitudinal_margin

Point = tuple[float, float]


def longitudinal_margin_sides(
    left: Sequence[float], right: Sequence[float], y_left: float, y_right: float
) -> float:
    """``longitudinal_margin`` of feet at ``(x, y_left)`` for x in ``left`` and ``(x,
    y_right)`` for x in ``right`` (``y_left > 0 > y_right``, Eq. 23), bit for bit.

    A pair's crossing point is monotone in both x's, and so is each rounded operation
    of its formula, so the cross-section's ends are the crossings of the extreme feet
    of the two sides: no loop over the pairs.
    """
    if not left or not right:
        return -math.inf
    w = y_left - y_right
    a = (min(left) * -y_right + min(right) * y_left) / w  # _cross_section's expression
    b = (max(left) * -y_right + max(right) * y_left) / w
    return min(b, -a)


def _side_extremes(
    x: NDArray[np.float64], down: NDArray[np.bool_], cols: list[int]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Row-wise min and max of ``x`` over the supporting feet among ``cols`` (+-inf: none)."""
    lo = np.where(down[:, cols[0]], x[:, cols[0]], math.inf)
    hi = np.where(down[:, cols[0]], x[:, cols[0]], -math.inf)
    for c in cols[1:]:
        np.minimum(lo, np.where(down[:, c], x[:, c], math.inf), out=lo)
        np.maximum(hi, np.where(down[:, c], x[:, c], -math.inf), out=hi)
    return lo, hi


def longitudinal_margins(
    x: NDArray[np.float64], y: Sequence[float], down: NDArray[np.bool_]
) -> NDArray[np.float64]:
    """Batched ``longitudinal_margin``: row r has feet at ``(x[r, i], y[i])``, those with
    ``down[r, i]`` supporting; returns ``(N,)`` margins, bit for bit those of
    ``longitudinal_margin`` of each row's supporting feet (``-inf`` where they do not
    straddle the axis).

    With one lateral offset per side (Eq. 23, every ``LegGeometry``) the crossing point
    of a left-right pair is a monotone function of the two x's, and so is each rounded
    operation of its formula, so the extreme crossings are those of the extreme feet of
    each side: two reductions instead of a loop over the pairs.
    """
    n = len(y)
    rows = x.shape[0]
    left = [i for i in range(n) if y[i] > 0.0]
    right = [j for j in range(n) if y[j] < 0.0]
    axis = [i for i in range(n) if y[i] == 0.0]
    if not left or not right:
        return np.full(rows, -math.inf)
    a = np.full(rows, math.inf)
    b = np.full(rows, -math.inf)
    if len({y[i] for i in left}) == 1 and len({y[j] for j in right}) == 1:
        yl, yr = y[left[0]], y[right[0]]
        # column by column: numpy's reductions along a short axis are slow
        lo_l, hi_l = _side_extremes(x, down, left)
        lo_r, hi_r = _side_extremes(x, down, right)
        a = (lo_l * -yr + lo_r * yl) / (yl - yr)  # _cross_section's expression
        b = (hi_l * -yr + hi_r * yl) / (yl - yr)
        straddles: NDArray[np.bool_] = np.isfinite(lo_l) & np.isfinite(lo_r)
    else:
        for i in left:
            for j in right:
                c = (x[:, i] * -y[j] + x[:, j] * y[i]) / (y[i] - y[j])
                ok = down[:, i] & down[:, j]
                np.minimum(a, np.where(ok, c, math.inf), out=a)
                np.maximum(b, np.where(ok, c, -math.inf), out=b)
        straddles = np.logical_and(down[:, left].any(axis=1), down[:, right].any(axis=1))
    for i in axis:
        np.minimum(a, np.where(down[:, i], x[:, i], math.inf), out=a)
        np.maximum(b, np.where(down[:, i], x[:, i], -math.inf), out=b)
    out: NDArray[np.float64] = np.minimum(b, -a)
    out[~straddles] = -math.inf
    return out


def test_batched_equals_scalar_bit_for_bit() -> None:
    rng = np.random.default_rng(0)
    for y in ([0.25, -0.25, 0.25, -0.25], [0.3, -0.1, 0.0, -0.4, 0.2, -0.25]):
        n = len(y)
        x = rng.uniform(-2.0, 2.0, (2000, n))
        x[rng.random((2000, n)) < 0.1] = 0.0
        down = rng.random((2000, n)) < 0.7
        got = longitudinal_margins(x, y, down)
        for r in range(2000):
            pts = [(float(x[r, i]), y[i]) for i in range(n) if down[r, i]]
            want = longitudinal_margin(pts)
            assert got[r] == want or (math.isinf(want) and got[r] == want), (r, got[r], want)
        assert np.isneginf(got).any() and np.isfinite(got).any()


def test_equal_offsets_per_side_take_the_reduction_and_stay_exact() -> None:
    rng = np.random.default_rng(1)
    y = [0.3, -0.3, 0.3, -0.3, 0.3, -0.3]
    x = rng.uniform(-3.0, 3.0, (3000, 6))
    x[:, 0] = x[:, 2]  # ties
    down = rng.random((3000, 6)) < 0.6
    got = longitudinal_margins(x, y, down)
    for r in range(3000):
        want = longitudinal_margin([(float(x[r, i]), y[i]) for i in range(6) if down[r, i]])
        assert got[r] == want


def test_sides_equals_scalar_bit_for_bit() -> None:
    rng = np.random.default_rng(2)
    for _ in range(5000):
        k_l, k_r = rng.integers(0, 4, 2)
        left = rng.uniform(-3, 3, k_l).tolist()
        right = rng.uniform(-3, 3, k_r).tolist()
        if rng.random() < 0.2 and left and right:
            right[0] = left[0]
        pts = [(x, 0.25) for x in left] + [(x, -0.25) for x in right]
        assert longitudinal_margin_sides(left, right, 0.25, -0.25) == longitudinal_margin(pts)
