"""The native vector walking env equals N single ones, bit for bit."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import creep_env  # noqa: F401
from creep_env.envs import WALK_ENV_ID
from creep_env.envs.walk import CreepingGaitWalkEnv
from creep_env.envs.walk_vector import CreepingGaitWalkVectorEnv


def _compare(beta: float, seed: int, steps: int, n_envs: int = 32, std: float = 0.4, **kw) -> int:
    vec = CreepingGaitWalkVectorEnv(n_envs, beta=beta, **kw)
    singles = [CreepingGaitWalkEnv(beta=beta, **kw) for _ in range(n_envs)]
    obs, _ = vec.reset(seed=seed)
    for k, env in enumerate(singles):
        o, _ = env.reset(options={"positions": vec.p[k].tolist()})
        assert np.array_equal(o, obs[k])
    rng = np.random.default_rng(seed)
    ends = 0
    mean = rng.uniform(-1, 1, (n_envs, 2))
    for _ in range(steps):
        acts = np.clip(mean + std * rng.normal(size=(n_envs, 2)), -1.2, 1.2).astype(np.float32)
        obs, rew, term, trunc, info = vec.step(acts)
        assert not trunc.any()
        for k, env in enumerate(singles):
            o, r, d, tr, inf = env.step(acts[k])
            assert r == rew[k] and d == term[k] and not tr, (k, r, rew[k], d, term[k])
            if d:
                ends += 1
                assert np.array_equal(o, info["final_obs"][k])
                assert inf["fell"] == info["final_info"]["fell"][k]
                if inf["fell"]:
                    assert np.isnan(info["final_info"]["margin"][k])
                else:
                    assert inf["margin"] == info["final_info"]["margin"][k]
                o, _ = env.reset(options={"positions": vec.p[k].tolist()})
            assert np.array_equal(o, obs[k]), k
            assert inf["leg"] == info["leg"][k] or d
    return ends


@pytest.mark.parametrize(("beta", "seed"), [(0.85, 0), (0.9, 1), (0.95, 2), (0.8, 3)])
def test_vector_equals_single(beta: float, seed: int) -> None:
    assert _compare(beta, seed, 400, warmup=1.0, window=3.0) > 20


def test_vector_equals_single_near_the_optimum() -> None:
    # corner actions (full strokes) with small noise: singular events, long episodes
    assert _compare(0.9, 5, 300, std=0.02, warmup=2.0, window=3.0) > 5


def test_make_vec_and_errors() -> None:
    v = gym.make_vec(WALK_ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", beta=0.85)
    assert isinstance(v.unwrapped, CreepingGaitWalkVectorEnv)
    obs, info = v.reset(seed=0)
    assert obs.shape == (3, 28) and list(info["leg"]) == [1, 1, 1]
    with pytest.raises(ValueError, match="num_envs"):
        CreepingGaitWalkVectorEnv(0)
    with pytest.raises(ValueError, match="render"):
        CreepingGaitWalkVectorEnv(2, render_mode="rgb_array")
    with pytest.raises(ValueError, match="finite"):
        v.step(np.full((3, 2), np.nan, np.float32))
    with pytest.raises(RuntimeError, match="reset"):
        CreepingGaitWalkVectorEnv(2).step(np.zeros((2, 2), np.float32))


def test_vector_equals_single_hexapod() -> None:
    assert _compare(0.9, 7, 200, n_envs=16, n_legs=6, warmup=1.0, window=2.0) > 5


def test_vector_equals_single_centre_starts() -> None:
    # autoreset to the centre posture (no random numbers) inside the compiled step
    assert _compare(0.9, 4, 200, start="center", std=0.5, warmup=1.0, window=2.0) > 5
