"""The step paths: the compiled ordered decoder in front of the engine's kernel
(``engine.ordered_gait`` for the single env, ``engine.ordered_rows`` for the vector env),
``OrderedEncoding.decode_order`` and the fast ``clean`` / ``sample_beta`` give exactly what
the general code gives (bit for bit), and the kernel equals the plain-Python reference."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from action_samples import ordered_actions, ordered_betas
from reference_margins import reference_min_longitudinal_margin

from creep_env import GaitFormula, engine, min_longitudinal_margin
from creep_env.envs.creeping_gait import CreepingGaitEnv, GaitTask
from creep_env.envs.encodings import OrderedEncoding, make_encoding, sequence_legs_batch
from creep_env.geometry import LegGeometry
from creep_env.paper import eq38_gait


def _actions(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    return ordered_actions(rng, n, size)


def _betas(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    return ordered_betas(rng, n, size)


def _geo(enc: OrderedEncoding) -> np.ndarray:
    return np.array([enc.placement_lo, enc.placement_span, enc.delta])


@pytest.mark.parametrize("n_legs", [4, 6, 8])
@pytest.mark.parametrize("half_width", [0.25, 0.1])
def test_ordered_gait_equals_decode_and_reference(n_legs: int, half_width: float) -> None:
    """``engine.ordered_gait``: the gait of ``decode_order``, the plain-Python reference's
    margin and ``GaitFormula``'s flags and sequence, bit for bit."""
    enc = make_encoding("ordered", n_legs, LegGeometry.default(n_legs, half_width))
    assert isinstance(enc, OrderedEncoding)
    geo = _geo(enc)
    gait_buf, order = np.zeros((4, n_legs)), np.zeros(n_legs - 1, dtype=np.int64)
    rng = np.random.default_rng(n_legs * 100 + int(half_width * 100))
    size = 1500
    acts, betas = _actions(rng, n_legs, size).astype(np.float32), _betas(rng, n_legs, size)
    n_singular = 0
    for a, b in zip(acts, betas, strict=True):
        beta = float(b)
        m, up, singular = engine.ordered_gait(a, beta, geo, gait_buf, order)
        gamma, phi, _ = enc.decode_order(enc.clean(a), beta)
        assert gait_buf[1].tolist() == gamma and gait_buf[3].tolist() == phi
        gait = GaitFormula(beta, gamma, enc.delta, phi)
        ref = reference_min_longitudinal_margin(gait)
        assert m == ref
        assert singular == gait.is_singular and (up <= 1) == gait.is_creeping
        assert tuple(i + 1 for i in (0, *order.tolist())) == gait.sequence_legs
        n_singular += singular
    assert n_singular > size // 4


@pytest.mark.parametrize("n_legs", [4, 6, 8])
def test_ordered_rows_equal_single_and_batch(n_legs: int) -> None:
    """``engine.ordered_rows`` (the vector env): ``ordered_gait`` row by row, the gaits of
    ``decode_batch``, the phase route of ``min_longitudinal_rows`` bit for bit and its
    critical-instant route to 1e-12."""
    enc = make_encoding("ordered", n_legs)
    assert isinstance(enc, OrderedEncoding)
    geo = _geo(enc)
    rng = np.random.default_rng(n_legs)
    acts = _actions(rng, n_legs, 2000).astype(np.float32)
    betas = _betas(rng, n_legs, len(acts))
    margin, gait, seq = engine.ordered_rows(acts, betas, geo)
    b, g, d, p = enc.decode_batch(acts, betas)
    assert all(np.array_equal(x, y) for x, y in zip(gait, (b, g, d, p), strict=True))
    assert np.array_equal(seq, sequence_legs_batch(p))
    assert np.array_equal(margin, engine.min_longitudinal_rows(b, g, d, p, reference=True))
    fast = engine.min_longitudinal_rows(b, g, d, p)
    assert np.array_equal(np.isneginf(fast), np.isneginf(margin))
    fin = np.isfinite(margin)
    assert np.max(np.abs(fast[fin] - margin[fin])) <= 1e-12
    gait_buf, order = np.zeros((4, n_legs)), np.zeros(n_legs - 1, dtype=np.int64)
    for k in range(0, len(acts), 7):
        m, _, _ = engine.ordered_gait(acts[k], float(betas[k]), geo, gait_buf, order)
        assert m == margin[k]


def test_ordered_rows_eq38_eq78_and_errors() -> None:
    enc = make_encoding("ordered", 4)
    assert isinstance(enc, OrderedEncoding)
    geo = _geo(enc)
    betas = np.array([0.76, 0.8, 0.9, 0.99])
    acts = np.array([enc.encode(eq38_gait(float(b))) for b in betas])
    margin, _, seq = engine.ordered_rows(acts, betas, geo)
    assert margin == pytest.approx(betas - 0.75, abs=1e-12)
    assert (seq == [1, 4, 2, 3]).all()  # the crawl 1423
    eq78 = np.array([[0, 1, -1, 0, -1, 0, -1, -1, -1, 1, 1]] * 4, dtype=np.float32)
    m78, _, _ = engine.ordered_rows(eq78, np.full(4, 0.9), geo)
    assert m78 == pytest.approx(np.full(4, 0.15), abs=1e-12)
    bad = eq78.copy()
    bad[2, 4] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        engine.ordered_rows(bad, np.full(4, 0.9), geo)
    m_nan, _, _ = engine.ordered_gait(bad[2], 0.9, geo, np.zeros((4, 4)), np.zeros(3, np.int64))
    assert math.isnan(m_nan)


def test_kernel_equals_reference_on_general_gaits() -> None:
    """Gaits of any sign pattern, feet on the axis, several offsets per side and
    ``beta = 1``: the kernel's pair route and its one-offset-per-side route both equal the
    plain-Python reference bit for bit (``margins.min_longitudinal_margin`` is the kernel)."""
    rng = np.random.default_rng(11)
    n_inf = 0
    for k in range(3000):
        n = int(rng.choice([3, 4, 6, 8]))
        beta = rng.uniform(0.3, 1.0, n)
        beta[rng.random(n) < 0.1] = 1.0
        delta = rng.uniform(0.05, 0.5, n) * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
        if k % 3 == 0:  # Eq. 23: one offset per side
            delta = np.where(np.arange(n) % 2 == 0, 0.25, -0.25)
        elif k % 3 == 1:
            delta[rng.random(n) < 0.2] = 0.0
            delta[rng.random(n) < 0.1] *= -1.0
        phi = rng.random(n)
        phi[0] = 0.0
        if k % 4 == 0:  # coincident events
            phi[1:] = np.floor(phi[1:] * 4) / 4
        gait = GaitFormula(
            beta.tolist(), rng.uniform(-1, 1, n).tolist(), delta.tolist(), phi.tolist()
        )
        ref = reference_min_longitudinal_margin(gait)
        got = min_longitudinal_margin(gait)
        assert got == ref or (math.isnan(got) and math.isnan(ref))
        m, up, singular = engine.gait_summary(
            np.array((gait.beta, gait.gamma, gait.delta, gait.phi))
        )
        assert m == got or (math.isnan(m) and math.isnan(got))
        assert singular == gait.is_singular and up == gait.max_legs_up()
        n_inf += got == -math.inf
    assert 100 < n_inf < 2900


def _reference_decode(enc: OrderedEncoding, acts: list[float], beta: float) -> tuple[Any, Any]:
    """The ordered decoder as first written (argsort by key, ties to the lower leg)."""
    n = enc.n_legs
    keys = acts[: n - 1]
    order = sorted(range(1, n), key=lambda i: (keys[i - 1], i))
    raw = [(a + 1.0) * 0.5 for a in acts[n - 1 : 2 * n - 1]]
    total = 0.0
    for r in raw:
        total += r
    air = 1.0 - beta
    free = 1.0 - n * air
    phi = [0.0] * n
    t = 0.0
    for k in range(n - 1):
        w = 1.0 / n if total == 0.0 else raw[k] / total
        t = t + (air + w * free)
        phi[order[k]] = t if t < 1.0 else math.nextafter(1.0, 0.0)
    lo = [enc.geometry.workspace(leg)[0] for leg in range(1, n + 1)]
    span = [enc.geometry.workspace(leg)[1] - x for leg, x in zip(range(1, n + 1), lo, strict=True)]
    gamma = [
        lo_i + beta + (s_i - beta) * ((a + 1.0) * 0.5)
        for lo_i, s_i, a in zip(lo, span, acts[2 * n - 1 :], strict=True)
    ]
    return gamma, phi


@pytest.mark.parametrize("n_legs", [4, 6])
def test_decode_order_equals_reference_decoder(n_legs: int) -> None:
    enc = make_encoding("ordered", n_legs)
    assert isinstance(enc, OrderedEncoding)
    rng = np.random.default_rng(7)
    acts = _actions(rng, n_legs, 3000)
    acts[::2, : n_legs - 1] = rng.choice([-0.5, 0.0, 0.5], (len(acts[::2]), n_legs - 1))
    for a, b in zip(acts, _betas(rng, n_legs, len(acts)), strict=True):
        beta = float(b)
        clean = enc.clean(a)
        gamma, phi, order = enc.decode_order(clean, beta)
        ref_gamma, ref_phi = _reference_decode(enc, clean, beta)
        assert gamma == ref_gamma and phi == ref_phi
        if 1.0 - beta >= 1e-6:  # gaps >= 1 - beta > 0: no ties in phi
            assert list(order) == sorted(range(1, n_legs), key=lambda i: (phi[i], i))


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
@pytest.mark.parametrize(
    "kwargs",
    [
        {"full_info": False},
        {"full_info": True},
        {"full_info": False, "stride_length": 0.3, "margin_floor": -0.05},
        {"full_info": False, "n_legs": 6},
    ],
    ids=str,
)
def test_step_path_equals_general_path(encoding: str, kwargs: dict[str, Any]) -> None:
    """``evaluate_action`` (the step) gives the reward and info of decode + ``evaluate``."""
    n = kwargs.get("n_legs", 4)
    lo = 1.0 - 1.0 / n
    task = GaitTask(encoding=encoding, beta_range=(lo, 1.0), static_info=False, **kwargs)
    rng = np.random.default_rng(3)
    acts = _actions(rng, n, 1500)[:, : task.encoding.dim]
    betas = _betas(rng, n, len(acts))
    if task.full_info:  # few betas: few of the oracle's LPs
        betas = rng.choice([0.76, 0.8, 0.9, 0.97, 0.999, 1.0], len(acts))
    for a, b in zip(acts, betas, strict=True):
        beta = float(b)
        reward, info = task.evaluate_action(a.astype(np.float32), beta)
        gait = task.encoding.decode(a.astype(np.float32), beta)
        ref_reward, ref_info = task.evaluate_gait(gait)
        assert reward == ref_reward
        assert info == ref_info
        if task.full_info or task.closed_form:  # the per-beta shortcuts
            assert info["optimum"] == task.optimum(beta)
        assert info["table_i"] == task.table_i(info["sequence"], beta)
        assert reward == max(min_longitudinal_margin(gait), task.margin_floor) * task.scale
        assert GaitFormula.from_dict(info["gait"]) == gait


def test_clean_fast_path_equals_slow_path() -> None:
    enc = make_encoding("ordered", 4)
    rng = np.random.default_rng(0)
    for a in rng.uniform(-3.0, 3.0, (300, 11)):
        want = [min(1.0, max(-1.0, float(v))) for v in a.astype(np.float32)]
        assert enc.clean(a.astype(np.float32)) == want
        assert enc.clean(a.astype(np.float32).tolist()) == want
        assert enc.clean(a) == [min(1.0, max(-1.0, float(v))) for v in a]
    big = np.full(11, 1e308)  # the sum overflows, the entries are finite
    assert enc.clean(big) == [1.0] * 11
    assert enc.clean(np.zeros(11, dtype=np.int64)) == [0.0] * 11
    for bad in (np.nan, np.inf, -np.inf):
        a = np.zeros(11)
        a[4] = bad
        with pytest.raises(ValueError, match="non-finite"):
            enc.clean(a)
    for shape in ((10,), (1, 11), ()):
        with pytest.raises(ValueError, match=r"shape \(11,\)"):
            enc.clean(np.zeros(shape, dtype=np.float32))


@pytest.mark.parametrize("beta_range", [(0.76, 0.99), (0.8, 0.8000001)])
def test_sample_beta_equals_array_rounding(beta_range: tuple[float, float]) -> None:
    task = GaitTask(beta_range=beta_range)
    r1, r2 = np.random.default_rng(5), np.random.default_rng(5)
    for _ in range(3000):
        b = task.sample_beta(r1)
        u = np.array([r2.uniform(task.beta_low, task.beta_high)])
        assert b == float(task.round_inward(u)[0])
        assert type(b) is float and beta_range[0] <= b <= beta_range[1]


def test_static_info_keyword() -> None:
    env = CreepingGaitEnv(static_info=True)
    env.reset(seed=0)
    action = env.action_space.sample()
    *_, info = env.step(action)
    gait = GaitFormula.from_dict(info["gait"])
    from creep_env import min_static_margin

    assert info["margin_static"] == min_static_margin(gait)
    lean = CreepingGaitEnv()
    lean.reset(seed=0)
    *_, lean_info = lean.step(action)
    assert lean_info["margin_static"] is None
    assert {k: v for k, v in info.items() if k != "margin_static"} == {
        k: v for k, v in lean_info.items() if k != "margin_static"
    }
    # the vector env's GaitTask keeps the old coupling: static with full_info
    assert GaitTask(full_info=True).want_static and not GaitTask(full_info=False).want_static


@pytest.mark.parametrize("n_legs", [4, 6])
def test_compiled_decoder_with_free_keys(n_legs: int) -> None:
    """``key_actions="free"``: the compiled decoder on ``clean_batch``'s rows (the vector
    env) and the single env's general path give the decoder's gaits and margins."""
    enc = make_encoding("ordered", n_legs, key_actions="free")
    assert isinstance(enc, OrderedEncoding)
    geo = _geo(enc)
    rng = np.random.default_rng(3)
    acts = rng.normal(0.0, 400.0, (300, enc.dim)).astype(np.float32)
    acts[:, n_legs - 1 :] = np.clip(acts[:, n_legs - 1 :] / 400.0, -1.2, 1.2)
    betas = _betas(rng, n_legs, len(acts))
    margin, gait, seq = engine.ordered_rows(enc.clean_batch(acts), betas, geo)
    _, g, _, p = enc.decode_batch(acts, betas)
    assert np.array_equal(gait[1], g) and np.array_equal(gait[3], p)
    assert np.array_equal(seq, sequence_legs_batch(p))
    task = GaitTask(
        n_legs=n_legs, key_actions="free", beta_range=(1 - 1 / n_legs, 0.999), full_info=False
    )
    for k in range(0, len(acts), 5):
        beta = float(betas[k])
        reward, info = task.evaluate_action(acts[k], beta)
        ref_reward, ref_info = task.evaluate_gait(enc.decode(acts[k], beta))
        assert reward == ref_reward and info == ref_info
        assert info["margin_longitudinal"] == (margin[k] if math.isfinite(margin[k]) else None)
