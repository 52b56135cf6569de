"""Walking rollouts: the optimal crawl walks, a gait with a negative margin tips."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import min_longitudinal_margin, min_static_margin
from creep_env.oracle import optimise_sequence
from creep_env.paper import eq78_gait
from creep_env.physics.cases import GAIT_1324
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.walk import EVENT_GUARD, walk

pytestmark = pytest.mark.physics


def test_optimal_crawl_walks_several_cycles_without_tipping() -> None:
    gait = eq78_gait(0.9)  # Eq. 78: margin beta - 3/4 = 0.15 strides
    res = walk(gait, 3.0)
    assert not res.tipped and res.stable
    assert res.cycles == pytest.approx(3.0)
    assert res.distance_strides == pytest.approx(3.0, abs=0.02)  # one stride per cycle
    assert res.max_tilt_rad < 2e-3
    assert res.support_agreement == 1.0
    # measured minima: the exact ones, plus what the event guard skips
    assert 0.15 - 1e-3 <= res.min_margin_longitudinal <= 0.15 + EVENT_GUARD + 1e-3
    exact_static = min_static_margin(gait)
    assert exact_static - 1e-3 <= res.min_margin_static <= exact_static + EVENT_GUARD + 1e-3


@pytest.mark.parametrize(
    ("sequence", "beta"), [("1423", 0.95), ("1342", 0.97), ("1243", 0.99), ("1423", 0.76)]
)
def test_optimal_gaits_hold_their_margin_at_two_seconds_per_cycle(
    sequence: str, beta: float
) -> None:
    # the LP optimum of `creep table`: singular (feet exchanged at one instant), short
    # swings at high beta (20 ms at beta = 0.99); soft touchdowns keep it quasi-static
    gait = optimise_sequence(sequence, beta).gait
    assert gait is not None
    kin = min_longitudinal_margin(gait)
    res = walk(gait, 1.0, machine=Machine(MachineSpec.for_legs(4)), period_s=2.0)
    assert res.stable, res
    assert abs(res.min_margin_longitudinal - kin) <= 0.01
    assert res.max_tilt_rad < 3e-3


def test_a_slightly_negative_margin_is_unstable_even_without_a_tip() -> None:
    # 1432 at beta = 0.99: margin beta - 1 = -0.01 for a moment each cycle; the body
    # rocks but does not fall, and the walk still says unstable
    gait = optimise_sequence("1432", 0.99).gait
    assert gait is not None
    res = walk(gait, 1.0, period_s=4.0)
    assert res.min_margin_longitudinal < 0.0
    assert not res.stable


def test_sequence_1324_tips() -> None:
    assert min_longitudinal_margin(GAIT_1324) < 0.0  # Table I: beta - 1 at best
    res = walk(GAIT_1324, 3.0)
    assert res.tipped and not res.stable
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


def test_feet_hand_over_their_load_before_lift_off() -> None:
    from creep_env.physics.trajectory import foot_motion
    from creep_env.physics.walk import LOAD_SHIFT, foot_loads

    gait = eq78_gait(0.9)
    weight = 98.1
    for t in (0.05, 0.2, 0.35, 0.45, 0.7, 0.85):
        pos = foot_motion(gait, t, 0.4, 0.04, 4.0)[0]
        loads = foot_loads(gait, t, pos[:, :2], weight)
        assert np.all(loads >= 0.0)
        assert loads.sum() == pytest.approx(weight)  # no moment about the COG, full weight
        assert float(loads @ pos[:, 0]) == pytest.approx(0.0, abs=1e-9)
        assert float(loads @ pos[:, 1]) == pytest.approx(0.0, abs=1e-9)
        for leg in range(1, 5):
            if not gait.in_stance(leg, t):
                assert loads[leg - 1] == 0.0
    # leg 4 lifts at t = 0.3: just before, it carries (almost) nothing; earlier, a share
    before = foot_loads(
        gait, 0.3 - 1e-6, foot_motion(gait, 0.3 - 1e-6, 0.4, 0.04)[0][:, :2], weight
    )
    earlier = 0.3 - 2 * LOAD_SHIFT
    mid = foot_loads(gait, earlier, foot_motion(gait, earlier, 0.4, 0.04)[0][:, :2], weight)
    assert before[3] < 1e-3 < mid[3]
