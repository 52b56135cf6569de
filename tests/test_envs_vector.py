"""Native vector environment and the Stable-Baselines3 adapter."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from creep_env import GaitFormula, interference, min_longitudinal_margin
from creep_env.envs import ENV_ID
from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.paper import eq38_gait


def make_vec(num_envs: int, **kwargs: Any) -> CreepingGaitVectorEnv:
    env = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    assert isinstance(env, CreepingGaitVectorEnv)
    return env


def _actions(venv: CreepingGaitVectorEnv, rng: np.random.Generator) -> np.ndarray:
    """Uniform actions, a third of them near the singular optimum, some outside the box."""
    n = venv.num_envs
    acts = rng.uniform(-1.3, 1.3, (n, venv.encoding.dim)).astype(np.float32)
    if venv.task.n_legs == 4:
        base = venv.encoding.encode(eq38_gait(0.9))
        noise = rng.normal(0, 2e-7, (len(acts[::3]), venv.encoding.dim))
        acts[::3] = base + noise.astype(np.float32)
    return acts


def test_make_vec_builds_native_vector_env() -> None:
    venv = make_vec(8)
    assert venv.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    assert venv.observation_space.shape == (8, 1)
    assert venv.action_space.shape == (8, 11)
    assert venv.single_action_space == CreepingGaitEnv().action_space


@pytest.mark.parametrize(
    "kwargs",
    [
        {"encoding": "ordered", "beta_range": (0.75, 1.0)},
        {"encoding": "raw", "beta_range": (0.75, 1.0)},
        {"encoding": "raw", "beta_range": (0.4, 1.0)},
    ],
    ids=str,
)
def test_vector_rewards_equal_exact_margin_of_each_gait(kwargs: dict[str, Any]) -> None:
    venv = make_vec(1024, full_info=True, **kwargs)
    rng = np.random.default_rng(0)
    lo, hi = kwargs["beta_range"]
    grid = np.linspace(lo, hi, 14)[:-1]  # few distinct betas (few LPs); beta = 1 is refused
    for _ in range(2):
        venv.reset(seed=0, options={"beta": rng.choice(grid, 1024)})
        _, reward, terminated, truncated, info = venv.step(_actions(venv, rng))
        assert terminated.all() and not truncated.any()
        final = info["final_info"]
        for k, single_info in enumerate(final["infos"]):
            gait = GaitFormula.from_dict(single_info["gait"])
            exact = max(min_longitudinal_margin(gait), -1.0)
            assert reward[k] == pytest.approx(exact, abs=1e-12)
            assert not interference(gait).interferes
        assert np.array_equal(final["floored"], ~(final["margin_longitudinal"] >= -1.0))
        assert info["final_obs"][:, 0].tolist() == np.float32(final["beta"]).tolist()


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
@pytest.mark.parametrize("reward_kind", ["longitudinal", "static"])
def test_vector_equals_single_on_same_actions(encoding: str, reward_kind: str) -> None:
    kwargs: dict[str, Any] = {
        "encoding": encoding,
        "beta_range": (0.76, 0.99),
        "reward": reward_kind,
        "stride_length": 0.3,
    }
    venv = make_vec(200, **kwargs)
    env = gym.make(ENV_ID, **kwargs)
    rng = np.random.default_rng(1)
    obs, info = venv.reset(seed=3)
    for _ in range(2):
        acts = _actions(venv, rng)
        betas = info["beta"]
        obs_next, rewards, *_, info = venv.step(acts)
        for k in range(venv.num_envs):
            o, _ = env.reset(options={"beta": float(betas[k])})
            assert o[0] == obs[k, 0]
            _, r, *_, i = env.step(acts[k])
            assert rewards[k] == pytest.approx(float(r), abs=1e-12)
            if reward_kind == "longitudinal":
                assert info["final_info"]["regret"][k] == pytest.approx(i["regret"], abs=1e-12)
        obs = obs_next


@pytest.mark.parametrize(
    "kwargs",
    [{}, {"beta_range": (0.76, 0.99)}, {"beta": 0.9999995}, {"n_legs": 6, "beta": 0.9}],
    ids=str,
)
def test_vector_default_path_equals_single_env_bitwise(kwargs: dict[str, Any]) -> None:
    """The ordered encoding's batched path (``engine.ordered_rows``) gives the single
    env's rewards, sequences and flags bit for bit, at any beta."""
    venv = make_vec(300, full_info=False, **kwargs)
    assert venv._ordered
    env = gym.make(ENV_ID, full_info=False, **kwargs)
    rng = np.random.default_rng(2)
    _, info = venv.reset(seed=1)
    for _ in range(2):
        acts = _actions(venv, rng)
        if venv.task.n_legs == 4:
            acts[1::3, 3:7] = -1.0  # equal gaps
            acts[2::5, :3] = 0.0  # tied keys
        betas = info["beta"]
        _, rewards, *_, info = venv.step(acts)
        final = info["final_info"]
        for k in range(venv.num_envs):
            env.reset(options={"beta": float(betas[k])})
            _, r, *_, i = env.step(acts[k])
            assert rewards[k] == r
            legs = "".join(str(x) for x in final["sequence_legs"][k])
            assert i["sequence"] == legs and final["floored"][k] == i["floored"]
            if i["regret"] is not None:
                assert final["regret"][k] == pytest.approx(i["regret"], abs=1e-12)


def test_vector_step_results_safe_to_keep() -> None:
    """Arrays returned by one step are not overwritten by the next (work buffers are
    internal)."""
    venv = make_vec(32, full_info=False)
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    first = venv.step(_actions(venv, rng))
    saved = [first[0].copy(), first[1].copy(), first[4]["final_info"]["sequence_legs"].copy()]
    saved.append(first[4]["final_info"]["margin_longitudinal"].copy())
    venv.step(_actions(venv, rng))
    got = [first[0], first[1], first[4]["final_info"]["sequence_legs"]]
    got.append(first[4]["final_info"]["margin_longitudinal"])
    for a, b in zip(saved, got, strict=True):
        assert np.array_equal(a, b)


def test_vector_seeding_and_contexts() -> None:
    a, b = make_vec(64, beta_range=(0.8, 0.95)), make_vec(64, beta_range=(0.8, 0.95))
    oa, _ = a.reset(seed=7)
    ob, _ = b.reset(seed=7)
    assert np.array_equal(oa, ob)
    assert len(np.unique(oa)) == 64
    acts = np.zeros((64, 11), dtype=np.float32)
    sa, sb = a.step(acts), b.step(acts)
    assert np.array_equal(sa[0], sb[0]) and np.array_equal(sa[1], sb[1])
    assert not np.array_equal(sa[0], oa)  # the next episodes' contexts
    oc, _ = make_vec(64, beta_range=(0.8, 0.95)).reset(seed=8)
    assert not np.array_equal(oa, oc)


def test_vector_arrays_do_not_share_memory() -> None:
    venv = make_vec(16, beta_range=(0.8, 0.95))
    obs, info = venv.reset(seed=0)
    assert venv._beta is not None
    assert not np.shares_memory(obs, venv._beta) and not np.shares_memory(info["beta"], venv._beta)
    obs2, rew, term, trunc, info2 = venv.step(np.zeros((16, 11), dtype=np.float32))
    for arr in (obs2, rew, term, trunc, info2["beta"], info2["final_obs"]):
        assert not np.shares_memory(arr, venv._beta)
    saved = venv._beta.copy()
    obs2[:] = 0.0
    info2["beta"][:] = 0.0
    assert np.array_equal(venv._beta, saved)


def test_vector_errors() -> None:
    with pytest.raises(ValueError, match="num_envs"):
        CreepingGaitVectorEnv(0)
    with pytest.raises(ValueError, match="empty or inverted"):
        make_vec(4, beta_range=(0.9, 0.8))
    venv = make_vec(4)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step(np.zeros((4, 11), dtype=np.float32))
    venv.reset(seed=0)
    bad = np.zeros((4, 11), dtype=np.float32)
    bad[2, 5] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        venv.step(bad)


# ------------------------------------------------------------------------ SB3
def test_sb3_adapter_matches_native_vector_env() -> None:
    pytest.importorskip("stable_baselines3")
    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv

    kwargs: dict[str, Any] = {"beta_range": (0.76, 0.99), "encoding": "raw"}
    sb3 = CreepingGaitSB3VecEnv(num_envs=32, **kwargs)
    native = make_vec(32, **kwargs)
    sb3.seed(5)
    obs_s = sb3.reset()
    obs_n, _ = native.reset(seed=5)
    assert np.array_equal(obs_s, obs_n)
    rng = np.random.default_rng(0)
    for _ in range(3):
        acts = _actions(native, rng)
        o_s, r_s, dones, infos = sb3.step(acts)
        o_n, r_n, *_, info_n = native.step(acts)
        assert np.array_equal(o_s, o_n)
        assert np.array_equal(r_s, r_n.astype(np.float32))
        assert dones.all() and len(infos) == 32
        for k, i in enumerate(infos):
            assert np.array_equal(i["terminal_observation"], info_n["final_obs"][k])
            assert i["TimeLimit.truncated"] is False
            assert i["sequence"] in {"1423", "1342", "1243", "1432", "1324", "1234"}
    sb3.seed(5)
    assert np.array_equal(sb3.reset(), obs_s)  # seeding reproduces the contexts
    assert sb3.get_attr("num_envs") == [32] * 32
    assert sb3.env_is_wrapped(gym.Wrapper) == [False] * 32


def test_sb3_adapter_full_info() -> None:
    pytest.importorskip("stable_baselines3")
    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv

    sb3 = CreepingGaitSB3VecEnv(num_envs=4, full_info=True)
    sb3.reset()
    _, rewards, _, infos = sb3.step(np.zeros((4, 11), dtype=np.float32))
    for r, info in zip(rewards, infos, strict=True):
        gait = GaitFormula.from_dict(info["gait"])
        assert r == np.float32(min_longitudinal_margin(gait))
        assert info["sequence"] == info["gait_name"] == "1234"  # tied keys: leg order
        assert info["margin_static"] is not None


@pytest.mark.train
def test_ppo_smoke_on_sb3_adapter() -> None:
    sb3 = pytest.importorskip("stable_baselines3")
    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv

    venv = CreepingGaitSB3VecEnv(num_envs=16, beta_range=(0.8, 0.95))
    model = sb3.PPO("MlpPolicy", venv, n_steps=16, batch_size=64, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=512)
    assert model.num_timesteps >= 512
    obs = venv.reset()
    action, _ = model.predict(obs, deterministic=True)
    _, rewards, dones, infos = venv.step(action)
    assert dones.all() and np.isfinite(rewards).all()
    assert all(-1.0 <= r <= i["optimum"] + 1e-9 for r, i in zip(rewards, infos, strict=True))
