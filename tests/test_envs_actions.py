"""Every registered id and native vector env takes actions of numbers only (issue 24): a
string, object or complex action is refused with one ``ValueError`` naming the problem,
before any work; lists of numbers and integer arrays still work."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest

from creep_env.envs import MUJOCO_ENV_ID

IDS = sorted(k for k in gym.registry if k.startswith("creep_env/"))
VECTOR_IDS = [i for i in IDS if gym.spec(i).vector_entry_point is not None]


def _bad(shape: tuple[int, ...]) -> list[Any]:
    return [
        np.full(shape, "0.1"),
        np.zeros(shape, dtype=object),
        np.zeros(shape, dtype=complex),
        np.full(shape, b"0"),
        np.zeros(shape, dtype="datetime64[s]"),
    ]


@pytest.mark.parametrize("env_id", IDS)
def test_single_env_refuses_actions_that_are_not_numbers(env_id: str) -> None:
    if env_id == MUJOCO_ENV_ID:
        pytest.importorskip("mujoco")
    env = gym.make(env_id).unwrapped
    dim = env.action_space.shape[0]
    for bad in [*_bad((dim,)), ["0.1"] * dim, [0.1] * (dim - 1) + ["x"], [None] * dim]:
        env.reset(seed=0)
        with pytest.raises(ValueError, match="must be numbers"):
            env.step(bad)
    if env_id != MUJOCO_ENV_ID:  # numbers in other forms still step (MuJoCo: slow)
        for ok in ([0.1] * dim, [0] * dim, np.zeros(dim, dtype=np.int64)):
            env.reset(seed=0)
            env.step(ok)


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_env_refuses_actions_that_are_not_numbers(env_id: str) -> None:
    env = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    env.reset(seed=0)
    shape = env.action_space.shape
    for bad in _bad(shape):
        with pytest.raises(ValueError, match="must be numbers"):
            env.step(bad)
    env.step(np.zeros(shape, dtype=np.int64))
    env.step(np.zeros(shape).tolist())
