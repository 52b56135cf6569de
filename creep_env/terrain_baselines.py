"""Baselines on the terrains of ``creep_env/CreepingGaitTerrain-v0``: the flat ground's
periodic optimum (Eq. 78's crawl, scripted) and uniformly random actions.

Eq. 78's crawl (``creep_env.paper.eq78_gait`` at the longest stride ``3 - beta``,
``docs/walk.md``) is run by ``GaitController`` from its own posture, over the terrain
the env draws for the seed: it never looks at the ground, so it tells how often the
flat-ground answer steps into a hole.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from creep_env.envs.terrain import CreepingGaitTerrainEnv
from creep_env.envs.walk import GaitController
from creep_env.paper import eq78_gait

__all__ = ["EpisodeOutcome", "eq78_episode", "random_episode", "summarise"]


@dataclass(frozen=True)
class EpisodeOutcome:
    """One episode: its return, whether it fell, and the leg that stepped into a hole."""

    episode_return: float
    fell: bool
    hole: int


def eq78_episode(env: CreepingGaitTerrainEnv, seed: int) -> EpisodeOutcome:
    """Eq. 78's crawl over the terrain of ``seed`` (the env's settings; quadrupeds with
    the default geometry, where the crawl's strokes fill the workspaces)."""
    task = env.task
    stride = task.swing + min(task.span)
    beta_gait = 1.0 - task.swing / stride
    ctl = GaitController(eq78_gait(beta_gait, task.delta[0]), task, stride)
    env.reset(seed=seed, options=ctl.start())
    total, done = 0.0, False
    info: dict[str, Any] = {}
    while not done:
        _, r, done, _, info = env.step_exact(*ctl.act(env.walk))
        total += r
    return EpisodeOutcome(total, bool(info["fell"]), int(info["hole"]))


def random_episode(env: CreepingGaitTerrainEnv, seed: int) -> EpisodeOutcome:
    """Uniform random actions (from ``seed``) over the terrain of ``seed``."""
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    total, done = 0.0, False
    info: dict[str, Any] = {}
    while not done:
        _, r, done, _, info = env.step(rng.uniform(-1.0, 1.0, 2).astype(np.float32))
        total += float(r)
    return EpisodeOutcome(total, bool(info["fell"]), int(info["hole"]))


def summarise(outcomes: list[EpisodeOutcome]) -> dict[str, Any]:
    """``episodes``, ``falls``, ``holes`` (falls into a hole) and ``mean_return``."""
    return {
        "episodes": len(outcomes),
        "falls": sum(o.fell for o in outcomes),
        "holes": sum(o.hole > 0 for o in outcomes),
        "mean_return": float(np.mean([o.episode_return for o in outcomes])),
    }
