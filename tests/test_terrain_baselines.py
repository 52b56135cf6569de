"""Baselines on the terrains: Eq. 78's scripted crawl and random actions."""

from __future__ import annotations

import pytest

from creep_env.envs.terrain import CreepingGaitTerrainEnv
from creep_env.terrain_baselines import eq78_episode, random_episode, summarise


def test_eq78_crawl_is_the_flat_optimum_and_steps_into_holes() -> None:
    flat = CreepingGaitTerrainEnv(density=0.0)
    for seed in range(3):
        out = eq78_episode(flat, seed)
        assert out.episode_return == pytest.approx((3 * 0.9 - 1) / 4, abs=1e-9)
        assert not out.fell
    rough = summarise([eq78_episode(CreepingGaitTerrainEnv(density=0.3), s) for s in range(12)])
    assert 0 < rough["holes"] == rough["falls"] < 12
    assert -1.0 <= rough["mean_return"] < 0.425


def test_random_actions_fall_and_score_the_floor() -> None:
    env = CreepingGaitTerrainEnv()
    res = summarise([random_episode(env, s) for s in range(5)])
    assert res["episodes"] == 5 and res["falls"] == 5 and res["mean_return"] == -1.0
