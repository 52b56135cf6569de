"""Random ordered-encoding actions that hit the evaluators' hard cases, and the rewards
of the same actions from the single and the vector env, shared by the env tests."""

from __future__ import annotations

from typing import Any

import numpy as np


def ordered_actions(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    """Uniform actions (some outside the box), half the gap weights zero (singular), some
    a hair above zero (near-singular), tied keys, extreme placements, all-equal gaps."""
    dim = 3 * n - 1
    acts = rng.uniform(-1.2, 1.2, (size, dim))
    w = acts[:, n - 1 : 2 * n - 1]
    w[rng.random((size, n)) < 0.5] = -1.0
    near = rng.random(size) < 0.2
    w[near] += np.abs(rng.normal(0.0, 1e-9, (int(near.sum()), n)))
    ties = rng.random(size) < 0.15
    acts[ties, : n - 1] = rng.choice([-1.0, 0.0, 1.0], (int(ties.sum()), n - 1))
    ends = rng.random(size) < 0.15
    acts[ends, 2 * n - 1 :] = rng.choice([-1.0, 1.0], (int(ends.sum()), n))
    acts[rng.random(size) < 0.05, n - 1 : 2 * n - 1] = -1.0  # all gaps equal
    return acts


def ordered_betas(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    """Duty factors of creeping n-leg gaits, a fifth of them at awkward values: the
    threshold 1 - 1/n, round ones, and next to 1 (where
    clamped touchdown times tie)."""
    lo = 1.0 - 1.0 / n
    beta = rng.uniform(lo, 1.0, size)
    special = [lo, 0.8, 0.9, 0.95, 0.99, 1.0 - 1e-6, 0.9999999, 1.0]
    pick = rng.random(size) < 0.2
    beta[pick] = rng.choice([b for b in special if b >= lo], int(pick.sum()))
    return beta


def single_and_vector_rewards(acts: np.ndarray, **settings: Any) -> tuple[Any, list[Any]]:
    """Rewards of the same ``(N, dim)`` actions from one vector env of N and from the
    single env stepped N times, both built from ``settings``."""
    from creep_env.envs.creeping_gait import CreepingGaitEnv
    from creep_env.envs.vector import CreepingGaitVectorEnv

    env = CreepingGaitEnv(**settings)
    venv = CreepingGaitVectorEnv(len(acts), **settings)
    venv.reset(seed=0)
    _, vector, *_ = venv.step(acts)
    single = []
    for a in acts:
        env.reset(seed=0)
        single.append(env.step(a)[1])
    return vector, single
