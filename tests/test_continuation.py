"""The continued longitudinal margin (creep_env.continuation) and the env's
``reward="longitudinal_continued"``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from numpy.typing import NDArray
from test_margins import eq38, gaits, sampled_longitudinal

from creep_env.batch import batch_min_longitudinal_margin, gait_arrays
from creep_env.continuation import (
    batch_min_longitudinal_margin_continued,
    min_longitudinal_margin_continued,
)
from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.gait import GaitFormula
from creep_env.margins import min_longitudinal_margin, support_phases

H = 1e-4  # sampling step, cycles


@given(gaits())
def test_equals_def10_where_finite_and_negative_elsewhere(g: GaitFormula) -> None:
    m = min_longitudinal_margin(g)
    c = min_longitudinal_margin_continued(g)
    assert math.isfinite(c)
    if math.isfinite(m):
        assert c == m
    else:
        assert c < 0.0  # never above a positive margin: the optimum cannot move


@given(gaits(n_max=6))
def test_against_dense_sampling(g: GaitFormula) -> None:
    """Reference from samples alone: the least finite sampled margin, and minus half the
    longest run of samples whose pattern does not straddle the axis."""
    if min(ph.duration for ph in support_phases(g)) < 20 * H:
        return  # a phase the grid cannot resolve
    t = (np.arange(round(1 / H)) + 0.5) * H
    s: NDArray[np.float64] = sampled_longitudinal(g, t)
    bad = ~np.isfinite(s)
    ref = float(s[~bad].min()) if (~bad).any() else math.inf
    if bad.any():
        if bad.all():
            run = 1.0
        else:
            roll = np.roll(bad, -int(np.argmin(bad)))  # start on a straddling sample
            runs, k = [], 0
            for b in roll:
                k = k + 1 if b else 0
                runs.append(k)
            run = max(runs) * H
        ref = min(ref, -0.5 * run)
    assert min_longitudinal_margin_continued(g) == pytest.approx(ref, abs=3 * H)


def test_late_touchdown_at_the_optimum_costs_half_the_overlap() -> None:
    beta = 0.9
    base = eq38(beta, 0.5)
    assert min_longitudinal_margin_continued(base) == pytest.approx(beta - 0.75, abs=1e-12)
    values = []
    for eps in (1e-4, 1e-3, 1e-2, 5e-2):
        phi = list(base.phi)
        phi[2] = (phi[2] + eps) % 1.0  # leg 3 lands after leg 1 lifts: left side up
        g = GaitFormula(beta, base.gamma, base.delta, phi)
        assert min_longitudinal_margin(g) == -math.inf
        values.append(min_longitudinal_margin_continued(g))
        assert values[-1] == pytest.approx(-eps / 2, abs=1e-12)
    assert values == sorted(values, reverse=True)  # longer unsupported phase, lower value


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
            assert -1.0 <= r < 0.0
        assert vr[k] == pytest.approx(r, abs=1e-12)
    assert n_cont > 20  # the case is exercised
    m = vinfo["final_info"]["margin_longitudinal"]  # Def. 10, -inf kept
    assert np.isneginf(m).sum() == n_cont
    assert np.all(vr[np.isneginf(m)] < 0.0)


def test_unknown_reward_is_rejected() -> None:
    with pytest.raises(ValueError, match="longitudinal_continued"):
        CreepingGaitEnv(reward="continued")
