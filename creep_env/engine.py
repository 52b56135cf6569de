"""The compiled margin engine: the one exact implementation of the minimum longitudinal
margin over the cycle (Def. 10, Eq. 6), serving one gait and batches (numba).

Every path calls it: ``creep_env.margins.min_longitudinal_margin`` (one gait, the phase
route), ``creep_env.batch.batch_min_longitudinal_margin`` (``min_longitudinal_rows``),
the single environment's step (``gait_summary``; ``ordered_gait`` for the ordered
encoding) and the vector environment (``ordered_rows``; the raw encoding through
``creep_env.batch``). The readable references it is tested against are
``margins.margin_trace`` (the patterns at both ends of every phase, plain Python), dense
sampling over the cycle and the plain-Python algorithm it replaced
(``tests/reference_margins.py``, bit for bit). Two exact routes:

* **phases** (``_phases_row``, the kernel): the 2n events sorted, each phase longer than
  ``tol`` read at its midpoint ``t0 + g / 2``, whose cross-section ``[a, b]`` with the x
  axis gives the phase minimum ``min(b, -a) - g / 2`` (the margin falls linearly
  towards both ends); a phase whose pattern does not straddle the axis makes the
  minimum ``-inf``. With one lateral offset per side (Eq. 23) the cross-section comes
  from each side's extreme feet (bit-identical to the loop over the pairs, see
  ``_phases_sides``); otherwise every left-right pair and the feet on the axis are
  visited. Any gait: singular ones, feet on the axis, ``beta = 1``.
* **critical instants** (``min_longitudinal_rows`` only, for the usual row of a batch:
  odd legs on the left, even legs on the right, ``|gamma| < GAMMA_BOUND``, both weights
  of every left-right pair >= ``MIN_PAIR_WEIGHT``, ``guard < beta < 1 - guard`` and
  events of different legs farther apart than the guard band ``GUARD_TOLS * tol +
  GUARD_SLACK``; the named constants say why): the front margin only falls
  while no foot is placed and the rear margin only while none is lifted, so the cycle's
  minimum is the smallest of the n front margins just before the touchdowns and the n
  rear margins just after the lift-offs (the paper's critical times of Eq. 7-22, for
  any n). Equal to the phase route to rounding (1e-12, tested); rows are processed in
  chunks of ``CHUNK`` in column layout, so the compiler vectorises across gaits.
  ``reference=True`` sends every row by the phase route.

The ordered encoding's decoder lives here three times, side by side: the reference
``ordered_phases`` (plain Python; ``OrderedEncoding.decode_order`` calls it), its numpy
batch ``ordered_phases_batch`` (``decode_batch``) and the compiled twin
``_decode_ordered`` in front of the kernel, so one environment step is a single
compiled call (the twins are tested equal to the reference, bit for bit).

Compilation: the kernels compile on their first call and are cached on disk
(``cache=True``: in ``__pycache__`` next to this file, or in numba's per-user cache
directory where that is not writable; ``NUMBA_CACHE_DIR`` overrides both), so later
processes load them in a fraction of a second (``benchmarks/bench_core.py`` measures
both). numba is imported with this module, which ``creep_env.margins`` imports on the
first margin and the environments on import.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, TypeVar, cast

import numba
import numpy as np
from numpy.typing import NDArray

from creep_env.arrays import BoolArray, FloatArray, IntArray
from creep_env.gait import EVENT_TOL

__all__ = [
    "CHUNK",
    "gait_summary",
    "instant_rows",
    "min_longitudinal_gait",
    "min_longitudinal_rows",
    "ordered_gait",
    "ordered_phases",
    "ordered_phases_batch",
    "ordered_rows",
    "support_margin",
]


_F = TypeVar("_F", bound=Callable[..., Any])

_BELOW_ONE = math.nextafter(1.0, 0.0)

GUARD_TOLS = 4.0
GUARD_SLACK = 1e-12
"""The critical-instant route needs events of different legs farther apart than
``GUARD_TOLS * tol + GUARD_SLACK`` (and ``beta`` that far from 0 and 1): closer events
may be merged by the phase route's ``tol``, and the slack keeps a band at ``tol = 0``."""

GAMMA_BOUND = 1e90
"""Touchdown positions of the critical-instant route stay below this in magnitude, so a
margin is never confused with the off-pattern sentinels (``OFF_PATTERN``)."""

MIN_PAIR_WEIGHT = 1e-6
"""Both weights of every left-right pair (their sum is 1) at least this: a weight times
``OFF_PATTERN`` stays beyond ``NO_SUPPORT``, and nearly equal lateral offsets (weights
that cancel badly) go by the phase route."""

OFF_PATTERN = 1e200
"""x of a foot that is not in the pattern (``-OFF_PATTERN`` for the front margin): so far
out that it never bounds a cross-section that real feet bound."""

NO_SUPPORT = -1e100
"""A candidate margin below this came from off-pattern feet only: the pattern does not
straddle the axis, the margin is ``-inf``."""

CHUNK = 256
"""Rows per chunk of the critical-instant route (its ~10 column buffers stay in L1)."""


def _jit(fn: _F) -> _F:
    """Compiled, cached; floating-point errors as IEEE values (``x / 0`` is inf or nan,
    never an exception: rows outside a route's premises are discarded anyway)."""
    return cast(_F, numba.njit(cache=True, nogil=True, error_model="numpy")(fn))


def _inline(fn: _F) -> _F:
    """``_jit``, inlined into its callers by numba (the steps of the per-row loops)."""
    jit = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
    return cast(_F, jit(fn))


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
    betas, gammas, deltas, phis, lifts = cols[0], cols[1], cols[2], cols[3], cols[4]
    n = betas.shape[0]
    guard = GUARD_TOLS * tol + GUARD_SLACK
    for r in range(c):
        ok[r] = True
    for j in range(n):
        for r in range(c):
            b = betas[j, r]
            side = deltas[j, r] > 0.0 if j % 2 == 0 else deltas[j, r] < 0.0
            fits = abs(gammas[j, r]) < GAMMA_BOUND and guard < b and b < 1.0 - guard
            ok[r] = ok[r] and side and fits
    p = 0
    for li in range(0, n, 2):
        for ri in range(1, n, 2):
            for r in range(c):
                d_l = deltas[li, r]
                d_r = deltas[ri, r]
                w_l = -d_r / (d_l - d_r)
                w_r = d_l / (d_l - d_r)
                w[0, p, r] = w_l
                w[1, p, r] = w_r
                ok[r] = ok[r] and w_l >= MIN_PAIR_WEIGHT and w_r >= MIN_PAIR_WEIGHT
            p += 1
    for i in range(n):  # circular distances between events of different legs
        for j in range(i + 1, n):
            for r in range(c):
                f1 = _frac(phis[i, r] - phis[j, r])
                f2 = _frac(phis[i, r] - lifts[j, r])
                f3 = _frac(lifts[i, r] - phis[j, r])
                f4 = _frac(lifts[i, r] - lifts[j, r])
                m12 = min(min(f1, 1.0 - f1), min(f2, 1.0 - f2))
                m34 = min(min(f3, 1.0 - f3), min(f4, 1.0 - f4))
                ok[r] = ok[r] and min(m12, m34) > guard


@_jit
def _instants_values(
    cols: FloatArray, c: int, w: FloatArray, xm: FloatArray, cand: FloatArray, best: FloatArray
) -> None:
    """``best[r]``: smallest front margin just before a touchdown and rear margin just
    after a lift-off of row r (``-inf`` where a pattern does not straddle the axis)."""
    betas, gammas, phis, lifts = cols[0], cols[1], cols[3], cols[4]
    n = betas.shape[0]
    for r in range(c):
        best[r] = np.inf
    for e in range(2 * n):
        i = e % n
        front = e < n  # touchdown of leg i (front margin), else its lift-off (rear)
        off = -OFF_PATTERN if front else OFF_PATTERN
        for j in range(n):
            for r in range(c):
                t = phis[i, r] if front else lifts[i, r]
                u = _frac(t - phis[j, r])
                on = j != i and u <= betas[j, r]
                xm[j, r] = gammas[j, r] - u if on else off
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
            best[r] = min(best[r], -np.inf if v < NO_SUPPORT else v)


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
# Row r of ``(B, n)`` arrays; scratch: ``times`` (2n), ``legs`` (2n, the events' legs),
# ``x`` (n), ``down`` (n).
@_inline
def _sort_events(
    beta: FloatArray, phi: FloatArray, r: int, times: FloatArray, legs: IntArray
) -> None:
    """The 2n event times of row r (touchdown, then lift-off, leg by leg) sorted into
    ``times`` and their legs into ``legs`` (insertion sort, stable: n <= MAX_LEGS)."""
    k = 0
    for i in range(phi.shape[1]):
        for t in (phi[r, i], _frac(phi[r, i] + beta[r, i])):
            kk = k
            while kk > 0 and times[kk - 1] > t:
                times[kk] = times[kk - 1]
                legs[kk] = legs[kk - 1]
                kk -= 1
            times[kk] = t
            legs[kk] = i
            k += 1


@_inline
def _side_weights(delta: FloatArray, r: int) -> tuple[float, float]:
    """``(w_l, w_r)``: the weights of every left-right pair of ``margins.crossing_pairs``
    when row r has one lateral offset per side and no foot on the axis (Eq. 23), else
    ``(nan, nan)``."""
    n = delta.shape[1]
    d_l = delta[r, 0]
    d_r = delta[r, 1]
    for i in range(n):
        d = delta[r, i]
        if d > 0.0 and d_l <= 0.0:
            d_l = d
        if d < 0.0 and d_r >= 0.0:
            d_r = d
    if not (d_l > 0.0 and d_r < 0.0):
        return np.nan, np.nan
    for i in range(n):
        if delta[r, i] != d_l and delta[r, i] != d_r:
            return np.nan, np.nan
    return -d_r / (d_l - d_r), d_l / (d_l - d_r)


@_inline
def _section_sides(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, r: int,
    mid: float, w_l: float, w_r: float,
) -> tuple[float, float]:  # fmt: skip
    """Cross-section ``(a, b)`` of row r's pattern at ``mid`` with one lateral offset per
    side (pair weights ``w_l``, ``w_r``): a pair's crossing ``w_l x_l + w_r x_r`` is
    monotone in both x's and so is each rounded operation of it, so the extreme
    crossings are, bit for bit, those of each side's extreme feet down (no loop over
    the pairs). ``(inf, -inf)`` if a side has no foot down."""
    lo_l = np.inf
    lo_r = np.inf
    hi_l = -np.inf
    hi_r = -np.inf
    for i in range(gamma.shape[1]):
        u = _frac(mid - phi[r, i])
        if u <= beta[r, i]:
            x = gamma[r, i] - u
            if delta[r, i] > 0.0:
                lo_l = min(lo_l, x)
                hi_l = max(hi_l, x)
            else:
                lo_r = min(lo_r, x)
                hi_r = max(hi_r, x)
    if hi_l == -np.inf or hi_r == -np.inf:
        return np.inf, -np.inf
    return w_l * lo_l + w_r * lo_r, w_l * hi_l + w_r * hi_r


@_inline
def _section_pairs(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, r: int,
    mid: float,
) -> tuple[float, float]:  # fmt: skip
    """Cross-section ``(a, b)`` of row r's pattern at ``mid`` over every left-right pair
    (``margins.crossing_pairs``'s weights and sums) and the feet on the axis; ``(inf,
    -inf)`` if no pair of feet down straddles the axis."""
    n = gamma.shape[1]
    a = np.inf
    b = -np.inf
    crossed = False
    for i in range(n):
        u = _frac(mid - phi[r, i])
        if not u <= beta[r, i]:
            continue
        x_i = gamma[r, i] - u
        di = delta[r, i]
        if di == 0.0:
            a = min(a, x_i)
            b = max(b, x_i)
        for j in range(n):
            dj = delta[r, j]
            if di > 0.0 and dj < 0.0:
                u_j = _frac(mid - phi[r, j])
                if u_j <= beta[r, j]:
                    c = (-dj / (di - dj)) * x_i + (di / (di - dj)) * (gamma[r, j] - u_j)
                    a = min(a, c)
                    b = max(b, c)
                    crossed = True
    if not crossed:
        return np.inf, -np.inf
    return a, b


@_inline
def _phases_row(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, r: int,
    tol: float, times: FloatArray, legs: IntArray, w_l: float, w_r: float,
) -> float:  # fmt: skip
    """Minimum longitudinal margin over the cycle of row r by the phase route (see the
    module): the events sorted, each phase longer than ``tol`` read at its midpoint,
    its minimum ``min(b, -a) - g / 2``; ``w_l``, ``w_r`` from ``_side_weights`` (nan:
    every pair). The one kernel behind every path; leaves the sorted events in
    ``times`` / ``legs`` (for ``_flags``)."""
    _sort_events(beta, phi, r, times, legs)
    m = 2 * gamma.shape[1]
    best = np.inf
    for k in range(m):
        t0 = times[k]
        t1 = times[k + 1] if k + 1 < m else times[0] + 1.0
        g = t1 - t0
        if g <= tol:
            continue
        mid = t0 + 0.5 * g
        if w_l == w_l:  # one offset per side
            a, b = _section_sides(beta, gamma, delta, phi, r, mid, w_l, w_r)
        else:
            a, b = _section_pairs(beta, gamma, delta, phi, r, mid)
        if b == -np.inf:  # no foot down on one side: not straddling
            return -np.inf
        best = min(best, min(b, -a) - 0.5 * g)
    return best


@_jit
def support_margin(x: FloatArray, delta: FloatArray, down: BoolArray) -> float:
    """Longitudinal margin (Def. 10) of the feet ``(x[i], delta[i])`` with ``down[i]``
    around the COG at 0: ``min(b, -a)`` of the support pattern's cross-section ``[a, b]``
    on the x axis, as ``margins.longitudinal_margin``; ``-inf`` when the feet do not
    straddle the axis (the walking env's margin, ``envs/walk_kernel.py``).

    The phase route's own cross-section (``_section_sides`` / ``_section_pairs``) on one
    row read at time 0 with every foot placed at 0 (``phi = 0``, so ``x = gamma - 0``
    exactly) and ``beta = 1`` for a foot down, ``-1`` for one in the air.
    """
    n = x.shape[0]
    beta = np.empty((1, n))
    for i in range(n):
        beta[0, i] = 1.0 if down[i] else -1.0
    gamma = x.reshape((1, n))
    d = delta.reshape((1, n))
    phi = np.zeros((1, n))
    w_l, w_r = _side_weights(d, 0)
    if w_l == w_l:
        a, b = _section_sides(beta, gamma, d, phi, 0, 0.0, w_l, w_r)
    else:
        a, b = _section_pairs(beta, gamma, d, phi, 0, 0.0)
    return -np.inf if b == -np.inf else min(b, -a)


@_jit
def _rows(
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
    legs = np.empty(2 * n, dtype=np.int64)
    for r in rows:
        w_l, w_r = _side_weights(delta, r)
        out[r] = _phases_row(beta, gamma, delta, phi, r, tol, times, legs, w_l, w_r)


@_jit
def _flags(
    beta: FloatArray, phi: FloatArray, r: int, tol: float, times: FloatArray, legs: IntArray
) -> tuple[int, bool]:
    """``(max feet up in a phase, singular)`` of row r from its events sorted by
    ``_sort_events``: ``GaitFormula.max_legs_up`` (phases longer than ``tol``, feet down
    at the midpoint) and ``GaitFormula.is_singular`` (events within ``tol`` form one
    instant, the last run joining the first across 1 = 0; an instant holds two legs iff
    two neighbours in it do)."""
    n = phi.shape[1]
    m = 2 * n
    max_up = 0
    for k in range(m):
        t0 = times[k]
        t1 = times[k + 1] if k + 1 < m else times[0] + 1.0
        g = t1 - t0
        if g > tol:
            mid = t0 + 0.5 * g
            up = 0
            for i in range(n):
                if not _frac(mid - phi[r, i]) <= beta[r, i]:
                    up += 1
            max_up = max(max_up, up)
    singular = False
    one_instant = True
    for k in range(1, m):
        if times[k] - times[k - 1] <= tol:
            singular = singular or legs[k] != legs[k - 1]
        else:
            one_instant = False
    if not one_instant and times[0] + 1.0 - times[m - 1] <= tol:
        singular = singular or legs[0] != legs[m - 1]
    return max_up, singular


# ----------------------------------------------------------- ordered decoder
@_inline
def _clip_action(actions: Any, r: int, a: FloatArray) -> bool:
    """``Encoding.clean`` of row r of ``(B, d)`` actions into ``a``: each entry as
    float64, clipped to ``[-1, 1]``; False if one is not finite (the caller raises)."""
    for i in range(actions.shape[1]):
        v = np.float64(actions[r, i])
        if not np.isfinite(v):
            return False
        a[i] = -1.0 if v < -1.0 else (1.0 if v > 1.0 else v)
    return True


@_inline
def _touchdown_order(a: FloatArray, phi: FloatArray, r: int, order: IntArray, by_key: bool) -> None:
    """Leg indices of legs 2..n into ``order``: ``by_key``, by their keys ``a[0 : n-1]``
    (ties to the lower leg); else ``order`` re-sorted by ``(phi, leg)`` of row r, as
    ``GaitFormula.sequence_legs`` (the two differ only where clamped touchdown times tie,
    next to beta = 1). Insertion sorts, stable."""
    n = phi.shape[1]
    for k in range(n - 1):
        leg = k + 1 if by_key else order[k]
        kk = k
        while kk > 0:
            prev = order[kk - 1]
            if by_key:
                later = a[prev - 1] > a[leg - 1]
            else:
                later = phi[r, prev] > phi[r, leg] or (phi[r, prev] == phi[r, leg] and prev > leg)
            if not later:
                break
            order[kk] = prev
            kk -= 1
        order[kk] = leg


# ----------------------------------------------------------- ordered decoder
# The ordered encoding's timing decoder three times, side by side: the reference (plain
# Python, ``OrderedEncoding.decode_order``), its numpy batch (``decode_batch``) and the
# compiled twin inside the step (``_decode_ordered``; it stays in this file because
# numba's disk cache does not notice changes to a compiled callee in another module).
# The same operations in the same order, so all three agree bit for bit
# (tests/test_envs_encodings.py).
def ordered_phases(
    acts: Sequence[float], beta: float, n: int
) -> tuple[list[float], tuple[int, ...]]:
    """The reference: touchdown phases ``phi`` and touchdown order of a cleaned ordered
    action (``acts[: n - 1]`` sort keys of legs 2..n, ``acts[n - 1 : 2n - 1]`` gap
    weights; the placements after them are not read). ``order`` holds the leg indices
    (0-based) of legs 2..n in ascending key order, ties to the lower leg; gap k is
    ``(1 - beta) + w_k (1 - n (1 - beta))`` with ``w = (a + 1)/2`` normalised (equal
    gaps when every weight is 0); a touchdown time that rounds to 1 is the largest
    float below it."""
    air = 1.0 - beta
    free = 1.0 - n * air
    order = tuple(i for _, i in sorted(zip(acts[: n - 1], range(1, n), strict=True)))
    raw = [(a + 1.0) * 0.5 for a in acts[n - 1 : 2 * n - 1]]
    total = 0.0
    for r in raw:
        total += r
    phi = [0.0] * n
    t = 0.0
    for k in range(n - 1):
        w = 1.0 / n if total == 0.0 else raw[k] / total
        t = t + (air + w * free)
        phi[order[k]] = t if t < 1.0 else _BELOW_ONE
    return phi, order


def ordered_phases_batch(acts: FloatArray, beta: FloatArray, n: int) -> FloatArray:
    """``ordered_phases`` of every row of ``acts`` (``(B, >= 2n - 1)``) at its ``beta``
    (``(B,)``), as numpy operations on columns: ``(B, n)`` phases, bit for bit."""
    bsz = acts.shape[0]
    order = np.argsort(acts[:, : n - 1], axis=1, kind="stable") + 1
    raw = (acts[:, n - 1 : 2 * n - 1] + 1.0) * 0.5
    total = raw[:, 0].copy()
    for k in range(1, n):  # left to right, as the reference sums
        total += raw[:, k]
    zero = total == 0.0
    w = raw[:, : n - 1] / np.where(zero, 1.0, total)[:, None]
    if zero.any():
        w[zero] = 1.0 / n
    air = (1.0 - beta)[:, None]
    free = 1.0 - n * air
    t = np.cumsum(air + w * free, axis=1)  # sequential: the reference's sums
    t[t >= 1.0] = _BELOW_ONE
    phi: FloatArray = np.zeros((bsz, n))
    np.put_along_axis(phi, order, t, axis=1)
    return phi


@_inline
def _decode_ordered(
    a: FloatArray, beta: float, geo: FloatArray, r: int, betas: FloatArray, gammas: FloatArray,
    deltas: FloatArray, phis: FloatArray, order: IntArray,
) -> None:  # fmt: skip
    """The compiled twin of ``ordered_phases`` (with the placements of
    ``OrderedEncoding.decode_order``) for the cleaned action ``a`` at ``beta``, same
    operations, into row r of ``betas, gammas, deltas, phis`` (the gait) and ``order`` (touchdown
    order, see ``_touchdown_order``); ``geo`` (``(3, n)``) holds the workspaces' rear
    ends ``lo``, their lengths ``span`` and the lateral positions ``delta``."""
    n = geo.shape[1]
    _touchdown_order(a, phis, r, order, True)
    air = 1.0 - beta
    free = 1.0 - n * air
    total = 0.0
    for k in range(n):
        total += (a[n - 1 + k] + 1.0) * 0.5
    phis[r, 0] = 0.0
    t = 0.0
    for k in range(n - 1):
        w = 1.0 / n if total == 0.0 else ((a[n - 1 + k] + 1.0) * 0.5) / total
        t = t + (air + w * free)
        phis[r, order[k]] = t if t < 1.0 else _BELOW_ONE
    _touchdown_order(a, phis, r, order, False)
    for i in range(n):
        betas[r, i] = beta
        gammas[r, i] = (geo[0, i] + beta) + (geo[1, i] - beta) * ((a[2 * n - 1 + i] + 1.0) * 0.5)
        deltas[r, i] = geo[2, i]


@_jit
def _ordered_rows(
    actions: Any, beta: FloatArray, geo: FloatArray, tol: float, gait: FloatArray,
    out: FloatArray, seq: Any,
) -> bool:  # fmt: skip
    """Rows of ``ordered_rows`` (gait: ``(4, B, n)``); False at a non-finite action."""
    n = geo.shape[1]
    betas, gammas, deltas, phis = gait[0], gait[1], gait[2], gait[3]
    a = np.empty(3 * n - 1)
    order = np.empty(n - 1, dtype=np.int64)
    times = np.empty(2 * n)
    legs = np.empty(2 * n, dtype=np.int64)
    w_l, w_r = _side_weights(geo[2:3], 0)  # geo[2] is delta
    for r in range(actions.shape[0]):
        if not _clip_action(actions, r, a):
            return False
        _decode_ordered(a, beta[r], geo, r, betas, gammas, deltas, phis, order)
        out[r] = _phases_row(betas, gammas, deltas, phis, r, tol, times, legs, w_l, w_r)
        seq[r, 0] = 1
        for k in range(n - 1):
            seq[r, k + 1] = order[k] + 1
    return True


@_jit
def _gait_one(g: FloatArray, tol: float) -> tuple[float, int, bool]:
    """``(margin, max feet up, singular)`` of the gait in the rows of ``g`` (``(4, n)``)."""
    n = g.shape[1]
    betas, gammas, deltas, phis = g[0:1], g[1:2], g[2:3], g[3:4]
    times = np.empty(2 * n)
    legs = np.empty(2 * n, dtype=np.int64)
    w_l, w_r = _side_weights(deltas, 0)
    m = _phases_row(betas, gammas, deltas, phis, 0, tol, times, legs, w_l, w_r)
    up, singular = _flags(betas, phis, 0, tol, times, legs)
    return m, up, singular


@_jit
def _ordered_one(
    action: Any, beta: float, geo: FloatArray, tol: float, gait: FloatArray, order: IntArray
) -> tuple[float, int, bool]:
    a = np.empty(3 * geo.shape[1] - 1)
    if not _clip_action(action.reshape((1, action.shape[0])), 0, a):
        return np.nan, 0, False
    _decode_ordered(a, beta, geo, 0, gait[0:1], gait[1:2], gait[2:3], gait[3:4], order)
    return _gait_one(gait, tol)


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
        _rows(beta, gamma, delta, phi, tol, rest, out)
    return out


def instant_rows(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, tol: float = EVENT_TOL
) -> BoolArray:
    """The rows ``min_longitudinal_rows`` evaluates by the critical-instant route."""
    size = gamma.shape[0]
    ok = np.empty(size, dtype=np.bool_)
    _instants(beta, gamma, delta, phi, float(tol), np.empty(size), ok)
    return ok


def gait_summary(g: FloatArray, tol: float = EVENT_TOL) -> tuple[float, int, bool]:
    """``(min longitudinal margin, max feet up, singular)`` of one gait given as a
    C-contiguous ``(4, n)`` float64 array of its ``beta, gamma, delta, phi`` (valid,
    unchecked): ``margins.min_longitudinal_margin`` (the phase route),
    ``GaitFormula.max_legs_up`` and ``GaitFormula.is_singular``."""
    m, up, singular = _gait_one(g, float(tol))
    return float(m), int(up), bool(singular)


def ordered_gait(
    action: Any, beta: float, geo: FloatArray, gait: FloatArray, order: IntArray,
    tol: float = EVENT_TOL,
) -> tuple[float, int, bool]:  # fmt: skip
    """One action (1-D C-contiguous float array) of the ordered encoding, clipped and
    decoded by ``OrderedEncoding.decode_order``'s operations into ``gait`` (``(4, n)``:
    beta, gamma, delta, phi) and ``order`` (leg indices of legs 2..n in touchdown
    order), and evaluated by the one kernel: ``gait_summary``'s ``(margin, max feet up,
    singular)``; the margin is nan if an entry is not finite. ``geo``: ``(3, n)``
    workspace rear ends, lengths and lateral positions. The sort keys are clipped to
    ``[-1, 1]`` (``key_actions="clip"``; for "free" keys pass ``clean_batch``'s rows)."""
    m, up, singular = _ordered_one(action, float(beta), geo, float(tol), gait, order)
    return float(m), int(up), bool(singular)


def ordered_rows(
    actions: Any, beta: FloatArray, geo: FloatArray, tol: float = EVENT_TOL
) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
    """``ordered_gait`` of each row of ``(B, 3n - 1)`` actions at duty factors ``beta``
    (``(B,)``): ``(margins, gait, sequence_legs)`` with ``gait`` ``(4, B, n)`` (beta,
    gamma, delta, phi) and ``sequence_legs`` the leg numbers in touchdown order.

    Raises:
        ValueError: an action has a non-finite entry.
    """
    size, n = beta.shape[0], geo.shape[1]
    out = np.empty(size)
    gait = np.empty((4, size, n))
    seq = np.empty((size, n), dtype=np.intp)
    if not _ordered_rows(actions, beta, geo, float(tol), gait, out, seq):
        raise ValueError("actions have non-finite entries")
    return out, gait, seq


def min_longitudinal_gait(
    beta: Sequence[float], gamma: Sequence[float], delta: Sequence[float], phi: Sequence[float],
    tol: float = EVENT_TOL,
) -> float:  # fmt: skip
    """Minimum longitudinal margin of one gait given by its four sequences (valid,
    unchecked): the phase route, as ``min_longitudinal_rows(..., reference=True)``."""
    g = np.array((beta, gamma, delta, phi), dtype=np.float64)
    return float(_gait_one(g, float(tol))[0])
