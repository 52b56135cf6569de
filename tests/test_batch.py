"""Batched margins == the single-gait path, on both routes of the compiled engine."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from creep_env import engine
from creep_env.batch import (
    as_gait_arrays,
    batch_min_longitudinal_margin,
    batch_min_static_margin,
    gait_arrays,
)
from creep_env.gait import COORD_LIMIT, EVENT_TOL, GaitError, GaitFormula
from creep_env.margins import min_longitudinal_margin, min_static_margin

Array = NDArray[np.float64]
Batch = tuple[Array, Array, Array, Array]


def single(b: Array, g: Array, d: Array, p: Array, tol: float = EVENT_TOL) -> Array:
    beta = np.broadcast_to(b.reshape(len(g), -1), g.shape)
    return np.array(
        [
            min_longitudinal_margin(GaitFormula(*row), tol)
            for row in zip(beta.tolist(), g.tolist(), d.tolist(), p.tolist(), strict=True)
        ]
    )


def assert_same(got: Array, want: Array) -> None:
    assert got.shape == want.shape
    inf = np.isinf(want)
    assert np.array_equal(got[inf], want[inf]), "infinite margins differ"
    assert np.all(np.isfinite(got[~inf]))
    err = np.abs(got[~inf] - want[~inf]) / (1.0 + np.abs(want[~inf]))
    assert err.max(initial=0.0) <= 1e-12


def standard_sign(n: int) -> Array:
    return np.where(np.arange(n) % 2 == 0, 1.0, -1.0)


def random_batch(rng: np.random.Generator, size: int, n: int, regular: bool) -> Batch:
    """Random gaits, half of them with beta >= 0.7 and front feet ahead (finite margins)."""
    hi = rng.random(size) < 0.5
    lo_beta = np.where(hi, 0.7, 0.05)
    if regular:
        beta = rng.uniform(lo_beta, 1.0)
        beta[rng.random(size) < 0.05] = 1.0
    else:
        beta = rng.uniform(lo_beta[:, None], 1.0, (size, n))
        beta[rng.random((size, n)) < 0.05] = 1.0
    pair = np.arange(n) // 2
    gamma = rng.uniform(-1.0, 1.0, (size, n))
    gamma[hi] = 0.4 + (pair.max() / 2 - pair) * 0.8 + rng.normal(0, 0.1, (int(hi.sum()), n))
    delta = standard_sign(n) * rng.uniform(0.05, 1.0, (size, n))
    phi = rng.random((size, n))
    phi[:, 0] = 0.0
    return beta, gamma, delta, phi


def eq38_batch(rng: np.random.Generator, size: int) -> Batch:
    beta = rng.uniform(0.75, 1.0, size)
    beta[:5] = (0.9, 0.77, 0.83, 0.8, 0.999)
    a = beta * rng.uniform(0.5, 2.0, size)
    h = beta / 2
    gamma = np.stack([a + h, a + h, h - a, h - a], axis=1)
    d = rng.uniform(0.01, 1.0, size)[:, None] * standard_sign(4)
    phi = np.stack([np.zeros(size), np.full(size, 0.5), beta, beta - 0.5], axis=1)
    return beta, gamma, d, phi


def both_paths(b: Array, g: Array, d: Array, p: Array, tol: float = EVENT_TOL) -> None:
    want = single(b, g, d, p, tol)
    assert_same(batch_min_longitudinal_margin(b, g, d, p, tol=tol), want)
    bb, gg, dd, pp = as_gait_arrays(b, g, d, p)
    ref = engine.min_longitudinal_rows(bb, gg, dd, pp, tol, reference=True)
    assert np.array_equal(ref, want)  # the phase route is the reference, bit for bit


# ------------------------------------------------------------ agreement
@pytest.mark.parametrize("n", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("regular", [True, False])
def test_random_gaits_match_single_path(n: int, regular: bool) -> None:
    rng = np.random.default_rng(100 * n + regular)
    b, g, d, p = random_batch(rng, 1500 if n == 4 else 400, n, regular)
    assert b.shape == ((len(g),) if regular else g.shape)
    both_paths(b, g, d, p)
    m = batch_min_longitudinal_margin(b, g, d, p)
    assert np.isfinite(m).mean() > 0.02  # the comparison is not only of -inf


def test_instant_route_takes_ordinary_rows_and_leaves_singular_ones() -> None:
    rng = np.random.default_rng(7)
    b = np.full((2000, 4), 0.9)
    _, g, d, p = random_batch(rng, 2000, 4, False)
    assert engine.instant_rows(*as_gait_arrays(b, g, d, p)).mean() > 0.99
    arrays = as_gait_arrays(*eq38_batch(rng, 500))
    assert not engine.instant_rows(*arrays).any()  # Eq. 38: coincident events
    assert not engine.instant_rows(*arrays, 0.0).any()


def test_eq38_family_batch() -> None:
    rng = np.random.default_rng(38)
    b, g, d, p = eq38_batch(rng, 2000)
    m = batch_min_longitudinal_margin(b, g, d, p)
    assert np.all(np.abs(m - (b - 0.75)) <= 1e-12)
    both_paths(b, g, d, p)


@pytest.mark.parametrize("n", [3, 4, 6, 8])
def test_singular_rows_match_single_path(n: int) -> None:
    """Touchdowns placed exactly at lift-offs (as the code computes them), several per
    gait, some legs with beta = 1: the clustered fast path against the single path."""
    rng = np.random.default_rng(50 + n)
    b, g, d, p = random_batch(rng, 1200, n, False)
    for _ in range(n):
        i = rng.integers(0, n, len(g))
        j = rng.integers(1, n, len(g))
        rows = np.flatnonzero(i != j)
        lift = (p[rows, i[rows]] + b[rows, i[rows]]) % 1.0
        p[rows, j[rows]] = lift
    p[p >= 1.0] = 0.0
    assert (~engine.instant_rows(*as_gait_arrays(b, g, d, p))).mean() > 0.5
    both_paths(b, g, d, p)
    both_paths(b, g, d, p, 1e-6)


def test_mixed_rows_match_single_path() -> None:
    """Any sign pattern, feet on the axis, beta = 1, coincident and nearly coincident
    events, tiny weights and huge positions: every row as in the single path."""
    rng = np.random.default_rng(11)
    size, n = 3000, 4
    b, g, d, p = random_batch(rng, size, n, False)
    k = rng.integers(0, 8, size)
    flip = k == 1
    d[flip] *= rng.choice([-1.0, 1.0], (int(flip.sum()), n))
    axis = k == 2
    d[axis, rng.integers(0, n, int(axis.sum()))] = 0.0
    full = k == 3
    b[full] = 1.0
    for kind, eps in ((4, 0.0), (5, 0.3 * EVENT_TOL), (6, 3 * EVENT_TOL)):
        rows = np.flatnonzero(k == kind)
        i = rng.integers(0, n, len(rows))
        j = (i + rng.integers(1, n, len(rows))) % n
        j = np.where(j == 0, (i + 1) % n, j)
        j = np.where(j == 0, 1, j)
        i = np.where(i == j, 0, i)
        lift = (p[rows, i] + b[rows, i]) % 1.0
        p[rows, j] = np.mod(lift + eps, 1.0)
    tiny = k == 7
    d[tiny, 1] = -1e-9
    g[rng.random(size) < 0.01, 0] = COORD_LIMIT  # the largest coordinate a gait may have
    p[:, 0] = 0.0
    p[p >= 1.0] = 0.0
    for tol in (EVENT_TOL, 0.0, 1e-6):
        both_paths(b, g, d, p, tol)


@pytest.mark.parametrize("tiny", [1e-10, 1e-9, 3e-9, 1e-6])
def test_tiny_duty_factors(tiny: float) -> None:
    """A stance shorter than tol is skipped by the single path, longer ones are not."""
    rng = np.random.default_rng(int(1e10 * tiny))
    b, g, d, p = random_batch(rng, 1000, 4, False)
    b[rng.random(b.shape) < 0.3] = tiny
    for tol in (EVENT_TOL, 0.0, 1e-6):
        both_paths(b, g, d, p, tol)


def test_degenerate_sign_patterns_raise_no_warnings() -> None:
    """All feet on one side (equal delta: 0/0 weights), all on the axis, huge gamma:
    the engine sends such rows to the phase route without floating-point warnings
    (errors here)."""
    rng = np.random.default_rng(13)
    b, g, d, p = random_batch(rng, 600, 4, False)
    d[:150] = 0.25
    d[150:300] = 0.0
    d[300:350, :2] = -0.25
    g[350:360] = COORD_LIMIT
    g[:20, 0] = 0.0
    both_paths(b, g, d, p)
    assert_same(batch_min_static_margin(b, g, d, p), single_static(b, g, d, p))


def test_beta_scalar_broadcasts() -> None:
    rng = np.random.default_rng(3)
    _, g, d, p = random_batch(rng, 200, 4, True)
    assert_same(batch_min_longitudinal_margin(0.9, g, d, p), single(np.full(200, 0.9), g, d, p))


@pytest.mark.parametrize(
    "size", [0, 1, engine.CHUNK - 1, engine.CHUNK, engine.CHUNK + 1, 3 * engine.CHUNK + 5]
)
def test_chunk_boundaries(size: int) -> None:
    rng = np.random.default_rng(size)
    b, g, d, p = random_batch(rng, max(size, 1), 4, False)
    b, g, d, p = (a[:size] for a in (b, g, d, p))
    m = batch_min_longitudinal_margin(b, g, d, p)
    assert m.shape == (size,)
    if size:
        idx = rng.choice(size, min(size, 300), replace=False)
        assert_same(m[idx], single(b[idx], g[idx], d[idx], p[idx]))


def test_inputs_untouched_and_validate_flag() -> None:
    rng = np.random.default_rng(5)
    arrays = random_batch(rng, 500, 6, False)
    copies = [a.copy() for a in arrays]
    m1 = batch_min_longitudinal_margin(*arrays)
    m2 = batch_min_longitudinal_margin(*arrays, validate=False)
    assert np.array_equal(m1, m2)
    for a, c in zip(arrays, copies, strict=True):
        assert np.array_equal(a, c)


def test_gait_arrays_round_trip() -> None:
    gaits = [
        GaitFormula(0.9, [1, 1, 0, 0], [0.2, -0.2, 0.2, -0.2], [0, 0.5, 0.75, 0.25]),
        GaitFormula(
            [0.8, 0.9, 1.0, 0.85], [0.5, 0.4, -0.1, 0], [0.3, -0.2, 0.1, -0.4], [0, 0.45, 0.7, 0.2]
        ),
    ]
    b, g, d, p = gait_arrays(gaits)
    assert b.shape == g.shape == d.shape == p.shape == (2, 4)
    want = np.array([min_longitudinal_margin(x) for x in gaits])
    assert_same(batch_min_longitudinal_margin(b, g, d, p), want)


def test_as_gait_arrays_shapes() -> None:
    b, g, d, p = as_gait_arrays([0.9, 0.8], np.zeros((2, 4)), [0.1, -0.1, 0.1, -0.1], np.zeros(4))
    assert b.shape == g.shape == d.shape == p.shape == (2, 4)
    assert all(a.flags.c_contiguous and a.dtype == np.float64 for a in (b, g, d, p))
    assert np.array_equal(b[:, 0], [0.9, 0.8]) and np.all(b[:, 1:] == b[:, :1])


# --------------------------------------------------------- static margin
def single_static(b: Array, g: Array, d: Array, p: Array, tol: float = EVENT_TOL) -> Array:
    beta = np.broadcast_to(b.reshape(len(g), -1), g.shape)
    return np.array(
        [
            min_static_margin(GaitFormula(*row), tol)
            for row in zip(beta.tolist(), g.tolist(), d.tolist(), p.tolist(), strict=True)
        ]
    )


@pytest.mark.parametrize("n", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("regular", [True, False])
def test_static_matches_single_path(n: int, regular: bool) -> None:
    rng = np.random.default_rng(200 * n + regular)
    b, g, d, p = random_batch(rng, 300, n, regular)
    d[rng.random(d.shape) < 0.2] *= -1.0  # the static margin needs no sign pattern
    d[rng.random(d.shape) < 0.05] = 0.0
    for tol in (EVENT_TOL, 0.0):
        want = single_static(b, g, d, p, tol)
        assert_same(batch_min_static_margin(b, g, d, p, tol=tol), want)
    assert np.isfinite(want).mean() > 0.3  # not only -inf compared


def test_static_eq38_and_mixed_rows() -> None:
    rng = np.random.default_rng(39)
    b, g, d, p = eq38_batch(rng, 200)
    assert_same(batch_min_static_margin(b, g, d, p), single_static(b, g, d, p))
    b, g, d, p = random_batch(rng, 400, 4, False)
    rows = np.arange(0, 400, 3)
    p[rows, 2] = (p[rows, 1] + b[rows, 1]) % 1.0  # touchdown at a lift-off: singular
    p[p >= 1.0] = 0.0
    assert_same(batch_min_static_margin(b, g, d, p), single_static(b, g, d, p))
    with pytest.raises(GaitError, match=r"delta\[1, 2\]"):
        d[1, 2] = np.nan
        batch_min_static_margin(b, g, d, p)


# ------------------------------------------------------------- validation
def good(size: int = 3) -> dict[str, Array]:
    rng = np.random.default_rng(0)
    b, g, d, p = random_batch(rng, size, 4, False)
    return {"beta": b, "gamma": g, "delta": d, "phi": p}


def call(*, beta: Array, gamma: Array, delta: Array, phi: Array, **opts: Any) -> Array:
    return batch_min_longitudinal_margin(beta, gamma, delta, phi, **opts)


@pytest.mark.parametrize("field", ["beta", "gamma", "delta", "phi"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_named(field: str, value: float) -> None:
    kw = good()
    kw[field][2, 1] = value
    with pytest.raises(GaitError, match=rf"{field}\[2, 1\] = .* (not finite|outside)"):
        call(**kw)


@pytest.mark.parametrize("value", [0.0, -0.5, 1.0 + 1e-12])
def test_beta_range(value: float) -> None:
    kw = good()
    kw["beta"][1, 3] = value
    with pytest.raises(GaitError, match=r"beta\[1, 3\] = .* outside \(0, 1\]"):
        call(**kw)


@pytest.mark.parametrize("value", [1.0, -0.1])
def test_phi_range(value: float) -> None:
    kw = good()
    kw["phi"][0, 2] = value
    with pytest.raises(GaitError, match=r"phi\[0, 2\] = .* outside \[0, 1\)"):
        call(**kw)


def test_phi1_zero() -> None:
    kw = good()
    kw["phi"][2, 0] = 0.5
    with pytest.raises(GaitError, match=r"phi\[2, 0\] = 0.5 must be 0"):
        call(**kw)


def test_shapes_and_types() -> None:
    kw = good()
    with pytest.raises(GaitError, match=r"delta has shape \(3, 5\), expected \(3, 4\)"):
        call(**{**kw, "delta": np.ones((3, 5))})
    with pytest.raises(GaitError, match=r"beta has shape"):
        call(**{**kw, "beta": np.full(2, 0.9)})
    with pytest.raises(GaitError, match=r"gamma must have shape \(B, n\)"):
        call(**{**kw, "gamma": np.zeros((3, 4, 1))})
    with pytest.raises(GaitError, match=r"at least 3 legs"):
        batch_min_longitudinal_margin(0.9, np.zeros((3, 2)), np.ones((3, 2)), np.zeros((3, 2)))
    with pytest.raises(GaitError, match=r"phi must be an array of numbers"):
        batch_min_longitudinal_margin(kw["beta"], kw["gamma"], kw["delta"], "zero")
    with pytest.raises(GaitError, match=r"tol"):
        call(**kw, tol=-1.0)
    with pytest.raises(GaitError, match="no gaits"):
        gait_arrays([])
    g3 = GaitFormula(0.9, [0, 0, 0], [1, -1, 1], [0, 0.3, 0.6])
    g4 = GaitFormula(0.9, [0, 0, 0, 0], [1, -1, 1, -1], [0, 0.3, 0.6, 0.1])
    with pytest.raises(GaitError, match="same number of legs"):
        gait_arrays([g3, g4])


def test_validate_false_skips_checks() -> None:
    kw = good()
    kw["beta"][0, 0] = 2.0  # invalid, but the caller promised valid arrays
    out = call(**kw, validate=False)
    assert out.shape == (3,)


@pytest.mark.slow
@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 8])
def test_random_gaits_match_single_path_big(n: int) -> None:
    rng = np.random.default_rng(1000 + n)
    for regular in (True, False):
        both_paths(*random_batch(rng, 20000 if n == 4 else 5000, n, regular))


@pytest.mark.slow
def test_engine_compiles_into_a_fresh_cache_and_loads_it(tmp_path: Path) -> None:
    """A fresh or read-only clone: with ``NUMBA_CACHE_DIR`` pointing at an empty folder
    the first process compiles and writes the cache there, the next one loads it (the
    same margins)."""
    import os
    import subprocess
    import sys

    code = (
        "import numpy as np; from creep_env.engine import min_longitudinal_rows as f\n"
        "a = np.full((2, 4), 0.9); d = np.tile([0.25, -0.25, 0.25, -0.25], (2, 1))\n"
        "p = np.tile([0.0, 0.5, 0.9, 0.4], (2, 1))\n"
        "print(repr(f(a, a, d, p).tolist()), repr(f(a, a, d, p, reference=True).tolist()))"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    outs = []
    for _ in range(2):
        res = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
        outs.append(res.stdout)
    assert outs[0] == outs[1]
    assert list(tmp_path.rglob("*.nbi")) and list(tmp_path.rglob("*.nbc"))
