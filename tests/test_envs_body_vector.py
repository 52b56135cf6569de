"""The body vector env equals the single body env row by row (rewards to 1e-9, the same
sequences and interference flags), over random bodies, duty factors and actions."""

from __future__ import annotations

import numpy as np
import pytest

from creep_env.envs.body import Body, CreepingGaitBodyEnv
from creep_env.envs.body_vector import CreepingGaitBodyVectorEnv
from creep_env.gait import sequence_string

N = 512


def _actions(rng: np.random.Generator, venv: CreepingGaitBodyVectorEnv) -> np.ndarray:
    """Uniform actions, a quarter past the box (clipping) and a quarter at its corners."""
    space = venv.single_action_space
    dim = space.shape[0]
    acts = rng.uniform(-1.0, 1.0, (N, dim)) * np.where(space.high > 1, 999.0, 1.0)
    acts[: N // 4] *= 1.5
    acts[N // 4 : N // 2] = np.sign(acts[N // 4 : N // 2])
    return acts.astype(np.float32)


@pytest.mark.parametrize("n_legs", [4, 6])
@pytest.mark.parametrize("keys", ["clip", "free"])
@pytest.mark.parametrize("split", ["train", "heldout"])
def test_vector_equals_single(n_legs: int, keys: str, split: str) -> None:
    venv = CreepingGaitBodyVectorEnv(N, n_legs=n_legs, split=split, key_actions=keys)
    env = CreepingGaitBodyEnv(n_legs=n_legs, split=split, key_actions=keys)
    env.reset(seed=0)
    rng = np.random.default_rng(n_legs)
    obs, info = venv.reset(seed=1)
    acts = _actions(rng, venv)
    reward, final = venv.evaluate(acts)
    assert final["interference"].any() or n_legs == 4
    for k in range(N):
        body = Body(info["hip_spacing"][k], info["reach"][k], info["half_width"][k])
        o, _ = env.reset(options={"beta": float(info["beta"][k]), "body": body.to_dict()})
        assert np.array_equal(o, obs[k])
        _, r, _, _, single = env.step(acts[k])
        assert reward[k] == pytest.approx(r, abs=1e-9)
        assert single["interference"] == bool(final["interference"][k])
        assert single["sequence"] == sequence_string(final["sequence_legs"][k].tolist())
        assert np.allclose(single["gait"]["gamma"], final["gamma"][k], atol=1e-12)


def test_step_draws_new_bodies_and_reports_the_finished_ones() -> None:
    venv = CreepingGaitBodyVectorEnv(64, n_legs=6)
    obs, info = venv.reset(seed=3)
    acts = np.zeros((64, 17), dtype=np.float32)
    obs2, _, term, trunc, info2 = venv.step(acts)
    assert term.all() and not trunc.any()
    assert np.array_equal(info2["final_obs"], obs)
    assert np.array_equal(info2["final_info"]["hip_spacing"], info["hip_spacing"])
    assert not np.array_equal(obs2, obs)
    assert not info2["heldout"].any()


def test_bad_arguments_say_what_is_wrong() -> None:
    with pytest.raises(ValueError, match="no setting 'reward'"):
        CreepingGaitBodyVectorEnv(4, reward="static")
    with pytest.raises(ValueError, match="shape"):
        venv = CreepingGaitBodyVectorEnv(4)
        venv.reset(seed=0)
        venv.step(np.zeros((3, 11), dtype=np.float32))


def test_sb3_adapter_steps_and_reports_the_body() -> None:
    pytest.importorskip("stable_baselines3")
    from creep_env.envs.body_sb3 import CreepingGaitBodySB3VecEnv

    venv = CreepingGaitBodySB3VecEnv(num_envs=8, n_legs=6, key_actions="free")
    venv.seed(4)
    obs = venv.reset()
    assert obs.shape == (8, 4)
    venv.step_async(np.zeros((8, 17), dtype=np.float32))
    obs2, rewards, dones, infos = venv.step_wait()
    assert dones.all() and rewards.dtype == np.float32 and obs2.shape == (8, 4)
    assert np.allclose(infos[0]["terminal_observation"], obs[0])
    assert {"hip_spacing", "reach", "half_width", "sequence", "interference"} <= set(infos[0])
