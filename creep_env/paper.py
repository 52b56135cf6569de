"""Closed forms of McGhee & Frank (1968): Eq. 5, Eq. 24-32, Eq. 38, Table I, Eq. 74-78.

Everything here is dimensionless (strides, cycles) except ``max_stride`` and
``absolute_margin`` (Eq. 74-77), which take lengths in any unit. Two of the printed
formulas are corrected (see ``docs/oracle.md`` for the numbers that settle it):

* Eq. 24 prints ``-2 phi4``; Eq. 7-8 give ``+2 phi4`` (as do Eq. 42 and Eq. 57).
* Eq. 31 prints ``2 beta3``; Eq. 19-20 (leg 1's lift-off at ``t7 = beta1``) give
  ``2 beta1``. The two agree for regular gaits (Eq. 34).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from creep_env.gait import GaitError, GaitFormula

__all__ = [
    "CRAWL",
    "TABLE_I",
    "ClosedForm",
    "absolute_margin",
    "crawl_critical_margins",
    "eq5_gait",
    "eq38_gait",
    "eq78_gait",
    "max_stride",
    "table_i_margin",
]

CRAWL = "1423"
"""Footfall sequence of the crawl of Fig. 1 in the Table I convention (not 1432)."""

_CRAWL_BETA_MIN = 0.75


@dataclass(frozen=True, slots=True)
class ClosedForm:
    """A margin linear in the duty factor: ``slope * beta + intercept`` (Table I)."""

    slope: Fraction
    intercept: Fraction

    def __call__(self, beta: float) -> float:
        """Value at duty factor ``beta``."""
        return float(self.slope) * beta + float(self.intercept)

    def __str__(self) -> str:
        slope = "" if self.slope == 1 else f"{self.slope} "
        sign = "-" if self.intercept < 0 else "+"
        return f"{slope}beta {sign} {abs(self.intercept)}"


TABLE_I: dict[str, ClosedForm] = {
    "1423": ClosedForm(Fraction(1), Fraction(-3, 4)),
    "1342": ClosedForm(Fraction(3, 2), Fraction(-5, 4)),
    "1243": ClosedForm(Fraction(3, 2), Fraction(-5, 4)),
    "1432": ClosedForm(Fraction(1), Fraction(-1)),
    "1324": ClosedForm(Fraction(1), Fraction(-1)),
    "1234": ClosedForm(Fraction(1), Fraction(-1)),
}
"""Table I: optimum dimensionless longitudinal margin of the six regular quadruped
creeping gaits, in the paper's row order (keys are footfall sequences)."""


def _check_beta(beta: float, where: str) -> float:
    b = float(beta)
    if not math.isfinite(b):
        raise GaitError(f"{where}: beta = {beta!r} is not a finite number")
    if not _CRAWL_BETA_MIN <= b < 1.0:
        raise GaitError(
            f"{where}: beta = {b} is outside [3/4, 1); a regular quadruped creeping gait "
            "needs 3/4 <= beta < 1 (Eq. 35-37)"
        )
    return b


def table_i_margin(sequence: str, beta: float) -> float:
    """Table I's optimum longitudinal margin of ``sequence`` at duty factor ``beta``."""
    form = TABLE_I.get(sequence)
    if form is None:
        raise GaitError(f"Table I has no sequence {sequence!r}; it lists {', '.join(TABLE_I)}")
    return form(_check_beta(beta, f"Table I, sequence {sequence}"))


def eq5_gait() -> GaitFormula:
    """The nonsingular crawl of Fig. 1 (Eq. 5): beta = 11/12, margin 1/24."""
    return GaitFormula(
        11 / 12, [1.0, 1.0, 0.0, 0.0], [0.25, -0.25, 0.25, -0.25], [0.0, 0.5, 0.75, 0.25]
    )


def eq38_gait(beta: float, a: float | None = None, delta: float = 0.25) -> GaitFormula:
    """Theorem 6's optimal regular crawl (Eq. 38-39), margin ``beta - 3/4`` (Eq. 41).

    Args:
        beta: duty factor in [3/4, 1).
        a: half the fore-aft spread of the feet, ``a >= beta/2`` (Eq. 53); default
            ``beta/2`` (the value of Eq. 77).
        delta: lateral foot offset, > 0 (Eq. 23).
    """
    b = _check_beta(beta, "Eq. 38")
    aa = b / 2 if a is None else float(a)
    if not math.isfinite(aa) or aa < b / 2:
        raise GaitError(
            f"Eq. 38: a = {aa} is below beta/2 = {b / 2}; the hind feet would pass the "
            "front feet (Eq. 52-53)"
        )
    if not delta > 0.0:
        raise GaitError(f"Eq. 38: delta = {delta} must be > 0 (Eq. 39)")
    return GaitFormula(
        b,
        [aa + b / 2, aa + b / 2, -aa + b / 2, -aa + b / 2],
        [delta, -delta, delta, -delta],
        [0.0, 0.5, b, b - 0.5],
    )


def eq78_gait(beta: float, delta: float = 0.25) -> GaitFormula:
    """Eq. 78: the crawl maximising the absolute margin, Eq. 38 with ``a = beta/2``."""
    return eq38_gait(beta, None, delta)


def _crawl_times(gait: GaitFormula) -> tuple[float, ...]:
    """t1..t8 of Eq. 7-22, after checking that ``gait`` is a creeping crawl."""
    if gait.n_legs != 4:
        raise GaitError(f"Eq. 24-32 are for quadrupeds, the gait has {gait.n_legs} legs")
    if gait.sequence != CRAWL:
        raise GaitError(
            f"Eq. 24-32 are for the crawl (sequence {CRAWL}), the gait has {gait.sequence}"
        )
    b1, b2, b3, b4 = gait.beta
    _, p2, p3, p4 = gait.phi
    times = (p4 + b4 - 1.0, p4, p2 + b2 - 1.0, p2, p3 + b3 - 1.0, p3, b1, 1.0)
    slack = -1e-12
    if any(t1 - t0 < slack for t0, t1 in zip((0.0, *times[:-1]), times, strict=True)):
        shown = ", ".join(f"{t:.6g}" for t in times)
        raise GaitError(
            "Eq. 7-22 assume the creeping event order t1 <= ... <= t8 "
            f"(lift-off, touch-down of legs 4, 2, 3, 1), got t = {shown}"
        )
    return times


def crawl_critical_margins(gait: GaitFormula) -> tuple[float, ...]:
    """f1..f8 of Eq. 24-32 (corrected forms of Eq. 24 and Eq. 31), strides.

    ``f_i`` is the distance from the COG to the rear (odd i, at a lift-off) or front
    (even i, at a touch-down) edge of the 3-foot pattern at t_i; t1..t8 are the
    lift-off and touch-down of legs 4, 2, 3, 1 in turn. The edges assume Eq. 23
    (symmetric delta) and no interference (Eq. 50-51).
    """
    _crawl_times(gait)
    b1, b2, b3, b4 = gait.beta
    g1, g2, g3, g4 = gait.gamma
    _, p2, p3, p4 = gait.phi
    return (
        0.5 * (-g2 - g3 - p2 - p3 + 2 * p4 + 2 * b4),  # Eq. 24 (corrected: +2 phi4)
        0.5 * (g1 + g2 + p2 - 2 * p4 - 1),  # Eq. 25
        0.5 * (-g3 - g4 - p3 - p4 + 2 * p2 + 2 * b2 - 1),  # Eq. 27
        0.5 * (g1 + g4 + p4 - 2 * p2),  # Eq. 28
        0.5 * (-g1 - g4 - p4 + 2 * p3 + 2 * b3 - 2),  # Eq. 29
        0.5 * (g1 + g2 + p2 - 2 * p3),  # Eq. 30
        0.5 * (-g3 - g4 - p3 - p4 + 2 * b1),  # Eq. 31 (corrected: beta1)
        0.5 * (g2 + g3 + p2 + p3 - 2),  # Eq. 32
    )


def max_stride(x_a: float, beta: float) -> float:
    """Eq. 76: the longest stride ``2 x_a / beta`` that keeps Eq. 75 (no interference)."""
    if not (math.isfinite(x_a) and x_a > 0.0):
        raise GaitError(f"Eq. 76: x_a = {x_a} must be a positive length")
    if not (math.isfinite(beta) and 0.0 < beta <= 1.0):
        raise GaitError(f"Eq. 76: beta = {beta} is outside (0, 1]")
    return 2.0 * x_a / beta


def absolute_margin(stride: float, margin: float) -> float:
    """Eq. 74: the margin in the units of the stride, ``x_s = lambda * s``."""
    if not (math.isfinite(stride) and stride > 0.0):
        raise GaitError(f"Eq. 74: stride = {stride} must be a positive length")
    return stride * margin
