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


def _compare_next_step(seed: int, steps: int, n_envs: int = 8, **kw: object) -> int:
    """NEXT_STEP against N single envs: a row that ended returns its last observation and
    results in the info, and the next step shows its new episode (its action ignored)."""
    vec = CreepingGaitWalkVectorEnv(n_envs, autoreset_mode="NextStep", beta=0.9, **kw)
    assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    singles = [CreepingGaitWalkEnv(beta=0.9, **kw) for _ in range(n_envs)]
    obs, _ = vec.reset(seed=seed)
    for k, env in enumerate(singles):
        env.reset(options={"positions": vec.p[k].tolist()})
    rng = np.random.default_rng(seed)
    ended = np.zeros(n_envs, dtype=np.bool_)
    ends = 0
    for _ in range(steps):
        acts = rng.uniform(-1.1, 1.1, (n_envs, 2)).astype(np.float32)
        obs, rew, term, trunc, info = vec.step(acts)
        assert not trunc.any() and "final_info" not in info and "final_obs" not in info
        for k, env in enumerate(singles):
            if ended[k]:  # the reset step of this row
                o, _ = env.reset(options={"positions": vec.p[k].tolist()})
                assert rew[k] == 0.0 and not term[k]
            else:
                o, r, d, _, inf = env.step(acts[k])
                assert r == rew[k] and d == term[k]
                if d:
                    ends += 1
                    assert info["_margin"][k] and info["fell"][k] == inf["fell"]
                    assert info["leg"][k] == 0 and info["time"][k] == inf["time"]
                    assert inf["fell"] or info["margin"][k] == inf["margin"]
                else:
                    assert info["leg"][k] == inf["leg"]
            assert np.array_equal(o, obs[k]), k
        ended = term.copy()
    return ends


def test_next_step_equals_single_envs() -> None:
    assert _compare_next_step(3, 300, warmup=1.0, window=2.0) > 10
    assert _compare_next_step(4, 200, start="center", warmup=1.0, window=2.0) > 5


def test_next_step_one_env_walks_the_same_episodes_as_same_step() -> None:
    """One row, seeded alike, the same actions on the steps that act: the same rewards,
    ends and new postures in both modes (the reset step only shows the new episode)."""
    kw = {"beta": 0.85, "warmup": 1.0, "window": 2.0}
    same = CreepingGaitWalkVectorEnv(1, **kw)
    nxt = CreepingGaitWalkVectorEnv(1, autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP, **kw)
    same.reset(seed=8)
    nxt.reset(seed=8)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(150):
        acts = rng.uniform(-1, 1, (1, 2)).astype(np.float32)
        o_s, r_s, d_s, _, i_s = same.step(acts)
        o_n, r_n, d_n, _, i_n = nxt.step(acts)
        assert r_s[0] == r_n[0] and d_s[0] == d_n[0]
        if d_n[0]:
            ends += 1
            assert np.array_equal(o_n, i_s["final_obs"])
            np.testing.assert_array_equal(i_n["margin"], i_s["final_info"]["margin"])
            o_n, r0, d0, _, _ = nxt.step(np.full((1, 2), np.nan, np.float32))  # ignored
            assert r0[0] == 0.0 and not d0[0]
        assert np.array_equal(o_s, o_n)
    assert ends > 5


def test_vector_wrappers_on_next_step() -> None:
    """Gymnasium's vector wrappers that keep statistics of the 28-dim observation need
    NEXT_STEP; they run on it and count episodes as the env ends them."""
    from gymnasium.wrappers import vector as vw

    env = gym.make_vec(
        WALK_ENV_ID,
        num_envs=4,
        vectorization_mode="vector_entry_point",
        autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP,
        warmup=1.0,
        window=2.0,
    )
    with pytest.raises(ValueError, match="NEXT_STEP"):  # the default SAME_STEP is refused
        vw.NormalizeObservation(
            gym.make_vec(WALK_ENV_ID, num_envs=2, vectorization_mode="vector_entry_point")
        )
    stats = vw.RecordEpisodeStatistics(vw.NormalizeReward(vw.NormalizeObservation(env)))
    obs, _ = stats.reset(seed=0)
    assert obs.shape == (4, 28)
    stats.action_space.seed(0)
    episodes = 0
    for _ in range(200):
        obs, rew, term, trunc, _ = stats.step(stats.action_space.sample())
        assert obs.shape == (4, 28) and np.isfinite(obs).all() and np.isfinite(rew).all()
        assert not trunc.any()
        episodes += int(term.sum())
    assert episodes > 5 and len(stats.return_queue) == min(episodes, 100)
    assert abs(float(np.mean(obs))) < 5.0  # normalised


def test_vector_actions_must_be_numbers() -> None:
    env = CreepingGaitWalkVectorEnv(2)
    env.reset(seed=0)
    for bad in (np.array([["0.1", "0.2"], ["0.3", "0.4"]]), np.zeros((2, 2), dtype=object)):
        with pytest.raises(ValueError, match="numbers"):
            env.step(bad)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(4, np.float32))
    with pytest.raises(ValueError, match="autoreset_mode"):
        CreepingGaitWalkVectorEnv(2, autoreset_mode="Disabled")
