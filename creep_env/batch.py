"""Batched exact margins over the cycle: many gaits at once, no Python loop per gait.

``batch_min_longitudinal_margin`` has two exact paths, chosen per row, both agreeing
with ``creep_env.margins.min_longitudinal_margin`` to rounding (1e-12):

* **Fast path** (the usual case): odd legs on the left (``delta > 0``), even legs on
  the right (``delta < 0``) and no two events of different legs within a guard band
  of ``4 * tol + 1e-12``, so that the single path skips no phase. Then the front
  margin ``b(t)`` only falls while no foot is placed (a lift-off can only shrink
  the pattern) and the rear margin ``-a(t)`` only falls while no foot is lifted, so
  the cycle's minimum is the smallest of ``n`` front margins just before the
  touchdowns and ``n`` rear margins just after the lift-offs (the paper's critical
  times t1..t8 of Eq. 7-22, for any n). No sorting is needed: each leg's position at
  each event is ``(event - phi_j) mod 1`` from its touchdown, and a foot off the
  ground is pushed to a huge negative value instead of being masked.
* **Clustered path** (singular gaits such as the optimum of Eq. 38, standard sides):
  events coincide to rounding (``_CLUSTER``) or are farther apart than the guard; the
  same 2n candidates, with the support read just outside each cluster.
* **General path** (any other sign pattern, feet on the axis, events nearly but not
  quite coincident, ``tol`` below ``_CLUSTER``, and batches of fewer than
  ``_FAST_MIN`` rows): the single path's algorithm as array operations (phases
  between sorted events, support read at each phase's midpoint, phase minimum
  ``min(b, -a) - g / 2``).

``batch_min_static_margin`` uses the same 2n critical instants (the static margin is
concave within a phase and monotone in the set of feet down) and hands rows with
nearly coincident events to the single-gait path.

The vector environment and the baselines use this module.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from creep_env.gait import EVENT_TOL, GaitError, GaitFormula

__all__ = [
    "as_gait_arrays",
    "batch_min_longitudinal_margin",
    "batch_min_static_margin",
    "gait_arrays",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_CHUNK = 8192
"""Rows per chunk of the fast path: large enough to amortise ~300 ufunc calls per chunk,
small enough for its ~70 working rows to stay in cache (measured best on 4 legs)."""

_FAST_MIN = 48
"""Smaller batches take the general path: the fast path's ~150 us per chunk of fixed
call overhead only pays from about this many rows."""

_GENERAL_CHUNK = 2048

_STATIC_CHUNK = 256

_BIG = 1e200
"""Slope of the penalty that pushes a lifted foot's position to -1e188 or lower."""

_INVALID = -1e100
"""Candidate margins below this came from a pattern that does not straddle the axis."""

_CLUSTER = 1e-14
"""Events this close (rounding, as in Eq. 38's singular instants) form one cluster."""

_SHIFT = 1e-13
"""``_clustered`` reads the support this far outside a cluster (>> _CLUSTER, << guard)."""

_GAMMA_MAX = 1e90
"""Fast-path rows need ``|gamma|`` below this (so valid and invalid values never mix)."""

_WEIGHT_MIN = 1e-6
"""Fast-path rows need both weights of every left-right pair above this."""


def gait_arrays(gaits: list[GaitFormula]) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Stack gait formulas (all with the same number of legs) into ``(B, n)`` arrays."""
    if not gaits:
        raise GaitError("no gaits given")
    n = gaits[0].n_legs
    if any(g.n_legs != n for g in gaits):
        raise GaitError("all gaits in a batch must have the same number of legs")
    return (
        np.array([g.beta for g in gaits], dtype=np.float64),
        np.array([g.gamma for g in gaits], dtype=np.float64),
        np.array([g.delta for g in gaits], dtype=np.float64),
        np.array([g.phi for g in gaits], dtype=np.float64),
    )


def _first_bad(name: str, bad: BoolArray, values: FloatArray, what: str, row0: int) -> GaitError:
    row, leg = (int(k) for k in np.argwhere(bad)[0])
    return GaitError(f"{name}[{row0 + row}, {leg}] = {values[row, leg]} {what}")


def _broadcast(
    beta: ArrayLike, gamma: ArrayLike, delta: ArrayLike, phi: ArrayLike, validate: bool
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Broadcast to ``(B, n)`` views (not copies) and check them."""
    try:
        g = np.atleast_2d(np.asarray(gamma, dtype=np.float64))
    except (TypeError, ValueError):
        raise GaitError("gamma must be an array of numbers") from None
    if g.ndim != 2:
        raise GaitError(f"gamma must have shape (B, n), got {g.shape}")
    shape = g.shape
    if shape[1] < 3:
        raise GaitError(f"a gait needs at least 3 legs, gamma has shape {shape}")
    out: list[FloatArray] = []
    for name, arr in (("beta", beta), ("delta", delta), ("phi", phi)):
        try:
            a = np.asarray(arr, dtype=np.float64)
        except (TypeError, ValueError):
            raise GaitError(f"{name} must be an array of numbers") from None
        if name == "beta" and a.ndim == 1:  # one regular duty factor per gait
            a = a.reshape(-1, 1)
        try:
            out.append(np.broadcast_to(a, shape))
        except ValueError:
            raise GaitError(f"{name} has shape {a.shape}, expected {shape}") from None
    b, d, p = out
    if validate:
        _validate(b, g, d, p)
    return b, g, d, p


def _validate(b: FloatArray, g: FloatArray, d: FloatArray, p: FloatArray, row0: int = 0) -> None:
    """Raise a GaitError naming the field and the first bad ``[row0 + row, leg]``."""
    if not g.size:
        return
    # Comparisons are False for NaN, so the range checks also catch non-finite values;
    # a sum is finite only if every term is (a false alarm on overflow is re-checked).
    if not (b.min() > 0.0 and b.max() <= 1.0):
        raise _first_bad("beta", ~((b > 0.0) & (b <= 1.0)), b, "is outside (0, 1]", row0)
    if not (p.min() >= 0.0 and p.max() < 1.0):
        raise _first_bad("phi", ~((p >= 0.0) & (p < 1.0)), p, "is outside [0, 1)", row0)
    if p[:, 0].max() != 0.0:
        bad0 = np.zeros(p.shape, dtype=bool)
        bad0[:, 0] = p[:, 0] != 0.0
        raise _first_bad("phi", bad0, p, "must be 0 (leg 1 touches down at t = 0)", row0)
    for name, a in (("gamma", g), ("delta", d)):
        if not np.isfinite(a.sum()) and not np.isfinite(a).all():
            raise _first_bad(name, ~np.isfinite(a), a, "is not finite", row0)


def _columns_ok(bt: FloatArray, gt: FloatArray, dt: FloatArray, pt: FloatArray) -> bool:
    """The checks of ``_validate`` on one chunk in column layout (fast, no messages)."""
    return bool(
        bt.min() > 0.0
        and bt.max() <= 1.0
        and pt.min() >= 0.0
        and pt.max() < 1.0
        and pt[0].max() == 0.0
        and np.isfinite(gt.sum() + dt.sum())
    )


def as_gait_arrays(
    beta: ArrayLike, gamma: ArrayLike, delta: ArrayLike, phi: ArrayLike, *, validate: bool = True
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Broadcast and check batched gait parameters; contiguous ``(B, n)`` float64 arrays.

    ``beta`` is a scalar, ``(B,)`` (one regular duty factor per gait) or ``(B, n)``.
    Errors name the field and the first bad ``[row, leg]``.
    """
    arrays = _broadcast(beta, gamma, delta, phi, validate)
    b, g, d, p = (np.ascontiguousarray(a) for a in arrays)
    return b, g, d, p


# ------------------------------------------------------------------ fast path
def _fast_chunk(
    bt: FloatArray, gt: FloatArray, dt: FloatArray, pt: FloatArray, tol: float
) -> tuple[FloatArray, BoolArray, BoolArray]:
    """Margins of one chunk in column layout ``(n, c)``, the rows where they are exact,
    and the rows ``_clustered`` can take instead (events coincide to rounding).

    Rows outside the fast path (other sign patterns, huge values) may meet 0/0 or
    inf - inf on the way; their values are discarded, so floating-point warnings are off.
    """
    with np.errstate(all="ignore"):
        return _fast_chunk_values(bt, gt, dt, pt, tol)


def _fast_chunk_values(
    bt: FloatArray, gt: FloatArray, dt: FloatArray, pt: FloatArray, tol: float
) -> tuple[FloatArray, BoolArray, BoolArray]:
    n, c = bt.shape
    guard = 4.0 * tol + 1e-12
    pairs = [(l_, r_) for l_ in range(0, n, 2) for r_ in range(1, n, 2)]

    # Rows the fast path may take; each test is first made on the whole chunk at once.
    ok = np.ones(c, dtype=bool)
    if not (dt[0::2].min() > 0.0 and dt[1::2].max() < 0.0):
        ok &= np.all(dt[0::2] > 0.0, axis=0)
        ok &= np.all(dt[1::2] < 0.0, axis=0)
    if not (gt.min() > -_GAMMA_MAX and gt.max() < _GAMMA_MAX):
        ok &= np.all(np.abs(gt) < _GAMMA_MAX, axis=0)
    # A stance of the whole cycle (beta = 1) has lift-off = touchdown (to rounding,
    # which the single path skips when tol >= 1e-15); otherwise a leg's own two
    # events must be apart.
    has_full = tol >= 1e-15 and bool((bt == 1.0).any())
    if not bt.max() < 1.0 - guard:
        own = bt < 1.0 - guard
        if has_full:
            own |= bt == 1.0
        ok &= np.all(own, axis=0)

    weights: list[tuple[FloatArray, FloatArray]] = []
    for l_, r_ in pairs:
        wl = np.subtract(dt[r_], dt[l_])
        np.divide(dt[r_], wl, out=wl)  # -delta_r / (delta_l - delta_r)
        wr = np.subtract(1.0, wl)
        if not (wl.min() >= _WEIGHT_MIN and wr.min() >= _WEIGHT_MIN):
            ok &= np.minimum(wl, wr) >= _WEIGHT_MIN  # NaN (non-standard rows) -> False
        weights.append((wl, wr))

    gb = gt - bt  # x = gamma - u = (gamma - beta) + s with s = beta - u
    ngb = np.negative(gb)

    # Rows of `chk` hold every signed distance between events of different legs
    # (touchdown-touchdown, touchdown-lift-off, lift-off-lift-off); all must exceed guard.
    m = n * (n - 1)
    chk = np.empty((2 * m + m // 2, c))
    row = 0
    dd: dict[tuple[int, int], FloatArray] = {}
    for i in range(n):
        for j in range(i + 1, n):
            dij = chk[row]
            np.subtract(pt[i], pt[j], out=dij)
            dji = chk[row + 1]
            np.floor(dij, out=dji)
            dij -= dji  # (phi_i - phi_j) mod 1
            np.subtract(1.0, dij, out=dji)
            dd[i, j] = dij
            dd[j, i] = dji
            row += 2

    tmp = np.empty(c)
    t2 = np.empty(c)
    cand = np.empty(c)
    best = np.full(c, np.inf)
    xm = np.empty((n, c))
    std: dict[tuple[int, int], FloatArray] = {}

    def masked(j: int, s: FloatArray, big: float, offset: FloatArray) -> None:
        # offset + s where s >= 0 (foot down); offset + big * s, below -1e188, elsewhere.
        np.multiply(s, big, out=tmp)
        np.minimum(s, tmp, out=tmp)
        np.add(offset[j], tmp, out=xm[j])

    def reduce_pairs(i: int) -> None:
        first = True
        for (l_, r_), (wl, wr) in zip(pairs, weights, strict=True):
            if not has_full and i in (l_, r_):
                continue
            out = cand if first else tmp
            np.multiply(wl, xm[l_], out=out)
            np.multiply(wr, xm[r_], out=t2)
            np.add(out, t2, out=out)
            if not first:
                np.maximum(cand, tmp, out=cand)
            first = False
        if first:  # no pair without leg i: the pattern cannot straddle the axis
            cand.fill(-np.inf)
        np.minimum(best, cand, out=best)

    # Front margins just before each touchdown, at t = phi_i: s = beta_j - u_j.
    for i in range(n):
        for j in range(n):
            if j != i:
                s = chk[row]
                row += 1
                np.subtract(bt[j], dd[i, j], out=s)
                std[i, j] = s
                masked(j, s, _BIG, gb)
            elif has_full:  # before its own touchdown a leg is at u = 1
                masked(j, np.subtract(bt[i], 1.0), _BIG, gb)
        reduce_pairs(i)

    # Rear margins just after each lift-off, as -x: ns = u_j - beta_j.
    for i in range(n):
        for j in range(n):
            if j != i:
                # u = (lift_i - phi_j) mod 1, lift_i - phi_j = beta_i - d[j, i] = std[j, i].
                w = std[j, i]
                ns = chk[row] if i < j else cand
                if i < j:
                    row += 1
                np.floor(w, out=t2)
                np.subtract(w, bt[j], out=ns)
                ns -= t2
                masked(j, ns, -_BIG, ngb)
            elif has_full:  # after its own lift-off: u = 1 (up), or u = 0 if beta = 1
                ns = np.subtract(1.0, bt[i])
                np.putmask(ns, bt[i] == 1.0, -1.0)
                masked(j, ns, -_BIG, ngb)
        reduce_pairs(i)

    np.abs(chk[m:], out=chk[m:])  # the first m rows (phase differences) are >= 0
    apart = chk.min(axis=0) > guard
    tight = ok & ~apart
    if tol >= _CLUSTER and tight.any():  # singular rows: clusters of rounding width only
        tight &= np.all((chk <= _CLUSTER) | (chk > guard), axis=0)
    else:
        tight[:] = False
    ok &= apart
    np.putmask(best, best < _INVALID, -np.inf)
    return best, ok, tight


def _clustered(bt: FloatArray, gt: FloatArray, dt: FloatArray, pt: FloatArray) -> FloatArray:
    """Fast-path rows (standard sides, column layout ``(n, c)``) of a singular gait:
    events either coincide to ``_CLUSTER`` or are farther apart than the guard band.

    The single path skips the rounding-width phases inside a cluster; here each
    touchdown's front margin and each lift-off's rear margin read the support ``_SHIFT``
    outside the cluster (inside the neighbouring real phase), with the feet placed at
    the event itself. A foot off the ground is pushed to a huge negative value."""
    n, c = gt.shape
    pairs = [(l_, r_) for l_ in range(0, n, 2) for r_ in range(1, n, 2)]
    weights = []
    for l_, r_ in pairs:
        wl = dt[r_] / (dt[r_] - dt[l_])  # -delta_r / (delta_l - delta_r)
        weights.append((wl, 1.0 - wl))
    gb = gt - bt
    lift = pt + bt
    lift -= np.floor(lift)
    best = np.full(c, np.inf)
    us = np.empty(c)
    tmp = np.empty(c)
    t2 = np.empty(c)
    cand = np.empty(c)
    xm = np.empty((n, c))
    events = [(pt[i], -_SHIFT, 1.0) for i in range(n)] + [(lift[i], _SHIFT, -1.0) for i in range(n)]
    for tau, side, sign in events:
        # sign = 1: x = gamma - u at tau (front, before); sign = -1: -x (rear, after).
        ts = tau + side
        for j in range(n):
            np.subtract(ts, pt[j], out=us)
            np.floor(us, out=tmp)
            us -= tmp  # time since leg j's touchdown, read just outside the cluster
            np.subtract(bt[j], us, out=us)  # s = beta_j - u >= 0: down
            np.multiply(us, _BIG, out=tmp)
            # x = gamma - (u - side) = gb + side + s; as -x for the rear margins.
            if sign > 0:
                np.minimum(us, tmp, out=tmp)
                np.add(gb[j], tmp, out=xm[j])
                xm[j] += side
            else:
                np.negative(us, out=us)
                np.minimum(us, tmp, out=tmp)
                np.subtract(tmp, gb[j], out=xm[j])
                xm[j] -= side
        for k, ((l_, r_), (wl, wr)) in enumerate(zip(pairs, weights, strict=True)):
            out = cand if k == 0 else t2
            np.multiply(wl, xm[l_], out=out)
            np.multiply(wr, xm[r_], out=tmp)
            out += tmp
            if k:
                np.maximum(cand, t2, out=cand)
        np.minimum(best, cand, out=best)
    np.putmask(best, best < _INVALID, -np.inf)
    return best


# --------------------------------------------------------------- general path
def _pairs(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    i, j = np.triu_indices(n, k=1)
    return i.astype(np.intp), j.astype(np.intp)


def _general_chunk(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, tol: float
) -> FloatArray:
    """The single path's phase-by-phase algorithm on ``(B, n)`` rows."""
    n = gamma.shape[1]
    lift = phi + beta
    lift -= np.floor(lift)
    times = np.concatenate([phi, lift], axis=1)
    times.sort(axis=1)
    gap = np.empty_like(times)
    np.subtract(times[:, 1:], times[:, :-1], out=gap[:, :-1])
    gap[:, -1] = times[:, 0] + 1.0 - times[:, -1]
    mid = times + 0.5 * gap  # (B, m)
    u = mid[:, :, None] - phi[:, None, :]  # (B, m, n)
    u -= np.floor(u)
    down = u <= beta[:, None, :]
    x = gamma[:, None, :] - u

    left = delta > 0.0
    right = delta < 0.0
    ii, jj = _pairs(n)
    dy = delta[:, ii] - delta[:, jj]
    crossing = left[:, ii] & right[:, jj] | right[:, ii] & left[:, jj]
    with np.errstate(divide="ignore", invalid="ignore"):
        wi = np.where(crossing, -delta[:, jj] / dy, 0.0)
    wj = np.where(crossing, 1.0 - wi, 0.0)
    c = wi[:, None, :] * x[:, :, ii]
    c += wj[:, None, :] * x[:, :, jj]  # (B, m, P)
    valid = down[:, :, ii] & down[:, :, jj]
    valid &= crossing[:, None, :]
    hi = np.where(valid, c, -np.inf).max(axis=2)
    lo = np.where(valid, c, np.inf).min(axis=2)
    on_axis = delta == 0.0
    if on_axis.any():
        ax = down & on_axis[:, None, :]
        hi = np.maximum(hi, np.where(ax, x, -np.inf).max(axis=2))
        lo = np.minimum(lo, np.where(ax, x, np.inf).min(axis=2))
    straddle = (down & left[:, None, :]).any(axis=2) & (down & right[:, None, :]).any(axis=2)
    value = np.minimum(hi, -lo)
    value -= 0.5 * gap
    value[~straddle] = -np.inf
    value[gap <= tol] = np.inf
    result: FloatArray = value.min(axis=1)
    return result


def _general(b: FloatArray, g: FloatArray, d: FloatArray, p: FloatArray, tol: float) -> FloatArray:
    out = np.empty(g.shape[0], dtype=np.float64)
    for s in range(0, g.shape[0], _GENERAL_CHUNK):
        e = s + _GENERAL_CHUNK
        out[s:e] = _general_chunk(b[s:e], g[s:e], d[s:e], p[s:e], tol)
    return out


def _columns(a: FloatArray, s: int, e: int) -> FloatArray:
    return np.ascontiguousarray(a[s:e].T)


def _min_longitudinal(
    b: FloatArray,
    g: FloatArray,
    d: FloatArray,
    p: FloatArray,
    tol: float,
    fast: bool,
    validate: bool = False,
) -> FloatArray:
    """Margins of broadcast ``(B, n)`` rows; ``fast=False`` sends every row the general way.

    With ``validate`` each chunk is checked once it is in cache (one pass over memory).
    """
    bsz = g.shape[0]
    out = np.empty(bsz, dtype=np.float64)
    ok = np.zeros(bsz, dtype=bool)
    fast = fast and bsz >= _FAST_MIN
    if validate and not fast:
        _validate(b, g, d, p)
    if fast:
        for s in range(0, bsz, _CHUNK):
            e = min(s + _CHUNK, bsz)
            cb, cg, cd, cp = (_columns(a, s, e) for a in (b, g, d, p))
            if validate and not _columns_ok(cb, cg, cd, cp):
                _validate(b[s:e], g[s:e], d[s:e], p[s:e], s)
            out[s:e], ok[s:e], tight = _fast_chunk(cb, cg, cd, cp, tol)
            if tight.any():
                idx = np.flatnonzero(tight)
                cols = (np.ascontiguousarray(a[:, idx]) for a in (cb, cg, cd, cp))
                out[s + idx] = _clustered(*cols)
                ok[s + idx] = True
    if not ok.all():
        rest = np.flatnonzero(~ok)
        out[rest] = _general(b[rest], g[rest], d[rest], p[rest], tol)
    return out


def batch_min_longitudinal_margin(
    beta: ArrayLike,
    gamma: ArrayLike,
    delta: ArrayLike,
    phi: ArrayLike,
    *,
    tol: float = EVENT_TOL,
    validate: bool = True,
) -> FloatArray:
    """Minimum longitudinal stability margin over the cycle of each gait in a batch.

    Args:
        beta: duty factors, ``(B, n)`` or ``(B,)`` for regular gaits.
        gamma, delta, phi: ``(B, n)`` arrays as in ``GaitFormula``.
        tol: events closer than this coincide (see ``EVENT_TOL``).
        validate: check ranges first (skip it only for arrays known to be valid).

    Returns:
        ``(B,)`` margins in strides; ``-inf`` where a phase does not straddle the axis.
    """
    if not (tol >= 0.0 and np.isfinite(tol)):
        raise GaitError(f"tol = {tol} must be a finite number >= 0")
    b, g, d, p = _broadcast(beta, gamma, delta, phi, validate=False)
    return _min_longitudinal(b, g, d, p, float(tol), fast=True, validate=validate)


# ------------------------------------------------------------ static margin
def _static_chunk(
    bt: FloatArray, gt: FloatArray, dt: FloatArray, pt: FloatArray, tol: float
) -> tuple[FloatArray, BoolArray]:
    """Minimum static margin of a chunk in column layout ``(n, c)`` from the 2n critical
    instants, and the rows where that is exact (no nearly coincident events)."""
    n = gt.shape[0]
    guard = 4.0 * tol + 1e-12
    eye = np.eye(n, dtype=bool)
    # u[e, j]: time since leg j's touchdown at event e (n touchdowns, then n lift-offs).
    dij = pt[:, None, :] - pt[None, :, :]
    dij -= np.floor(dij)
    lift = pt + bt
    lift -= np.floor(lift)
    lij = lift[:, None, :] - pt[None, :, :]
    lij -= np.floor(lij)
    u = np.concatenate([dij, lij], axis=0)  # (2n, n, c)
    # Circular distance of each event to every other leg's touchdown and lift-off.
    s = bt[None, :, :] - u
    np.abs(s, out=s)
    near = np.minimum(np.minimum(u, 1.0 - u), np.minimum(s, 1.0 - s))
    near[np.concatenate([eye, eye])] = 1.0
    ok: BoolArray = near.min(axis=(0, 1)) > guard
    full = bt == 1.0
    own = bt < 1.0 - guard
    if tol >= 1e-15:
        own |= full
    ok &= np.all(own, axis=0)
    # A leg's own events: just before its touchdown it is at u = 1 (down iff beta = 1),
    # just after its lift-off it is up, or at u = 0 if beta = 1.
    u[:n][eye] = 1.0
    u[n:][eye] = np.where(full, 0.0, 2.0)
    x = gt[None, :, :] - u  # (2n, n, c)
    pen = np.where(u <= bt[None, :, :], 0.0, -np.inf)
    y = np.broadcast_to(dt[None, :, :], x.shape)
    # Def. 4 as min over unit theta of max over feet of p . theta (the support function);
    # its minimum lies on a pair normal or opposite a foot, so those directions suffice.
    i, k = np.triu_indices(n, 1)
    nx = y[:, i] - y[:, k]
    ny = x[:, k] - x[:, i]
    tx = np.concatenate([nx, -nx, -x], axis=1)  # (2n, D, c)
    ty = np.concatenate([ny, -ny, -y], axis=1)
    with np.errstate(over="ignore", under="ignore"):
        norm = tx * tx
        norm += ty * ty
    if norm.min() > 1e-280 and norm.max() < 1e280:  # no under/overflow: 15x faster than hypot
        np.sqrt(norm, out=norm)
    else:
        norm = np.hypot(tx, ty)
    zero = norm == 0.0
    if zero.any():
        tx[zero] = 1.0
        norm[zero] = 1.0
    tx /= norm
    ty /= norm
    best = np.full(tx.shape, -np.inf)
    tmp = np.empty_like(tx)
    t2 = np.empty_like(tx)
    for j in range(n):
        np.multiply(tx, x[:, j : j + 1], out=tmp)
        np.multiply(ty, y[:, j : j + 1], out=t2)
        tmp += t2
        tmp += pen[:, j : j + 1]
        np.maximum(best, tmp, out=best)
    value: FloatArray = best.min(axis=(0, 1))
    return value, ok


def batch_min_static_margin(
    beta: ArrayLike,
    gamma: ArrayLike,
    delta: ArrayLike,
    phi: ArrayLike,
    *,
    tol: float = EVENT_TOL,
    validate: bool = True,
) -> FloatArray:
    """Minimum static stability margin (Def. 4) over the cycle of each gait in a batch.

    Same conventions as ``batch_min_longitudinal_margin`` and the same values as
    ``creep_env.margins.min_static_margin`` (to 1e-12). The margin is concave within a
    phase and monotone in the set of feet down, so its minimum is one of the 2n values
    just before a touchdown or just after a lift-off; rows with nearly coincident events
    (singular gaits) are evaluated by the single-gait path instead.
    """
    if not (tol >= 0.0 and np.isfinite(tol)):
        raise GaitError(f"tol = {tol} must be a finite number >= 0")
    from creep_env.margins import min_static_margin

    b, g, d, p = _broadcast(beta, gamma, delta, phi, validate)
    bsz = g.shape[0]
    out = np.empty(bsz, dtype=np.float64)
    ok = np.empty(bsz, dtype=bool)
    for s in range(0, bsz, _STATIC_CHUNK):
        e = min(s + _STATIC_CHUNK, bsz)
        cb, cg, cd, cp = (_columns(a, s, e) for a in (b, g, d, p))
        out[s:e], ok[s:e] = _static_chunk(cb, cg, cd, cp, float(tol))
    for r in np.flatnonzero(~ok):
        gait = GaitFormula(b[r].tolist(), g[r].tolist(), d[r].tolist(), p[r].tolist())
        out[r] = min_static_margin(gait, tol)
    return out
