"""Action encodings: a point of ``[-1, 1]^d`` -> a regular kinematic gait formula (Def. 9).

Two encodings, chosen by name (``make_encoding``):

``"ordered"`` (``d = 3n - 1``): the footfall order, the timing and the placements are
separate parts of the action.

* ``a[0 : n-1]`` are sort keys of legs ``2..n``: the legs touch down after leg 1 in
  ascending key order (``argsort``; ties go to the lower leg number).
* ``a[n-1 : 2n-1]`` are gap weights ``w_k = (a_k + 1) / 2``, normalised to sum 1
  (all ``-1`` gives equal weights). The ``k``-th touchdown gap of the cycle is
  ``(1 - beta) + w_k (1 - n (1 - beta))``: every gap is at least one swing time, so
  the gait is creeping (at most one foot in the air, Def. 5) by construction. A zero
  weight places the next touchdown exactly at a lift-off (the singular optimum of
  Theorem 6). Eq. 38's crawl 1423 has gaps ``(beta - 1/2, 1 - beta, beta - 1/2,
  1 - beta)``, i.e. weights ``(1/2, 0, 1/2, 0)``: actions ``(0, -1, 0, -1)``.
  Needs ``beta >= 1 - 1/n`` (below it no creeping gait exists).
* ``a[2n-1 : 3n-1]`` are placements, one per leg (see below).
* ``key_actions="free"`` reads the sort keys without saturation: their bounds become
  ``+-KEY_FREE_BOUND`` (999; stable-baselines3 needs finite bounds) and the decoder
  divides them by it, so only their order matters and a Gaussian sample past ``+-1``
  still orders the legs by its value. With the default ``"clip"`` keys past one face
  all sit on it and tie, and the tie rule (leg number) orders them. The decoded gait
  of a free action ``a`` is the clipped encoding's gait of ``a`` with the keys divided
  by 999, so no gait is added or removed; a uniform draw orders the legs uniformly at
  random either way.

``"raw"`` (``d = 2n - 1``): the action is the gait formula itself.

* ``a[0 : n-1]`` are the touchdown phases ``phi_i = (a_i + 1) / 2`` of legs
  ``2..n`` (``phi = 1`` wraps to 0); the footfall order follows from them.
* ``a[n-1 : 2n-1]`` are placements.
* **Snap.** The optimal gaits are singular: a foot touches down at the instant another
  is lifted (Theorem 6). A float32 action cannot hit ``phi_3 = beta`` for an arbitrary
  beta, and a touchdown 1e-8 cycles late leaves two feet of one side in the air, a
  pattern that does not straddle the x axis (margin ``-inf``). The raw decoder
  therefore places every touchdown that lies within ``snap_tol`` (default ``1e-6``
  cycles, about 30 float32 steps) of another leg's lift-off exactly at that lift-off
  (if the touchdown is leg 1's, which is fixed at ``t = 0``, the other leg's phase
  moves instead so that it lifts off at ``t = 0``). Snaps are resolved outward from
  leg 1 (a phase moves only relative to an already fixed one), so chains such as
  Eq. 38's ``phi_4 = phi_2 + beta - 1`` come out exact. ``snap_tol=0`` disables it.
  Any beta in ``(0, 1]`` is allowed; below ``1 - 1/n`` the gait cannot be creeping.

Placements (both encodings): the foot of leg ``i`` touches down at
``gamma_i = lo_i + beta + (hi_i - lo_i - beta) (a + 1) / 2`` in the leg's workspace
``[lo_i, hi_i]`` of the ``LegGeometry``, so the whole stroke ``[gamma_i - beta,
gamma_i]`` stays inside it. Workspaces of same-side neighbours are disjoint along x,
so the feet never interfere (Eq. 50-51) by construction. ``delta`` is the geometry's
``+-half_width`` (Eq. 23). Wherever the front workspaces start and the hind ones end
at x = 0 (the default quadruped geometry: front ``[0, 2]``, hind ``[-2, 0]``), Eq. 78's
``gamma = (beta, beta, 0, 0)`` is placement ``(-1, -1, 1, 1)``; placement ``(0, 0, 0,
0)`` is Eq. 38 with ``a`` = half the workspace length (``a = 1`` by default).

Actions outside ``[-1, 1]`` are clipped; non-finite entries raise ``ValueError``.
``decode`` works in plain Python floats (the single environment's hot path);
``decode_batch`` does the same arithmetic in the same order on arrays, so both give
bit-identical gaits.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from creep_env.arrays import BoolArray, FloatArray, GaitArrays
from creep_env.engine import ordered_phases, ordered_phases_batch
from creep_env.envs.checks import refuse_non_numeric
from creep_env.gait import GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.spec import (
    DEFAULT_SNAP_TOL,
    check_action_option,
    check_n_legs,
    check_snap_tol,
)

__all__ = [
    "DEFAULT_SNAP_TOL",
    "ENCODINGS",
    "KEY_FREE_BOUND",
    "PHASE_WRAP_BOUND",
    "Encoding",
    "OrderedEncoding",
    "RawEncoding",
    "make_encoding",
]


_isfinite = math.isfinite


def _wrap(x: float) -> float:
    """``x mod 1`` in ``[0, 1)`` (Python's ``%`` can round ``-1e-17 % 1`` up to 1.0)."""
    r = x % 1.0
    return 0.0 if r >= 1.0 else r


def _wrap_array(x: FloatArray) -> FloatArray:
    """``_wrap`` on arrays, bit for bit: ``x - floor(x)`` rounds exactly like Python's
    ``x % 1.0`` (both are the exact fractional part, rounded once) and is faster than
    ``np.mod``."""
    r: FloatArray = x - np.floor(x)
    r[r >= 1.0] = 0.0
    return r


class Encoding(ABC):
    """Maps actions in ``[-1, 1]^dim`` to regular gait formulas of ``n_legs`` legs.

    Attributes:
        name: the encoding's name for ``make_encoding``.
        n_legs: number of legs n.
        geometry: the foot workspaces the placements live in.
        dim: action dimension d.
        delta: lateral foot positions (Eq. 23), one per leg.
        action_space: ``Box(-1, 1, (d,), float32)``.
    """

    name: ClassVar[str]

    def __init__(self, n_legs: int, geometry: LegGeometry) -> None:
        if geometry.n_legs != n_legs:
            raise ValueError(f"geometry has {geometry.n_legs} legs, the encoding {n_legs}")
        self.n_legs = n_legs
        self.geometry = geometry
        self.dim = self._dim()
        self.action_space = spaces.Box(-1.0, 1.0, (self.dim,), dtype=np.float32)
        ws = [geometry.workspace(leg) for leg in range(1, n_legs + 1)]
        self._lo = [lo for lo, _ in ws]
        self._span = [hi - lo for lo, hi in ws]
        self.delta = list(geometry.delta())
        self.placement_lo: FloatArray = np.array(self._lo, dtype=np.float64)
        """Rear end ``lo_i`` of each leg's workspace (placements start at ``lo_i + beta``)."""
        self.placement_span: FloatArray = np.array(self._span, dtype=np.float64)
        """Length ``hi_i - lo_i`` of each leg's workspace."""
        self._delta_arr = np.array(self.delta, dtype=np.float64)
        self.lead_bound = 1.0
        """Bound of the first n - 1 action components (1: clipped to the box)."""

    @abstractmethod
    def _dim(self) -> int: ...

    @abstractmethod
    def labels(self) -> list[str]:
        """Meaning of each action component, for documentation."""

    # --------------------------------------------------------------- checks
    def clean(self, action: Any) -> list[float]:
        """The action as a list of floats, clipped to ``[-1, 1]``.

        Raises:
            ValueError: wrong size, an entry that is not a number (a string, an object
                array), or a non-finite entry.
        """
        if self.lead_bound != 1.0:  # an option unbounds the first n - 1 components
            refuse_non_numeric(action)
            try:
                a = np.array(action, dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError(f"action must be an array of numbers, got {action!r}") from None
            if a.shape != (self.dim,):
                raise ValueError(
                    f"action must have shape ({self.dim},), got {np.shape(action)} "
                    f"({self.name} encoding, {self.n_legs} legs)"
                )
            row: list[float] = self.clean_batch(a.reshape(1, -1))[0].tolist()
            return row
        if type(action) is np.ndarray:
            vals = action.tolist()
            # the usual case, a 1-D float array; a finite sum means finite entries
            if (
                type(vals) is list
                and len(vals) == self.dim
                and type(vals[0]) is float
                and _isfinite(sum(vals))
            ):
                return [-1.0 if v < -1.0 else (1.0 if v > 1.0 else v) for v in vals]
            refuse_non_numeric(action)
        else:
            try:
                vals = list(action)
            except TypeError:  # a scalar
                raise ValueError(
                    f"action must have shape ({self.dim},), got a {type(action).__name__} "
                    f"of shape {np.shape(action)}"
                ) from None
            refuse_non_numeric(vals)
        if type(vals) is not list or len(vals) != self.dim or (vals and isinstance(vals[0], list)):
            raise ValueError(
                f"action must have shape ({self.dim},), got {np.shape(action)} "
                f"({self.name} encoding, {self.n_legs} legs)"
            )
        out: list[float] = []
        for v in vals:
            f = float(v)
            if not math.isfinite(f):
                raise ValueError(f"action has a non-finite entry ({f}): {vals}")
            out.append(-1.0 if f < -1.0 else (1.0 if f > 1.0 else f))
        return out

    def clean_batch(self, actions: ArrayLike) -> FloatArray:
        """``(B, dim)`` float64 copy of ``actions``, clipped (the first n - 1 components
        read by ``_read_lead`` where an option unbounds them); raises like ``clean``."""
        refuse_non_numeric(actions)
        a = np.array(actions, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != self.dim:
            raise ValueError(f"actions must have shape (B, {self.dim}), got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError("actions have non-finite entries")
        if self.lead_bound == 1.0:
            np.clip(a, -1.0, 1.0, out=a)
            return a
        k = self.n_legs - 1
        np.clip(a[:, :k], -self.lead_bound, self.lead_bound, out=a[:, :k])
        self._read_lead(a[:, :k])
        np.clip(a[:, k:], -1.0, 1.0, out=a[:, k:])
        return a

    def _unbound_lead(self, bound: float) -> None:
        """Bounds ``+-bound`` for the first n - 1 action components (sort keys or
        phases), read by ``_read_lead`` instead of clipped to ``[-1, 1]``."""
        k = self.n_legs - 1
        low = np.array([-bound] * k + [-1.0] * (self.dim - k), dtype=np.float32)
        self.action_space = spaces.Box(low, -low, dtype=np.float32)
        self.lead_bound = bound

    def _read_lead(self, lead: FloatArray) -> None:
        """The first n - 1 components (clipped to ``+-lead_bound``) mapped into
        ``[-1, 1]`` in place, for an encoding with unbounded lead components."""
        raise NotImplementedError

    # ------------------------------------------------------------ placements
    def _gamma(self, acts: list[float], beta: float) -> list[float]:
        return [
            lo + beta + (span - beta) * ((a + 1.0) * 0.5)
            for lo, span, a in zip(self._lo, self._span, acts, strict=True)
        ]

    def _gamma_batch(self, acts: FloatArray, beta: FloatArray) -> FloatArray:
        b = beta[:, None]
        out: FloatArray = self.placement_lo + b + (self.placement_span - b) * ((acts + 1.0) * 0.5)
        return out

    def _placement_action(self, gait: GaitFormula) -> list[float]:
        beta = gait.beta[0]
        out = []
        for lo, span, g in zip(self._lo, self._span, gait.gamma, strict=True):
            free = span - beta
            out.append(0.0 if free <= 0.0 else 2.0 * (g - lo - beta) / free - 1.0)
        return out

    # ------------------------------------------------------------- decoding
    @abstractmethod
    def decode_floats(self, acts: list[float], beta: float) -> tuple[list[float], list[float]]:
        """``(gamma, phi)`` as lists from a cleaned action (no validation)."""

    def decode(self, action: Any, beta: float) -> GaitFormula:
        """The gait formula of one action at duty factor ``beta`` (clipped first)."""
        gamma, phi = self.decode_floats(self.clean(action), float(beta))
        return GaitFormula(beta, gamma, self.delta, phi)

    @abstractmethod
    def _decode_arrays(self, acts: FloatArray, beta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(gamma, phi)`` arrays from cleaned ``(B, dim)`` actions."""

    def decode_batch(self, actions: ArrayLike, beta: ArrayLike) -> GaitArrays:
        """Decode ``(B, dim)`` actions with duty factors ``beta`` (``(B,)`` or a scalar).

        Returns:
            ``(beta, gamma, delta, phi)``, each ``(B, n)`` float64, ready for
            ``creep_env.batch.batch_min_longitudinal_margin``; row ``b`` equals
            ``decode(actions[b], beta[b])`` bit for bit.
        """
        a = self.clean_batch(actions)
        bsz = a.shape[0]
        b = np.broadcast_to(np.asarray(beta, dtype=np.float64), (bsz,)).copy()
        gamma, phi = self._decode_arrays(a, b)
        n = self.n_legs
        return (
            np.repeat(b[:, None], n, axis=1),
            gamma,
            np.repeat(self._delta_arr[None, :], bsz, axis=0),
            phi,
        )

    @abstractmethod
    def encode(self, gait: GaitFormula) -> NDArray[np.float32]:
        """An action (float32) that decodes to ``gait`` (exact where the gait's numbers
        are representable, e.g. Eq. 38 and Eq. 78; otherwise to float32 precision).

        Raises:
            ValueError: the gait is not regular, has another number of legs, or lies
                outside what the encoding can express.
        """

    def _check_encodable(self, gait: GaitFormula) -> float:
        if gait.n_legs != self.n_legs:
            raise ValueError(f"gait has {gait.n_legs} legs, the encoding {self.n_legs}")
        if not gait.is_regular:
            raise ValueError("only regular gaits (all beta_i equal) can be encoded")
        beta = gait.beta[0]
        for leg, (lo, span, g) in enumerate(zip(self._lo, self._span, gait.gamma, strict=True)):
            if not lo + beta - 1e-12 <= g <= lo + span + 1e-12:
                raise ValueError(
                    f"leg {leg + 1}'s stroke [{g - beta}, {g}] leaves its workspace "
                    f"[{lo}, {lo + span}]"
                )
        return beta


KEY_FREE_BOUND = 999.0
"""Ordered encoding with ``key_actions="free"``: bound of the sort-key actions."""


class OrderedEncoding(Encoding):
    """Order (n-1 sort keys), timing (n gap weights), placements (n); see the module.

    ``key_actions="free"``: the sort keys' bounds are ``+-KEY_FREE_BOUND`` and they are
    divided by it (no ties at the faces of ``[-1, 1]``); the rest is clipped as before.
    """

    name = "ordered"

    def __init__(self, n_legs: int, geometry: LegGeometry, key_actions: str = "clip") -> None:
        self.key_actions = check_action_option("key_actions", key_actions, "ordered")
        super().__init__(n_legs, geometry)
        if key_actions == "free":
            self._unbound_lead(KEY_FREE_BOUND)

    def _read_lead(self, lead: FloatArray) -> None:
        """``key_actions="free"``: the keys divided by ``KEY_FREE_BOUND``."""
        lead /= KEY_FREE_BOUND

    def _dim(self) -> int:
        return 3 * self.n_legs - 1

    def labels(self) -> list[str]:
        n = self.n_legs
        return (
            [f"sort key of leg {leg}" for leg in range(2, n + 1)]
            + [f"weight of touchdown gap {k + 1}" for k in range(n)]
            + [f"placement of leg {leg}" for leg in range(1, n + 1)]
        )

    def decode_floats(self, acts: list[float], beta: float) -> tuple[list[float], list[float]]:
        gamma, phi, _ = self.decode_order(acts, beta)
        return gamma, phi

    def decode_order(
        self, acts: list[float], beta: float
    ) -> tuple[list[float], list[float], tuple[int, ...]]:
        """``(gamma, phi, order)`` from a cleaned action: ``order`` holds the leg indices
        (0-based) of legs 2..n in ascending key order; ``decode_floats`` is its first two
        entries. The timing is ``creep_env.engine.ordered_phases``, the reference of the
        numpy batch and of the compiled decoder of the environments' step."""
        phi, order = ordered_phases(acts, beta, self.n_legs)
        return self._gamma(acts[2 * self.n_legs - 1 :], beta), phi, order

    def _decode_arrays(self, acts: FloatArray, beta: FloatArray) -> tuple[FloatArray, FloatArray]:
        n = self.n_legs
        phi = ordered_phases_batch(acts, beta, n)
        return self._gamma_batch(acts[:, 2 * n - 1 :], beta), phi

    def encode(self, gait: GaitFormula) -> NDArray[np.float32]:
        beta = self._check_encodable(gait)
        n = self.n_legs
        if not gait.is_creeping:
            raise ValueError("the ordered encoding only expresses creeping gaits")
        seq = gait.sequence_legs
        rank = {leg: k for k, leg in enumerate(seq)}
        keys = [-1.0 + 2.0 * rank[leg] / n for leg in range(2, n + 1)]
        times = [gait.phi[leg - 1] for leg in seq] + [1.0]
        free = 1.0 - n * (1.0 - beta)
        if free <= 0.0:
            weights = [-1.0] * n
        else:
            w = [(times[k + 1] - times[k] - (1.0 - beta)) / free for k in range(n)]
            weights = [2.0 * max(0.0, x) - 1.0 for x in w]
        return np.array(keys + weights + self._placement_action(gait), dtype=np.float32)


PHASE_WRAP_BOUND = 999.0
"""Raw encoding with ``phase_actions="wrap"``: bound of the phase actions (finite for SB3)."""


class RawEncoding(Encoding):
    """Phases of legs 2..n and placements, with touchdowns snapped to lift-offs.

    ``phase_actions="wrap"`` reads the phase components modulo the cycle instead of
    clipping them: their action bounds are ``+-PHASE_WRAP_BOUND`` (999 periods of 2;
    stable-baselines3 needs finite bounds) and ``phi_i = ((a_i + 1)/2) mod 1``, so an
    action past ``[-1, 1]`` is a later (or earlier) phase, as on the circle, not
    ``phi_i = 0`` (the clipped edges ``a = -1`` and ``a = +1`` both decode to 0). A
    uniform draw from the box is still a uniform phase. The placements are clipped
    either way.
    """

    name = "raw"

    def __init__(
        self,
        n_legs: int,
        geometry: LegGeometry,
        snap_tol: float = DEFAULT_SNAP_TOL,
        phase_actions: str = "clip",
    ) -> None:
        self.snap_tol = check_snap_tol(snap_tol)
        self.phase_actions = check_action_option("phase_actions", phase_actions, "raw")
        super().__init__(n_legs, geometry)
        if phase_actions == "wrap":
            self._unbound_lead(PHASE_WRAP_BOUND)

    def _read_lead(self, lead: FloatArray) -> None:
        """``phase_actions="wrap"``: the phases wrapped into ``[-1, 1)`` (period 2)."""
        lead[:] = np.mod(lead + 1.0, 2.0) - 1.0

    def _dim(self) -> int:
        return 2 * self.n_legs - 1

    def labels(self) -> list[str]:
        n = self.n_legs
        return [f"phase of leg {leg}" for leg in range(2, n + 1)] + [
            f"placement of leg {leg}" for leg in range(1, n + 1)
        ]

    def _snap(self, phi: list[float], beta: float) -> list[float]:
        n = self.n_legs
        tol = self.snap_tol
        lift = [_wrap(p + beta) for p in phi]
        link = [[False] * n for _ in range(n)]  # link[i][j]: TD of j near LO of i
        pending = [False] * n
        for i in range(n):
            for j in range(n):
                if i != j:
                    d = abs(phi[j] - lift[i])
                    if min(d, 1.0 - d) <= tol:
                        link[i][j] = True
                        pending[i] = pending[j] = True
        if not any(pending):
            return phi
        out = list(phi)
        fixed = [not p for p in pending]
        fixed[0] = True
        while not all(fixed):
            f0 = list(fixed)
            progress = False
            for j in range(1, n):
                if f0[j]:
                    continue
                for i in range(n):
                    if not f0[i]:
                        continue
                    if link[i][j]:
                        out[j] = _wrap(out[i] + beta)
                    elif link[j][i]:
                        out[j] = _wrap(out[i] - beta)
                    else:
                        continue
                    fixed[j] = progress = True
                    break
            if not progress:
                fixed[fixed.index(False)] = True
        return out

    def decode_floats(self, acts: list[float], beta: float) -> tuple[list[float], list[float]]:
        n = self.n_legs
        phi = [0.0] + [_wrap((a + 1.0) * 0.5) for a in acts[: n - 1]]
        if self.snap_tol > 0.0:
            phi = self._snap(phi, beta)
        return self._gamma(acts[n - 1 :], beta), phi

    def _snap_arrays(self, phi: FloatArray, beta: FloatArray) -> FloatArray:
        n = self.n_legs
        bsz = phi.shape[0]
        lift = _wrap_array(phi + beta[:, None])
        d = np.abs(phi[:, None, :] - lift[:, :, None])  # [b, i, j] = |TD_j - LO_i|
        link_all: BoolArray = np.less_equal(np.minimum(d, 1.0 - d), self.snap_tol)
        link_all[:, np.arange(n), np.arange(n)] = False
        if not link_all.any():  # the usual case: nothing to snap
            return phi
        rows_with = np.flatnonzero(link_all.reshape(bsz, n * n).any(axis=1))
        link = link_all[rows_with]
        sub = phi[rows_with]
        b = beta[rows_with][:, None]
        m = sub.shape[0]
        pending: BoolArray = np.logical_or(link.any(axis=1), link.any(axis=2))
        out = sub.copy()
        fixed: BoolArray = np.logical_not(pending)
        fixed[:, 0] = True
        link_t = link.transpose(0, 2, 1)  # [b, i, j] = link[b, j, i]
        rows = np.arange(m)[:, None]
        legs = np.arange(n)[None, :]
        for _ in range(2 * n):
            if fixed.all():
                break
            f0 = fixed.copy()
            a_ok = link & f0[:, :, None]
            b_ok = link_t & f0[:, :, None]
            cand = (a_ok | b_ok) & ~f0[:, None, :]
            has: BoolArray = np.any(cand, axis=1)  # (m, n) over j
            i_first = np.argmax(cand, axis=1)  # lowest fixed i for each j
            use_a = a_ok[rows, i_first, legs]
            base = out[rows, i_first]
            val = np.where(use_a, _wrap_array(base + b), _wrap_array(base - b))
            out = np.where(has, val, out)
            fixed |= has
            stuck: BoolArray = ~np.any(has, axis=1) & ~np.all(fixed, axis=1)
            if stuck.any():
                j0 = np.argmax(~fixed, axis=1)
                fixed[np.flatnonzero(stuck), j0[stuck]] = True
        result = phi.copy()
        result[rows_with] = out
        return result

    def _decode_arrays(self, acts: FloatArray, beta: FloatArray) -> tuple[FloatArray, FloatArray]:
        n = self.n_legs
        phi = np.zeros((acts.shape[0], n))
        phi[:, 1:] = _wrap_array((acts[:, : n - 1] + 1.0) * 0.5)
        if self.snap_tol > 0.0:
            phi = self._snap_arrays(phi, beta)
        return self._gamma_batch(acts[:, n - 1 :], beta), phi

    def encode(self, gait: GaitFormula) -> NDArray[np.float32]:
        self._check_encodable(gait)
        phases = [2.0 * p - 1.0 for p in gait.phi[1:]]
        return np.array(phases + self._placement_action(gait), dtype=np.float32)


ENCODINGS: dict[str, type[Encoding]] = {"ordered": OrderedEncoding, "raw": RawEncoding}
"""Encodings by name."""


def make_encoding(
    name: str,
    n_legs: int,
    geometry: LegGeometry | None = None,
    *,
    snap_tol: float = DEFAULT_SNAP_TOL,
    phase_actions: str = "clip",
    key_actions: str = "clip",
) -> Encoding:
    """The encoding called ``name`` ("ordered" or "raw") for ``n_legs`` legs.

    Args:
        name: encoding name, a key of ``ENCODINGS``.
        n_legs: number of legs (even, >= 4).
        geometry: foot workspaces; default ``LegGeometry.default(n_legs)``.
        snap_tol: raw encoding only: snap tolerance in cycles (see the module).
        phase_actions: raw encoding only: "clip" the phase actions to the box, or
            "wrap" them modulo the cycle (see ``RawEncoding``).
        key_actions: ordered encoding only: "clip" the sort keys to the box, or read
            them "free" (see ``OrderedEncoding``).
    """
    if name not in ENCODINGS:
        raise ValueError(f"unknown encoding {name!r}; choose one of {', '.join(ENCODINGS)}")
    check_n_legs(n_legs)
    geo = LegGeometry.default(n_legs) if geometry is None else geometry
    check_action_option("key_actions", key_actions, name)
    check_action_option("phase_actions", phase_actions, name)
    if name == "raw":
        return RawEncoding(n_legs, geo, snap_tol, phase_actions)
    return OrderedEncoding(n_legs, geo, key_actions)


def sequence_legs_batch(phi: FloatArray) -> NDArray[np.intp]:
    """``(B, n)`` leg numbers in touchdown order (ties by leg number), like
    ``GaitFormula.sequence_legs``."""
    out: NDArray[np.intp] = np.argsort(phi, axis=1, kind="stable") + 1
    return out
