"""The raw encoding's ``phase_actions="wrap"``: phases read modulo the cycle."""

from __future__ import annotations

import numpy as np
import pytest
from action_samples import single_and_vector_rewards

from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.encodings import PHASE_WRAP_BOUND, make_encoding


def test_wrapped_phases_decode_like_their_value_in_the_box() -> None:
    clip = make_encoding("raw", 4)
    wrap = make_encoding("raw", 4, phase_actions="wrap")
    assert wrap.action_space.low[:3].tolist() == [-PHASE_WRAP_BOUND] * 3
    assert wrap.action_space.high[3:].tolist() == [1.0] * 4
    rng = np.random.default_rng(0)
    inside = rng.uniform(-1, 1, (500, 7))
    shifted = inside.copy()
    shifted[:, :3] += 2.0 * rng.integers(-5, 6, (500, 3))  # whole periods
    shifted[:, 3:] *= 1.0 + rng.uniform(0, 2, (500, 4)) * (np.abs(shifted[:, 3:]) > 0.9)
    for a, s in zip(inside, shifted, strict=True):
        g0, g1 = clip.decode(a, 0.9), wrap.decode(s, 0.9)
        np.testing.assert_allclose(g1.phi, g0.phi, atol=1e-12)
        np.testing.assert_allclose(g1.gamma, clip.decode(s.clip(-1, 1), 0.9).gamma)
    b0 = clip.decode_batch(inside, 0.9)
    b1 = wrap.decode_batch(shifted, 0.9)
    np.testing.assert_allclose(b1[3], b0[3], atol=1e-12)
    # past the edge: the clipped encoding puts the leg at phase 0, the wrapped one further on
    a = np.array([1.2, 0.0, 0.0, 0, 0, 0, 0])
    assert clip.decode(a, 0.9).phi[1] == 0.0
    assert wrap.decode(a, 0.9).phi[1] == pytest.approx(0.1)


def test_env_single_and_vector_agree_with_wrapped_phases() -> None:
    rng = np.random.default_rng(1)
    acts = rng.normal(0, 3, (64, 7)).astype(np.float32)
    vr, rs = single_and_vector_rewards(acts, beta=0.85, encoding="raw", phase_actions="wrap")
    np.testing.assert_allclose(vr, rs, atol=1e-12)


def test_bad_phase_actions() -> None:
    with pytest.raises(ValueError, match="phase_actions"):
        CreepingGaitEnv(encoding="raw", phase_actions="fold")
    with pytest.raises(ValueError, match="raw encoding"):
        CreepingGaitEnv(encoding="ordered", phase_actions="wrap")
    env = CreepingGaitEnv(encoding="raw", phase_actions="wrap")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.array([np.nan] * 7, dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(6, dtype=np.float32))
