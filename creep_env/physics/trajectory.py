"""Foot targets of a gait in the body frame: the kinematic model the machine executes.

Pure numpy (no MuJoCo), so it can be tested on its own. Positions are in metres in
the body frame (origin at the centre of gravity, x forward, y left, z up); the
machine's stride length ``stride_m`` converts the gait's strides to metres.

A supporting foot follows Eq. 2-3, ``x_i(t) = gamma_i - ((t - phi_i) mod 1)``,
``y_i = delta_i``, at ground level. A swing foot leaves the ground where it lifted
(``gamma_i - beta_i``), rises, is carried forward to its next touchdown point
``gamma_i`` and is lowered so that it arrives at ``t = phi_i`` (mod 1). Over the
ground (the body moves one stride per cycle):

* first ``SWING_RISE_FRACTION`` of the swing: straight up to the lift height;
* middle part: forward by one stride at the lift height;
* last ``SWING_RISE_FRACTION``: straight down.

Each part is a minimum-jerk (quintic) profile, ``10 s^3 - 15 s^4 + 6 s^5``: the
foot starts and stops with zero velocity *and* zero acceleration over the ground,
so it lifts off without a jerk and arrives at its touchdown point at rest, exactly
on time, with the velocity of the stance feet relative to the body.
``foot_motion`` also gives the velocities and accelerations of the targets (per
second, for a cycle of ``period_s`` seconds): the servos use them as feed-forward
terms so that the feet follow the targets without lag.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from creep_env.gait import GaitFormula

__all__ = [
    "MAX_LIFT_SPEED_M_PER_S",
    "SWING_RISE_FRACTION",
    "FootMotion",
    "foot_motion",
    "foot_targets",
    "min_jerk",
    "stance_mask",
]

SWING_RISE_FRACTION = 0.2
"""Fraction of a swing spent lifting the foot (and, at its end, lowering it)."""

MAX_LIFT_SPEED_M_PER_S = 1.0
"""Peak vertical speed of a swing foot. A short swing (high duty factor, short
period) lifts its foot less than ``lift_m``, so that it still comes down at this
speed at most and lands softly: the peak speed of a minimum-jerk profile over a
height ``h`` in a time ``T`` is ``1.875 h / T``."""

FootMotion = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]
"""``(position, velocity, acceleration)``, each ``(n, 3)``: m, m/s, m/s^2."""


def min_jerk(s: float) -> tuple[float, float, float]:
    """Quintic ramp from 0 at ``s <= 0`` to 1 at ``s >= 1`` and its first two
    derivatives in ``s``; all derivatives vanish at both ends."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    s2 = s * s
    return (
        s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - s) ** 2,
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    )


def stance_mask(gait: GaitFormula, t: float) -> npt.NDArray[np.bool_]:
    """``mask[i]``: leg ``i + 1`` is on the ground at time ``t`` (cycles)."""
    return np.array([gait.in_stance(leg, t) for leg in range(1, gait.n_legs + 1)])


def foot_motion(
    gait: GaitFormula, t: float, stride_m: float, lift_m: float, period_s: float = 1.0
) -> FootMotion:
    """Foot positions relative to the ground point below the COG, with their velocities
    and accelerations for a cycle of ``period_s`` seconds (see ``FootMotion``).

    Row ``i`` is leg ``i + 1``: ``(x, y, z)`` with ``z = 0`` on the ground and
    ``z = lift_m`` at the top of a swing (less for a short swing, see
    ``MAX_LIFT_SPEED_M_PER_S``). Stance feet follow Eq. 2-3.
    """
    n = gait.n_legs
    pos = np.zeros((n, 3))
    vel = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    r = SWING_RISE_FRACTION
    for i in range(n):
        beta, gamma, phi = gait.beta[i], gait.gamma[i], gait.phi[i]
        u = (t - phi) % 1.0
        pos[i, 1] = gait.delta[i] * stride_m
        if u <= beta or beta >= 1.0:
            pos[i, 0] = (gamma - u) * stride_m
            vel[i, 0] = -stride_m / period_s
            continue
        swing_s = (1.0 - beta) * period_s  # duration of the swing, seconds
        s = (u - beta) / (1.0 - beta)
        mid = 1.0 - 2.0 * r
        # over the ground the foot moves one stride while the body moves 1 - beta:
        # it is at rest over the ground while it rises and while it is lowered
        p, dp, ddp = min_jerk((s - r) / mid)
        pos[i, 0] = (gamma - beta + p - (1.0 - beta) * s) * stride_m
        vel[i, 0] = stride_m * (dp / mid / swing_s - 1.0 / period_s)
        acc[i, 0] = stride_m * ddp / (mid * swing_s) ** 2
        if s < 0.5:
            p, dp, ddp = min_jerk(s / r)
            sign = 1.0
        else:
            p, dp, ddp = min_jerk((1.0 - s) / r)
            sign = -1.0
        h = min(lift_m, MAX_LIFT_SPEED_M_PER_S * r * swing_s / 1.875)
        pos[i, 2] = h * p
        vel[i, 2] = sign * h * dp / (r * swing_s)
        acc[i, 2] = h * ddp / (r * swing_s) ** 2
    return pos, vel, acc


def foot_targets(
    gait: GaitFormula, t: float, stride_m: float, lift_m: float
) -> npt.NDArray[np.float64]:
    """``(n, 3)`` foot positions relative to the ground point below the COG, metres
    (the positions of ``foot_motion``)."""
    return foot_motion(gait, t, stride_m, lift_m)[0]
