"""Batched exact minimum longitudinal margin for the ordered encoding (the native vector
environment's default step path).

``OrderedBatchEvaluator`` is ``fast.OrderedEvaluator`` (and ``OrderedEncoding.decode``)
vectorised over a batch of actions: the same float operations in the same order on each
row, so its margins are the single environment's bit for bit (and so
``creep_env.margins.min_longitudinal_margin``'s, to which ``OrderedEvaluator`` is
bit-identical). The cyclic event order of an ordered-encoding gait is known
(``docs/oracle.md`` section 2), so each of the n swing phases is evaluated once, at its
midpoint, from the four extreme feet down; no sorting of events, no search.

Work is done in column layout (one contiguous ``(N,)`` row per leg or phase) with
buffers reused across calls. Differences from the scalar code that cannot change a bit:

* the footfall order comes from pairwise key comparisons (ties to the lower leg, like
  the stable sort), and ``phi`` from one gather of the touchdown times by rank;
* ``u mod 1`` for ``u`` in ``(-1, 1)`` is ``u - floor(u)`` (one rounding, as ``u + 1``);
* ``0.5 * x + 0.5 * y`` is ``0.5 * (x + y)`` and ``min(b, -a) - g / 2`` is
  ``0.5 * min(F - g, -(R + g))`` with ``F = 2b``, ``R = -2a``: halving is exact (the
  values are far from the subnormal range) and rounding is monotone;
* the phase minimum of the foremost and rearmost feet: a foot's entry in the phase where
  it is in the air is replaced by its same-side neighbour's (one ``take`` / ``put``).

Rows whose swing is shorter than ``fast.ORDERED_MIN_SWING`` (``1 - beta < 1e-6``, where
the single environment runs the general evaluator) are decoded with
``OrderedEncoding.decode_batch`` and evaluated by
``creep_env.batch.batch_min_longitudinal_margin`` (agreement 1e-12).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from creep_env.batch import batch_min_longitudinal_margin
from creep_env.envs.encodings import KEY_FREE_BOUND, OrderedEncoding, sequence_legs_batch
from creep_env.envs.fast import ORDERED_MIN_SWING

__all__ = ["OrderedBatchEvaluator"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_BELOW_ONE = math.nextafter(1.0, 0.0)


class _Buffers:
    """Work arrays for batches of ``size`` rows (reused from call to call)."""

    def __init__(self, n: int, dim: int, size: int) -> None:
        m = n - 1
        self.size = size
        self.a = np.empty((dim, size))
        self.tt = np.empty((n + 1, size))  # 0, t_1..t_{n-1}, 1
        self.tt[0] = 0.0
        self.tt[n] = 1.0
        self.ll = np.empty((n + 1, size))  # L_1..L_{n-1}, beta, inf
        self.ll[n] = np.inf
        self.total = np.empty(size)
        self.cnt = np.empty((m, size), dtype=np.uint8)
        self.idx = np.empty((m, size), dtype=np.intp)
        self.cmp = np.empty(size, dtype=np.bool_)
        self.cmp8 = self.cmp.view(np.uint8)
        self.stride = np.intp(size)
        self.phi = np.empty((m, size))
        self.gamma = np.empty((n, size))
        self.t0 = np.empty((n, size))
        self.g = np.empty((n, size))
        self.mid = np.empty((n, size))
        self.x = np.empty((n, n, size))
        self.tmp = np.empty((n, size))
        self.col = np.arange(size, dtype=np.intp)
        self.seq_base = np.arange(size, dtype=np.intp) * n + 1
        self.seq_vals = np.repeat(np.arange(2, n + 1, dtype=np.intp)[:, None], size, axis=1)
        self.sel = np.empty(size)


class OrderedBatchEvaluator:
    """Minimum longitudinal margins and footfall sequences of ordered-encoding actions.

    Args:
        encoding: the ordered encoding (Eq. 23 lateral positions ``+-h``).

    Raises:
        ValueError: the encoding's ``delta`` is not ``(+h, -h, +h, -h, ...)``.
    """

    def __init__(self, encoding: OrderedEncoding) -> None:
        delta = encoding.delta
        h = delta[0]
        if not (h > 0.0 and all(d == (h if i % 2 == 0 else -h) for i, d in enumerate(delta))):
            raise ValueError("OrderedBatchEvaluator needs Eq. 23's delta = (+h, -h, +h, -h, ...)")
        self.encoding = encoding
        self.n = n = encoding.n_legs
        self.dim = encoding.dim
        self._free_keys = encoding.key_actions == "free"
        self._lo = encoding.placement_lo[:, None]
        self._span = encoding.placement_span[:, None]
        self._buf: _Buffers | None = None
        self._beta_consts: tuple[float, FloatArray, FloatArray] | None = None
        # (leg, substitute), 0-based: while `leg` swings, the foremost right foot (leg 1),
        # the rearmost left (n - 2) or right (n - 1) one is its same-side neighbour
        self._subs = ((1, 3), (n - 2, n - 4), (n - 1, n - 3))
        # legs whose foot position is needed (all of them up to n = 8)
        self._legs_x = sorted({0, 1, 2, n - 4, n - 3, n - 2, n - 1, 3})

    def _buffers(self, size: int) -> _Buffers:
        buf = self._buf
        if buf is None or buf.size != size:
            buf = self._buf = _Buffers(self.n, self.dim, size)
        return buf

    def clean(self, actions: ArrayLike, buf: _Buffers) -> FloatArray:
        """Actions clipped to ``[-1, 1]`` in column layout ``(dim, N)`` (the buffer)."""
        act = np.asarray(actions)
        if act.shape != (buf.size, self.dim):
            raise ValueError(f"actions must have shape ({buf.size}, {self.dim}), got {act.shape}")
        a = buf.a
        try:
            np.copyto(a, act.T, casting="same_kind")
        except TypeError:
            raise ValueError(f"actions must be numbers, got dtype {act.dtype}") from None
        # a sum is finite only if every term is (a false alarm on overflow is re-checked)
        if not math.isfinite(a.sum()) and not np.isfinite(a).all():
            raise ValueError("actions have non-finite entries")
        if self._free_keys:  # key_actions="free": the encoding's clean_batch, column-wise
            k = self.n - 1
            np.clip(a[:k], -KEY_FREE_BOUND, KEY_FREE_BOUND, out=a[:k])
            a[:k] /= KEY_FREE_BOUND
        np.clip(a, -1.0, 1.0, out=a)
        return a

    def __call__(
        self, actions: ArrayLike, beta: FloatArray, beta_scalar: float | None = None
    ) -> tuple[FloatArray, IntArray]:
        """``(margins (N,), sequence_legs (N, n))`` of ``(N, dim)`` actions at duty factors
        ``beta`` (``(N,)``; pass ``beta_scalar`` when all are equal, for speed).

        Margins are those of ``fast.OrderedEvaluator`` on the decoded gaits, bit for bit
        (``batch_min_longitudinal_margin`` where ``1 - beta < ORDERED_MIN_SWING``);
        ``sequence_legs`` are the leg numbers in touchdown order. Returned arrays are new.
        """
        beta = np.asarray(beta, dtype=np.float64)
        size = beta.shape[0]
        if beta_scalar is not None and 1.0 - beta_scalar < ORDERED_MIN_SWING:
            return self._general(actions, beta)
        buf = self._buffers(size)
        a = self.clean(actions, buf)
        fallback = self._decode(a, beta, beta_scalar, buf)
        margin = self._margins(beta, beta_scalar, buf)
        seq = self._sequences(buf)
        if fallback is not None:
            self._fallback(actions, beta, fallback, margin, seq)
        return margin, seq

    def _decode(
        self, a: FloatArray, beta: FloatArray, beta_scalar: float | None, buf: _Buffers
    ) -> IntArray | None:
        """``OrderedEncoding.decode_order`` row-wise: touchdown times ``buf.tt``, ranks
        ``buf.cnt`` / ``buf.idx``, ``buf.phi`` and ``buf.gamma`` from the cleaned
        actions ``a``; the rows to hand to the general path (or None)."""
        n = self.n
        m = n - 1
        r = a[m:]
        r += 1.0
        r *= 0.5  # gap weights and placements (a + 1) / 2
        total = buf.total
        np.add(r[0], r[1], out=total)
        for k in range(2, n):  # left to right, as the scalar decoder sums
            total += r[k]
        tt = buf.tt
        t = tt[1:n]  # touchdown times t_1..t_{n-1} (rank order)
        if total.min() > 0.0:
            np.divide(r[:m], total, out=t)
        else:  # all weights 0: equal gaps (1 / n each)
            zero = total == 0.0
            total[zero] = 1.0
            np.divide(r[:m], total, out=t)
            t[:, zero] = 1.0 / n
        if beta_scalar is not None:
            air_s = 1.0 - beta_scalar
            free_s = 1.0 - n * air_s
            t *= free_s
            t += air_s
            fallback = None
        else:
            air = 1.0 - beta
            free = 1.0 - n * air
            t *= free
            t += air
            low = air < ORDERED_MIN_SWING
            fallback = np.flatnonzero(low) if low.any() else None
        for k in range(2, n):
            tt[k] += tt[k - 1]
        if t[m - 1].max() >= 1.0:  # t is non-decreasing: the last row is the largest
            np.minimum(t, _BELOW_ONE, out=t)
        self._ranks(a[:m], t, buf)
        self._placements(r[n:], beta, beta_scalar, buf)
        return fallback

    def _ranks(self, keys: FloatArray, t: FloatArray, buf: _Buffers) -> None:
        """Touchdown ranks ``buf.cnt`` / ``buf.idx`` of legs 2..n from their keys (ties to
        the lower leg, as the stable sort) and ``buf.phi``: the times ``t`` gathered by rank."""
        m = self.n - 1
        # ranks: cnt[i] = number of legs 2..n (other than leg i + 2) touching down before it
        cnt = buf.cnt
        cmp = buf.cmp
        cmp8 = buf.cmp8
        for i in range(m):
            cnt[i].fill(m - 1 - i)
        for i in range(m):
            for j in range(i + 1, m):
                np.less_equal(keys[i], keys[j], out=cmp)  # leg i first (ties: lower leg)
                cnt[j] += cmp8
                cnt[i] -= cmp8  # uint8: wraps on the way, exact at the end (0..m-1)
        idx = buf.idx
        np.multiply(cnt, buf.stride, out=idx)
        idx += buf.col
        phi = buf.phi  # phi of legs 2..n
        np.take(t.ravel(), idx, out=phi, mode="clip")  # 'clip': unbuffered (idx is valid)

    def _placements(
        self, r: FloatArray, beta: FloatArray, beta_scalar: float | None, buf: _Buffers
    ) -> None:
        """``buf.gamma``: the placements ``(lo + beta) + (span - beta) * r`` of the scalar
        decoder, from the rescaled placement actions ``r = (a + 1) / 2``."""
        gamma = buf.gamma
        if beta_scalar is not None:
            c = self._beta_consts
            if c is None or c[0] != beta_scalar:
                c = self._beta_consts = (
                    beta_scalar,
                    self._lo + beta_scalar,
                    self._span - beta_scalar,
                )
            np.multiply(c[2], r, out=gamma)
            gamma += c[1]
        else:  # (lo + beta) + (span - beta) * r, as the scalar decoder
            np.subtract(self._span, beta, out=gamma)
            gamma *= r
            np.add(self._lo, beta, out=buf.tmp)
            gamma += buf.tmp

    def _margins(self, beta: FloatArray, beta_scalar: float | None, buf: _Buffers) -> FloatArray:
        """``OrderedEvaluator.__call__`` on the decoded rows, all swing phases at once."""
        n = self.n
        m = n - 1
        tt = buf.tt
        t = tt[1:n]
        phi = buf.phi
        gamma = buf.gamma
        idx = buf.idx
        ll = buf.ll
        lift = ll[:m]
        if beta_scalar is not None:
            np.add(t, beta_scalar, out=lift)
            ll[m].fill(beta_scalar)
        else:
            np.add(t, beta, out=lift)
            ll[m] = beta
        tmp = buf.tmp
        np.floor(lift, out=tmp[:m])
        lift -= tmp[:m]  # (t + beta) mod 1
        t0 = buf.t0
        np.maximum(ll[:n], tt[:n], out=t0)  # swing start: max(L_k, p_{k-1}); beta, p_{n-1}
        g = buf.g
        np.minimum(tt[1:], ll[1:], out=g)  # swing end: min(p_k, L_{k+1}); 1
        g -= t0
        mid = buf.mid
        np.multiply(g, 0.5, out=mid)
        mid += t0
        x = buf.x
        np.subtract(gamma[0], mid, out=x[0])  # leg 1 touched down at 0 <= mid
        for j in self._legs_x:
            if j == 0:
                continue
            xj = x[j]
            np.subtract(mid, phi[j - 1], out=xj)
            np.floor(xj, out=tmp)
            xj -= tmp  # (mid - phi) mod 1
            gj = gamma[j]
            for k in range(n):
                np.subtract(gj, xj[k], out=xj[k])
        # foremost left foot: leg 1, or leg 3 while leg 1 swings (the last phase)
        x[0, n - 1] = x[2, n - 1]
        sel = buf.sel
        for leg, sub in self._subs:  # while `leg` swings, use its same-side neighbour
            ii = idx[leg - 1]
            np.take(x[sub].ravel(), ii, out=sel, mode="clip")
            x[leg].ravel()[ii] = sel
        front = np.add(x[0], x[1], out=tmp)
        front -= g
        rear = np.add(x[n - 2], x[n - 1], out=x[0])
        rear += g
        margin: FloatArray = front.min(axis=0)
        np.negative(rear.max(axis=0), out=sel)
        np.minimum(margin, sel, out=margin)
        margin *= 0.5
        return margin

    def _sequences(self, buf: _Buffers) -> IntArray:
        """Leg numbers in touchdown order, ``(N, n)``, from the ranks ``buf.cnt``."""
        n = self.n
        idx = buf.idx
        seq = np.empty((buf.size, n), dtype=np.intp)
        seq[:, 0] = 1
        np.add(buf.cnt, buf.seq_base, out=idx)
        seq.ravel()[idx] = buf.seq_vals
        return seq

    def _general(self, actions: ArrayLike, beta: FloatArray) -> tuple[FloatArray, IntArray]:
        b, g, d, p = self.encoding.decode_batch(actions, beta)
        return batch_min_longitudinal_margin(b, g, d, p, validate=False), sequence_legs_batch(p)

    def _fallback(
        self, actions: Any, beta: FloatArray, rows: IntArray, margin: FloatArray, seq: IntArray
    ) -> None:
        act = np.asarray(actions)[rows]
        b, g, d, p = self.encoding.decode_batch(act, beta[rows])
        margin[rows] = batch_min_longitudinal_margin(b, g, d, p, validate=False)
        seq[rows] = sequence_legs_batch(p)
