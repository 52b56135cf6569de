"""The exact optimum of Def. 11 (Eq. 6) as a linear programme, for any even n >= 4.

For a footfall sequence ``s_0 = 1, s_1, ..., s_{n-1}`` and a regular duty factor
``beta`` (Eq. 34), let leg ``s_k`` touch down at ``p_k`` (``p_0 = 0``). A regular gait
is creeping exactly when ``p_k - p_{k-1} >= 1 - beta`` and ``p_{n-1} <= beta``
(Eq. 35-37 for n legs), so creeping needs ``beta >= 1 - 1/n``. The event order is
then fixed (lift-off of ``s_k`` at ``p_k - (1 - beta)``, its touch-down at ``p_k``,
lift-off of leg 1 at ``beta``) and every foot position at every event is linear in
``(gamma, p)``. With Eq. 23 (left feet at ``+delta``, right at ``-delta``) the
pattern cuts the x axis in ``[(min x_left + min x_right)/2, (max x_left +
max x_right)/2]``, and with no interference (Eq. 50-51: a foot never ahead of a
lower-numbered foot on its side) the extreme feet are the lowest- and
highest-numbered feet down. The margin's minimum is at the ends of the n swing
phases (Eq. 24-32 for the crawl), which gives the LP

    maximise s  over gamma (n), p_1..p_{n-1}, s, subject to
    s <= -rear(lift-off of s_k),  s <= front(touch-down of s_k)   (2n margins)
    p_k - p_{k-1} >= 1 - beta,  p_{n-1} <= beta                  (creeping order)
    x_i - x_j >= 0 for same-side legs i < j both down             (Eq. 50-51)
    lo_i <= gamma_i - beta,  gamma_i <= hi_i                      (workspaces, optional)

solved by HiGHS (``scipy.optimize.linprog``). Each same-side clearance is constant
while both feet are down and takes two values a cycle apart, so one row per pair
holds it at all times. ``docs/oracle.md`` gives the derivation and its checks.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from scipy.optimize import linprog

from creep_env.arrays import FloatArray
from creep_env.enumeration import creeping_sequences, parse_sequence
from creep_env.gait import GaitError, GaitFormula, check_leg_count, gait_name, sequence_string
from creep_env.geometry import LegGeometry

__all__ = [
    "LP_TOL",
    "OracleResult",
    "StrideResult",
    "best_creeping_gait",
    "clear_cache",
    "optimise_sequence",
    "optimise_stride",
    "rank_sequences",
    "result_to_dict",
]

Status = Literal["optimal", "infeasible", "unbounded"]

LP_TOL = 1e-10
"""Primal and dual feasibility tolerance given to HiGHS."""

_HIGHS_OPTIONS = {
    "primal_feasibility_tolerance": LP_TOL,
    "dual_feasibility_tolerance": LP_TOL,
}
_DEFAULT_HALF_WIDTH = 0.25


def _readonly(a: FloatArray) -> FloatArray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class _LP:
    """``minimise c @ z  s.t.  A @ z <= b`` with free variables; ``names`` label the rows."""

    A: FloatArray
    b: FloatArray
    c: FloatArray
    names: tuple[str, ...]


@dataclass(frozen=True)
class OracleResult:
    """The optimum longitudinal margin of one footfall sequence at one duty factor.

    ``margin`` (strides) and ``gait`` are None unless ``status == "optimal"``;
    ``message`` says in words what was found. ``duals`` maps each constraint's name to
    its shadow price, ``-d s*/d b >= 0`` in the ``A z <= b`` form: how much the optimum
    would rise per stride of relaxation (HiGHS marginals, negated for maximisation);
    it is read-only, as results are cached and shared.
    """

    sequence: str
    legs: tuple[int, ...]
    n_legs: int
    beta: float
    status: Status
    margin: float | None
    gait: GaitFormula | None
    duals: Mapping[str, float]
    message: str
    geometry: LegGeometry | None = None
    _lp: _LP | None = field(default=None, repr=False, compare=False)
    _x: FloatArray | None = field(default=None, repr=False, compare=False)
    _y: FloatArray | None = field(default=None, repr=False, compare=False)

    @property
    def name(self) -> str:
        """Common name of the sequence ("crawl" for the quadruped's 1423)."""
        return gait_name(self.sequence) if self.n_legs == 4 else self.sequence

    @property
    def lp_size(self) -> tuple[int, int] | None:
        """``(constraints, variables)`` of the LP that was solved (strides as the unit);
        None unless optimal."""
        return None if self._lp is None else (self._lp.A.shape[0], self._lp.A.shape[1])

    def certificate_ok(self, tol: float = 1e-8) -> bool:
        """Check optimality from the LP data: primal and dual feasibility and strong
        duality (``b @ y == c @ z == -margin``). False when there is no optimum."""
        if self.status != "optimal" or self._lp is None or self._x is None or self._y is None:
            return False
        lp, x, y = self._lp, self._x, self._y
        assert self.margin is not None
        primal = float(np.max(lp.A @ x - lp.b, initial=-math.inf)) <= tol
        dual_sign = float(np.max(y, initial=-math.inf)) <= tol
        stationary = float(np.max(np.abs(lp.A.T @ y - lp.c))) <= tol
        gap = abs(float(lp.b @ y) - float(lp.c @ x)) <= tol
        value = abs(float(lp.c @ x) + self.margin) <= tol
        return primal and dual_sign and stationary and gap and value


# ------------------------------------------------------------------ building
def _check_beta(beta: float) -> float:
    if isinstance(beta, bool) or not isinstance(beta, int | float | np.floating):
        raise GaitError(f"beta must be a number, got {beta!r}")
    b = float(beta)
    if not (math.isfinite(b) and 0.0 < b <= 1.0):
        raise GaitError(f"beta = {beta} is outside (0, 1]")
    return b


def _check_geometry(geometry: LegGeometry | None, n: int) -> None:
    if geometry is not None:
        if not isinstance(geometry, LegGeometry):
            raise GaitError(f"geometry must be a LegGeometry, got {type(geometry).__name__}")
        if geometry.n_legs != n:
            raise GaitError(f"the geometry has {geometry.n_legs} legs, the sequence has {n}")


def _check_legs(legs: tuple[int, ...]) -> None:
    n = len(legs)
    if n < 4 or n % 2:
        raise GaitError(
            f"the oracle needs an even number of legs >= 4 (two sides, Eq. 23), got {n}"
        )


class _Rows:
    """The LP's rows under construction: unit vectors of its variables and ``add``."""

    def __init__(self, legs: tuple[int, ...]) -> None:
        self.legs = legs
        self.n = n = len(legs)
        self.pos = {leg: k for k, leg in enumerate(legs)}
        self.s_col, self.t_col = 2 * n - 1, 2 * n
        self.unit_t = self._unit(self.t_col)
        self.unit_s = self._unit(self.s_col)
        self.rows: list[FloatArray] = []
        self.rhs: list[float] = []
        self.names: list[str] = []

    def _unit(self, col: int) -> FloatArray:
        v = np.zeros(2 * self.n + 1)
        v[col] = 1.0
        return v

    def gamma(self, leg: int) -> FloatArray:
        return self._unit(leg - 1)

    def p(self, k: int) -> FloatArray:
        """Touchdown time of s_k; p_0 = 0, p_n = 1 (next cycle)."""
        if k == 0:
            return np.zeros(2 * self.n + 1)
        return self.unit_t.copy() if k == self.n else self._unit(self.n + k - 1)

    def add(self, row: FloatArray, bound: float, name: str) -> None:
        self.rows.append(row)
        self.rhs.append(bound)
        self.names.append(name)


def _margin_rows(lp: _Rows, beta: float) -> None:
    """``s <=`` the front margin at each touchdown and the rear one at each lift-off."""
    legs, n = lp.legs, lp.n
    for k in range(1, n + 1):  # swing phase of leg s_k (k = n: leg 1's swing, [beta, 1])
        swing = legs[k % n]
        lift = lp.p(k) - (1.0 - beta) * lp.unit_t
        land = lp.p(k)
        down = [leg for leg in legs if leg != swing]

        def x(leg: int, time: FloatArray, k: int = k) -> FloatArray:
            # elapsed stance time: t - p_j for legs placed earlier in this cycle,
            # t - p_j + 1 for legs placed in the previous cycle (j > k)
            j = lp.pos[leg]
            elapsed = time - lp.p(j) + (lp.unit_t if j > k else 0.0)
            return lp.gamma(leg) - elapsed

        left = [leg for leg in down if leg % 2 == 1]
        right = [leg for leg in down if leg % 2 == 0]
        front = 0.5 * (x(min(left), land) + x(min(right), land))
        rear = 0.5 * (x(max(left), lift) + x(max(right), lift))
        lp.add(lp.unit_s - front, 0.0, f"front at touchdown of leg {swing}")
        lp.add(lp.unit_s + rear, 0.0, f"rear at liftoff of leg {swing}")


def _order_rows(lp: _Rows, beta: float) -> None:
    """The event order of a creeping gait and Eq. 50-51 for every same-side pair."""
    legs, n, p, gamma, pos = lp.legs, lp.n, lp.p, lp.gamma, lp.pos
    for k in range(1, n):
        lp.add(
            (1.0 - beta) * lp.unit_t - p(k) + p(k - 1),
            0.0,
            f"liftoff of leg {legs[k]} after touchdown of leg {legs[k - 1]}",
        )
    lp.add(p(n - 1) - beta * lp.unit_t, 0.0, f"touchdown of leg {legs[-1]} before liftoff of leg 1")
    for i in range(1, n + 1):
        for j in range(i + 2, n + 1, 2):  # same side, i ahead of j
            a, bpos = pos[i], pos[j]
            if a < bpos:  # clearance gamma_i - gamma_j - (p_b - p_a)
                clearance = gamma(i) - gamma(j) - p(bpos) + p(a)
            else:  # i placed later: gamma_i - gamma_j + p_a - p_b - 1
                clearance = gamma(i) - gamma(j) + p(a) - p(bpos) - lp.unit_t
            lp.add(-clearance, 0.0, f"no interference of legs {i} and {j}")


def _build(legs: tuple[int, ...], beta: float, geometry: LegGeometry | None) -> _LP:
    """Rows ``A[:, :-1] @ z + A[:, -1] * t <= b``; z = (gamma_1..n, p_1..p_{n-1}, s) and
    t is the constant 1 (strides) or the stride lambda (absolute units)."""
    lp = _Rows(legs)
    _margin_rows(lp, beta)
    _order_rows(lp, beta)
    if geometry is not None:
        for leg in range(1, lp.n + 1):
            lo, hi = geometry.workspace(leg)
            lp.add(lp.gamma(leg), hi, f"leg {leg} touches down inside its workspace (x <= {hi:g})")
            lp.add(
                beta * lp.unit_t - lp.gamma(leg),
                -lo,
                f"leg {leg} lifts off inside its workspace (x >= {lo:g})",
            )
    c = np.zeros(2 * lp.n + 1)
    c[lp.s_col] = -1.0
    return _LP(np.array(lp.rows), np.array(lp.rhs), c, tuple(lp.names))


def _solve(lp: _LP) -> tuple[int, FloatArray | None, FloatArray | None, str]:
    n_var = lp.A.shape[1]
    res = linprog(
        lp.c,
        A_ub=lp.A,
        b_ub=lp.b,
        bounds=[(None, None)] * n_var,
        method="highs",
        options=_HIGHS_OPTIONS,
    )
    if res.status == 0:
        return (
            0,
            np.asarray(res.x, dtype=np.float64),
            np.asarray(res.ineqlin.marginals, dtype=np.float64),
            "",
        )
    return int(res.status), None, None, str(res.message)


def _fix_stride(lp: _LP) -> _LP:
    """Strides as the unit: move the ``t`` column (t = 1) to the right-hand side."""
    return _LP(_readonly(lp.A[:, :-1].copy()), _readonly(lp.b - lp.A[:, -1]), lp.c[:-1], lp.names)


def _gait_from(
    legs: tuple[int, ...], beta: float, gamma: FloatArray, p: FloatArray, half_width: float
) -> GaitFormula:
    n = len(legs)
    phi = [0.0] * n
    for k in range(1, n):
        phi[legs[k] - 1] = min(max(float(p[k - 1]), 0.0), math.nextafter(1.0, 0.0))
    delta = [half_width if leg % 2 else -half_width for leg in range(1, n + 1)]
    return GaitFormula(beta, [float(g) for g in gamma], delta, phi)


def _infeasible_message(seq: str, n: int, beta: float, geometry: LegGeometry | None) -> str:
    need = 1.0 - 1.0 / n
    if beta < need:
        return (
            f"no creeping gait with sequence {seq} exists at beta={beta:g}: a regular creeping "
            f"gait of {n} legs needs beta >= {need:g} (n swings of 1 - beta in one cycle)"
        )
    if beta >= 1.0:
        return (
            f"beta=1 leaves no time to lift a foot: there is no creeping gait with sequence "
            f"{seq} to optimise (the oracle needs {need:g} <= beta < 1)"
        )
    if geometry is not None:
        short = [leg for leg in range(1, n + 1) if 2 * geometry.reach[leg - 1] < beta]
        if short:
            return (
                f"no creeping gait with sequence {seq} fits the geometry at beta={beta:g}: the "
                f"stance of {beta:g} strides is longer than the workspace of leg(s) "
                f"{', '.join(map(str, short))}"
            )
        return (
            f"no creeping gait with sequence {seq} at beta={beta:g} keeps every foot in its "
            "workspace without interference (Eq. 50-51)"
        )
    return f"no creeping gait with sequence {seq} exists at beta={beta:g}"


def _unbounded_message(seq: str, beta: float) -> str:
    return (
        f"the margin of sequence {seq} at beta={beta:g} has no upper bound: without a body "
        "geometry, spreading the legs further apart along the body always helps; give a "
        "LegGeometry (hip positions and reach)"
    )


@functools.lru_cache(maxsize=4096)
def _optimise(legs: tuple[int, ...], beta: float, geometry: LegGeometry | None) -> OracleResult:
    n = len(legs)
    seq = sequence_string(legs)
    half_width = geometry.half_width if geometry is not None else _DEFAULT_HALF_WIDTH

    def fail(status: Status, message: str) -> OracleResult:
        return OracleResult(
            seq, legs, n, beta, status, None, None, MappingProxyType({}), message, geometry
        )

    if beta < 1.0 - 1.0 / n - 1e-12 or beta >= 1.0:
        return fail("infeasible", _infeasible_message(seq, n, beta, geometry))
    lp = _fix_stride(_build(legs, beta, geometry))
    code, x, y, msg = _solve(lp)
    if code == 2:
        return fail("infeasible", _infeasible_message(seq, n, beta, geometry))
    if code == 3:
        return fail("unbounded", _unbounded_message(seq, beta))
    if code != 0 or x is None or y is None:
        raise GaitError(f"the LP for sequence {seq} at beta={beta:g} failed: {msg}")
    margin = float(x[2 * n - 1]) + 0.0  # no -0.0
    gait = _gait_from(legs, beta, x[:n], x[n : 2 * n - 1], half_width)
    duals = MappingProxyType({name: float(-v) for name, v in zip(lp.names, y, strict=True)})
    message = f"optimal: margin {margin:+.6f} strides"
    return OracleResult(
        seq, legs, n, beta, "optimal", margin, gait, duals, message, geometry,
        lp, _readonly(x), _readonly(y),
    )  # fmt: skip


# ---------------------------------------------------------------------- API
def optimise_sequence(
    sequence: str | Sequence[int], beta: float, geometry: LegGeometry | None = None
) -> OracleResult:
    """Maximise the minimum longitudinal margin (Eq. 6) over the regular gait formulas
    of one footfall sequence at duty factor ``beta``, feet at ``+-delta`` (Eq. 23)."""
    legs = parse_sequence(sequence)
    _check_legs(legs)
    b = _check_beta(beta)
    _check_geometry(geometry, len(legs))
    return _optimise(legs, b, geometry)


def _rank_key(r: OracleResult) -> tuple[int, float]:
    if r.status == "unbounded":
        return (0, 0.0)
    if r.status == "optimal":
        assert r.margin is not None
        return (1, round(-r.margin, 9))  # ties within 1e-9 keep the sequence order
    return (2, 0.0)


@functools.lru_cache(maxsize=256)
def _rank(n_legs: int, beta: float, geometry: LegGeometry | None) -> tuple[OracleResult, ...]:
    results = [
        _optimise(parse_sequence(s, n_legs), beta, geometry) for s in creeping_sequences(n_legs)
    ]
    return tuple(sorted(results, key=_rank_key))


def clear_cache() -> None:
    """Forget every cached LP and ranking: the next ``optimise_sequence`` /
    ``rank_sequences`` solves from scratch (benchmarks; the caches hold at most 4096
    results and 256 rankings)."""
    _optimise.cache_clear()
    _rank.cache_clear()


def _check_n(n_legs: int) -> int:
    if isinstance(n_legs, bool) or not isinstance(n_legs, int) or n_legs < 4 or n_legs % 2:
        raise GaitError(f"n_legs must be an even integer >= 4, got {n_legs!r}")
    return check_leg_count(n_legs, "the machine")


def rank_sequences(
    n_legs: int,
    beta: float,
    geometry: LegGeometry | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[OracleResult]:
    """Every creeping sequence of ``n_legs`` optimised at ``beta``, best first.

    Order: unbounded results, then optimal ones by decreasing margin, then infeasible
    ones; ties keep the order of ``creeping_sequences`` (Table I's rows for n = 4).
    ``progress(done, total)``, if given, is called after each LP (the ranking is then
    not taken from, nor put in, the cache of rankings; the LPs still are).
    """
    n = _check_n(n_legs)
    b = _check_beta(beta)
    _check_geometry(geometry, n)
    if progress is None:
        return list(_rank(n, b, geometry))
    seqs = creeping_sequences(n)
    results = []
    for k, s in enumerate(seqs, start=1):
        results.append(_optimise(parse_sequence(s, n), b, geometry))
        progress(k, len(seqs))
    return sorted(results, key=_rank_key)


def best_creeping_gait(
    n_legs: int, beta: float, geometry: LegGeometry | None = None
) -> OracleResult:
    """The best of all ``(n - 1)!`` creeping sequences at ``beta`` (first of ``rank_sequences``)."""
    return rank_sequences(n_legs, beta, geometry)[0]


# ------------------------------------------------------- absolute units (Eq. 74-78)
@dataclass(frozen=True)
class StrideResult:
    """The stride and gait maximising the absolute margin ``lambda * s`` (Eq. 74).

    ``stride`` and ``absolute_margin`` are in the units of the geometry; ``margin`` and
    ``gait`` are dimensionless (strides, Def. 6-7). Status ``"zero_stride"``: the best is
    to stand still (stride 0, ``absolute_margin`` is the standing margin, no gait); this
    happens for bodies of six legs or more, whose margin does not vanish with the stride
    (a quadruped's does: its 3-foot patterns' diagonals pass through the COG).
    """

    sequence: str
    beta: float
    status: Literal["optimal", "infeasible", "unbounded", "zero_stride"]
    stride: float | None
    absolute_margin: float | None
    margin: float | None
    gait: GaitFormula | None
    message: str
    _lp: _LP | None = field(default=None, repr=False, compare=False)
    _x: FloatArray | None = field(default=None, repr=False, compare=False)
    _y: FloatArray | None = field(default=None, repr=False, compare=False)

    def certificate_ok(self, tol: float = 1e-8) -> bool:
        """Primal and dual feasibility and strong duality of the absolute-units LP."""
        if self.status not in ("optimal", "zero_stride"):
            return False
        if self._lp is None or self._x is None or self._y is None:
            return False
        lp, x, y = self._lp, self._x, self._y
        return (
            float(np.max(lp.A @ x - lp.b)) <= tol
            and float(np.max(y)) <= tol
            and float(np.max(np.abs(lp.A.T @ y - lp.c))) <= tol
            and abs(float(lp.b @ y) - float(lp.c @ x)) <= tol
        )


def optimise_stride(
    sequence: str | Sequence[int], beta: float, geometry_abs: LegGeometry
) -> StrideResult:
    """Maximise the absolute margin ``lambda * s*(lambda)`` over the stride (Eq. 74-77).

    ``geometry_abs`` is the body in absolute units. In those units every position is
    linear in the touch-down positions, ``lambda * p`` and ``lambda`` itself, so the
    LP of ``optimise_sequence`` with the stride as one more variable (the ``t``
    column) is exact: it equals ``max over lambda`` of ``optimise_sequence(sequence,
    beta, geometry_abs.scaled(1 / lambda)).margin * lambda``.
    """
    legs = parse_sequence(sequence)
    _check_legs(legs)
    b = _check_beta(beta)
    if not isinstance(geometry_abs, LegGeometry):
        raise GaitError("optimise_stride needs a LegGeometry in absolute units")
    _check_geometry(geometry_abs, len(legs))
    n, seq = len(legs), sequence_string(legs)
    if b < 1.0 - 1.0 / n - 1e-12 or b >= 1.0:
        msg = _infeasible_message(seq, n, b, geometry_abs)
        return StrideResult(seq, b, "infeasible", None, None, None, None, msg)
    full = _build(legs, b, geometry_abs)
    # stride lambda >= 0: one more row, -lambda <= 0
    guard = np.zeros(full.A.shape[1])
    guard[-1] = -1.0
    lp = _LP(
        _readonly(np.vstack([full.A, guard])),
        _readonly(np.append(full.b, 0.0)),
        full.c,
        (*full.names, "stride >= 0"),
    )
    code, x, y, message = _solve(lp)
    if code == 2:
        msg = _infeasible_message(seq, n, b, geometry_abs)
        return StrideResult(seq, b, "infeasible", None, None, None, None, msg)
    if code == 3:
        return StrideResult(seq, b, "unbounded", None, None, None, None, _unbounded_message(seq, b))
    if code != 0 or x is None or y is None:
        raise GaitError(f"the stride LP for sequence {seq} at beta={b:g} failed: {message}")
    lam = float(x[-1])
    absolute = float(x[2 * n - 1])
    if lam <= 1e-12:
        msg = (
            f"the absolute margin of sequence {seq} at beta={b:g} is largest at stride 0 "
            f"({absolute:+.6g} standing still): with this body every stride lowers it"
        )
        return StrideResult(seq, b, "zero_stride", 0.0, absolute, None, None, msg, lp, x, y)
    gait = _gait_from(legs, b, x[:n] / lam, x[n : 2 * n - 1] / lam, geometry_abs.half_width / lam)
    text = f"optimal: stride {lam:.6g}, absolute margin {absolute:+.6g}"
    return StrideResult(
        seq, b, "optimal", lam, absolute, absolute / lam, gait, text,
        lp, _readonly(x), _readonly(y),
    )  # fmt: skip


def result_to_dict(r: OracleResult) -> dict[str, Any]:
    """A JSON-ready dict of one oracle result (keys in ``docs/oracle.md``)."""
    return {
        "sequence": r.sequence,
        "name": r.name,
        "beta": r.beta,
        "status": r.status,
        "margin": r.margin,
        "certificate_ok": r.certificate_ok(),
        "gait": r.gait.to_dict() if r.gait is not None else None,
        "message": r.message,
    }
