"""A finite continuation of the minimum longitudinal margin (Def. 10) to gaits with a
phase whose support pattern does not straddle the x axis.

Def. 10 gives such a phase the margin ``-inf`` (there is no distance *along the axis*
to a pattern the axis does not cross; ``docs/model.md``). For learning that is a
plateau and a cliff: a reward floor turns every such gait into the same number, and
the optimum of Eq. 38 is singular, so a touchdown a hair late falls off it. The
continuation asks what the gait would be worth had the body kept its support:

* an *unsupported interval* is a maximal run of consecutive support phases whose
  patterns do not straddle the axis (or have no foot down); ``G`` is their total length;
* the *held gait* (``held_gait``) is the gait with every foot that lifts off during an
  unsupported interval kept on the ground until the interval ends (its duty factor
  lengthened; at most to ``1 - 4 tol``, short of the degenerate ``beta = 1``). The
  pattern just before an interval straddles the axis and none of its feet leaves
  before the interval ends, so the held gait straddles everywhere and its Def. 10
  margin is finite, unless a foot would have to be held through its whole swing (two
  feet of one side with the same phase): then the held gait still loses support for
  an instant and the value is ``-1``;
* the continued margin is that margin less ``K G`` with ``K = HOLD_PENALTY = 2``
  strides per cycle of unsupported time.

Properties (``tests/test_continuation.py``):

1. it **equals Def. 10 wherever Def. 10 is finite** (there is nothing to hold);
2. it is **continuous where an unsupported interval shrinks to an instant**: the held
   gait tends to the singular gait in between, so a touchdown ``eps`` cycles late at
   Eq. 38's singular instant costs ``O(eps)``, not a fall to the floor;
3. it **cannot beat the optimum**: holding feet lengthens duty factors by at most ``G``,
   the margin is monotone in each duty factor (``docs/model.md``) and the best margin
   of a quadruped grows with the duty factor at rate 1 (Theorem 6), so the held gait
   is worth at most ``beta + G - 3/4`` and the continuation at most
   ``beta - 3/4 - (K - 1) G``, below the optimum for ``G > 0``. ``K`` is the only
   constant; it must exceed that rate. CMA-ES on the continued margin (eight restarts
   at beta = 0.76, 0.8, 0.9, 0.95) finds nothing above ``beta - 3/4``.

Where no phase straddles the axis at all there is nothing to hold and the value is
``-1`` (the environments' default floor). Like any finite value (``docs/model.md``) it
is not monotone in the support set.

The values are computed from the public primitives of ``creep_env.margins`` (single
gait) and ``creep_env.batch`` (batches: the exact batched Def. 10 margin, and the
single-gait continuation only for the rows where that is ``-inf``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from creep_env.batch import as_gait_arrays, batch_min_longitudinal_margin
from creep_env.gait import EVENT_TOL, GaitFormula
from creep_env.margins import longitudinal_margin, min_longitudinal_margin, support_phases

__all__ = [
    "HOLD_PENALTY",
    "batch_min_longitudinal_margin_continued",
    "continue_margins",
    "held_gait",
    "min_longitudinal_margin_continued",
]

FloatArray = NDArray[np.float64]


HOLD_PENALTY = 2.0
"""Strides of margin lost per cycle of unsupported time (``K`` in the module)."""


def _unsupported_runs(gait: GaitFormula, tol: float) -> list[tuple[float, float]] | None:
    """Maximal unsupported intervals ``(t0, length)`` of the cycle, in time order (the
    last may run on across the end of the cycle); None if no phase straddles the axis."""
    phases = support_phases(gait, tol)
    unsupported = [
        min(
            longitudinal_margin(ph.points(gait, ph.t_start)),
            longitudinal_margin(ph.points(gait, ph.t_end)),
        )
        == -math.inf
        for ph in phases
    ]
    if all(unsupported):
        return None
    k0 = unsupported.index(False)  # start the scan on a straddling phase
    runs: list[tuple[float, float]] = []
    open_run = False
    for k in range(len(phases)):
        ph = phases[(k0 + k) % len(phases)]
        if unsupported[(k0 + k) % len(phases)]:
            if open_run:
                t0, length = runs[-1]
                runs[-1] = (t0, length + ph.duration)
            else:
                runs.append((ph.t_start, ph.duration))
            open_run = True
        else:
            open_run = False
    return runs


def held_gait(gait: GaitFormula, tol: float = EVENT_TOL) -> tuple[GaitFormula, float] | None:
    """The gait with every foot that lifts during an unsupported interval held down
    until the interval ends (its duty factor lengthened, at most to ``1 - 4 tol``), and
    the total unsupported time; None if no phase of the gait straddles the axis."""
    runs = _unsupported_runs(gait, tol)
    if runs is None:
        return None
    beta = list(gait.beta)
    cap = 1.0 - 4.0 * tol
    total = 0.0
    for t0, length in runs:
        total += length
        for i in range(gait.n_legs):
            since = (gait.phi[i] + gait.beta[i] - t0) % 1.0  # lift-off, after t0
            if since > 1.0 - tol:
                since = 0.0
            if since < length:
                beta[i] = max(beta[i], min(cap, gait.beta[i] + (length - since)))
    return GaitFormula(beta, gait.gamma, gait.delta, gait.phi), total


def min_longitudinal_margin_continued(gait: GaitFormula, tol: float = EVENT_TOL) -> float:
    """Minimum over the cycle of the continued longitudinal margin (see the module),
    strides: Def. 10's value (``min_longitudinal_margin``, bit for bit) where that is
    finite; else the Def. 10 margin of ``held_gait`` less ``HOLD_PENALTY`` times the
    unsupported time (``-1`` when no phase straddles the axis)."""
    m = min_longitudinal_margin(gait, tol)
    if m != -math.inf:
        return m
    held = held_gait(gait, tol)
    if held is None:
        return -1.0
    h, total = held
    value = min_longitudinal_margin(h, tol) - HOLD_PENALTY * total
    return value if value > -math.inf else -1.0


def continue_margins(
    margins: FloatArray,
    beta: ArrayLike,
    gamma: ArrayLike,
    delta: ArrayLike,
    phi: ArrayLike,
    *,
    tol: float = EVENT_TOL,
) -> FloatArray:
    """``margins`` (Def. 10 minima of the batch's gaits, e.g. from
    ``batch_min_longitudinal_margin``) with every ``-inf`` replaced by the continued
    value of its gait; a new array."""
    out = np.array(margins, dtype=np.float64)
    rows = np.flatnonzero(out == -np.inf)
    if rows.size:
        b, g, d, p = as_gait_arrays(beta, gamma, delta, phi, validate=False)
        for r in rows:
            gait = GaitFormula(b[r].tolist(), g[r].tolist(), d[r].tolist(), p[r].tolist())
            out[r] = min_longitudinal_margin_continued(gait, tol)
    return out


def batch_min_longitudinal_margin_continued(
    beta: ArrayLike,
    gamma: ArrayLike,
    delta: ArrayLike,
    phi: ArrayLike,
    *,
    tol: float = EVENT_TOL,
    validate: bool = True,
) -> FloatArray:
    """``min_longitudinal_margin_continued`` of each gait of a batch (arguments as
    ``batch_min_longitudinal_margin``)."""
    m = batch_min_longitudinal_margin(beta, gamma, delta, phi, tol=tol, validate=validate)
    return continue_margins(m, beta, gamma, delta, phi, tol=tol)
