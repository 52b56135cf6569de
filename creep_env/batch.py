"""Batched exact minimum longitudinal margin: many gaits at once, no Python loop per gait.

The same algorithm as ``creep_env.margins.min_longitudinal_margin`` (phases between
sorted events, support read at each phase's midpoint, phase minimum
``min(b, -a) - g / 2``), written as array operations over a batch. It agrees with
the single-gait path to 1e-12 and is what the vector environment and the
baselines use.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from creep_env.gait import EVENT_TOL, GaitError, GaitFormula

__all__ = ["as_gait_arrays", "batch_min_longitudinal_margin", "gait_arrays"]

FloatArray = NDArray[np.float64]

_CHUNK = 4096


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


def as_gait_arrays(
    beta: ArrayLike, gamma: ArrayLike, delta: ArrayLike, phi: ArrayLike, *, validate: bool = True
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Broadcast and check batched gait parameters.

    ``beta`` is a scalar, ``(B,)`` (one regular duty factor per gait) or ``(B, n)``.
    """
    g = np.atleast_2d(np.asarray(gamma, dtype=np.float64))
    if g.ndim != 2:
        raise GaitError(f"gamma must have shape (B, n), got {g.shape}")
    b_arr = np.asarray(beta, dtype=np.float64)
    if b_arr.ndim == 1:  # one regular duty factor per gait
        b_arr = b_arr.reshape(-1, 1)
    shape = g.shape
    out: list[FloatArray] = []
    for name, arr in (("beta", b_arr), ("delta", delta), ("phi", phi)):
        a = np.asarray(arr, dtype=np.float64)
        try:
            out.append(np.ascontiguousarray(np.broadcast_to(a, shape)))
        except ValueError:
            raise GaitError(f"{name} has shape {a.shape}, expected {shape}") from None
    b, d, p = out
    if validate:
        for name, a in (("beta", b), ("gamma", g), ("delta", d), ("phi", p)):
            if not np.all(np.isfinite(a)):
                raise GaitError(f"{name} has non-finite entries")
        if np.any((b <= 0.0) | (b > 1.0)):
            raise GaitError("beta has entries outside (0, 1]")
        if np.any((p < 0.0) | (p >= 1.0)):
            raise GaitError("phi has entries outside [0, 1)")
        if np.any(p[:, 0] != 0.0):
            raise GaitError("phi[:, 0] must be 0")
    return b, np.ascontiguousarray(g), d, p


def _pairs(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    i, j = np.triu_indices(n, k=1)
    return i.astype(np.intp), j.astype(np.intp)


def _chunk_margin(
    beta: FloatArray, gamma: FloatArray, delta: FloatArray, phi: FloatArray, tol: float
) -> FloatArray:
    bsz, n = gamma.shape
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
    b, g, d, p = as_gait_arrays(beta, gamma, delta, phi, validate=validate)
    out = np.empty(g.shape[0], dtype=np.float64)
    for s in range(0, g.shape[0], _CHUNK):
        e = s + _CHUNK
        out[s:e] = _chunk_margin(b[s:e], g[s:e], d[s:e], p[s:e], tol)
    return out


