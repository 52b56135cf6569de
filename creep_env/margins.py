"""Exact stability margins of a gait over its cycle (Def. 4, Def. 10, Eq. 6, Eq. 33).

Within one support phase the feet are fixed on the ground and the centre of
gravity (COG) moves forward at one stride per cycle, so in the body frame every
foot moves backward at unit speed. Both margins are concave in time over a phase
(the signed distance to a convex set is convex), so their minimum over the cycle
is reached at a phase boundary: the evaluator works from the event times, with
one-sided limits at each boundary, never by sampling.

Values of degenerate patterns (documented in ``docs/model.md``):

* longitudinal margin (Def. 10): the pattern's cross-section with the x axis is
  ``[a, b]`` and the margin is ``min(b, -a)``; positive inside, negative outside,
  ``-|p|`` for a pattern that meets the axis in one point ``p`` (two feet on opposite
  sides, or three collinear). A pattern with no foot strictly on one side of the
  axis does not straddle it: its distance along the axis is infinite and the margin
  is ``-inf``. This is the only value that keeps the margin monotone in the support
  set (a larger duty factor never reduces it).
* static margin (Def. 4): signed Euclidean distance from the COG to the pattern's
  boundary; a pattern of zero area has no inside, so its margin is minus the
  distance to it (never positive); no foot on the ground gives ``-inf``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

from creep_env.gait import EVENT_TOL, GaitFormula, SupportPhase, support_phases

__all__ = [
    "Interference",
    "MarginTrace",
    "PhaseMargins",
    "SupportPhase",
    "convex_hull",
    "interference",
    "longitudinal_margin",
    "margin_trace",
    "min_longitudinal_margin",
    "min_static_margin",
    "static_margin",
    "support_phases",
]

Point = tuple[float, float]


# --------------------------------------------------------------------- geometry
def _cross_section(points: list[Point]) -> tuple[float, float] | None:
    """``(a, b)``: the pattern's intersection with the x axis, or None if it does not
    straddle the axis (no foot strictly left or none strictly right)."""
    left = [(x, y) for x, y in points if y > 0.0]
    right = [(x, y) for x, y in points if y < 0.0]
    if not left or not right:
        return None
    a = math.inf
    b = -math.inf
    for x, y in points:
        if y == 0.0:
            a = min(a, x)
            b = max(b, x)
    for xl, yl in left:
        for xr, yr in right:
            x = (xl * -yr + xr * yl) / (yl - yr)
            a = min(a, x)
            b = max(b, x)
    return a, b


def _margin_of(section: tuple[float, float] | None) -> float:
    """``min(b, -a)`` of a cross-section ``(a, b)``; ``-inf`` when there is none."""
    if section is None:
        return -math.inf
    a, b = section
    return min(b, -a)


def longitudinal_margin(points: list[Point]) -> float:
    """Longitudinal stability margin (Def. 10) of feet ``points`` around the COG at 0."""
    return _margin_of(_cross_section(points))


def _cross(o: Point, p: Point, q: Point) -> float:
    return (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])


def convex_hull(points: Sequence[Point]) -> list[Point]:
    """Convex hull of 2-D points, counter-clockwise, collinear points dropped (monotone
    chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts
    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and _cross(lower[-2], lower[-1], p) <= 0.0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and _cross(upper[-2], upper[-1], p) <= 0.0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _segment_distance(p: Point, q: Point) -> float:
    """Distance from the origin to the segment pq."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    ll = dx * dx + dy * dy
    s = 0.0 if ll == 0.0 else min(1.0, max(0.0, -(p[0] * dx + p[1] * dy) / ll))
    return math.hypot(p[0] + s * dx, p[1] + s * dy)


def static_margin(points: list[Point]) -> float:
    """Static stability margin (Def. 4): signed distance from the COG at 0 to the
    boundary of the support pattern, positive inside."""
    hull = convex_hull(points)
    if not hull:
        return -math.inf
    if len(hull) == 1:
        return -math.hypot(*hull[0])
    if len(hull) == 2:
        return -_segment_distance(hull[0], hull[1])
    edges = list(zip(hull, hull[1:] + hull[:1], strict=True))
    if all(_cross(p, q, (0.0, 0.0)) >= 0.0 for p, q in edges):
        return min(_cross(p, q, (0.0, 0.0)) / math.dist(p, q) for p, q in edges)
    return -min(_segment_distance(p, q) for p, q in edges)


# ------------------------------------------------------------- over the cycle
def min_longitudinal_margin(gait: GaitFormula, tol: float = EVENT_TOL) -> float:
    """Minimum over the cycle of the longitudinal stability margin (Eq. 6, Eq. 33).

    In a phase of length g whose cross-section at its midpoint is ``[a, b]`` the
    margin falls linearly towards both ends, so the phase's minimum is
    ``min(b, -a) - g / 2``. Computed by the compiled engine's phase route
    (``creep_env.engine``, the kernel every path shares; numba is imported on the first
    call); ``margin_trace`` evaluates the same minimum from the patterns at both ends
    of every phase, in plain Python.
    """
    from creep_env.engine import min_longitudinal_gait

    return min_longitudinal_gait(gait.beta, gait.gamma, gait.delta, gait.phi, tol)


def min_static_margin(gait: GaitFormula, tol: float = EVENT_TOL) -> float:
    """Minimum over the cycle of the static stability margin (Def. 4)."""
    return min(
        min(static_margin(ph.points(gait, ph.t_start)), static_margin(ph.points(gait, ph.t_end)))
        for ph in support_phases(gait, tol)
    )


@dataclass(frozen=True, slots=True)
class PhaseMargins:
    """Margins of one support phase at both of its ends (one-sided limits)."""

    t_start: float
    t_end: float
    legs: tuple[int, ...]
    longitudinal_start: float
    longitudinal_end: float
    rear_start: float
    """Distance along x from the COG back to the pattern's rear edge at ``t_start``."""
    front_end: float
    """Distance along x from the COG forward to the pattern's front edge at ``t_end``."""
    static_start: float
    static_end: float

    @property
    def critical_time(self) -> float:
        """Time of the phase's smallest longitudinal margin (its start or its end)."""
        return self.t_start if self.longitudinal_start <= self.longitudinal_end else self.t_end

    @property
    def min_longitudinal(self) -> float:
        """Smallest longitudinal margin in the phase."""
        return min(self.longitudinal_start, self.longitudinal_end)


@dataclass(frozen=True, slots=True)
class MarginTrace:
    """Margins over one cycle, phase by phase, for plots and for the critical times."""

    phases: tuple[PhaseMargins, ...]

    @property
    def min_longitudinal(self) -> float:
        """Minimum longitudinal margin over the cycle."""
        return min(p.min_longitudinal for p in self.phases)

    @property
    def min_static(self) -> float:
        """Minimum static margin over the cycle."""
        return min(min(p.static_start, p.static_end) for p in self.phases)

    @property
    def critical_times(self) -> tuple[float, ...]:
        """Times at which the cycle's minimum longitudinal margin is reached."""
        lo = self.min_longitudinal
        return tuple(p.critical_time % 1.0 for p in self.phases if p.min_longitudinal <= lo + 1e-12)

    def to_dict(self) -> list[dict[str, object]]:
        """The phases as plain dicts (JSON-ready apart from infinite margins)."""
        return [asdict(p) for p in self.phases]


def margin_trace(gait: GaitFormula, tol: float = EVENT_TOL) -> MarginTrace:
    """Per support phase: interval, feet down, and both margins at both ends."""
    out: list[PhaseMargins] = []
    for ph in support_phases(gait, tol):
        start = ph.points(gait, ph.t_start)
        end = ph.points(gait, ph.t_end)
        sec_start = _cross_section(start)
        sec_end = _cross_section(end)
        out.append(
            PhaseMargins(
                t_start=ph.t_start,
                t_end=ph.t_end,
                legs=ph.legs,
                longitudinal_start=_margin_of(sec_start),
                longitudinal_end=_margin_of(sec_end),
                rear_start=-sec_start[0] if sec_start else -math.inf,
                front_end=sec_end[1] if sec_end else -math.inf,
                static_start=static_margin(start),
                static_end=static_margin(end),
            )
        )
    return MarginTrace(tuple(out))


# ---------------------------------------------------------------- interference
@dataclass(frozen=True, slots=True)
class Interference:
    """Worst front/hind clearance on the same side (Eq. 50-51) over the cycle.

    ``min_clearance`` is the smallest ``x_front - x_hind`` of two same-side feet on the
    ground at once (front = lower leg number); negative means the hind foot is ahead.
    """

    min_clearance: float
    legs: tuple[int, int] | None
    time: float | None

    @property
    def interferes(self) -> bool:
        """Whether some hind foot is ever ahead of a front foot on its side."""
        return self.min_clearance < -EVENT_TOL

    @property
    def worst_violation(self) -> float:
        """How far (strides) the worst hind foot gets ahead of its front foot; 0 if never."""
        return max(0.0, -self.min_clearance)


def interference(gait: GaitFormula, tol: float = EVENT_TOL) -> Interference:
    """Check Eq. 50-51 for every same-side pair, in every phase and at every instant
    between phases (where a singular gait has the feet of both phases down)."""
    phases = support_phases(gait, tol)
    worst: tuple[float, tuple[int, int] | None, float | None] = (math.inf, None, None)

    def scan(feet: dict[int, float], t: float) -> None:
        nonlocal worst
        legs = sorted(feet)
        for ii, i in enumerate(legs):
            for j in legs[ii + 1 :]:
                if (i - j) % 2 == 0:
                    c = feet[i] - feet[j]
                    if c < worst[0]:
                        worst = (c, (i, j), t % 1.0)

    for k, ph in enumerate(phases):
        scan(dict(zip(ph.legs, ph.x_mid, strict=True)), 0.5 * (ph.t_start + ph.t_end))
        nxt = phases[(k + 1) % len(phases)]
        half, half_next = 0.5 * ph.duration, 0.5 * nxt.duration
        instant = {leg: x - half for leg, x in zip(ph.legs, ph.x_mid, strict=True)}
        for leg, x in zip(nxt.legs, nxt.x_mid, strict=True):
            instant.setdefault(leg, x + half_next)
        scan(instant, ph.t_end)
    if worst[1] is None:
        return Interference(math.inf, None, None)
    return Interference(*worst)
