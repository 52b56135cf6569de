"""The continued longitudinal margin (creep_env.continuation) and the env's
``reward="longitudinal_continued"``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from test_margins import eq38, gaits

from creep_env.batch import batch_min_longitudinal_margin, gait_arrays
from creep_env.continuation import (
    HOLD_PENALTY,
    batch_min_longitudinal_margin_continued,
    held_gait,
    min_longitudinal_margin_continued,
)
from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.encodings import make_encoding
from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.gait import GaitFormula
from creep_env.margins import min_longitudinal_margin


@given(gaits())
def test_equals_def10_where_finite(g: GaitFormula) -> None:
    m = min_longitudinal_margin(g)
    c = min_longitudinal_margin_continued(g)
    assert math.isfinite(c)
    if math.isfinite(m):
        assert c == m


@given(gaits())
def test_held_gait_straddles_and_bounds_the_value(g: GaitFormula) -> None:
    if math.isfinite(min_longitudinal_margin(g)):
        return
    held = held_gait(g)
    c = min_longitudinal_margin_continued(g)
    if held is None:  # no phase straddles the axis: nothing to hold
        assert c == -1.0
        return
    h, total = held
    assert total > 0.0
    assert all(hb >= gb for hb, gb in zip(h.beta, g.beta, strict=True))
    assert max(hb - gb for hb, gb in zip(h.beta, g.beta, strict=True)) <= total + 1e-12
    assert h.phi == g.phi and h.gamma == g.gamma
    m = min_longitudinal_margin(h)
    if math.isfinite(m):  # the held gait is supported throughout ...
        assert c == m - HOLD_PENALTY * total
    else:  # ... unless a foot had to be held through its whole swing (capped)
        assert any(hb == 1.0 - 4e-9 < gb + total for hb, gb in zip(h.beta, g.beta, strict=True))
        assert c == -1.0


@pytest.mark.parametrize("beta", [0.8, 0.9, 0.95])
def test_never_above_the_optimum(beta: float) -> None:
    """Random raw gaits and gaits a little off Eq. 78 (both sides of its singular
    instants): the continued margin stays at or below beta - 3/4, strictly below where
    the gait loses support."""
    enc = make_encoding("raw", 4)
    rng = np.random.default_rng(7)
    eq78 = enc.encode(eq38(beta, beta / 2))
    acts = np.concatenate(
        [
            rng.uniform(-1, 1, (400, 7)),
            eq78 + rng.normal(0, 1e-3, (400, 7)),
            eq78 + rng.normal(0, 3e-2, (400, 7)),
        ]
    ).astype(np.float32)
    n_lost = 0
    for a in acts:
        g = enc.decode(a, beta)
        c = min_longitudinal_margin_continued(g)
        assert c <= beta - 0.75 + 1e-12
        if not math.isfinite(min_longitudinal_margin(g)):
            n_lost += 1
            assert c < beta - 0.75
    assert n_lost > 100
    best = min_longitudinal_margin_continued(enc.decode(eq78, beta))
    assert best == pytest.approx(beta - 0.75, abs=1e-12)


def test_continuous_at_the_singular_optimum() -> None:
    beta = 0.9
    base = eq38(beta, 0.5)
    assert min_longitudinal_margin_continued(base) == pytest.approx(beta - 0.75, abs=1e-12)
    values = []
    for eps in (1e-6, 1e-4, 1e-3, 1e-2, 5e-2):
        phi = list(base.phi)
        phi[2] = (phi[2] + eps) % 1.0  # leg 3 lands after leg 1 lifts: left side up
        g = GaitFormula(beta, base.gamma, base.delta, phi)
        assert min_longitudinal_margin(g) == -math.inf
        values.append(min_longitudinal_margin_continued(g))
        assert beta - 0.75 - 3 * eps <= values[-1] < beta - 0.75
    assert values == sorted(values, reverse=True)  # longer unsupported interval, lower value


@given(gaits(n_min=4, n_max=6))
def test_batch_equals_single(g: GaitFormula) -> None:
    rnd = np.random.default_rng(0)
    gs = [g] + [
        GaitFormula(g.beta, g.gamma, g.delta, [0.0, *rnd.random(g.n_legs - 1).tolist()])
        for _ in range(60)
    ]
    b, ga, d, p = gait_arrays(gs)
    out = batch_min_longitudinal_margin_continued(b, ga, d, p)
    ref = np.array([min_longitudinal_margin_continued(x) for x in gs])
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12)
    finite = np.isfinite(batch_min_longitudinal_margin(b, ga, d, p))
    assert np.array_equal(out[finite], batch_min_longitudinal_margin(b, ga, d, p)[finite])


@pytest.mark.parametrize("beta", [0.6, 0.8, 0.9])
def test_env_reward_single_and_vector(beta: float) -> None:
    rng = np.random.default_rng(3)
    n = 200
    acts = rng.uniform(-1.2, 1.2, (n, 7)).astype(np.float32)
    env = CreepingGaitEnv(beta=beta, encoding="raw", reward="longitudinal_continued")
    plain = CreepingGaitEnv(beta=beta, encoding="raw")
    venv = CreepingGaitVectorEnv(n, beta=beta, encoding="raw", reward="longitudinal_continued")
    venv.reset(seed=0)
    _, vr, *_, vinfo = venv.step(acts)
    n_cont = 0
    for k in range(n):
        env.reset(seed=k)
        plain.reset(seed=k)
        _, r, _, _, info = env.step(acts[k])
        _, r0, _, _, info0 = plain.step(acts[k])
        assert info["margin_longitudinal"] == info0["margin_longitudinal"]  # still Def. 10
        g = GaitFormula.from_dict(info["gait"])
        assert r == min_longitudinal_margin_continued(g) or r == -1.0
        if info0["margin_longitudinal"] is not None and r0 > -1.0:
            assert r == r0
        if info0["margin_longitudinal"] is None:
            n_cont += 1
            assert -1.0 <= r < max(beta - 0.75, 0.0)
        assert vr[k] == pytest.approx(r, abs=1e-12)
    assert n_cont > 20  # the case is exercised
    m = vinfo["final_info"]["margin_longitudinal"]  # Def. 10, -inf kept
    assert np.isneginf(m).sum() == n_cont
    assert np.all(vr[np.isneginf(m)] < max(beta - 0.75, 0.0))


def test_unknown_reward_is_rejected() -> None:
    with pytest.raises(ValueError, match="longitudinal_continued"):
        CreepingGaitEnv(reward="continued")
