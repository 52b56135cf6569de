"""Exact margins against dense sampling, invariances, monotonicity, Eq. 38, trace, interference."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from creep_env.gait import EVENT_TOL, GaitFormula
from creep_env.margins import (
    interference,
    longitudinal_margin,
    margin_trace,
    min_longitudinal_margin,
    min_static_margin,
    static_margin,
    support_phases,
)

Array = NDArray[np.float64]
EXAMPLES = settings().max_examples  # the active hypothesis profile (see conftest.py)
H = 1e-3  # sampling step, cycles
OFFSET = 0.3819660112501051  # irrational grid offset: samples miss the "nice" event times


def eq38(beta: float, a: float, d: float = 0.25) -> GaitFormula:
    """Theorem 6's singular optimal crawl (Eq. 38): margin beta - 3/4."""
    h = beta / 2
    return GaitFormula(
        beta, [a + h, a + h, -a + h, -a + h], [d, -d, d, -d], [0.0, 0.5, beta, beta - 0.5]
    )


# ----------------------------------------------------------- random gaits
@st.composite
def gaits(draw: st.DrawFn, n_min: int = 3, n_max: int = 8) -> GaitFormula:
    """Random n-legged gaits: plain random, crawl-like (finite margins), singular
    (events made to coincide exactly, as the code computes them) and near-singular."""
    n = draw(st.integers(n_min, n_max))
    kind = draw(st.sampled_from(["random", "crawl", "singular", "near"]))
    rnd = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    regular = draw(st.booleans())
    if kind == "crawl":
        b = rnd.uniform(0.7, 1.0)
        beta = np.full(n, b) if regular else np.clip(b + rnd.uniform(-0.05, 0.05, n), 0.05, 1.0)
        order = rnd.permutation(n - 1) + 1
        phi = np.zeros(n)
        phi[order] = (np.arange(1, n) + rnd.uniform(-0.3, 0.3, n - 1)) / n
        pair = np.arange(n) // 2
        gamma = b / 2 + (pair.max() / 2 - pair) * rnd.uniform(0.3, 1.0) + rnd.normal(0, 0.05, n)
        sign = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
        delta = sign * rnd.uniform(0.1, 0.5, n)
    else:
        beta = np.full(n, rnd.uniform(0.05, 1.0)) if regular else rnd.uniform(0.05, 1.0, n)
        if rnd.random() < 0.2:
            beta[rnd.integers(n)] = 1.0
            if regular:
                beta[:] = 1.0
        phi = rnd.random(n)
        gamma = rnd.uniform(-1.5, 1.5, n)
        sign = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
        if rnd.random() < 0.3:  # any sign pattern, feet on the axis
            sign = rnd.choice([-1.0, 0.0, 1.0], n)
        delta = sign * rnd.uniform(0.05, 1.0, n)
    phi[0] = 0.0
    if kind in ("singular", "near"):
        eps = 0.0 if kind == "singular" else rnd.choice([-1.0, 1.0]) * 10 ** rnd.uniform(-8, -4)
        for _ in range(rnd.integers(1, n + 1)):
            i, j = rnd.choice(n, 2, replace=False)
            if j == 0:
                i, j = j, i
            if j == 0:
                continue
            lift_i = (phi[i] + beta[i]) % 1.0
            if rnd.random() < 0.5:  # j touches down as i lifts off
                phi[j] = (lift_i + eps) % 1.0
            else:  # j lifts off as i lifts off
                bj = (lift_i - phi[j]) % 1.0 + eps
                if 0.0 < bj <= 1.0:
                    beta[j] = bj
        phi = np.where(phi >= 1.0, 0.0, phi)
    return GaitFormula(beta.tolist(), gamma.tolist(), delta.tolist(), phi.tolist())


# ---------------------------------------------------------- dense sampling
def sample_feet(g: GaitFormula, t: Array) -> tuple[Array, Array, NDArray[np.bool_]]:
    """x (N, n), y (n,), down (N, n) at times ``t``: closed stance intervals (Eq. 2-3)."""
    phi, beta = np.array(g.phi), np.array(g.beta)
    u = np.mod(t[:, None] - phi[None, :], 1.0)
    down = u <= beta[None, :]
    x = np.array(g.gamma)[None, :] - u
    return x, np.array(g.delta), down


def sampled_longitudinal(g: GaitFormula, t: Array) -> Array:
    """Def. 10 at each time, from the pattern's cross-section with the x axis."""
    x, y, down = sample_feet(g, t)
    left, right, axis = y > 0, y < 0, y == 0
    i, j = np.nonzero(left[:, None] & right[None, :])
    wi = -y[j] / (y[i] - y[j])
    c = wi * x[:, i] + (1 - wi) * x[:, j]
    ok = down[:, i] & down[:, j]
    a = np.where(ok, c, np.inf).min(axis=1, initial=np.inf)
    b = np.where(ok, c, -np.inf).max(axis=1, initial=-np.inf)
    on = down & axis[None, :]
    a = np.minimum(a, np.where(on, x, np.inf).min(axis=1))
    b = np.maximum(b, np.where(on, x, -np.inf).max(axis=1))
    straddle = (down & left).any(axis=1) & (down & right).any(axis=1)
    return np.where(straddle, np.minimum(b, -a), -np.inf)


def sampled_static(g: GaitFormula, t: Array) -> Array:
    """Def. 4 at each time as ``min over unit theta of max_feet p . theta`` (the support
    function), over the directions where its minimum can lie: normals of every pair of
    feet and the direction away from every foot. Exact, without building a hull."""
    x, y, down = sample_feet(g, t)
    n = len(y)
    i, k = np.triu_indices(n, 1)
    yy = np.broadcast_to(y, x.shape)
    nx = -(yy[:, k] - yy[:, i])
    ny = x[:, k] - x[:, i]
    dirs = np.concatenate(
        [np.stack([nx, ny], -1), np.stack([-nx, -ny], -1), np.stack([-x, -yy], -1)], axis=1
    )  # (N, D, 2)
    norm = np.hypot(dirs[..., 0], dirs[..., 1])
    zero = norm == 0.0
    dirs[zero] = (1.0, 0.0)
    norm[zero] = 1.0
    dirs /= norm[..., None]
    proj = dirs[:, :, None, 0] * x[:, None, :] + dirs[:, :, None, 1] * yy[:, None, :]
    proj = np.where(down[:, None, :], proj, -np.inf)
    result: Array = np.asarray(proj.max(axis=2).min(axis=1), dtype=np.float64)
    return result


def grid(h: float = H) -> Array:
    return (np.arange(round(1 / h), dtype=np.float64) + OFFSET) * h


def check_dense(g: GaitFormula, exact: float, sampled: Array, h: float) -> None:
    low = float(sampled.min())
    if exact == -math.inf:
        assert low == -math.inf or min(ph.duration for ph in support_phases(g)) <= 2 * h
        return
    assert low >= exact - 1e-12, (g, low, exact)
    if min(ph.duration for ph in support_phases(g)) > 2 * h:
        assert low <= exact + h + 1e-12, (g, low, exact)


@settings(max_examples=10 * EXAMPLES)  # test_dense_sampling_sweep (slow): 4000 more
@given(gaits())
def test_longitudinal_against_dense_sampling(g: GaitFormula) -> None:
    h = H / 4
    check_dense(g, min_longitudinal_margin(g), sampled_longitudinal(g, grid(h)), h)


@settings(max_examples=5 * EXAMPLES)
@given(gaits(n_max=6))
def test_static_against_dense_sampling(g: GaitFormula) -> None:
    check_dense(g, min_static_margin(g), sampled_static(g, grid(H)), H)


@pytest.mark.slow
def test_dense_sampling_sweep() -> None:
    """4000 more random gaits from a fixed seed (Eq. 38 among them), both margins."""
    rnd = np.random.default_rng(12345)
    for _ in range(4000):
        g = _random_gait(rnd)
        check_dense(g, min_longitudinal_margin(g), sampled_longitudinal(g, grid(H)), H)
        if g.n_legs <= 6:
            check_dense(g, min_static_margin(g), sampled_static(g, grid(H)), H)


def _random_gait(rnd: np.random.Generator) -> GaitFormula:
    n = int(rnd.integers(3, 9))
    if rnd.random() < 0.25 and n == 4:
        return eq38(rnd.uniform(0.75, 1.0), rnd.uniform(0.3, 0.8), rnd.uniform(0.05, 1))
    beta = rnd.uniform(0.6, 1.0, n) if rnd.random() < 0.5 else np.full(n, rnd.uniform(0.6, 1))
    phi = rnd.random(n)
    phi[0] = 0.0
    sign = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    gamma, delta = rnd.uniform(-1, 1, n), sign * rnd.uniform(0.05, 1, n)
    return GaitFormula(beta.tolist(), gamma.tolist(), delta.tolist(), phi.tolist())


def test_dense_sampler_matches_gait_support() -> None:
    g = GaitFormula.from_dict(
        {
            "beta": 11 / 12,
            "gamma": [1, 1, 0, 0],
            "delta": [0.25, -0.25, 0.25, -0.25],
            "phi": [0, 0.5, 0.75, 0.25],
        }
    )
    t = grid(0.01)
    x, _, down = sample_feet(g, t)
    for k, tk in enumerate(t):
        assert tuple(np.flatnonzero(down[k]) + 1) == g.support(float(tk))
        pts = [(x[k, leg - 1], g.delta[leg - 1]) for leg in g.support(float(tk))]
        assert sampled_longitudinal(g, t[k : k + 1])[0] == pytest.approx(longitudinal_margin(pts))
        assert sampled_static(g, t[k : k + 1])[0] == pytest.approx(static_margin(pts), abs=1e-12)


# ---------------------------------------------------------------- Eq. 38
BETAS = [0.76, 0.77, 0.8, 0.83, 0.85, 0.9, 0.91, 0.95, 0.97, 0.99, 0.999, 3 / 4 + 1e-9]


@pytest.mark.parametrize("beta", BETAS)
@pytest.mark.parametrize("a_over", [0.5, 0.6, 1.0, 1.7])
def test_eq38_margin_is_beta_minus_three_quarters(beta: float, a_over: float) -> None:
    g = eq38(beta, a_over * beta)
    assert g.is_singular
    m = min_longitudinal_margin(g)
    assert m != -math.inf
    assert abs(m - (beta - 0.75)) <= 1e-12
    assert abs(margin_trace(g).min_longitudinal - (beta - 0.75)) <= 1e-12
    s = min_static_margin(g)
    assert 0.0 <= s <= m + 1e-12


@given(st.floats(0.7501, 0.9999), st.floats(0.5, 3.0), st.floats(0.01, 2.0))
def test_eq38_margin_hypothesis(beta: float, a_over: float, d: float) -> None:
    g = eq38(beta, a_over * beta, d)
    assert abs(min_longitudinal_margin(g) - (beta - 0.75)) <= 1e-12


def test_eq5_crawl_margin() -> None:
    g = GaitFormula(11 / 12, [1, 1, 0, 0], [0.25, -0.25, 0.25, -0.25], [0, 0.5, 0.75, 0.25])
    # Eq. 7-8 and 24 at Eq. 5: at leg 4's lift-off x2 = 1/3, x3 = -5/12, f1 = 1/24;
    # f5 (Eq. 29) is the same, the other six are larger.
    assert min_longitudinal_margin(g) == pytest.approx(1 / 24, abs=1e-12)
    assert sampled_longitudinal(g, grid(1e-4)).min() == pytest.approx(1 / 24, abs=1e-4)


# ----------------------------------------------------------- invariances
def same(a: float, b: float) -> bool:
    return a == b or abs(a - b) <= 1e-9


@given(gaits(n_min=4, n_max=8).filter(lambda g: g.n_legs % 2 == 0))
def test_mirror_keeps_margins(g: GaitFormula) -> None:
    m = g.mirrored()
    assert same(min_longitudinal_margin(m), min_longitudinal_margin(g))
    assert same(min_static_margin(m), min_static_margin(g))


@given(gaits(), st.randoms(use_true_random=False))
def test_relabelling_keeps_margins(g: GaitFormula, rnd: random.Random) -> None:
    order = list(range(1, g.n_legs + 1))
    rnd.shuffle(order)
    r = g.relabelled(order)
    assert same(min_longitudinal_margin(r), min_longitudinal_margin(g))
    assert same(min_static_margin(r), min_static_margin(g))


@given(gaits(), st.data())
def test_monotone_in_each_duty_factor(g: GaitFormula, data: st.DataObject) -> None:
    """The paper's argument before Eq. 34 and in Theorem 7: a larger beta_i never
    lowers the margin (the support only grows)."""
    i = data.draw(st.integers(0, g.n_legs - 1))
    b = data.draw(st.floats(g.beta[i], 1.0))
    beta = list(g.beta)
    beta[i] = b
    h = GaitFormula(beta, g.gamma, g.delta, g.phi)
    assert min_longitudinal_margin(h) >= min_longitudinal_margin(g) - 1e-9
    assert min_static_margin(h) >= min_static_margin(g) - 1e-9


@given(gaits())
def test_static_and_longitudinal_agree_in_sign(g: GaitFormula) -> None:
    """Euclidean distance <= distance along x: 0 <= static <= longitudinal when stable,
    longitudinal <= static <= 0 otherwise."""
    lo, st_ = min_longitudinal_margin(g), min_static_margin(g)
    if lo >= 0:
        assert -1e-12 <= st_ <= lo + 1e-12
    else:
        assert lo - 1e-12 <= st_ <= 1e-12


# -------------------------------------------------------------- trace
@given(gaits())
def test_margin_trace_consistent(g: GaitFormula) -> None:
    tr = margin_trace(g)
    assert same(tr.min_longitudinal, min_longitudinal_margin(g))
    assert same(tr.min_static, min_static_margin(g))
    events = [e.time for e in g.events()]
    for t in tr.critical_times:
        assert min(min(abs(t - e), 1 - abs(t - e)) for e in events) <= EVENT_TOL
    phases = support_phases(g)
    assert [p.legs for p in tr.phases] == [p.legs for p in phases]
    assert sum(p.duration for p in phases) == pytest.approx(1.0, abs=len(events) * EVENT_TOL)
    for p in tr.phases:
        assert p.min_longitudinal == min(p.longitudinal_start, p.longitudinal_end)


def test_margin_trace_of_eq38_critical_times() -> None:
    tr = margin_trace(eq38(0.9, 0.6))
    assert tr.min_longitudinal == pytest.approx(0.15, abs=1e-12)
    assert len(tr.phases) == 6  # Eq. 40
    assert tr.critical_times  # f1, f4, f5, f8 all bind (Eq. 42-49)


# --------------------------------------------------------- interference
@pytest.mark.parametrize("beta", [0.8, 0.9, 0.77])
@pytest.mark.parametrize("frac", [0.0, 0.25, 0.5, 0.9])
def test_eq38_interferes_when_a_below_half_beta(beta: float, frac: float) -> None:
    a = frac * beta / 2
    inter = interference(eq38(beta, a))
    assert inter.interferes
    assert inter.worst_violation == pytest.approx(beta - 2 * a, abs=1e-12)
    assert inter.legs in ((1, 3), (2, 4))


@pytest.mark.parametrize("beta", [0.8, 0.9, 0.77])
@pytest.mark.parametrize("frac", [1.0, 1.2, 2.0])
def test_eq38_no_interference_when_a_at_least_half_beta(beta: float, frac: float) -> None:
    inter = interference(eq38(beta, frac * beta / 2))
    assert not inter.interferes
    assert inter.worst_violation <= 1e-12
    assert inter.min_clearance == pytest.approx((frac - 1) * beta, abs=1e-12)


def test_interference_hind_foot_ahead() -> None:
    # Hind feet placed ahead of the front feet all the time.
    g = GaitFormula(0.9, [0.0, 0.0, 0.6, 0.6], [0.2, -0.2, 0.2, -0.2], [0, 0.5, 0.75, 0.25])
    inter = interference(g)
    assert inter.interferes and inter.worst_violation > 0.5
