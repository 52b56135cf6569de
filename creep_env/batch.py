"""Batched exact margins over the cycle: many gaits at once, no Python loop per gait.

``batch_min_longitudinal_margin`` checks and broadcasts its arrays and hands them to
the compiled engine (``creep_env.engine.min_longitudinal_rows``, numba): the critical
instants route for the usual rows (to rounding, 1e-12, of
``creep_env.margins.min_longitudinal_margin``) and the reference's own phase algorithm
(bit for bit) for singular gaits, other sign patterns and feet on the axis.

``batch_min_static_margin`` uses the 2n critical instants (the static margin is
concave within a phase and monotone in the set of feet down) and hands rows with
nearly coincident events to the single-gait path.

The vector environment and the baselines use this module.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from creep_env.arrays import BoolArray, FloatArray
from creep_env.gait import EVENT_TOL, GaitError, GaitFormula

__all__ = [
    "as_gait_arrays",
    "batch_min_longitudinal_margin",
    "batch_min_static_margin",
    "gait_arrays",
]


_STATIC_CHUNK = 256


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


def _columns(a: FloatArray, s: int, e: int) -> FloatArray:
    return np.ascontiguousarray(a[s:e].T)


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
    from creep_env.engine import min_longitudinal_rows

    if not (tol >= 0.0 and np.isfinite(tol)):
        raise GaitError(f"tol = {tol} must be a finite number >= 0")
    b, g, d, p = as_gait_arrays(beta, gamma, delta, phi, validate=validate)
    return min_longitudinal_rows(b, g, d, p, float(tol))


# ------------------------------------------------------------ static margin
def _static_instants(
    bt: FloatArray, pt: FloatArray, tol: float
) -> tuple[FloatArray, BoolArray, BoolArray]:
    """``(u, ok, full)`` of a chunk in column layout: ``u[e, j]`` the time since leg j's
    touchdown at critical instant e (n touchdowns, then n lift-offs; ``(2n, n, c)``),
    ``ok`` the rows without nearly coincident events, ``full`` where ``beta = 1``."""
    n = pt.shape[0]
    guard = 4.0 * tol + 1e-12
    eye = np.eye(n, dtype=bool)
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
    full: BoolArray = bt == 1.0
    own = bt < 1.0 - guard
    if tol >= 1e-15:
        own |= full
    ok &= np.all(own, axis=0)
    return u, ok, full


def _support_min(x: FloatArray, y: FloatArray, pen: FloatArray) -> FloatArray:
    """Def. 4 per row: min over the instants and unit directions theta of the max over
    the feet down (``pen`` 0; -inf in the air) of ``p . theta`` (the support function);
    its minimum lies on a pair normal or opposite a foot, so those directions suffice."""
    n = x.shape[1]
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
    return value


def _static_chunk(
    bt: FloatArray, gt: FloatArray, dt: FloatArray, pt: FloatArray, tol: float
) -> tuple[FloatArray, BoolArray]:
    """Minimum static margin of a chunk in column layout ``(n, c)`` from the 2n critical
    instants, and the rows where that is exact (no nearly coincident events)."""
    n = gt.shape[0]
    eye = np.eye(n, dtype=bool)
    u, ok, full = _static_instants(bt, pt, tol)
    # A leg's own events: just before its touchdown it is at u = 1 (down iff beta = 1),
    # just after its lift-off it is up, or at u = 0 if beta = 1.
    u[:n][eye] = 1.0
    u[n:][eye] = np.where(full, 0.0, 2.0)
    x = gt[None, :, :] - u  # (2n, n, c)
    pen = np.where(u <= bt[None, :, :], 0.0, -np.inf)
    y = np.broadcast_to(dt[None, :, :], x.shape)
    return _support_min(x, y, pen), ok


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
