"""``fast_batch.OrderedBatchEvaluator`` (the native vector env's default path) gives the
single environment's margins bit for bit, and ``batch_min_longitudinal_margin``'s to 1e-12."""

from __future__ import annotations

import numpy as np
import pytest
from action_samples import ordered_actions, ordered_betas

from creep_env.batch import batch_min_longitudinal_margin
from creep_env.envs.encodings import OrderedEncoding, make_encoding, sequence_legs_batch
from creep_env.envs.fast import ORDERED_MIN_SWING, Evaluator, OrderedEvaluator
from creep_env.envs.fast_batch import OrderedBatchEvaluator
from creep_env.geometry import LegGeometry
from creep_env.paper import eq38_gait


def _actions(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    return ordered_actions(rng, n, size).astype(np.float32)


def _betas(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    return ordered_betas(rng, n, size)


def _encoding(n: int, half_width: float = 0.25) -> OrderedEncoding:
    enc = make_encoding("ordered", n, LegGeometry.default(n, half_width))
    assert isinstance(enc, OrderedEncoding)
    return enc


@pytest.mark.parametrize("n_legs", [4, 6, 8])
@pytest.mark.parametrize("half_width", [0.25, 0.1])
def test_batch_equals_single_and_batch_module(n_legs: int, half_width: float) -> None:
    enc = _encoding(n_legs, half_width)
    fast = OrderedBatchEvaluator(enc)
    ordered, general = OrderedEvaluator(enc.delta), Evaluator(enc.delta)
    rng = np.random.default_rng(n_legs * 10 + int(half_width * 100))
    size = 3000
    acts, betas = _actions(rng, n_legs, size), _betas(rng, n_legs, size)
    margin, seq = fast(acts, betas)
    b, g, d, p = enc.decode_batch(acts, betas)
    # the general batched evaluator: same values to 1e-12, -inf in the same rows
    ref = batch_min_longitudinal_margin(b, g, d, p)
    assert np.array_equal(np.isneginf(margin), np.isneginf(ref))
    finite = np.isfinite(ref)
    assert np.isfinite(margin[finite]).all()
    assert np.max(np.abs(margin[finite] - ref[finite])) <= 1e-12
    assert np.array_equal(seq, sequence_legs_batch(p))
    # the single environment's evaluators, bit for bit where the specialisation runs
    n_special = n_singular = 0
    for k in range(size):
        beta = float(betas[k])
        gamma, phi, order, times = enc.decode_order(enc.clean(acts[k]), beta)
        res = ordered(beta, gamma, phi, order, times)
        if res is None:
            assert 1.0 - beta < ORDERED_MIN_SWING
            assert margin[k] == pytest.approx(general(beta, gamma, phi)[0], abs=1e-12)
            continue
        assert margin[k] == res[0]  # bitwise (-inf included)
        n_special += 1
        n_singular += res[1]
    assert size // 2 < n_special < size
    assert n_singular > size // 4


@pytest.mark.parametrize("n_legs", [4, 6, 8])
def test_fixed_beta_path_equals_array_path(n_legs: int) -> None:
    enc = _encoding(n_legs)
    fast = OrderedBatchEvaluator(enc)
    rng = np.random.default_rng(1)
    acts = _actions(rng, n_legs, 500)
    for beta in (1.0 - 1.0 / n_legs, 0.9, 0.99, 1.0 - ORDERED_MIN_SWING, 0.9999999, 1.0):
        betas = np.full(len(acts), beta)
        m_scalar, s_scalar = fast(acts, betas, beta)
        m_array, s_array = fast(acts, betas)
        assert np.array_equal(m_scalar, m_array) and np.array_equal(s_scalar, s_array)
        b, g, d, p = enc.decode_batch(acts, betas)
        ref = batch_min_longitudinal_margin(b, g, d, p)
        fin = np.isfinite(ref)
        assert np.array_equal(np.isfinite(m_scalar), fin)
        assert np.max(np.abs(m_scalar[fin] - ref[fin]), initial=0.0) <= 1e-12


def test_eq38_and_eq78_exact() -> None:
    enc = _encoding(4)
    fast = OrderedBatchEvaluator(enc)
    betas = np.array([0.76, 0.8, 0.9, 0.99])
    acts = np.array([enc.encode(eq38_gait(float(b))) for b in betas])
    margin, seq = fast(acts, betas)
    assert margin == pytest.approx(betas - 0.75, abs=1e-12)
    assert (seq == [1, 4, 2, 3]).all()  # the crawl 1423
    eq78 = np.array([[0, 1, -1, 0, -1, 0, -1, -1, -1, 1, 1]] * 4, dtype=np.float32)
    m78, _ = fast(eq78, np.full(4, 0.9), 0.9)
    assert m78 == pytest.approx(np.full(4, 0.15), abs=1e-12)


def test_results_are_fresh_arrays_and_errors() -> None:
    enc = _encoding(4)
    fast = OrderedBatchEvaluator(enc)
    rng = np.random.default_rng(2)
    a1, a2 = _actions(rng, 4, 64), _actions(rng, 4, 64)
    betas = np.full(64, 0.9)
    m1, s1 = fast(a1, betas, 0.9)
    keep = m1.copy(), s1.copy()
    m2, s2 = fast(a2, betas, 0.9)  # reuses the work buffers
    assert np.array_equal(m1, keep[0]) and np.array_equal(s1, keep[1])
    assert not np.shares_memory(m1, m2) and not np.shares_memory(s1, s2)
    a_copy = a1.copy()
    fast(a1, betas)
    assert np.array_equal(a1, a_copy)  # the caller's actions are not modified
    m_small, _ = fast(a1[:5], betas[:5])  # another batch size
    assert np.array_equal(m_small, keep[0][:5])
    with pytest.raises(ValueError, match=r"shape \(64, 11\)"):
        fast(a1[:, :10], betas)
    bad = a1.copy()
    bad[3, 4] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        fast(bad, betas)
    with pytest.raises(ValueError, match=r"Eq\. 23"):
        OrderedBatchEvaluator(_encoding_with_delta())


def _encoding_with_delta() -> OrderedEncoding:
    enc = _encoding(4)
    enc.delta = [0.25, -0.25, 0.25, -0.2]
    return enc
