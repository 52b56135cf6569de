"""Every registered id and native vector env survives ``pickle`` and ``cloudpickle`` at
any point of its life (fresh, after ``reset``, after ``step``; wrapped and unwrapped) and
then steps exactly as the original: same observations, rewards, ends and infos. The
vector envs' ``get_state`` / ``set_state`` put a copy on the same course."""

from __future__ import annotations

import math
import os
import pickle
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from creep_env.envs import MUJOCO_ENV_ID, WALK_ENV_ID

cloudpickle = pytest.importorskip("cloudpickle")

ALL_IDS = sorted(k for k in gym.registry if k.startswith("creep_env/"))
"""Every id this package registers (read from the registry, not from a list of ours)."""
FAST_IDS = [i for i in ALL_IDS if i != MUJOCO_ENV_ID]
VECTOR_IDS = [i for i in ALL_IDS if gym.spec(i).vector_entry_point is not None]
STAGES = ("fresh", "reset", "step")
PICKLERS: dict[str, Callable[[Any], bytes]] = {
    "pickle": pickle.dumps,
    "cloudpickle": cloudpickle.dumps,
}


def assert_same(a: Any, b: Any, where: str = "") -> None:
    """Equal values, recursively: arrays bit for bit (nan equal to nan), floats alike."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for k in a:
            assert_same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, list | tuple):
        assert type(a) is type(b) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray), where
        np.testing.assert_array_equal(a, b, err_msg=where)
        assert a.dtype == b.dtype, where
    elif isinstance(a, float) and math.isnan(a):
        assert isinstance(b, float) and math.isnan(b), where
    else:
        assert a == b and type(a) is type(b), where


def _drive(env: Any, rng: np.random.Generator, steps: int) -> list[Any]:
    """``steps`` steps of random actions (from ``rng``), resetting (unseeded, so from the
    env's own generator) whenever an episode ended; the transcript of what came back."""
    space = env.unwrapped.action_space if hasattr(env, "unwrapped") else env.action_space
    out: list[Any] = []
    for _ in range(steps):
        if getattr(env, "_needs_reset", False):
            out.append(("reset", env.reset()))
            env._needs_reset = False
        action = rng.uniform(space.low, space.high).astype(space.dtype)
        obs, reward, term, trunc, info = env.step(action)
        out.append((obs, reward, term, trunc, info))
        if np.any(term) or np.any(trunc):
            env._needs_reset = not isinstance(env, gym.vector.VectorEnv)
    return out


def _bring_to(env: Any, stage: str) -> None:
    """Age ``env`` to ``stage``: fresh (as made), after a seeded reset, after a step."""
    env._needs_reset = stage == "fresh"
    if stage != "fresh":
        env.reset(seed=3)
    if stage == "step":
        _drive(env, np.random.default_rng(9), 1)
    if stage == "fresh":  # a first reset, seeded, in both copies
        env.reset(seed=5)
        env._needs_reset = False


def _check_round_trip(make: Callable[[], Any], stage: str, dumps: Any, steps: int) -> None:
    for unwrap in (False, True):
        env = make()
        target = env.unwrapped if unwrap and hasattr(env, "unwrapped") else env
        if stage != "fresh":
            _bring_to(target, stage)
        copy = pickle.loads(dumps(target))
        if stage == "fresh":
            _bring_to(target, stage)
            _bring_to(copy, stage)
        expected = _drive(target, np.random.default_rng(7), steps)
        got = _drive(copy, np.random.default_rng(7), steps)
        assert_same(expected, got, f"{stage}, unwrapped={unwrap}")


@pytest.mark.parametrize("pickler", PICKLERS)
@pytest.mark.parametrize("stage", STAGES)
@pytest.mark.parametrize("env_id", FAST_IDS)
def test_env_round_trips_and_steps_alike(env_id: str, stage: str, pickler: str) -> None:
    steps = 12 if env_id == WALK_ENV_ID else 4  # the walk: across an episode's end
    kw = {"max_episode_steps": 5} if env_id == WALK_ENV_ID else {}
    _check_round_trip(lambda: gym.make(env_id, **kw), stage, PICKLERS[pickler], steps)


@pytest.mark.parametrize("render_mode", ["rgb_array", "ansi"])
def test_env_round_trips_after_render(render_mode: str) -> None:
    env = gym.make("creep_env/CreepingGait-v0", render_mode=render_mode)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    env.render()
    copy = pickle.loads(cloudpickle.dumps(env))
    assert_same(env.render(), copy.render())


@pytest.mark.physics
def test_mujoco_env_round_trips_after_a_step_and_a_render() -> None:
    pytest.importorskip("mujoco")
    from creep_env.physics.render import RenderError

    env = gym.make(MUJOCO_ENV_ID, render_mode="rgb_array", width=64, height=48)
    _bring_to(env, "step")
    try:
        env.render()  # the renderer (an OpenGL context) is left out of the pickle
    except RenderError as exc:
        if os.environ.get("CI"):
            raise  # CI installs libegl1 / libosmesa6: rendering must work there
        pytest.skip(f"no headless OpenGL backend here: {exc}")
    for dumps in PICKLERS.values():
        copy = pickle.loads(dumps(env))
        expected = _drive(env, np.random.default_rng(2), 1)
        assert_same(expected, _drive(copy, np.random.default_rng(2), 1))
        assert copy.render().shape == (48, 64, 3)


@pytest.mark.slow
@pytest.mark.physics
@pytest.mark.parametrize("stage", STAGES)
def test_mujoco_env_round_trips_at_every_stage(stage: str) -> None:
    pytest.importorskip("mujoco")
    for dumps in PICKLERS.values():
        _check_round_trip(lambda: gym.make(MUJOCO_ENV_ID), stage, dumps, 1)


def _make_vec(env_id: str, mode: AutoresetMode = AutoresetMode.SAME_STEP) -> Any:
    kw: dict[str, Any] = {"autoreset_mode": mode}
    return gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point", **kw)


@pytest.mark.parametrize("pickler", PICKLERS)
@pytest.mark.parametrize("stage", STAGES)
@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_env_round_trips_and_steps_alike(env_id: str, stage: str, pickler: str) -> None:
    steps = 20 if env_id == WALK_ENV_ID else 4
    _check_round_trip(lambda: _make_vec(env_id), stage, PICKLERS[pickler], steps)


@pytest.mark.parametrize("mode", [AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP])
@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_set_state_continues_exactly(env_id: str, mode: AutoresetMode) -> None:
    """A second env given ``get_state()`` of the first (after its reset and some steps,
    a NEXT_STEP reset pending included) steps exactly as the first, without private
    attributes; the state is a copy (stepping the first does not change it)."""
    steps = 20 if env_id == WALK_ENV_ID else 5
    env = _make_vec(env_id, mode)
    env.reset(seed=11)
    _drive(env, np.random.default_rng(1), 3)
    state = env.get_state()
    before = pickle.dumps(state)
    other = _make_vec(env_id, mode)
    other.reset(seed=99)  # another course, then put on the first one's
    other.set_state(state)
    expected = _drive(env, np.random.default_rng(4), steps)
    assert pickle.dumps(state) == before
    assert_same(expected, _drive(other, np.random.default_rng(4), steps))
    # and it keeps doing so after an unseeded reset (the generator was restored)
    assert_same(env.reset(), other.reset())


def test_gait_vector_state_before_reset_and_bad_shape() -> None:
    env = _make_vec("creep_env/CreepingGaitContext-v0")
    state = env.get_state()
    assert state["beta"] is None
    with pytest.raises(RuntimeError, match="reset"):
        other = _make_vec("creep_env/CreepingGaitContext-v0")
        other.set_state(state)
        other.step(other.action_space.sample())
    env.reset(seed=0)
    bad = {**env.get_state(), "beta": np.zeros(5)}
    with pytest.raises(ValueError, match="shape"):
        env.set_state(bad)
