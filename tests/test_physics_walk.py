"""Walking rollouts: the optimal crawl walks, a gait with a negative margin tips."""

from __future__ import annotations

import importlib.util

import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import min_longitudinal_margin, min_static_margin
from creep_env.paper import eq78_gait
from creep_env.physics.cases import GAIT_1324
from creep_env.physics.walk import walk

pytestmark = pytest.mark.physics


def test_optimal_crawl_walks_several_cycles_without_tipping() -> None:
    gait = eq78_gait(0.9)  # Eq. 78: margin beta - 3/4 = 0.15 strides
    res = walk(gait, 3.0)
    assert not res.tipped
    assert res.cycles == pytest.approx(3.0)
    assert res.distance_strides == pytest.approx(3.0, abs=0.02)  # one stride per cycle
    assert res.max_tilt_rad < 2e-3
    assert res.support_agreement == 1.0
    # measured minima: the exact ones, plus what the 30 ms event guard skips (0.0075)
    assert 0.15 <= res.min_margin_longitudinal <= 0.15 + 0.0075 + 0.002
    exact_static = min_static_margin(gait)
    assert exact_static <= res.min_margin_static <= exact_static + 0.0075 + 0.002


def test_sequence_1324_tips() -> None:
    assert min_longitudinal_margin(GAIT_1324) < 0.0  # Table I: beta - 1 at best
    res = walk(GAIT_1324, 3.0)
    assert res.tipped
    assert res.tip_time is not None and res.tip_time < 1.0
    assert res.min_margin_longitudinal < 0.0
    assert res.distance_strides < 1.0


def test_hexapod_tripod_like_creep_walks() -> None:
    # six legs, beta = 0.9, legs lift one at a time in the order 1, 4, 5, 2, 3, 6
    order = [1, 4, 5, 2, 3, 6]
    phi = [0.0] * 6
    for k, leg in enumerate(order):
        phi[leg - 1] = k / 6.0
    beta = 0.9
    # feet around hips at x = 1, 0, -1 strides with strokes of 0.9
    gamma = [1.0 + 0.45, 1.45, 0.45, 0.45, -0.55, -0.55]
    gait = GaitFormula(beta, gamma, [0.25, -0.25] * 3, phi)
    assert min_static_margin(gait) > 0.05
    res = walk(gait, 2.0)
    assert not res.tipped
    assert res.distance_strides == pytest.approx(2.0, abs=0.02)


def test_walk_is_deterministic_and_checks_arguments() -> None:
    a = walk(eq78_gait(0.9), 0.25)
    b = walk(eq78_gait(0.9), 0.25)
    assert a.distance_m == b.distance_m and a.min_margin_static == b.min_margin_static
    with pytest.raises(GaitError, match="cycles"):
        walk(eq78_gait(0.9), 0.0)
