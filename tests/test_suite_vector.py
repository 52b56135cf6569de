"""The native vector env under Gymnasium's vector wrappers: both autoreset modes."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from gymnasium.wrappers import vector as vw

from creep_env.envs import CONTEXT_ENV_ID, ENV_ID, ENV_IDS, MUJOCO_ENV_ID

FORMULA_IDS = [i for i in ENV_IDS if i != MUJOCO_ENV_ID]


def _vec(env_id: str, n: int, mode: Any, **kw: Any) -> Any:
    return gym.make_vec(
        env_id, num_envs=n, vectorization_mode="vector_entry_point", autoreset_mode=mode, **kw
    )


@pytest.mark.parametrize("env_id", FORMULA_IDS)
def test_next_step_alternates_episodes_and_resets(env_id: str) -> None:
    venv = _vec(env_id, 8, AutoresetMode.NEXT_STEP)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, info = venv.reset(seed=0)
    same = _vec(env_id, 8, AutoresetMode.SAME_STEP)
    same.reset(seed=0)
    venv.action_space.seed(1)
    for _ in range(3):
        acts = venv.action_space.sample()
        obs2, r, term, trunc, info = venv.step(acts)
        assert term.all() and not trunc.any()
        np.testing.assert_array_equal(obs2, obs)  # the finished episodes' observations
        np.testing.assert_allclose(info["beta"], obs[:, 0], atol=1e-7)
        assert "final_info" not in info and info["_margin_longitudinal"].all()
        # the same actions in the default mode give the same rewards
        _, r_same, *_ = same.step(acts)
        np.testing.assert_array_equal(r, r_same)
        obs, r0, term0, trunc0, info0 = venv.step(venv.action_space.sample())  # the reset
        assert not term0.any() and not trunc0.any() and not r0.any()
        np.testing.assert_allclose(info0["beta"], obs[:, 0], atol=1e-7)
        assert venv.observation_space.contains(obs)


def test_next_step_reset_clears_a_pending_reset() -> None:
    venv = _vec(ENV_ID, 4, AutoresetMode.NEXT_STEP)
    venv.reset(seed=0)
    venv.step(venv.action_space.sample())
    venv.reset(seed=1)
    _, _, term, *_ = venv.step(venv.action_space.sample())
    assert term.all()


def test_next_step_contexts_match_same_step() -> None:
    """Seeded alike, both modes draw the same sequence of contexts."""
    a = _vec(CONTEXT_ENV_ID, 5, AutoresetMode.NEXT_STEP)
    b = _vec(CONTEXT_ENV_ID, 5, AutoresetMode.SAME_STEP)
    oa, _ = a.reset(seed=3)
    ob, _ = b.reset(seed=3)
    for _ in range(4):
        np.testing.assert_array_equal(oa, ob)
        act = a.action_space.sample()
        a.step(act)
        oa, *_ = a.step(act)
        ob, *_ = b.step(act)


@pytest.mark.parametrize("mode", ["NextStep", AutoresetMode.NEXT_STEP])
def test_gymnasium_observation_wrappers_compose_with_next_step(mode: Any) -> None:
    venv = _vec(CONTEXT_ENV_ID, 16, mode)
    venv = norm = vw.NormalizeObservation(venv)
    venv = vw.TransformObservation(venv, lambda o: np.clip(o, -5, 5), venv.observation_space)
    venv = vw.RecordEpisodeStatistics(venv)
    venv = vw.ClipAction(venv)
    venv = vw.NormalizeReward(venv, gamma=0.0)
    obs, _ = venv.reset(seed=0)
    episodes = 0
    for _ in range(20):
        obs, r, term, _, info = venv.step(venv.action_space.sample() * 3)
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(r))
        if term.any():
            assert info["episode"]["l"][info["_episode"]].tolist() == [1] * 16
            episodes += int(term.sum())
    assert episodes == 10 * 16
    # the statistics saw only contexts in [0.76, 0.98]
    assert 0.76 <= float(norm.obs_rms.mean[0]) <= 0.98


def test_same_step_refused_by_observation_wrappers_and_fine_for_episode_statistics() -> None:
    venv = _vec(ENV_ID, 4, AutoresetMode.SAME_STEP)
    with pytest.raises(ValueError, match="autoreset_mode"):
        vw.NormalizeObservation(venv)
    stats = vw.RecordEpisodeStatistics(_vec(ENV_ID, 4, AutoresetMode.SAME_STEP))
    stats.reset(seed=0)
    _, r, _, _, info = stats.step(stats.action_space.sample())
    np.testing.assert_allclose(info["episode"]["r"], r)
    assert info["episode"]["l"].tolist() == [1] * 4


def test_sync_vector_env_same_step_matches_native() -> None:
    """SyncVectorEnv of the single env with autoreset_mode=SAME_STEP: no reset steps,
    and the same rewards as the native env on the same (beta, action) pairs."""
    sync = gym.make_vec(
        ENV_ID, num_envs=4, vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": AutoresetMode.SAME_STEP},
    )  # fmt: skip
    native = _vec(ENV_ID, 4, AutoresetMode.SAME_STEP)
    sync.reset(seed=0)
    native.reset(seed=0)
    for _ in range(3):
        acts = native.action_space.sample()
        _, r1, t1, *_ = sync.step(acts)
        _, r2, t2, *_ = native.step(acts)
        assert t1.all() and t2.all()
        np.testing.assert_array_equal(r1, r2)


def test_bad_autoreset_mode_and_sb3_adapter() -> None:
    with pytest.raises(ValueError, match=r"choose AutoresetMode\.SAME_STEP"):
        _vec(ENV_ID, 2, AutoresetMode.DISABLED)
    with pytest.raises(ValueError, match=r"choose AutoresetMode\.SAME_STEP"):
        _vec(ENV_ID, 2, "sometimes")
    pytest.importorskip("stable_baselines3")
    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv
    from creep_env.envs.vector import CreepingGaitVectorEnv

    with pytest.raises(ValueError, match="SAME_STEP"):
        CreepingGaitSB3VecEnv(CreepingGaitVectorEnv(2, autoreset_mode=AutoresetMode.NEXT_STEP))
