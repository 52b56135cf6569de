"""Theorem 1 in physics: Definition 3's experiment agrees with the support pattern."""

from __future__ import annotations

import importlib.util
import math

import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from creep_env.gait import GaitError
from creep_env.paper import eq78_gait
from creep_env.physics.cases import GAIT_1324, random_pairs, uneven_pairs
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.probe import HOLD_S, hold_for, probe, static_loads

pytestmark = pytest.mark.physics

MARGIN_TOL = 1e-3
"""Measured minus kinematic margin of a standing machine, strides."""


def _theorem1(n_pairs: int, seed: int, uneven: bool = False) -> None:
    machine = Machine(MachineSpec.for_legs(4))
    pairs = uneven_pairs(n_pairs, seed, gap=0.005) if uneven else random_pairs(n_pairs, seed)
    agree = 0
    hard = {True: 0, False: 0}  # three or four feet down, by kinematic verdict
    worst_static = 0.0
    worst_long = 0.0
    for gait, t, margin in pairs:
        res = probe(gait, t, machine=machine)
        assert res.kinematic_static == margin
        agree += res.stable == (margin > 0.0)
        if len(res.stance_legs) >= 3:
            hard[margin > 0.0] += 1
        if res.stable and margin > 0.0:
            # on four feet one foot may carry no load (no MuJoCo contact) yet touch
            assert set(res.contact_legs) <= set(res.stance_legs)
            assert len(res.contact_legs) >= len(res.stance_legs) - 1 >= 2
            worst_static = max(worst_static, abs(res.margin_static - margin))
            worst_long = max(worst_long, abs(res.margin_longitudinal - res.kinematic_longitudinal))
    assert agree >= math.ceil(0.99 * n_pairs), f"{agree}/{n_pairs} verdicts agree"
    # the sample must contain real tests of the theorem, both ways, on 3-4 feet
    assert hard[True] >= n_pairs // 10 and hard[False] >= n_pairs // 20, hard
    assert worst_static <= MARGIN_TOL, worst_static
    assert worst_long <= MARGIN_TOL, worst_long


def test_theorem1_on_50_random_pairs() -> None:
    _theorem1(50, seed=7)


def test_theorem1_on_40_pairs_with_uneven_lateral_offsets() -> None:
    # each foot's lateral offset drawn on its own (0.05-0.5), 30 % irregular gaits,
    # |margin| >= 0.005: shallow edges magnify longitudinal errors
    _theorem1(40, seed=11, uneven=True)


@pytest.mark.slow
def test_theorem1_on_500_random_pairs() -> None:
    _theorem1(500, seed=2026)


@pytest.mark.slow
def test_theorem1_on_300_pairs_with_uneven_lateral_offsets() -> None:
    _theorem1(300, seed=2027, uneven=True)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)), min_size=3, max_size=4, unique=True
    )
)
def test_static_loads_balance_the_weight_without_a_moment(
    points: list[tuple[float, float]],
) -> None:
    feet = np.array(points)
    loads = static_loads(feet, 100.0)
    assert np.all(loads >= 0.0)
    u, v = feet[1] - feet[0], feet[2] - feet[0]
    area2 = abs(u[0] * v[1] - u[1] * v[0])
    inside = static_margin_of(points) > 1e-3 and area2 > 1e-3
    if inside:  # the COG inside the pattern: loads carry it exactly
        assert loads.sum() == pytest.approx(100.0, rel=1e-6)
        assert float(loads @ feet[:, 0]) == pytest.approx(0.0, abs=1e-6)
        assert float(loads @ feet[:, 1]) == pytest.approx(0.0, abs=1e-6)


def static_margin_of(points: list[tuple[float, float]]) -> float:
    from creep_env.margins import static_margin

    return static_margin(points)


def test_the_hold_is_long_enough_to_tip_near_the_boundary() -> None:
    spec = MachineSpec.for_legs(4)
    assert hold_for(0.2, spec) == HOLD_S
    assert hold_for(-1e-4, spec) > hold_for(-1e-3, spec) > hold_for(-1e-2, spec)
    assert hold_for(1e-12, spec) <= 5.0
    # 2-foot pose just outside: tips within the automatic hold, and the time is logged
    gait = GAIT_1324
    res = probe(gait, 0.96)
    assert not res.stable and res.tip_time_s is not None and res.tip_time_s < 1.0
    assert probe(eq78_gait(0.9), 0.45).tip_time_s is None


def test_crawl_stands_at_its_critical_time_and_measures_eq78_margin() -> None:
    # Eq. 78 at beta = 0.9: margin beta - 3/4 = 0.15 at the critical times; at
    # t = 0.45 (legs 1, 3, 4 down) the longitudinal margin is 0.2.
    gait = eq78_gait(0.9)
    res = probe(gait, 0.45)
    assert res.stable
    assert res.stance_legs == (1, 3, 4) == res.contact_legs
    assert res.margin_longitudinal == pytest.approx(0.2, abs=MARGIN_TOL)
    assert res.tilt_rad < 1e-3


def test_cog_outside_tips_over_onto_the_lifted_foot() -> None:
    # t just after leg 1 lifts in 1324 (legs 2, 3, 4 down, COG ahead of the pattern)
    t = 0.96
    res = probe(GAIT_1324, t)
    assert res.kinematic_static < -0.02
    assert not res.stable
    assert res.lost_legs or res.max_tilt_rad > 0.05


def test_probe_rejects_a_machine_with_other_legs() -> None:
    with pytest.raises(GaitError, match="legs"):
        probe(eq78_gait(0.9), 0.1, machine=Machine(MachineSpec.for_legs(6)))
    with pytest.raises(GaitError, match="finite"):
        probe(eq78_gait(0.9), math.nan)
