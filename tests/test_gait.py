"""GaitFormula: validation errors, classification, sequences, transformations, JSON."""

from __future__ import annotations

import itertools
import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from creep_env.gait import GaitError, GaitFormula, gait_name, leg_side, sequence_string

DELTA4 = [0.25, -0.25, 0.25, -0.25]
CRAWL_EQ5: dict[str, Any] = {
    "beta": 11 / 12,
    "gamma": [1.0, 1.0, 0.0, 0.0],
    "delta": DELTA4,
    "phi": [0.0, 0.5, 0.75, 0.25],
}


def eq38(beta: float, a: float, d: float = 0.25) -> GaitFormula:
    """Theorem 6's singular optimal crawl (Eq. 38)."""
    h = beta / 2
    return GaitFormula(
        beta, [a + h, a + h, -a + h, -a + h], [d, -d, d, -d], [0.0, 0.5, beta, beta - 0.5]
    )


def sequence_gait(seq: str, beta: float = 0.9) -> GaitFormula:
    """A regular creeping quadruped gait whose legs touch down in the order ``seq``."""
    phi = [0.0] * 4
    for k, leg in enumerate(seq):
        phi[int(leg) - 1] = k / 4
    return GaitFormula(beta, [0.5, 0.5, -0.5, -0.5], DELTA4, phi)


# ------------------------------------------------------------------ validation
GOOD: dict[str, Any] = {
    "beta": [0.9, 0.8, 0.85, 0.95],
    "gamma": [1.0, 1.0, 0.0, 0.0],
    "delta": DELTA4,
    "phi": [0.0, 0.5, 0.75, 0.25],
}


def with_field(field: str, value: Any) -> dict[str, Any]:
    data = {k: list(v) for k, v in GOOD.items()}
    data[field] = value
    return data


def with_entry(field: str, index: int, value: Any) -> dict[str, Any]:
    data = {k: list(v) for k, v in GOOD.items()}
    data[field][index] = value
    return data


@pytest.mark.parametrize("field", ["beta", "gamma", "delta", "phi"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_names_field_and_index(field: str, value: float) -> None:
    with pytest.raises(GaitError, match=rf"{field}\[2\].*(not finite|outside)"):
        GaitFormula(**with_entry(field, 2, value))


@pytest.mark.parametrize("value", [0.0, -0.1, 1.0 + 1e-12, 2.0])
def test_beta_outside_unit_interval(value: float) -> None:
    with pytest.raises(GaitError, match=r"beta\[1\] = .* outside \(0, 1\]"):
        GaitFormula(**with_entry("beta", 1, value))
    with pytest.raises(GaitError, match=r"beta\[0\]"):
        GaitFormula(**with_field("beta", value))  # a single number for every leg


def test_beta_one_is_allowed() -> None:
    assert GaitFormula(**with_field("beta", 1.0)).beta == (1.0,) * 4


@pytest.mark.parametrize("field", ["beta", "delta", "phi"])
@pytest.mark.parametrize("length", [3, 5])
def test_wrong_length(field: str, length: int) -> None:
    value = (GOOD[field] * 2)[:length]
    with pytest.raises(GaitError, match=rf"one entry per leg.*{field} has {length}"):
        GaitFormula(**with_field(field, value))


def test_phi1_must_be_zero() -> None:
    with pytest.raises(GaitError, match=r"phi\[0\] = 0.1 must be 0"):
        GaitFormula(**with_entry("phi", 0, 0.1))


@pytest.mark.parametrize("value", [1.0, 1.5, -0.25])
def test_phase_outside(value: float) -> None:
    with pytest.raises(GaitError, match=r"phi\[3\] = .* outside \[0, 1\)"):
        GaitFormula(**with_entry("phi", 3, value))


@pytest.mark.parametrize("n", [0, 1, 2])
def test_fewer_than_three_legs(n: int) -> None:
    with pytest.raises(GaitError, match=r"at least 3 legs"):
        GaitFormula([0.9] * n, [0.0] * n, [0.1] * n, [0.0] * n)


@pytest.mark.parametrize("value", [None, "0.5", [0.5], complex(1, 0), b"1"])
@pytest.mark.parametrize("field", ["beta", "gamma", "delta", "phi"])
def test_non_numbers(field: str, value: Any) -> None:
    with pytest.raises(GaitError, match=rf"{field}\[1\] must be a number"):
        GaitFormula(**with_entry(field, 1, value))


@pytest.mark.parametrize("value", [None, "0.9 0.9", 3, True])
@pytest.mark.parametrize("field", ["gamma", "delta", "phi"])
def test_field_not_a_list(field: str, value: Any) -> None:
    with pytest.raises(GaitError, match=rf"{field} must be a list of numbers"):
        GaitFormula(**with_field(field, value))


def test_bool_entries_rejected() -> None:
    with pytest.raises(GaitError, match=r"beta\[0\] must be a number"):
        GaitFormula(**with_entry("beta", 0, True))


def test_integer_too_large_for_a_float() -> None:
    # A JSON file may hold an integer literal no float can represent.
    with pytest.raises(GaitError, match=r"gamma\[0\]"):
        GaitFormula(**with_entry("gamma", 0, 10**400))
    text = json.dumps(GOOD).replace("1.0, 1.0, 0.0, 0.0", "1" + "0" * 400 + ", 1.0, 0.0, 0.0")
    with pytest.raises(GaitError, match=r"gamma\[0\]"):
        GaitFormula.from_json(text)


def test_numpy_scalars() -> None:
    beta: Any = np.float32(0.75)  # a number, though not a float
    g = GaitFormula(beta, list(np.ones(4)), list(np.array(DELTA4)), list(np.array(GOOD["phi"])))
    assert g.beta == (0.75,) * 4 and g.is_regular
    one: Any = np.int64(1)
    assert GaitFormula(one, GOOD["gamma"], GOOD["delta"], GOOD["phi"]).beta == (1.0,) * 4


@pytest.mark.parametrize("missing", ["beta", "gamma", "delta", "phi"])
def test_dict_missing_key(missing: str) -> None:
    data = dict(GOOD)
    del data[missing]
    with pytest.raises(GaitError, match=rf"missing key\(s\) {missing}"):
        GaitFormula.from_dict(data)


def test_dict_unknown_key() -> None:
    with pytest.raises(GaitError, match=r"unknown key\(s\) betta, extra"):
        GaitFormula.from_dict({**GOOD, "betta": 1, "extra": 2})


@pytest.mark.parametrize("text", ["", "{", '{"beta": }', "[1, 2", "nan nan"])
def test_bad_json(text: str) -> None:
    with pytest.raises(GaitError, match=r"not valid JSON"):
        GaitFormula.from_json(text)


@pytest.mark.parametrize("text", ["[1, 2, 3]", "1.5", '"gait"', "null"])
def test_json_not_an_object(text: str) -> None:
    with pytest.raises(GaitError, match=r"must be a JSON object"):
        GaitFormula.from_json(text)


def test_json_non_finite_numbers() -> None:
    for literal in ("NaN", "Infinity", "1e999"):
        text = json.dumps(GOOD).replace("0.95", literal)
        with pytest.raises(GaitError, match=r"beta\[3\]"):
            GaitFormula.from_json(text)


def test_gait_error_is_a_value_error() -> None:
    assert issubclass(GaitError, ValueError)


# -------------------------------------------------------------- classification
def test_eq5_crawl_classification() -> None:
    g = GaitFormula.from_dict(CRAWL_EQ5)
    assert g.is_creeping and not g.is_singular and g.is_regular
    assert g.sequence == "1423" and g.sequence_legs == (1, 4, 2, 3)
    assert g.name == "crawl" == gait_name("1423")
    assert g.max_legs_up() == 1
    assert len(g.event_groups()) == 8


@pytest.mark.parametrize("beta", [0.76, 0.8, 0.83, 0.9, 0.77, 0.99])
def test_eq38_is_singular_creeping(beta: float) -> None:
    g = eq38(beta, beta / 2)
    assert g.is_singular and g.is_creeping and g.is_regular
    assert g.sequence == "1423"
    # Eq. 40: six phases; at two instants one foot is placed as another is lifted.
    groups = g.event_groups()
    assert len(groups) == 6
    pairs = [grp for grp in groups if len(grp) == 2]
    assert len(pairs) == 2
    assert all({e.kind for e in grp} == {"touchdown", "liftoff"} for grp in pairs)
    assert {frozenset(e.leg for e in grp) for grp in pairs} == {
        frozenset({2, 4}),
        frozenset({1, 3}),
    }


SIX = ["1423", "1342", "1243", "1432", "1324", "1234"]


@pytest.mark.parametrize("seq", SIX)
def test_six_creeping_sequences(seq: str) -> None:
    g = sequence_gait(seq)
    assert g.sequence == seq
    assert g.is_creeping and not g.is_singular and g.is_regular
    assert g.name == ("crawl" if seq == "1423" else seq)


def test_not_creeping_and_irregular() -> None:
    trot = GaitFormula(0.5, [0.25] * 4, DELTA4, [0.0, 0.5, 0.5, 0.0])
    assert not trot.is_creeping and trot.is_singular and trot.max_legs_up() == 2
    irregular = GaitFormula([0.9, 0.8, 0.9, 0.9], [0.5] * 4, DELTA4, [0.0, 0.5, 0.75, 0.25])
    assert not irregular.is_regular


def test_sequence_permutations_are_all_named() -> None:
    seen = set()
    for perm in itertools.permutations("234"):
        seen.add(sequence_gait("1" + "".join(perm)).sequence)
    assert seen == set(SIX)


def test_sequence_string_and_sides() -> None:
    assert sequence_string([1, 4, 2, 3]) == "1423"
    assert sequence_string([1, 10, 2]) == "1-10-2"
    assert [leg_side(k) for k in (1, 2, 3, 4)] == ["left", "right", "left", "right"]


def test_support_closed_intervals() -> None:
    g = eq38(0.9, 0.45)
    # Leg 2 lifts off ((0.5 + 0.9) % 1 = 0.3999...) as leg 4 touches down (0.9 - 0.5).
    assert {1, 3, 4} <= set(g.support(0.4))
    assert g.in_stance(1, 0.0) and g.in_stance(1, 0.9) and not g.in_stance(1, 0.95)
    assert g.support(0.2) == (1, 2, 3, 4)
    assert g.foot_positions(0.0)[1] == (0.9, 0.25)


def test_events_sorted_touchdowns_first() -> None:
    g = GaitFormula.from_dict(CRAWL_EQ5)
    evs = g.events()
    assert [e.time for e in evs] == sorted(e.time for e in evs)
    assert evs[0].time == 0.0 and evs[0].leg == 1 and evs[0].kind == "touchdown"
    assert sum(e.kind == "liftoff" for e in evs) == 4


# ------------------------------------------------------------- transformations
def gaits4(distinct: bool = True) -> st.SearchStrategy[GaitFormula]:
    """Random quadruped gaits; with ``distinct`` the touchdowns are 0.01 apart or more."""
    unit = st.floats(0.0, 1.0, exclude_max=True)

    def build(
        beta: list[float], gamma: list[float], delta: list[float], phi: list[float]
    ) -> GaitFormula:
        return GaitFormula(beta, gamma, delta, [0.0, *phi])

    phis = st.lists(unit, min_size=3, max_size=3)
    if distinct:
        phis = phis.filter(
            lambda p: min(abs(a - b) for a, b in itertools.combinations([0.0, *p, 1.0], 2)) > 0.01
        )
    return st.builds(
        build,
        st.lists(st.floats(0.01, 1.0), min_size=4, max_size=4),
        st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4),
        st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4),
        phis,
    )


@given(gaits4(), st.permutations([1, 2, 3, 4]))
def test_relabelled_sequence(g: GaitFormula, order: list[int]) -> None:
    new = g.relabelled(order)
    old = list(g.sequence_legs)
    k = old.index(order[0])
    rotated = old[k:] + old[:k]
    label = {old_leg: new_leg for new_leg, old_leg in enumerate(order, start=1)}
    assert new.sequence == sequence_string([label[leg] for leg in rotated])
    for new_leg, old_leg in enumerate(order, start=1):
        assert new.beta[new_leg - 1] == g.beta[old_leg - 1]
        assert new.gamma[new_leg - 1] == g.gamma[old_leg - 1]


@given(gaits4(distinct=False))
def test_relabelled_identity_and_inverse(g: GaitFormula) -> None:
    assert g.relabelled([1, 2, 3, 4]) == g
    back = g.relabelled([2, 3, 4, 1]).relabelled([4, 1, 2, 3])
    for a, b in zip(back.phi, g.phi, strict=True):
        assert min(abs(a - b), 1 - abs(a - b)) <= 1e-15
    assert back.gamma == g.gamma and back.beta == g.beta and back.delta == g.delta


def test_relabelled_rejects_non_permutations() -> None:
    g = GaitFormula.from_dict(CRAWL_EQ5)
    for order in ([1, 2, 3], [1, 1, 2, 3], [0, 1, 2, 3]):
        with pytest.raises(GaitError, match="permutation"):
            g.relabelled(order)


def test_relabelled_rounding_at_one() -> None:
    # (phi_i - phi_new1) mod 1 of a tiny negative difference rounds to 1.0 in floats;
    # the relabelled gait must still be valid (phase 0, the same instant).
    g = GaitFormula(0.9, [1, 1, 0, 0], DELTA4, [0.0, 0.5 - 2.0**-54, 0.5, 0.25])
    new = g.relabelled([3, 1, 2, 4])
    assert all(0.0 <= p < 1.0 for p in new.phi)
    assert new.phi[2] == 0.0
    m = g.mirrored()  # legs 1<->2, 3<->4: new leg 1 is old leg 2
    assert all(0.0 <= p < 1.0 for p in m.phi)


@pytest.mark.parametrize(("seq", "mirror"), [("1432", "1234"), ("1342", "1243")])
def test_mirror_sequences(seq: str, mirror: str) -> None:
    assert sequence_gait(seq).mirrored().sequence == mirror
    assert sequence_gait(mirror).mirrored().sequence == seq


@pytest.mark.parametrize("seq", ["1423", "1324"])
def test_self_mirror_sequences(seq: str) -> None:
    assert sequence_gait(seq).mirrored().sequence == seq


def test_mirror_negates_delta_and_needs_even_legs() -> None:
    g = GaitFormula.from_dict(CRAWL_EQ5)
    m = g.mirrored()
    assert m.delta == (0.25, -0.25, 0.25, -0.25)  # swapped sides, negated: same pattern
    assert m.mirrored() == g
    with pytest.raises(GaitError, match="even number"):
        GaitFormula(0.9, [0, 0, 0], [1, -1, 1], [0, 0.3, 0.6]).mirrored()


# ------------------------------------------------------------------ conversion
@given(gaits4(distinct=False))
def test_dict_and_json_round_trip(g: GaitFormula) -> None:
    assert GaitFormula.from_dict(g.to_dict()) == g
    assert GaitFormula.from_json(g.to_json()) == g
    assert GaitFormula.from_json(g.to_json(indent=2)) == g


def test_beta_single_number_in_dict() -> None:
    g = GaitFormula.from_dict(CRAWL_EQ5)
    assert g.beta == (11 / 12,) * 4 and g.is_regular
    assert g.to_dict()["beta"] == [11 / 12] * 4
    assert GaitFormula.from_json(json.dumps(CRAWL_EQ5)) == g
    assert GaitFormula.from_json(
        '{"beta": 1, "gamma": [0,0,0], "delta": [1,-1,1], "phi": [0, 0.5, 0.25]}'
    ).beta == (1.0, 1.0, 1.0)


def test_from_dict_accepts_any_mapping_and_tuples() -> None:
    from types import MappingProxyType

    data = MappingProxyType({k: tuple(v) if isinstance(v, list) else v for k, v in GOOD.items()})
    assert GaitFormula.from_dict(data) == GaitFormula.from_dict(GOOD)
