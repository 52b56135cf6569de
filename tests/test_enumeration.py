"""Nonsingular and creeping gaits as event orderings (Theorem 3), cross-checked with the model."""

from __future__ import annotations

import itertools

import pytest

from creep_env.enumeration import (
    EventOrdering,
    count_creeping,
    count_nonsingular,
    creeping_orderings,
    creeping_sequences,
    gait_for_ordering,
    nonsingular_orderings,
    ordering_of_gait,
    parse_sequence,
)
from creep_env.gait import GaitError
from creep_env.paper import TABLE_I, eq5_gait, eq38_gait


def test_counts_quadruped() -> None:
    orderings = list(nonsingular_orderings(4))
    assert len(orderings) == count_nonsingular(4) == 5040
    assert len(set(orderings)) == 5040
    creeping = [o for o in orderings if o.is_creeping]
    assert len(creeping) == count_creeping(4) == 6
    assert {o.sequence for o in creeping} == {"1423", "1342", "1243", "1432", "1324", "1234"}
    assert set(creeping) == set(creeping_orderings(4))


def test_counts_other_n() -> None:
    orderings = list(nonsingular_orderings(3))
    assert len(orderings) == count_nonsingular(3) == 120
    creeping = [o for o in orderings if o.is_creeping]
    assert len(creeping) == count_creeping(3) == 2
    assert sorted(o.sequence for o in creeping) == creeping_sequences(3) == ["123", "132"]
    assert count_nonsingular(2) == 6 and count_creeping(2) == 1
    assert sum(o.is_creeping for o in nonsingular_orderings(2)) == 1
    assert count_creeping(6) == 120 == len(set(creeping_sequences(6)))


def test_creeping_sequences_order() -> None:
    assert creeping_sequences(4) == list(TABLE_I)  # Table I's rows
    six = creeping_sequences(6)
    assert six == sorted(six) and six[0] == "123456" and six[-1] == "165432"
    assert [o.sequence for o in creeping_orderings(5)] == creeping_sequences(5)
    assert all(o.is_creeping for o in creeping_orderings(5))


def test_every_quadruped_ordering_against_a_gait_formula() -> None:
    """A gait formula built to realise each of the 5040 orderings has that event order,
    that touch-down sequence and the same creeping flag."""
    for o in nonsingular_orderings(4):
        g = gait_for_ordering(o)
        assert not g.is_singular
        assert ordering_of_gait(g) == o
        assert g.sequence == o.sequence
        assert g.is_creeping == o.is_creeping
        assert g.max_legs_up() == o.max_legs_up()


def test_ordering_of_papers_gaits() -> None:
    o = ordering_of_gait(eq5_gait())
    assert o.is_creeping and o.sequence == "1423"
    assert o.events == (
        (1, "touchdown"), (4, "liftoff"), (4, "touchdown"), (2, "liftoff"), (2, "touchdown"),
        (3, "liftoff"), (3, "touchdown"), (1, "liftoff"),
    )  # fmt: skip
    with pytest.raises(GaitError, match="nonsingular"):
        ordering_of_gait(eq38_gait(0.9))  # Theorem 6's optimum is singular


def test_max_legs_up_examples() -> None:
    diagonal = EventOrdering(
        ((1, "touchdown"), (4, "touchdown"), (2, "liftoff"), (3, "liftoff"),
         (2, "touchdown"), (3, "touchdown"), (1, "liftoff"), (4, "liftoff"))
    )  # fmt: skip
    assert diagonal.down_at_start() == {1, 2, 3}
    assert diagonal.max_legs_up() == 2 and not diagonal.is_creeping
    assert diagonal.sequence == "1423"  # the touch-down order alone does not make a gait creep
    worst = max(nonsingular_orderings(4), key=EventOrdering.max_legs_up)
    assert worst.max_legs_up() == 4  # each leg lands and lifts before the next lands
    assert worst.events[:2] == ((1, "touchdown"), (1, "liftoff"))


def test_bad_orderings_and_sequences() -> None:
    with pytest.raises(GaitError, match="exactly once"):
        EventOrdering(((1, "touchdown"), (1, "liftoff"), (2, "touchdown")))
    with pytest.raises(GaitError, match="starts with"):
        EventOrdering(((2, "touchdown"), (1, "liftoff"), (1, "touchdown"), (2, "liftoff")))
    for bad in ("1123", "2134", "12a4", ""):
        with pytest.raises(GaitError):
            parse_sequence(bad)
    assert parse_sequence("1-3-2") == (1, 3, 2)
    assert parse_sequence([1, 4, 2, 3], 4) == (1, 4, 2, 3)
    with pytest.raises(GaitError):
        parse_sequence("1423", 6)
    for bad_n in (1, 0, True):
        with pytest.raises(GaitError):
            count_nonsingular(bad_n)


def test_permutation_count_matches_factorials() -> None:
    for n in (2, 3, 4, 5):
        assert count_creeping(n) == len(list(itertools.permutations(range(2, n + 1))))
