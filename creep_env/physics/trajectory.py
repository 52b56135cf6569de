"""Foot targets of a gait in the body frame: the kinematic model the machine executes.

Pure numpy (no MuJoCo), so it can be tested on its own. Positions are in metres in
the body frame (origin at the centre of gravity, x forward, y left, z up); the
machine's stride length ``stride_m`` converts the gait's strides to metres.

A supporting foot follows Eq. 2-3, ``x_i(t) = gamma_i - ((t - phi_i) mod 1)``,
``y_i = delta_i``, at ground level. A swing foot leaves the ground where it lifted
(``gamma_i - beta_i``), rises, is carried forward to its next touchdown point
``gamma_i`` and is lowered so that it arrives at ``t = phi_i`` (mod 1):

* first ``SWING_RISE_FRACTION`` of the swing: straight up to the lift height;
* middle part: forward at the lift height;
* last ``SWING_RISE_FRACTION``: straight down.

Each part uses a smooth (cosine) profile, so the foot starts and stops at rest.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from creep_env.gait import GaitFormula

__all__ = ["SWING_RISE_FRACTION", "foot_targets", "stance_mask"]

SWING_RISE_FRACTION = 0.2
"""Fraction of a swing spent lifting the foot (and, at its end, lowering it)."""


def _smooth(s: float) -> float:
    """Cosine ramp from 0 at ``s <= 0`` to 1 at ``s >= 1``, with zero end slopes."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return 1.0
    return 0.5 - 0.5 * math.cos(math.pi * s)


def stance_mask(gait: GaitFormula, t: float) -> npt.NDArray[np.bool_]:
    """``mask[i]``: leg ``i + 1`` is on the ground at time ``t`` (cycles)."""
    return np.array([gait.in_stance(leg, t) for leg in range(1, gait.n_legs + 1)])


def foot_targets(
    gait: GaitFormula, t: float, stride_m: float, lift_m: float
) -> npt.NDArray[np.float64]:
    """``(n, 3)`` foot positions relative to the ground point below the COG, metres.

    Row ``i`` is leg ``i + 1``: ``(x, y, z)`` with ``z = 0`` on the ground and
    ``z = lift_m`` at the top of a swing. Stance feet follow Eq. 2-3.
    """
    n = gait.n_legs
    out = np.zeros((n, 3))
    for i in range(n):
        beta, gamma, phi = gait.beta[i], gait.gamma[i], gait.phi[i]
        u = (t - phi) % 1.0
        if u <= beta or beta >= 1.0:
            x = gamma - u
            z = 0.0
        else:
            s = (u - beta) / (1.0 - beta)
            r = SWING_RISE_FRACTION
            x = (gamma - beta) + beta * _smooth((s - r) / (1.0 - 2.0 * r))
            z = lift_m * (_smooth(s / r) if s < 0.5 else _smooth((1.0 - s) / r))
        out[i] = (x * stride_m, gait.delta[i] * stride_m, z)
    return out
