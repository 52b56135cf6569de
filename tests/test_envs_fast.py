"""The lean step path: ``OrderedEvaluator``, ``OrderedEncoding.decode_order`` and the fast
``clean`` / ``sample_beta`` give exactly what the general code gives (bit for bit)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from action_samples import ordered_actions, ordered_betas

from creep_env import GaitFormula, min_longitudinal_margin
from creep_env.envs.creeping_gait import CreepingGaitEnv, GaitTask
from creep_env.envs.encodings import OrderedEncoding, make_encoding
from creep_env.envs.fast import ORDERED_MIN_SWING, Evaluator, OrderedEvaluator
from creep_env.geometry import LegGeometry


def _actions(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    return ordered_actions(rng, n, size)


def _betas(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    return ordered_betas(rng, n, size)


@pytest.mark.parametrize("n_legs", [4, 6, 8])
@pytest.mark.parametrize("half_width", [0.25, 0.1])
def test_ordered_evaluator_equals_general_evaluator(n_legs: int, half_width: float) -> None:
    enc = make_encoding("ordered", n_legs, LegGeometry.default(n_legs, half_width))
    assert isinstance(enc, OrderedEncoding)
    general = Evaluator(enc.delta)
    ordered = OrderedEvaluator(enc.delta)
    rng = np.random.default_rng(n_legs * 100 + int(half_width * 100))
    size = 4000
    acts, betas = _actions(rng, n_legs, size), _betas(rng, n_legs, size)
    n_singular = n_fallback = 0
    for a, b in zip(acts, betas, strict=True):
        beta = float(b)
        clean = enc.clean(a)
        gamma, phi, order, times = enc.decode_order(clean, beta)
        got = ordered(beta, gamma, phi, order, times)
        m_long, _, creeping, singular, seq = general(beta, gamma, phi)
        if n_legs == 4:  # the unrolled decode + evaluate of the default step
            fused = ordered.quadruped_step(clean, enc.beta_constants(beta))
            assert (fused is None) == (got is None)
            if fused is not None:
                assert fused == (gamma, phi, order, m_long, singular)
        if got is None:
            assert 1.0 - beta < ORDERED_MIN_SWING
            n_fallback += 1
            continue
        assert got == (m_long, singular)  # bit for bit (so certainly to 1e-12)
        assert abs(got[0] - m_long) <= 1e-12
        assert creeping
        assert seq == "".join(str(i + 1) for i in (0, *order)) or n_legs >= 10
        n_singular += singular
    assert n_singular > size // 4
    assert 0 < n_fallback < size // 10


def test_ordered_evaluator_needs_symmetric_delta() -> None:
    with pytest.raises(ValueError, match=r"Eq\. 23"):
        OrderedEvaluator([0.25, -0.25, 0.25, -0.2])
    with pytest.raises(ValueError, match=r"Eq\. 23"):
        OrderedEvaluator([0.25, 0.25, -0.25, -0.25])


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
        gamma, phi, order, times = enc.decode_order(clean, beta)
        ref_gamma, ref_phi = _reference_decode(enc, clean, beta)
        assert gamma == ref_gamma and phi == ref_phi
        assert times == [0.0, *(phi[i] for i in order)]
        if 1.0 - beta >= ORDERED_MIN_SWING:  # gaps >= 1 - beta > 0: no ties in phi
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
