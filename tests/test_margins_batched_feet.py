"""``margins.longitudinal_margins``: the batched margin of supporting feet equals the scalar one."""

from __future__ import annotations

import math

import numpy as np

from creep_env.margins import (
    longitudinal_margin,
    longitudinal_margin_sides,
    longitudinal_margins,
)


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
