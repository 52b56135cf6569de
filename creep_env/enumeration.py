"""Nonsingular gaits as event orderings, and the creeping ones (Theorem 3, Def. 5).

A nonsingular gait of n legs lifts and places no two feet at once, so one cycle is
an ordering of its 2n events (each leg's touch-down and lift-off). Starting the
cycle at leg 1's touch-down leaves the other 2n - 1 events in any order: there are
``(2n - 1)!`` orderings (5040 for n = 4, [3]). A creeping gait never has two feet
up, so each lift-off is followed at once by the same leg's touch-down and the
ordering is fixed by the touch-down order: ``(n - 1)!`` creeping gaits (6 for n = 4).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Literal

from creep_env.gait import MAX_LEGS, GaitError, GaitFormula, sequence_string

__all__ = [
    "EventOrdering",
    "count_creeping",
    "count_nonsingular",
    "creeping_orderings",
    "creeping_sequences",
    "gait_for_ordering",
    "nonsingular_orderings",
    "ordering_of_gait",
    "parse_sequence",
]

Kind = Literal["touchdown", "liftoff"]

_TABLE_I_ORDER = ("1423", "1342", "1243", "1432", "1324", "1234")


def _check_n(n_legs: int, minimum: int = 2) -> int:
    if isinstance(n_legs, bool) or not isinstance(n_legs, int) or n_legs < minimum:
        raise GaitError(f"n_legs must be an integer >= {minimum}, got {n_legs!r}")
    if n_legs > MAX_LEGS:
        raise GaitError(f"n_legs = {n_legs}: at most {MAX_LEGS} legs are supported (MAX_LEGS)")
    return n_legs


@dataclass(frozen=True, slots=True)
class EventOrdering:
    """One cycle of a nonsingular gait: ``(leg, kind)`` events, leg 1's touch-down first."""

    events: tuple[tuple[int, Kind], ...]

    def __post_init__(self) -> None:
        n, rem = divmod(len(self.events), 2)
        expected = {(leg, k) for leg in range(1, n + 1) for k in ("touchdown", "liftoff")}
        if rem or n < 2 or set(self.events) != expected:
            raise GaitError(
                "an event ordering must hold each leg's touchdown and liftoff exactly once, "
                f"got {list(self.events)}"
            )
        if self.events[0] != (1, "touchdown"):
            raise GaitError(
                f"an event ordering starts with leg 1's touchdown, not {self.events[0]}"
            )

    @property
    def n_legs(self) -> int:
        """Number of legs."""
        return len(self.events) // 2

    def down_at_start(self) -> frozenset[int]:
        """Legs on the ground just after leg 1's touch-down (those that lift before they land)."""
        seen: set[int] = set()
        down = {1}
        for leg, kind in self.events[1:]:
            if leg not in seen:
                seen.add(leg)
                if kind == "liftoff":
                    down.add(leg)
        return frozenset(down)

    def max_legs_up(self) -> int:
        """Largest number of feet in the air between two events."""
        down = set(self.down_at_start())
        worst = self.n_legs - len(down)
        for leg, kind in self.events[1:]:
            if kind == "liftoff":
                down.discard(leg)
            else:
                down.add(leg)
            worst = max(worst, self.n_legs - len(down))
        return worst

    @property
    def is_creeping(self) -> bool:
        """Never more than one foot up (Def. 5)."""
        return self.max_legs_up() <= 1

    @property
    def touchdown_order(self) -> tuple[int, ...]:
        """Legs in the order they touch down, starting with leg 1 (the footfall sequence)."""
        return tuple(leg for leg, kind in self.events if kind == "touchdown")

    @property
    def sequence(self) -> str:
        """Footfall sequence in the Table I convention ("1423" for the crawl)."""
        return sequence_string(self.touchdown_order)


def count_nonsingular(n_legs: int) -> int:
    """Number of nonsingular gaits of n legs, ``(2n - 1)!`` (5040 for n = 4, [3])."""
    return math.factorial(2 * _check_n(n_legs) - 1)


def count_creeping(n_legs: int) -> int:
    """Number of nonsingular creeping gaits of n legs, ``(n - 1)!`` (6 for n = 4, Theorem 3)."""
    return math.factorial(_check_n(n_legs) - 1)


def nonsingular_orderings(n_legs: int) -> Iterator[EventOrdering]:
    """Every nonsingular gait of n legs as an event ordering (``(2n - 1)!`` of them)."""
    n = _check_n(n_legs)
    rest: list[tuple[int, Kind]] = [(1, "liftoff")]
    for leg in range(2, n + 1):
        rest += [(leg, "touchdown"), (leg, "liftoff")]
    for perm in itertools.permutations(rest):
        yield EventOrdering(((1, "touchdown"), *perm))


def _ordering_for_sequence(legs: Sequence[int]) -> EventOrdering:
    events: list[tuple[int, Kind]] = [(1, "touchdown")]
    for leg in legs[1:]:
        events += [(leg, "liftoff"), (leg, "touchdown")]
    events.append((1, "liftoff"))
    return EventOrdering(tuple(events))


def creeping_sequences(n_legs: int) -> list[str]:
    """Footfall sequences of the creeping gaits, ``(n - 1)!`` of them.

    Order: for n = 4 Table I's row order (1423 1342 1243 1432 1324 1234); otherwise
    the lexicographic order of the touch-down orders.
    """
    n = _check_n(n_legs)
    if n == 4:
        return list(_TABLE_I_ORDER)
    return [sequence_string((1, *p)) for p in itertools.permutations(range(2, n + 1))]


def creeping_orderings(n_legs: int) -> list[EventOrdering]:
    """The creeping gaits as event orderings, in the order of ``creeping_sequences``."""
    return [_ordering_for_sequence(parse_sequence(s, n_legs)) for s in creeping_sequences(n_legs)]


def parse_sequence(sequence: str | Sequence[int], n_legs: int | None = None) -> tuple[int, ...]:
    """Legs of a footfall sequence ("1423", "1-2-...-10" or a list), checked.

    It must be a permutation of 1..n starting with leg 1.
    """
    if isinstance(sequence, str):
        text = sequence.strip()
        parts = text.split("-") if "-" in text else list(text)
        if not all(p.isdigit() for p in parts) or not parts:
            raise GaitError(f"sequence {sequence!r} must be leg numbers such as 1423")
        legs = tuple(int(p) for p in parts)
    else:
        try:
            legs = tuple(int(leg) for leg in sequence)
        except (TypeError, ValueError):
            raise GaitError(f"sequence {sequence!r} must be leg numbers") from None
    n = len(legs) if n_legs is None else n_legs
    if sorted(legs) != list(range(1, n + 1)):
        raise GaitError(f"sequence {sequence_string(legs)} is not a permutation of legs 1..{n}")
    if legs[0] != 1:
        raise GaitError(f"sequence {sequence_string(legs)} must start with leg 1 (Theorem 3)")
    return legs


def ordering_of_gait(gait: GaitFormula) -> EventOrdering:
    """Event ordering of a nonsingular gait formula (from ``gait.events()``)."""
    if gait.is_singular or any(abs(b - 1.0) < 1e-12 for b in gait.beta):
        raise GaitError("only a nonsingular gait (no two events at once) has one event ordering")
    events = gait.events()
    start = next(k for k, e in enumerate(events) if e.leg == 1 and e.kind == "touchdown")
    rotated = events[start:] + events[:start]
    return EventOrdering(tuple((e.leg, e.kind) for e in rotated))


def gait_for_ordering(ordering: EventOrdering) -> GaitFormula:
    """A gait formula realising ``ordering``: event k at time k / 2n.

    Duty factors follow from the times (the gait is irregular in general); feet
    touch down at ``x = beta/2`` on alternate sides (Eq. 23 with delta = 1/4).
    """
    m = len(ordering.events)
    n = ordering.n_legs
    td = [0.0] * n
    lo = [0.0] * n
    for k, (leg, kind) in enumerate(ordering.events):
        (td if kind == "touchdown" else lo)[leg - 1] = k / m
    beta = [(lo[i] - td[i]) % 1.0 for i in range(n)]
    delta = [0.25 if leg % 2 else -0.25 for leg in range(1, n + 1)]
    return GaitFormula(beta, [b / 2 for b in beta], delta, td)
