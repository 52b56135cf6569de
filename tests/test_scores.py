"""``creep_env.score``: 1 at the optimum, about 0 for uniform random actions, the table
agrees with a fresh measurement, clear errors."""

from __future__ import annotations

import json
import math
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import creep_env
from creep_env.envs import (
    CONTEXT_ENV_ID,
    ENV_ID,
    HEXAPOD_ENV_ID,
    MUJOCO_ENV_ID,
    SCORED_IDS,
    WALK_ENV_ID,
)
from creep_env.scores import (
    CONTEXT_GRID,
    SCORES_JSON,
    _optimum_action,
    compute_refs,
    markdown_table,
    score,
    score_refs,
)

FAST_IDS = [i for i in SCORED_IDS if i not in (MUJOCO_ENV_ID, WALK_ENV_ID)]
"""The one-step gait-design ids without physics."""


def test_every_scored_id_has_constants() -> None:
    assert set(score_refs()) == set(SCORED_IDS)
    assert creep_env.score is score
    data = json.loads(SCORES_JSON.read_text(encoding="utf-8"))
    assert data["generated_by"] == "python -m creep_env.scores --write"


@pytest.mark.parametrize("env_id", FAST_IDS)
def test_optimum_scores_one(env_id: str) -> None:
    env = gym.make(f"creep_env:{env_id}")
    betas = [0.76, 0.8123, 0.9, 0.98] if env_id == CONTEXT_ENV_ID else [None]
    for beta in betas:
        env.reset(seed=0, options=None if beta is None else {"beta": beta})
        b = env.unwrapped.task.beta if beta is None else beta
        _, reward, *_, info = env.step(_optimum_action(env, b))
        s = score(env_id, float(reward), beta=info["beta"])
        assert s == pytest.approx(1.0, abs=1e-6)
        assert s <= 1.0 + 1e-12


@pytest.mark.parametrize("env_id", FAST_IDS)
def test_random_actions_score_about_zero(env_id: str) -> None:
    """Another seed and another sample than the table's: the mean is 0 within noise."""
    env = gym.make(f"creep_env:{env_id}")
    env.reset(seed=123)
    env.action_space.seed(123)
    scores = []
    for _ in range(4000):
        _, reward, *_, info = env.step(env.action_space.sample())
        scores.append(score(env_id, float(reward), beta=info["beta"]))
        env.reset()
    arr = np.array(scores)
    stderr = arr.std(ddof=1) / math.sqrt(len(arr))
    assert abs(arr.mean()) < 5 * stderr + 1e-3, (arr.mean(), stderr)


def test_context_random_mean_is_smooth_between_grid_points() -> None:
    """Linear interpolation of the random mean: off-grid betas score about 0 too."""
    venv = gym.make_vec(CONTEXT_ENV_ID, num_envs=4096, vectorization_mode="vector_entry_point")
    rng = np.random.default_rng(5)
    for beta in (0.765, 0.8345, 0.9051, 0.975):
        venv.reset(seed=1, options={"beta": beta})
        acts = rng.uniform(-1, 1, size=(4096, 11)).astype(np.float32)
        _, rewards, *_ = venv.step(acts)
        s = np.array([score(CONTEXT_ENV_ID, float(r), beta=beta) for r in rewards])
        assert abs(s.mean()) < 5 * s.std(ddof=1) / 64 + 2e-3


def test_table_matches_a_fresh_measurement() -> None:
    """The committed constants agree with a smaller measurement (another seed)."""
    ids = [ENV_ID, HEXAPOD_ENV_ID]
    fresh = compute_refs(ids, n_samples=2**15, seed=7)
    for env_id in ids:
        ref, new = score_refs()[env_id], fresh[env_id]
        assert new.optimum == pytest.approx(ref.optimum, abs=1e-12)
        sigma = math.hypot(ref.random_stderr[0], new.random_stderr[0])
        assert abs(new.random[0] - ref.random[0]) < 5 * sigma
    assert "| `creep_env/CreepingGait-v0` | 0.9 |" in markdown_table(fresh)


def test_context_grid_and_interpolation() -> None:
    ref = score_refs()[CONTEXT_ENV_ID]
    assert ref.contextual and ref.betas == CONTEXT_GRID
    assert ref.optimum == pytest.approx([b - 0.75 for b in CONTEXT_GRID], abs=1e-12)
    rnd, opt = ref.at(0.805)
    assert opt == pytest.approx(0.055)
    assert min(ref.random[4], ref.random[5]) <= rnd <= max(ref.random[4], ref.random[5])


@pytest.mark.parametrize(
    ("args", "kwargs", "match"),
    [
        (("creep_env/Nope-v0", 0.1), {}, "no score constants"),
        ((CONTEXT_ENV_ID, 0.1), {}, "pass the episode's beta"),
        ((CONTEXT_ENV_ID, 0.1), {"beta": 0.5}, "outside"),
        ((ENV_ID, 0.1), {"beta": 0.8}, "do not apply"),
        ((ENV_ID, math.nan), {}, "must be finite"),
    ],
)
def test_bad_input(args: tuple[Any, ...], kwargs: dict[str, Any], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        score(*args, **kwargs)


def test_module_prefix_id_and_scalar_types() -> None:
    a = score(ENV_ID, 0.0)
    assert score(f"creep_env:{ENV_ID}", np.float32(0.0)) == pytest.approx(a)
    assert score(ENV_ID, 0.0, beta=0.9) == a
    ref = score_refs()[ENV_ID]
    assert score(ENV_ID, ref.random[0]) == pytest.approx(0.0, abs=1e-12)


def test_mujoco_optimum_is_the_oracle_gait_walked() -> None:
    """The MuJoCo task's score 1 is the measured return of the oracle's gait: one
    episode, so a material change of the physics shows here (rerun the --write
    command); small solver-level changes (below 2e-3 strides, 1.3% of the optimum) pass."""
    pytest.importorskip("mujoco")
    ref = score_refs()[MUJOCO_ENV_ID]
    env = gym.make(f"creep_env:{MUJOCO_ENV_ID}")
    env.reset(seed=0)
    _, reward, *_ = env.step(_optimum_action(env, 0.9))
    assert float(reward) == pytest.approx(ref.optimum[0], abs=2e-3)
    assert score(MUJOCO_ENV_ID, float(reward)) == pytest.approx(1.0, abs=5e-3)


def test_walk_scores_episode_returns() -> None:
    """Walk-v0: score 1 is ``walk_optimum`` (also the env's info["optimum"]); random
    episodes (uniform actions until the episode ends) score about 0."""
    from creep_env.envs.walk import walk_optimum
    from creep_env.geometry import LegGeometry

    ref = score_refs()[WALK_ENV_ID]
    best = walk_optimum(0.9, LegGeometry.default(4))
    assert best is not None and ref.optimum == (pytest.approx(best[0], abs=1e-12),)
    env = gym.make(f"creep_env:{WALK_ENV_ID}")
    env.reset(seed=11)
    env.action_space.seed(11)
    scores = []
    for _ in range(300):
        total, done, info = 0.0, False, {}
        while not done:
            _, r, term, trunc, info = env.step(env.action_space.sample())
            total += float(r)
            done = term or trunc
        assert info["optimum"] == pytest.approx(ref.optimum[0])
        scores.append(score(WALK_ENV_ID, total))
        env.reset()
    assert abs(np.mean(scores)) < 0.02
    assert score(WALK_ENV_ID, ref.optimum[0]) == pytest.approx(1.0)
