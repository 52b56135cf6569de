"""A finite continuation of the minimum longitudinal margin (Def. 10) to gaits with a
phase whose support pattern does not straddle the x axis.

Def. 10 gives such a phase the margin ``-inf`` (there is no distance *along the axis*
to a pattern the axis does not cross; ``docs/model.md``). For learning that is a
plateau: a reward floor turns every such gait into the same number, so nothing says
which of them is closer to supporting the body. The continuation keeps Def. 10's
phase-by-phase rule and replaces only the missing value:

* a phase whose pattern straddles the axis has its Def. 10 value, the smaller margin
  at its two ends, ``min(b, -a) - g/2`` with ``[a, b]`` the cross-section at the
  phase's midpoint and ``g`` its length;
* an *unsupported interval*, a maximal run of consecutive phases whose patterns do
  not straddle the axis (or have no foot down), of total length ``g``, gets
  ``0 - g/2``: the same rule with the midpoint margin set to 0, the best margin a
  degenerate pattern can have (a pattern that meets the axis in one point p has
  margin ``-|p| <= 0``), as if the interval were one phase;

and the gait's value is the least over the phases, as in Eq. 6. It follows from the
definition (and is tested):

1. it **equals Def. 10 wherever Def. 10 is finite** (no phase is non-straddling);
2. a gait with an unsupported interval scores ``<= -g/2 < 0``, below every gait with a
   positive margin, so for ``beta > 3/4`` the maximisers are Def. 10's: the
   continuation cannot move the optimum or make a non-creeping gait look good;
3. it is finite, and falls monotonically with the length of the longest unsupported
   interval (``-1/2`` when no phase straddles the axis): shortening the time the
   COG spends without support along the axis is rewarded.

It is not continuous where an unsupported interval shrinks to an instant (Def. 10 itself
jumps there, from ``-inf``; the continuation jumps from a value near 0 instead), and
like any finite value it is not monotone in the support set (``docs/model.md``).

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
    "batch_min_longitudinal_margin_continued",
    "continue_margins",
    "min_longitudinal_margin_continued",
]

FloatArray = NDArray[np.float64]


def min_longitudinal_margin_continued(gait: GaitFormula, tol: float = EVENT_TOL) -> float:
    """Minimum over the cycle of the continued longitudinal margin (see the module),
    strides: Def. 10's value (``min_longitudinal_margin``, bit for bit) where that is
    finite, else finite and ``< 0``."""
    m = min_longitudinal_margin(gait, tol)
    if m != -math.inf:
        return m
    phases = support_phases(gait, tol)
    values = [
        min(
            longitudinal_margin(ph.points(gait, ph.t_start)),
            longitudinal_margin(ph.points(gait, ph.t_end)),
        )
        for ph in phases
    ]
    best = min((v for v in values if v != -math.inf), default=math.inf)
    # Maximal unsupported intervals: runs of consecutive non-straddling phases, the last
    # one running on into the first across the end of the cycle.
    unsupported = [v == -math.inf for v in values]
    if all(unsupported):
        return -0.5
    k0 = unsupported.index(False)  # start the scan on a straddling phase
    longest = run = 0.0
    for k in range(len(phases)):
        idx = (k0 + k) % len(phases)
        run = run + phases[idx].duration if unsupported[idx] else 0.0
        longest = max(longest, run)
    return min(best, -0.5 * longest)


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
