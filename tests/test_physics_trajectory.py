"""Foot targets (plain numpy): Eq. 2-3 in stance, soft minimum-jerk swings."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from creep_env.gait import GaitFormula
from creep_env.paper import eq78_gait
from creep_env.physics.trajectory import MAX_LIFT_SPEED_M_PER_S, foot_motion, min_jerk


def test_min_jerk_ends_at_rest() -> None:
    assert min_jerk(0.0) == (0.0, 0.0, 0.0)
    assert min_jerk(1.0) == (1.0, 0.0, 0.0)
    p, dp, ddp = min_jerk(0.5)
    assert p == pytest.approx(0.5) and dp == pytest.approx(1.875) and ddp == pytest.approx(0.0)
    for s in (1e-4, 1.0 - 1e-4):  # velocity and acceleration vanish at both ends
        _, dp, ddp = min_jerk(s)
        assert abs(dp) < 1e-6 and abs(ddp) < 1e-2


@settings(max_examples=40, deadline=None)
@given(
    beta=st.floats(0.76, 0.99),
    t=st.floats(0.0, 1.0),
    period=st.floats(1.0, 8.0),
)
def test_velocities_and_accelerations_are_the_derivatives(
    beta: float, t: float, period: float
) -> None:
    gait = eq78_gait(beta)
    h = 1e-7  # cycles
    pos, vel, acc = foot_motion(gait, t, 0.4, 0.04, period)
    p_plus = foot_motion(gait, t + h, 0.4, 0.04, period)
    p_minus = foot_motion(gait, t - h, 0.4, 0.04, period)
    # skip the instants where a foot lifts or lands (derivatives jump there)
    if any(abs(((t - e.time + 0.5) % 1.0) - 0.5) < 1e-5 for e in gait.events()):
        return
    dt = h * period
    assert np.allclose((p_plus[0] - p_minus[0]) / (2 * dt), vel, atol=1e-3 * (1 + abs(vel).max()))
    assert np.allclose((p_plus[1] - p_minus[1]) / (2 * dt), acc, atol=1e-2 * (1 + abs(acc).max()))
    assert np.allclose(pos[:, 1], np.array(gait.delta) * 0.4)


def test_a_swing_foot_lands_on_time_at_rest_over_the_ground() -> None:
    gait = eq78_gait(0.9)
    period = 4.0
    stance_v = -0.4 / period  # stance feet move back at one stride per cycle
    for leg in range(1, 5):
        phi = gait.phi[leg - 1]
        for t in (phi - 1e-9, phi + 1e-9, phi - 0.1 + 1e-9):  # touchdown, after, lift-off
            pos, vel, acc = foot_motion(gait, t, 0.4, 0.04, period)
            assert pos[leg - 1, 2] == pytest.approx(0.0, abs=1e-9)
            assert vel[leg - 1, 2] == pytest.approx(0.0, abs=1e-6)
            assert vel[leg - 1, 0] == pytest.approx(stance_v, abs=1e-6)  # at rest over the ground
            assert acc[leg - 1, 0] == pytest.approx(0.0, abs=1e-3)
        # at touchdown the foot is where Eq. 2-3 puts it
        pos = foot_motion(gait, phi, 0.4, 0.04, period)[0]
        assert pos[leg - 1, 0] == pytest.approx(gait.gamma[leg - 1] * 0.4)


def test_short_swings_lift_less_and_land_slowly() -> None:
    period = 2.0
    for beta in (0.9, 0.99):
        gait = GaitFormula(beta, [0.9, 0.9, 0.0, 0.0], [0.25, -0.25] * 2, [0.0, 0.5, 0.75, 0.25])
        ts = np.linspace(0.0, 1.0, 20001)
        z = np.array([foot_motion(gait, t, 0.4, 0.04, period)[0][0, 2] for t in ts])
        vz = np.array([foot_motion(gait, t, 0.4, 0.04, period)[1][0, 2] for t in ts])
        assert z.max() <= 0.04 + 1e-12
        assert np.abs(vz).max() <= MAX_LIFT_SPEED_M_PER_S * 1.0001
    assert z.max() < 0.005  # beta 0.99: a 20 ms swing barely clears the floor
