"""The compiled margin engine: the minimum longitudinal margin over the cycle of many
gaits at once, in one numba kernel (``min_longitudinal_rows``).

``creep_env.margins.min_longitudinal_margin`` is the readable reference (pure Python,
from the event times); this module is the fast implementation behind
``creep_env.batch.batch_min_longitudinal_margin`` (and so the vector environment's raw
path and its fallbacks). Each row takes one of two exact routes:

* **critical instants** (the usual row: odd legs on the left, even legs on the right,
  ``|gamma| < 1e90``, both weights of every left-right pair >= 1e-6, ``guard < beta <
  1 - guard`` and events of different legs farther apart than the guard band
  ``4 tol + 1e-12``): the front margin only falls while no foot is placed and the rear
  margin only while none is lifted, so the cycle's minimum is the smallest of the n
  front margins just before the touchdowns and the n rear margins just after the
  lift-offs (the paper's critical times of Eq. 7-22, for any n). Equal to the
  reference to rounding (1e-12, tested). Rows are processed in chunks of ``CHUNK`` in
  column layout, so the compiler vectorises across gaits; a foot in the air is pushed
  to ``-+1e200`` instead of being masked.
* **phases** (every other row: singular gaits whose events coincide, other sign
  patterns, feet on the axis, ``beta = 1``, ...): the reference's own algorithm
  operation for operation (sorted events, support read at each phase's midpoint, phase
  minimum ``min(b, -a) - g / 2``, phases no longer than ``tol`` skipped), so these rows
  equal ``margins.min_longitudinal_margin`` bit for bit. ``reference=True`` sends
  every row this way.

Compilation: each kernel compiles on its first call (seconds) and is cached on disk
(``cache=True``: in ``__pycache__`` next to this file, or in numba's per-user cache
directory where that is not writable; ``NUMBA_CACHE_DIR`` overrides both), so later
processes load it in a fraction of a second. numba is imported with this module, which
``creep_env.batch`` imports on first use.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba
import numpy as np
from numpy.typing import NDArray

from creep_env.gait import EVENT_TOL

__all__ = ["CHUNK", "instant_rows", "min_longitudinal_rows", "support_margin"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_F = TypeVar("_F", bound=Callable[..., Any])

CHUNK = 256
"""Rows per chunk of the critical-instant route (its ~10 column buffers stay in L1)."""


def _jit(fn: _F) -> _F:
    """Compiled, cached; floating-point errors as IEEE values (``x / 0`` is inf or nan,
    never an exception: rows outside a route's premises are discarded anyway)."""
    return cast(_F, numba.njit(cache=True, nogil=True, error_model="numpy")(fn))


@_jit
def _frac(d: float) -> float:
    """Python's ``d % 1.0`` bit for bit: ``d - floor(d)`` is the exact fractional part
    rounded once, as ``fmod`` followed by ``+ 1.0`` for a negative ``d`` is."""
    return float(d - np.floor(d))


# ------------------------------------------------------- critical instants
@_jit
def _load_columns(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, s: int, c: int,
    cols: FloatArray,
) -> None:  # fmt: skip
    """Rows ``s .. s + c`` of the four arrays into ``cols[0..3]`` as ``(n, c)`` columns,
    and the lift-off times into ``cols[4]``."""
    n = gamma.shape[1]
    for j in range(n):
        for r in range(c):
            cols[0, j, r] = beta[s + r, j]
            cols[1, j, r] = gamma[s + r, j]
            cols[2, j, r] = delta[s + r, j]
            cols[3, j, r] = phi[s + r, j]
            cols[4, j, r] = _frac(phi[s + r, j] + beta[s + r, j])


@_jit
def _instants_apply(cols: FloatArray, c: int, tol: float, w: FloatArray, ok: BoolArray) -> None:
    """``ok[r]``: the critical-instant route is exact for row r (see the module); the
    left-right pair weights go to ``w[0]`` (left) and ``w[1]`` (right)."""
    bt, gt, dt, pt, lt = cols[0], cols[1], cols[2], cols[3], cols[4]
    n = bt.shape[0]
    guard = 4.0 * tol + 1e-12
    for r in range(c):
        ok[r] = True
    for j in range(n):
        for r in range(c):
            b = bt[j, r]
            side = dt[j, r] > 0.0 if j % 2 == 0 else dt[j, r] < 0.0
            fits = abs(gt[j, r]) < 1e90 and guard < b and b < 1.0 - guard
            ok[r] = ok[r] and side and fits
    p = 0
    for li in range(0, n, 2):
        for ri in range(1, n, 2):
            for r in range(c):
                d_l = dt[li, r]
                d_r = dt[ri, r]
                w_l = -d_r / (d_l - d_r)
                w_r = d_l / (d_l - d_r)
                w[0, p, r] = w_l
                w[1, p, r] = w_r
                ok[r] = ok[r] and w_l >= 1e-6 and w_r >= 1e-6
            p += 1
    for i in range(n):  # circular distances between events of different legs
        for j in range(i + 1, n):
            for r in range(c):
                f1 = _frac(pt[i, r] - pt[j, r])
                f2 = _frac(pt[i, r] - lt[j, r])
                f3 = _frac(lt[i, r] - pt[j, r])
                f4 = _frac(lt[i, r] - lt[j, r])
                m12 = min(min(f1, 1.0 - f1), min(f2, 1.0 - f2))
                m34 = min(min(f3, 1.0 - f3), min(f4, 1.0 - f4))
                ok[r] = ok[r] and min(m12, m34) > guard


@_jit
def _instants_values(
    cols: FloatArray, c: int, w: FloatArray, xm: FloatArray, cand: FloatArray, best: FloatArray
) -> None:
    """``best[r]``: smallest front margin just before a touchdown and rear margin just
    after a lift-off of row r (``-inf`` where a pattern does not straddle the axis)."""
    bt, gt, pt, lt = cols[0], cols[1], cols[3], cols[4]
    n = bt.shape[0]
    for r in range(c):
        best[r] = np.inf
    for e in range(2 * n):
        i = e % n
        front = e < n  # touchdown of leg i (front margin), else its lift-off (rear)
        off = -1e200 if front else 1e200
        for j in range(n):
            for r in range(c):
                t = pt[i, r] if front else lt[i, r]
                u = _frac(t - pt[j, r])
                on = j != i and u <= bt[j, r]
                xm[j, r] = gt[j, r] - u if on else off
        for r in range(c):
            cand[r] = -np.inf if front else np.inf
        p = 0
        for li in range(0, n, 2):
            for ri in range(1, n, 2):
                for r in range(c):
                    v = w[0, p, r] * xm[li, r] + w[1, p, r] * xm[ri, r]
                    cand[r] = max(cand[r], v) if front else min(cand[r], v)
                p += 1
        for r in range(c):
            v = cand[r] if front else -cand[r]
            best[r] = min(best[r], -np.inf if v < -1e100 else v)


@_jit
def _instants(
    beta: FloatArray,
    gamma: FloatArray,
    delta: FloatArray,
    phi: FloatArray,
    tol: float,
    out: FloatArray,
    ok: BoolArray,
) -> None:
    rows, n = gamma.shape
    cols = np.empty((5, n, CHUNK))
    w = np.empty((2, ((n + 1) // 2) * (n // 2), CHUNK))  # left x right pairs
    xm = np.empty((n, CHUNK))
    cand = np.empty(CHUNK)
    best = np.empty(CHUNK)
    okc = np.empty(CHUNK, dtype=np.bool_)
    for s in range(0, rows, CHUNK):
        c = min(CHUNK, rows - s)
        _load_columns(beta, gamma, delta, phi, s, c, cols)
        _instants_apply(cols, c, tol, w, okc)
        _instants_values(cols, c, w, xm, cand, best)
        for r in range(c):
            out[s + r] = best[r]
            ok[s + r] = okc[r]


# ------------------------------------------------------------------ phases
@_jit
def _phases_row(
    beta: FloatArray,
    gamma: FloatArray,
    delta: FloatArray,
    phi: FloatArray,
    r: int,
    tol: float,
    times: FloatArray,
    x: FloatArray,
    down: BoolArray,
) -> float:
    """``margins.min_longitudinal_margin`` of row r, operation for operation (the
    pairs of ``margins.crossing_pairs``, the same sums, the same skipped phases)."""
    n = gamma.shape[1]
    m = 2 * n
    k = 0
    for i in range(n):  # insertion sort of the event times (n <= MAX_LEGS)
        for t in (phi[r, i], _frac(phi[r, i] + beta[r, i])):
            kk = k
            while kk > 0 and times[kk - 1] > t:
                times[kk] = times[kk - 1]
                kk -= 1
            times[kk] = t
            k += 1
    best = np.inf
    for k in range(m):
        t0 = times[k]
        t1 = times[k + 1] if k + 1 < m else times[0] + 1.0
        g = t1 - t0
        if g <= tol:
            continue
        mid = t0 + 0.5 * g
        for i in range(n):
            u = _frac(mid - phi[r, i])
            down[i] = u <= beta[r, i]
            x[i] = gamma[r, i] - u
        m_phase = support_margin(x, delta[r], down)
        if m_phase == -np.inf:  # no foot down on one side: not straddling
            return -np.inf
        best = min(best, m_phase - 0.5 * g)
    return best


@_jit
def support_margin(x: FloatArray, delta: FloatArray, down: BoolArray) -> float:
    """Longitudinal margin (Def. 10) of the feet ``(x[i], delta[i])`` with ``down[i]``
    around the COG at 0: ``min(b, -a)`` of the support pattern's cross-section ``[a, b]``
    on the x axis (the crossings of every left-right pair and the feet on the axis), as
    ``margins.longitudinal_margin``; ``-inf`` when the feet do not straddle the axis.
    The phase route's support margin, and the walking env's (``envs/walk_kernel.py``).

    With one lateral offset per side (Eq. 23, every ``LegGeometry``) a pair's crossing
    is monotone in both x's, and so is each rounded operation of its formula, so the
    extreme crossings are those of the extreme feet of the two sides, bit for bit (as
    ``margins.longitudinal_margins``): two crossings instead of a loop over the pairs.
    """
    n = x.shape[0]
    lo_l = lo_r = np.inf
    hi_l = hi_r = -np.inf
    d_l = d_r = 0.0
    uniform = True
    for i in range(n):
        if down[i]:
            di = delta[i]
            if di > 0.0:
                uniform = uniform and (d_l == 0.0 or di == d_l)
                d_l = di
                lo_l = min(lo_l, x[i])
                hi_l = max(hi_l, x[i])
            elif di < 0.0:
                uniform = uniform and (d_r == 0.0 or di == d_r)
                d_r = di
                lo_r = min(lo_r, x[i])
                hi_r = max(hi_r, x[i])
    if d_l == 0.0 or d_r == 0.0:
        return -np.inf
    if uniform:
        w_l = -d_r / (d_l - d_r)
        w_r = d_l / (d_l - d_r)
        a = w_l * lo_l + w_r * lo_r
        b = w_l * hi_l + w_r * hi_r
    else:
        a = np.inf
        b = -np.inf
        for i in range(n):
            di = delta[i]
            if di > 0.0 and down[i]:
                for j in range(n):
                    dj = delta[j]
                    if dj < 0.0 and down[j]:
                        c = (-dj / (di - dj)) * x[i] + (di / (di - dj)) * x[j]
                        a = min(a, c)
                        b = max(b, c)
    for i in range(n):
        if delta[i] == 0.0 and down[i]:
            a = min(a, x[i])
            b = max(b, x[i])
    return float(min(b, -a))


@_jit
def _phases(
    beta: FloatArray,
    gamma: FloatArray,
    delta: FloatArray,
    phi: FloatArray,
    tol: float,
    rows: Any,
    out: FloatArray,
) -> None:
    n = gamma.shape[1]
    times = np.empty(2 * n)
    x = np.empty(n)
    down = np.empty(n, dtype=np.bool_)
    for r in rows:
        out[r] = _phases_row(beta, gamma, delta, phi, r, tol, times, x, down)


# ------------------------------------------------------------------ public
def min_longitudinal_rows(
    beta: FloatArray,
    gamma: FloatArray,
    delta: FloatArray,
    phi: FloatArray,
    tol: float = EVENT_TOL,
    *,
    reference: bool = False,
) -> FloatArray:
    """Minimum longitudinal margin over the cycle of each row of C-contiguous ``(B, n)``
    float64 arrays of valid gaits (unchecked here: see ``creep_env.batch``).

    Each row takes the critical-instant route where it is exact and the phase route
    (``margins.min_longitudinal_margin`` bit for bit) elsewhere; ``reference=True``
    takes the phase route for every row.
    """
    size = gamma.shape[0]
    out = np.empty(size, dtype=np.float64)
    tol = float(tol)
    if reference:
        rest = np.arange(size, dtype=np.intp)
    else:
        ok = np.empty(size, dtype=np.bool_)
        _instants(beta, gamma, delta, phi, tol, out, ok)
        rest = np.flatnonzero(~ok)
    if rest.size:
        _phases(beta, gamma, delta, phi, tol, rest, out)
    return out


def instant_rows(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, tol: float = EVENT_TOL
) -> BoolArray:
    """The rows ``min_longitudinal_rows`` evaluates by the critical-instant route."""
    size = gamma.shape[0]
    ok = np.empty(size, dtype=np.bool_)
    _instants(beta, gamma, delta, phi, float(tol), np.empty(size), ok)
    return ok
