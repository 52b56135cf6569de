"""The kinematic gait formula of McGhee & Frank (1968), Definition 9.

A gait of an n-legged machine is ``k = (beta_1..n, gamma_1..n, delta_1..n, phi_2..n)``
with ``phi_1 = 0``. Space is in strides (lambda = 1, Def. 6), time in cycles
(Theorem 4), ``t = 0`` when leg 1 touches down.

Legs are numbered as in the paper: odd legs on the left, even legs on the right,
front to back in pairs (for a quadruped: 1 left front, 2 right front, 3 left hind,
4 right hind). The public API speaks of *leg numbers* ``1..n``; arrays are indexed
``0..n-1`` with ``index = leg - 1``.
"""

from __future__ import annotations

import itertools
import json
import math
import numbers
from collections.abc import Iterable, Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass
from typing import Any, Literal

__all__ = [
    "COORD_LIMIT",
    "EVENT_TOL",
    "MAX_LEGS",
    "GaitError",
    "GaitEvent",
    "GaitFormula",
    "SupportPhase",
    "check_leg_count",
    "check_numbers",
    "gait_name",
    "leg_side",
    "sequence_string",
    "support_phases",
]

EVENT_TOL = 1e-9
"""Events closer than this (in cycles) are simultaneous.

Optimal gaits are singular (a foot is placed at the instant another is lifted,
Theorem 6), and the float arithmetic of ``(phi + beta) mod 1`` puts such events
1e-16 apart. A support phase shorter than ``EVENT_TOL`` is treated as an instant.
"""

MAX_LEGS = 8
"""Most legs of any machine in this package (gait formulas, geometries, ``--legs``, the
environments, configs). An n-legged machine has (n - 1)! creeping footfall sequences,
which the oracle, ``creep table`` and the environments' optimum enumerate: 5,040 at 8
legs, 362,880 at 10."""

COORD_LIMIT = 1e6
"""Largest absolute foot coordinate or geometry length accepted, strides. Within it the
margins are exact to rounding (products stay below 1e12); far beyond, a cross product
overflows and a margin would come out NaN or with the wrong sign."""

GAIT_KEYS = ("beta", "gamma", "delta", "phi")


class GaitError(ValueError):
    """A gait formula, or something built from one, is not valid."""


def leg_side(leg: int) -> Literal["left", "right"]:
    """Side of leg number ``leg``: odd legs are on the left (y > 0)."""
    return "left" if leg % 2 == 1 else "right"


def sequence_string(legs: Sequence[int]) -> str:
    """Footfall sequence as the paper writes it ("1423"); legs >= 10 use dashes."""
    if any(leg >= 10 for leg in legs):
        return "-".join(str(leg) for leg in legs)
    return "".join(str(leg) for leg in legs)


_QUADRUPED_NAMES = {"1423": "crawl"}


def gait_name(sequence: str) -> str:
    """Common name of a footfall sequence: "crawl" for 1423, else the sequence itself."""
    return _QUADRUPED_NAMES.get(sequence, sequence)


@dataclass(frozen=True, slots=True)
class GaitEvent:
    """A touchdown or lift-off of one leg at ``time`` in [0, 1)."""

    time: float
    leg: int
    kind: Literal["touchdown", "liftoff"]


def check_leg_count(n: int, what: str = "a gait") -> int:
    """``n`` if ``3 <= n <= MAX_LEGS``, else ``GaitError`` (checked before any cost)."""
    if n > MAX_LEGS:
        raise GaitError(f"{what} has {n} legs; at most {MAX_LEGS} are supported (MAX_LEGS)")
    if n < 3:
        raise GaitError(f"{what} needs at least 3 legs, got {n}")
    return n


def _short(value: Any) -> str:
    """A bounded repr of an unchecked value (for error messages)."""
    import reprlib

    r = reprlib.Repr()
    r.maxlevel, r.maxlist, r.maxdict, r.maxstring, r.maxother = 2, 4, 4, 30, 30
    return r.repr(value)


def check_numbers(
    name: str, values: Any, *, limit: float = math.inf, max_len: int = MAX_LEGS
) -> tuple[float, ...]:
    """``values`` as a tuple of finite floats with ``|v| <= limit``: a list or tuple of
    at most ``max_len`` real numbers (no strings, bools or containers), else ``GaitError``."""
    try:
        if isinstance(values, str | bytes | Mapping | AbstractSet):
            raise TypeError
        size = len(values)
        iter(values)
    except TypeError:
        raise GaitError(f"{name} must be a list of numbers, got {_short(values)}") from None
    if size > max_len:
        raise GaitError(f"{name} has {size} entries; at most {max_len} (MAX_LEGS)")
    out: list[float] = []
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, numbers.Real):
            raise GaitError(f"{name}[{i}] must be a number, got {_short(v)}")
        try:
            f = float(v)
        except (OverflowError, TypeError, ValueError):
            raise GaitError(f"{name}[{i}] = {_short(v)} is not a finite number") from None
        if not math.isfinite(f):
            raise GaitError(f"{name}[{i}] = {f} is not finite")
        if abs(f) > limit:
            raise GaitError(f"{name}[{i}] = {f:g} is outside [-{limit:g}, {limit:g}] strides")
        out.append(f)
    return tuple(out)


def _as_floats(name: str, values: Any, n: int | None, limit: float = math.inf) -> tuple[float, ...]:
    out = check_numbers(name, values, limit=limit)
    if n is not None and len(out) != n:
        raise GaitError(f"{name} has {len(out)} entries, expected {n} (one per leg)")
    return out


def _phase(t: float) -> float:
    """``t mod 1`` in [0, 1): a tiny negative ``t`` gives 1 - 2**-54, which rounds to 1.0."""
    p = t % 1.0
    return 0.0 if p >= 1.0 else p


@dataclass(frozen=True, slots=True, init=False)
class GaitFormula:
    """Kinematic gait formula (Def. 9) of an n-legged machine, 3 <= n <= ``MAX_LEGS``.

    Leg ``i`` is on the ground for ``t in [phi_i, phi_i + beta_i] (mod 1)`` and its
    foot is then at ``x_i(t) = gamma_i - ((t - phi_i) mod 1)``, ``y_i = delta_i``
    (Eq. 2-3); the centre of gravity is the origin of the body frame.

    Args:
        beta: duty factors in (0, 1], one per leg, or a single number (regular gait).
        gamma: longitudinal foot position at touchdown, strides (``|gamma| <= COORD_LIMIT``).
        delta: lateral foot position, strides, positive to the left (``|delta| <=
            COORD_LIMIT``).
        phi: touchdown phases in [0, 1), ``phi[0] == 0``.
    """

    beta: tuple[float, ...]
    gamma: tuple[float, ...]
    delta: tuple[float, ...]
    phi: tuple[float, ...]

    def __init__(
        self,
        beta: float | Sequence[float],
        gamma: Sequence[float],
        delta: Sequence[float],
        phi: Sequence[float],
    ) -> None:
        gamma_t = _as_floats("gamma", gamma, None, COORD_LIMIT)
        delta_t = _as_floats("delta", delta, None, COORD_LIMIT)
        phi_t = _as_floats("phi", phi, None)
        n = len(gamma_t)
        single = isinstance(beta, numbers.Real) and not isinstance(beta, bool | Iterable)
        # one number (numpy scalars too): a regular gait
        beta_t = _as_floats("beta", [beta] * n if single else beta, None)
        lengths = {"beta": len(beta_t), "gamma": n, "delta": len(delta_t), "phi": len(phi_t)}
        if len(set(lengths.values())) > 1:
            listed = ", ".join(f"{k} has {v}" for k, v in lengths.items())
            raise GaitError(f"one entry per leg is needed, but {listed}")
        check_leg_count(n)
        for i, b in enumerate(beta_t):
            if not 0.0 < b <= 1.0:
                raise GaitError(f"beta[{i}] = {b} is outside (0, 1]")
        if phi_t[0] != 0.0:
            raise GaitError(f"phi[0] = {phi_t[0]} must be 0 (time starts at leg 1's touchdown)")
        for i, p in enumerate(phi_t):
            if not 0.0 <= p < 1.0:
                raise GaitError(f"phi[{i}] = {p} is outside [0, 1)")
        object.__setattr__(self, "beta", beta_t)
        object.__setattr__(self, "gamma", gamma_t)
        object.__setattr__(self, "delta", delta_t)
        object.__setattr__(self, "phi", phi_t)

    # ----------------------------------------------------------------- basics
    @property
    def n_legs(self) -> int:
        """Number of legs n."""
        return len(self.gamma)

    @property
    def is_regular(self) -> bool:
        """All duty factors equal (Eq. 34)."""
        return max(self.beta) - min(self.beta) <= 1e-12

    def liftoff_times(self) -> tuple[float, ...]:
        """Lift-off time of each leg, ``(phi_i + beta_i) mod 1``."""
        return tuple((p + b) % 1.0 for p, b in zip(self.phi, self.beta, strict=True))

    def in_stance(self, leg: int, t: float) -> bool:
        """Whether leg number ``leg`` is on the ground at time ``t`` (closed interval)."""
        i = leg - 1
        return (t - self.phi[i]) % 1.0 <= self.beta[i]

    def support(self, t: float) -> tuple[int, ...]:
        """Leg numbers on the ground at time ``t`` (stance intervals are closed)."""
        return tuple(leg for leg in range(1, self.n_legs + 1) if self.in_stance(leg, t))

    def foot_positions(self, t: float) -> dict[int, tuple[float, float]]:
        """``{leg: (x, y)}`` of the supporting feet at time ``t`` (Eq. 2-3), strides."""
        out: dict[int, tuple[float, float]] = {}
        for leg in self.support(t):
            i = leg - 1
            out[leg] = (self.gamma[i] - (t - self.phi[i]) % 1.0, self.delta[i])
        return out

    def events(self) -> list[GaitEvent]:
        """Touchdowns and lift-offs in one cycle, sorted by time (touchdowns first on ties)."""
        evs = [GaitEvent(p, i + 1, "touchdown") for i, p in enumerate(self.phi)]
        evs += [GaitEvent(t, i + 1, "liftoff") for i, t in enumerate(self.liftoff_times())]
        evs.sort(key=lambda e: (e.time, e.kind != "touchdown", e.leg))
        return evs

    def event_groups(self, tol: float = EVENT_TOL) -> list[list[GaitEvent]]:
        """Events grouped into instants: events within ``tol`` of each other coincide."""
        evs = self.events()
        groups: list[list[GaitEvent]] = [[evs[0]]]
        for prev, cur in itertools.pairwise(evs):
            if cur.time - prev.time <= tol:
                groups[-1].append(cur)
            else:
                groups.append([cur])
        if len(groups) > 1 and groups[0][0].time + 1.0 - groups[-1][-1].time <= tol:
            groups[0] = groups.pop() + groups[0]
        return groups

    # --------------------------------------------------------- classification
    @property
    def sequence_legs(self) -> tuple[int, ...]:
        """Legs in touchdown order within one cycle, starting with leg 1."""
        return tuple(sorted(range(1, self.n_legs + 1), key=lambda leg: (self.phi[leg - 1], leg)))

    @property
    def sequence(self) -> str:
        """Footfall sequence in the Table I convention; the crawl of Fig. 1 is "1423"."""
        return sequence_string(self.sequence_legs)

    @property
    def name(self) -> str:
        """Common name of the footfall sequence ("crawl" for 1423)."""
        return gait_name(self.sequence) if self.n_legs == 4 else self.sequence

    @property
    def is_singular(self) -> bool:
        """Two different legs lift or touch down at the same instant ([3], Def. 5 ff.)."""
        return any(len({e.leg for e in g}) > 1 for g in self.event_groups())

    def max_legs_up(self, tol: float = EVENT_TOL) -> int:
        """Largest number of feet in the air during any support phase."""
        return max(self.n_legs - len(ph.legs) for ph in support_phases(self, tol))

    @property
    def is_creeping(self) -> bool:
        """At least n - 1 feet on the ground at all times (Def. 5)."""
        return self.max_legs_up() <= 1

    # -------------------------------------------------------- transformations
    def relabelled(self, order: Sequence[int]) -> GaitFormula:
        """Renumber the legs: new leg ``k+1`` is old leg ``order[k]``; the clock is
        restarted at the new leg 1's touchdown. The motion of every foot is unchanged."""
        n = self.n_legs
        if sorted(order) != list(range(1, n + 1)):
            raise GaitError(f"order must be a permutation of 1..{n}, got {list(order)}")
        idx = [leg - 1 for leg in order]
        t0 = self.phi[idx[0]]
        # gamma is the position at touchdown, independent of where the clock starts.
        return GaitFormula(
            [self.beta[i] for i in idx],
            [self.gamma[i] for i in idx],
            [self.delta[i] for i in idx],
            [_phase(self.phi[i] - t0) for i in idx],
        )

    def mirrored(self) -> GaitFormula:
        """Left-right mirror image: legs 1<->2, 3<->4, ..., delta negated."""
        n = self.n_legs
        if n % 2:
            raise GaitError(f"the left-right mirror needs an even number of legs, got {n}")
        order = [leg + 1 if leg % 2 else leg - 1 for leg in range(1, n + 1)]
        g = self.relabelled(order)
        return GaitFormula(g.beta, g.gamma, tuple(-d for d in g.delta), g.phi)

    # ------------------------------------------------------------ conversion
    def to_dict(self) -> dict[str, list[float]]:
        """Plain dict with lists ``beta``, ``gamma``, ``delta``, ``phi``."""
        return {
            "beta": list(self.beta),
            "gamma": list(self.gamma),
            "delta": list(self.delta),
            "phi": list(self.phi),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> GaitFormula:
        """Build from a dict with keys ``beta`` (number or list), ``gamma``, ``delta``, ``phi``."""
        if not isinstance(data, Mapping):
            raise GaitError(f"a gait must be a JSON object, got {type(data).__name__}")
        missing = [k for k in GAIT_KEYS if k not in data]
        if missing:
            raise GaitError(f"gait is missing key(s) {', '.join(missing)}")
        unknown = sorted(set(data) - set(GAIT_KEYS))
        if unknown:
            raise GaitError(
                f"gait has unknown key(s) {', '.join(unknown)}; expected {', '.join(GAIT_KEYS)}"
            )
        return cls(data["beta"], data["gamma"], data["delta"], data["phi"])

    def to_json(self, **kwargs: Any) -> str:
        """JSON text of ``to_dict()``."""
        return json.dumps(self.to_dict(), **kwargs)

    @classmethod
    def from_json(cls, text: str) -> GaitFormula:
        """Parse JSON text written by ``to_json`` (or by hand)."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise GaitError(f"not valid JSON: {exc.msg} at line {exc.lineno}") from None
        except RecursionError:
            raise GaitError("not a gait: the JSON is nested too deeply") from None
        return cls.from_dict(data)


# ------------------------------------------------------------- support phases
@dataclass(frozen=True, slots=True)
class SupportPhase:
    """An open time interval with a constant set of feet on the ground.

    ``x_mid`` holds the supporting feet's x at the phase's midpoint, in the order of
    ``legs``; at any time ``t`` of the phase a foot is at ``x_mid - (t - t_mid)``.
    """

    t_start: float
    t_end: float
    legs: tuple[int, ...]
    x_mid: tuple[float, ...]

    @property
    def duration(self) -> float:
        """Length of the phase in cycles."""
        return self.t_end - self.t_start

    def points(self, gait: GaitFormula, t: float) -> list[tuple[float, float]]:
        """Foot positions ``(x, y)`` of the phase's feet at time ``t`` (within the phase)."""
        shift = t - 0.5 * (self.t_start + self.t_end)
        return [
            (x - shift, gait.delta[leg - 1]) for leg, x in zip(self.legs, self.x_mid, strict=True)
        ]


def support_phases(gait: GaitFormula, tol: float = EVENT_TOL) -> list[SupportPhase]:
    """The support phases of one cycle, in time order, starting at the first event.

    Phases shorter than ``tol`` are instants of a singular gait and are skipped (see
    ``EVENT_TOL``); the support of a phase is read at its midpoint, where it is
    unambiguous.
    """
    phi, beta, gamma = gait.phi, gait.beta, gait.gamma
    n = len(phi)
    times = sorted([*phi, *((p + b) % 1.0 for p, b in zip(phi, beta, strict=True))])
    m = len(times)
    phases: list[SupportPhase] = []
    for k in range(m):
        t0 = times[k]
        t1 = times[k + 1] if k + 1 < m else times[0] + 1.0
        if t1 - t0 <= tol:
            continue
        mid = 0.5 * (t0 + t1)
        legs: list[int] = []
        xs: list[float] = []
        for i in range(n):
            u = (mid - phi[i]) % 1.0
            if u <= beta[i]:
                legs.append(i + 1)
                xs.append(gamma[i] - u)
        phases.append(SupportPhase(t0, t1, tuple(legs), tuple(xs)))
    return phases
