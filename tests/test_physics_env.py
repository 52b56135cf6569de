"""``creep_env/CreepingGaitMujoco-v0``: spaces, reward from physics, check_env."""

from __future__ import annotations

import importlib.util

import gymnasium as gym
import numpy as np
import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from gymnasium.utils.env_checker import check_env

import creep_env.envs
from creep_env.envs.encodings import make_encoding
from creep_env.envs.mujoco import PHYSICAL_REWARDS, CreepingGaitMujocoEnv
from creep_env.geometry import LegGeometry
from creep_env.margins import min_static_margin
from creep_env.physics.walk import walk
from creep_env.spec import REWARD_KINDS

pytestmark = pytest.mark.physics

ENV_ID = creep_env.envs.MUJOCO_ENV_ID
# ordered encoding: keys (leg 2, 3, 4), gap weights, placements
CRAWL_EQ78 = np.array([0, 1, -1, 0, -1, 0, -1, -1, -1, 1, 1], dtype=np.float32)
SEQ_1324 = np.array([0, -1, 1, -1, -1, -1, -1, 0, 0, 0, 0], dtype=np.float32)


def test_passes_gymnasium_check_env() -> None:
    creep_env.envs.register_envs()
    env = gym.make(ENV_ID, cycles=0.5)
    try:
        check_env(env.unwrapped)
    finally:
        env.close()


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
def test_action_space_is_the_kinematic_envs(encoding: str) -> None:
    env = CreepingGaitMujocoEnv(encoding=encoding)
    kinematic = gym.make("creep_env/CreepingGait-v0", encoding=encoding)
    expected = make_encoding(encoding, 4, LegGeometry.default(4)).action_space
    assert env.action_space == expected == kinematic.action_space
    assert env.observation_space == kinematic.observation_space
    kinematic.close()
    env.close()


def test_crawl_scores_its_measured_margin() -> None:
    env = CreepingGaitMujocoEnv(cycles=1.0)
    env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(CRAWL_EQ78)
    assert terminated and not truncated
    assert info["sequence"] == "1423" and not info["tipped"]
    assert info["gait"]["gamma"] == pytest.approx([0.9, 0.9, 0.0, 0.0])
    assert info["kinematic_margin_longitudinal"] == pytest.approx(0.15)
    # the reward is the physics rollout's, not the formula's
    assert env.last_walk is not None
    assert reward == env.last_walk.min_margin_longitudinal == info["margin_longitudinal"]
    assert 0.15 <= float(reward) < 0.16
    env.close()


def test_tipping_gait_scores_no_more_than_its_kinematic_margin() -> None:
    env = CreepingGaitMujocoEnv(cycles=1.0)
    env.reset(seed=0)
    _, reward, _, _, info = env.step(SEQ_1324)
    assert info["sequence"] == "1324"
    assert info["tipped"] is True and info["stable"] is False
    kin = info["kinematic_margin_longitudinal"]
    assert kin < 0.0
    # the fall is not spared the rest of its cycle: the formula scores it
    assert float(reward) == pytest.approx(max(kin, -1.0))
    env.close()


@pytest.mark.parametrize("beta", [0.76, 0.95, 0.99])
def test_the_crawl_is_never_floored(beta: float) -> None:
    from creep_env.paper import eq78_gait

    env = CreepingGaitMujocoEnv(cycles=1.0, period_s=2.0)
    env.reset(options={"beta": beta})
    reward, info = env.score(eq78_gait(beta))
    assert info["stable"] and not info["floored"]
    assert abs(reward - (beta - 0.75)) <= 0.01  # Eq. 78: beta - 3/4
    env.close()


def test_reward_matches_a_direct_rollout_of_the_decoded_gait() -> None:
    env = CreepingGaitMujocoEnv(cycles=0.5, reward="static")
    env.reset(options={"beta": 0.85})
    action = np.linspace(-0.8, 0.8, 11).astype(np.float32)
    _, reward, _, _, info = env.step(action)
    gait = env.encoding.decode(action, 0.85)
    direct = walk(gait, 0.5)
    if direct.stable:
        expected = max(direct.min_margin_static, -1.0)
    else:
        expected = max(min(min_static_margin(gait), 0.0), -1.0)
    assert float(reward) == pytest.approx(expected)
    assert info["tipped"] == direct.tipped
    env.close()


def test_docstring_tables_match_the_spaces() -> None:
    doc = CreepingGaitMujocoEnv.__doc__ or ""
    sections = ["Description", "Action Space", "Observation Space", "Rewards", "Starting State"]
    sections += ["Episode End", "Info", "Arguments", "Version History"]
    positions = [doc.index(f"## {name}") for name in sections]
    assert positions == sorted(positions)
    env = CreepingGaitMujocoEnv()
    assert env.observation_space.shape == (1,)
    assert "| 0     | duty factor beta     | 0   | 1   |" in doc
    assert (
        float(env.observation_space.low[0]) == 0.0 and float(env.observation_space.high[0]) == 1.0
    )
    env.close()


def test_arguments_table_is_the_signature_and_the_spec() -> None:
    import dataclasses
    import inspect

    from creep_env.envs.mujoco import SPEC_EXCLUDED
    from creep_env.spec import TaskSpec

    doc = CreepingGaitMujocoEnv.__doc__ or ""
    table = doc[doc.index("## Arguments") : doc.index("## Version History")]
    rows = [line.split("|")[1:4] for line in table.splitlines() if line.strip().startswith("| ")]
    documented = {name.strip(): default.strip() for name, _, default in rows[2:]}
    params = inspect.signature(CreepingGaitMujocoEnv.__init__).parameters
    fields = dataclasses.fields(TaskSpec)
    actual = {f.name: f.default for f in fields if f.name not in SPEC_EXCLUDED}
    actual.update({k: p.default for k, p in params.items() if k not in ("self", "settings")})
    assert set(documented) == set(actual)
    for name, default in actual.items():
        shown = f'"{default}"' if isinstance(default, str) else repr(default)
        assert documented[name] == shown, name


def test_bad_arguments_raise() -> None:
    with pytest.raises(ValueError, match="cycles"):
        CreepingGaitMujocoEnv(cycles=0)
    with pytest.raises(ValueError, match="render_mode"):
        CreepingGaitMujocoEnv(render_mode="human")


def test_step_needs_a_reset_before_and_after_the_one_step() -> None:
    env = CreepingGaitMujocoEnv(cycles=0.25)
    with pytest.raises(gym.error.ResetNeeded, match="reset"):
        env.step(CRAWL_EQ78)
    env.reset(options={"beta": 0.9})
    env.step(CRAWL_EQ78)
    with pytest.raises(gym.error.ResetNeeded, match="episode has ended"):
        env.step(CRAWL_EQ78)
    env.close()


def test_continued_reward_refused() -> None:
    # the continued margin (creep_env.continuation) is defined from the gait formula,
    # not measured: the MuJoCo env must refuse it rather than score it as longitudinal
    with pytest.raises(ValueError, match=r"longitudinal_continued.*not measured"):
        CreepingGaitMujocoEnv(reward="longitudinal_continued")
    assert set(PHYSICAL_REWARDS) < set(REWARD_KINDS)


@pytest.mark.slow
@pytest.mark.parametrize("beta", [0.8, 0.98])
def test_physics_ranks_stable_gaits_like_the_formula(beta: float) -> None:
    # random actions with a positive kinematic margin (the unstable ones score their
    # kinematic margin by construction); results/physics/reward_rank.py runs 30 per beta
    from scipy.stats import spearmanr

    phys = CreepingGaitMujocoEnv(period_s=2.0)
    kine = gym.make("creep_env/CreepingGait-v0").unwrapped
    rng = np.random.default_rng(3)
    ph: list[float] = []
    ki: list[float] = []
    while len(ph) < 10:
        action = rng.uniform(-1.0, 1.0, phys.action_space.shape).astype(np.float32)
        kine.reset(options={"beta": beta})
        rk = float(kine.step(action)[1])
        if not rk > 0.0:
            continue
        phys.reset(options={"beta": beta})
        _, rp, _, _, info = phys.step(action)
        assert info["stable"]
        ph.append(float(rp))
        ki.append(rk)
    assert float(spearmanr(ph, ki).statistic) >= 0.95
    assert max(abs(a - b) for a, b in zip(ph, ki, strict=True)) <= 0.01
    phys.close()
