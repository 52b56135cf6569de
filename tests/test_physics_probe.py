"""Theorem 1 in physics: Definition 3's experiment agrees with the support pattern."""

from __future__ import annotations

import importlib.util
import math

import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.gait import GaitError
from creep_env.paper import eq78_gait
from creep_env.physics.cases import random_pairs
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.probe import probe

pytestmark = pytest.mark.physics

MARGIN_TOL = 1e-3
"""Measured minus kinematic margin of a standing machine, strides."""


def _theorem1(n_pairs: int, seed: int) -> None:
    machine = Machine(MachineSpec.for_legs(4))
    pairs = random_pairs(n_pairs, seed)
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


@pytest.mark.slow
def test_theorem1_on_500_random_pairs() -> None:
    _theorem1(500, seed=2026)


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
    from creep_env.physics.cases import GAIT_1324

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
