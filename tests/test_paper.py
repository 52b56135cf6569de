"""Closed forms of the paper (Eq. 5, 24-32, 38, 74-78, Table I) against the exact model."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import interference, margin_trace, min_longitudinal_margin
from creep_env.paper import (
    TABLE_I,
    absolute_margin,
    crawl_critical_margins,
    eq5_gait,
    eq38_gait,
    eq78_gait,
    max_stride,
    table_i_margin,
)

BETAS = np.linspace(0.75, 1.0, 27)[1:-1]  # 25 values in (3/4, 1)

# Eq. 7-22: t_i, the two critical feet, and whether f_i is a rear (-) or front (+) edge.
CRITICAL_FEET = (
    ((3, 2), -1),  # t1, leg 4 lift-off, Eq. 7-8
    ((1, 2), +1),  # t2, leg 4 touch-down, Eq. 9-10
    ((3, 4), -1),  # t3, leg 2 lift-off, Eq. 11-12
    ((1, 4), +1),  # t4, leg 2 touch-down, Eq. 13-14
    ((1, 4), -1),  # t5, leg 3 lift-off, Eq. 15-16
    ((1, 2), +1),  # t6, leg 3 touch-down, Eq. 17-18
    ((3, 4), -1),  # t7, leg 1 lift-off, Eq. 19-20
    ((2, 3), +1),  # t8, leg 1 touch-down, Eq. 21-22
)
SWING_OF = {4: (0, 1), 2: (2, 3), 3: (4, 5), 1: (6, 7)}  # lifted leg -> (f rear, f front)


def critical_times(g: GaitFormula) -> list[float]:
    b1, b2, b3, b4 = g.beta
    _, p2, p3, p4 = g.phi
    return [p4 + b4 - 1, p4, p2 + b2 - 1, p2, p3 + b3 - 1, p3, b1, 1.0]


def from_positions(g: GaitFormula) -> list[float]:
    """f1..f8 straight from the model's foot positions at t1..t8 (Eq. 2-3)."""
    out = []
    for t, ((a, b), sign) in zip(critical_times(g), CRITICAL_FEET, strict=True):
        feet = g.foot_positions(t)
        out.append(sign * 0.5 * (feet[a][0] + feet[b][0]))
    return out


def from_trace(g: GaitFormula) -> list[float]:
    """f1..f8 as the evaluator's rear_start / front_end of the 3-foot phases."""
    out = [np.nan] * 8
    for ph in margin_trace(g).phases:
        if len(ph.legs) == 3:
            (lifted,) = set(range(1, 5)) - set(ph.legs)
            rear, front = SWING_OF[lifted]
            out[rear], out[front] = ph.rear_start, ph.front_end
    return out


# ----------------------------------------------------------------------- Eq. 5
def test_eq5_critical_margins_are_the_papers_fig1_values() -> None:
    g = eq5_gait()
    f = crawl_critical_margins(g)
    expected = [Fraction(1, 24), Fraction(1, 2), Fraction(5, 12), Fraction(1, 8)] * 2
    assert f == pytest.approx([float(x) for x in expected], abs=1e-12)
    assert from_trace(g) == pytest.approx(f, abs=1e-12)
    assert from_positions(g) == pytest.approx(f, abs=1e-12)
    assert min_longitudinal_margin(g) == pytest.approx(1 / 24, abs=1e-12)
    assert not interference(g).interferes
    assert g.sequence == "1423" and g.is_creeping and not g.is_singular


def test_printed_eq24_disagrees_with_positions_and_eq42() -> None:
    """The paper prints -2 phi4 in Eq. 24; the positions of Eq. 7-8 give +2 phi4."""

    def printed_f1(g: GaitFormula) -> float:
        _, g2, g3, _ = g.gamma
        _, p2, p3, p4 = g.phi
        return 0.5 * (-g2 - g3 - p2 - p3 - 2 * p4 + 2 * g.beta[3])

    g = eq5_gait()
    assert printed_f1(g) == pytest.approx(-11 / 24)  # would make Fig. 1 unstable
    assert from_positions(g)[0] == pytest.approx(1 / 24)
    k = eq38_gait(0.9)
    assert printed_f1(k) == pytest.approx(-0.9 + 0.25)  # not Eq. 42's beta - 3/4
    assert crawl_critical_margins(k)[0] == pytest.approx(0.9 - 0.75)


# -------------------------------------------------------------------- Eq. 24-32
@st.composite
def crawl_gaits(draw: st.DrawFn) -> GaitFormula:
    """Nonsingular creeping crawls (irregular in general) without interference."""
    w = [draw(st.floats(0.02, 1.0)) for _ in range(8)]
    total = sum(w)
    times = np.cumsum([x / total for x in w])  # t1..t8, t8 = 1
    t = [float(x) for x in times]
    b4, p4 = 1 - (t[1] - t[0]), t[1]
    b2, p2 = 1 - (t[3] - t[2]), t[3]
    b3, p3 = 1 - (t[5] - t[4]), t[5]
    b1 = t[6]
    g1 = draw(st.floats(-1.0, 2.0))
    g2 = draw(st.floats(-1.0, 2.0))
    c13 = draw(st.floats(0.0, 1.0))
    c24 = draw(st.floats(0.0, 1.0))
    g3 = g1 - p3 - c13  # x1 - x3 >= 0 (Eq. 50, 52)
    g4 = g2 + p2 - p4 - 1 - c24  # x2 - x4 >= 0 (Eq. 51)
    d = draw(st.floats(0.05, 1.0))
    return GaitFormula([b1, b2, b3, b4], [g1, g2, g3, g4], [d, -d, d, -d], [0.0, p2, p3, p4])


@settings(deadline=None)  # examples: the hypothesis profile (tests/conftest.py)
@given(crawl_gaits())
def test_eq24_32_against_the_model(g: GaitFormula) -> None:
    f = crawl_critical_margins(g)
    assert from_positions(g) == pytest.approx(f, abs=1e-9)
    assert from_trace(g) == pytest.approx(f, abs=1e-9)
    assert min_longitudinal_margin(g) == pytest.approx(min(f), abs=1e-9)  # Eq. 33


def test_crawl_critical_margins_rejects_other_gaits() -> None:
    with pytest.raises(GaitError, match="crawl"):
        crawl_critical_margins(GaitFormula(0.9, [1, 1, 0, 0], [1, -1, 1, -1], [0, 0.2, 0.4, 0.9]))
    with pytest.raises(GaitError, match="event order"):  # leg 4 lifts off after it lands
        crawl_critical_margins(GaitFormula(0.6, [1, 1, 0, 0], [1, -1, 1, -1], [0, 0.5, 0.75, 0.25]))


# ------------------------------------------------------------------ Eq. 38-55
@pytest.mark.parametrize("beta", BETAS)
def test_eq38_optimum_for_several_a(beta: float) -> None:
    for a in (beta / 2, beta / 2 + 0.1, 0.7, 1.5):
        g = eq38_gait(beta, a)
        f = crawl_critical_margins(g)
        low, high = beta - 0.75, a - beta / 2 + 0.25  # Eq. 42-49
        assert f == pytest.approx([low, high, high, low, low, high, high, low], abs=1e-12)
        assert min_longitudinal_margin(g) == pytest.approx(beta - 0.75, abs=1e-12)  # Eq. 41
        assert high >= 0.25 - 1e-12 and low < 0.25  # Eq. 54-55
        inter = interference(g)
        assert not inter.interferes
        assert inter.min_clearance == pytest.approx(2 * a - beta, abs=1e-12)  # Eq. 52
        assert g.is_creeping and g.is_singular and g.sequence == "1423"


@pytest.mark.parametrize("beta", [0.8, 0.9, 0.97])
def test_eq38_below_beta_over_2_interferes(beta: float) -> None:
    a = beta / 2 - 0.05
    g = GaitFormula(
        beta,
        [a + beta / 2, a + beta / 2, -a + beta / 2, -a + beta / 2],
        [0.25, -0.25, 0.25, -0.25],
        [0, 0.5, beta, beta - 0.5],
    )
    inter = interference(g)
    assert inter.interferes
    assert inter.worst_violation == pytest.approx(0.1, abs=1e-12)  # beta - 2a
    with pytest.raises(GaitError, match="beta/2"):
        eq38_gait(beta, a)


@pytest.mark.parametrize("bad", [0.7, 1.0, float("nan")])
def test_eq38_beta_range(bad: float) -> None:
    with pytest.raises(GaitError):
        eq38_gait(bad)


# --------------------------------------------------------------- Eq. 74-78
@pytest.mark.parametrize("beta", BETAS)
def test_eq78_gait(beta: float) -> None:
    g = eq78_gait(beta, delta=0.3)
    assert g.gamma == pytest.approx((beta, beta, 0, 0))
    assert g.phi == pytest.approx((0, 0.5, beta, beta - 0.5))
    assert g.delta == (0.3, -0.3, 0.3, -0.3)
    assert min_longitudinal_margin(g) == pytest.approx(beta - 0.75, abs=1e-12)
    inter = interference(g)  # hind foot placed in the front foot's footprint
    assert not inter.interferes and inter.min_clearance == pytest.approx(0.0, abs=1e-12)


def test_max_stride_and_absolute_margin() -> None:
    assert max_stride(0.5, 0.8) == pytest.approx(1.25)  # Eq. 76
    lam = max_stride(0.3, 0.9)
    assert 2 * 0.3 - lam * 0.9 == pytest.approx(0.0)  # Eq. 75 tight
    assert 0.3 / lam == pytest.approx(0.45)  # Eq. 77: a_m = beta/2
    assert absolute_margin(2.0, 0.1) == pytest.approx(0.2)  # Eq. 74
    for bad in ((0.0, 0.8), (-1.0, 0.8), (1.0, 0.0), (1.0, 1.5)):
        with pytest.raises(GaitError):
            max_stride(*bad)
    with pytest.raises(GaitError):
        absolute_margin(0.0, 0.1)


# ------------------------------------------------------------------- Table I
def test_table_i_values() -> None:
    assert list(TABLE_I) == ["1423", "1342", "1243", "1432", "1324", "1234"]
    assert [str(f) for f in TABLE_I.values()] == [
        "beta - 3/4",
        "3/2 beta - 5/4",
        "3/2 beta - 5/4",
        "beta - 1",
        "beta - 1",
        "beta - 1",
    ]
    for beta in BETAS:
        assert table_i_margin("1423", beta) == pytest.approx(beta - 0.75)
        assert table_i_margin("1243", beta) == pytest.approx(1.5 * beta - 1.25)
        assert table_i_margin("1324", beta) == pytest.approx(beta - 1)
        # Theorem 7: the crawl is the best for every beta in (3/4, 1)
        crawl = table_i_margin("1423", beta)
        assert all(table_i_margin(s, beta) < crawl for s in TABLE_I if s != "1423")


def test_table_i_errors() -> None:
    with pytest.raises(GaitError, match="1432"):
        table_i_margin("1111", 0.9)
    with pytest.raises(GaitError, match="3/4"):
        table_i_margin("1423", 0.7)
