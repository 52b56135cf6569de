"""``creep_env/CreepingGaitTerrain-v0`` and its ground (``creep_env.terrain``): the model,
the generator's construction rule, the env's contracts (checkers, pickling, n_legs 4
and 6, falls into holes, the forbidden map) and density 0 = CreepingGaitWalk-v0."""

from __future__ import annotations

import json
import pickle
import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import creep_env  # noqa: F401  (registers the ids)
from creep_env.envs import TERRAIN_ENV_ID
from creep_env.envs.terrain import ARGUMENTS_TABLE, CreepingGaitTerrainEnv
from creep_env.envs.walk import CreepingGaitWalkEnv
from creep_env.geometry import LegGeometry
from creep_env.terrain import (
    REFERENCE_CLEARANCE,
    Terrain,
    TerrainError,
    TerrainLayout,
    generate_terrain,
    longest_stride,
    reference_crawl_footholds,
)

GEO = LegGeometry.default(4)


def _run(env: gym.Env, seed: int, actions: np.ndarray) -> list:  # type: ignore[type-arg]
    out = [env.reset(seed=seed)]
    for a in actions:
        step = env.step(a)
        out.append(step)
        if step[2] or step[3]:
            break
    return out


# ------------------------------------------------------------------ the model
def test_terrain_json_round_trip_and_queries() -> None:
    t = Terrain.from_dict({"left": [[1.0, 2.0], [3.0, 3.5]], "right": [[0.5, 0.75]]})
    assert Terrain.from_dict(json.loads(json.dumps(t.to_dict()))) == t
    assert t.in_hole(0, 1.5) and not t.in_hole(0, 1.0) and not t.in_hole(0, 2.0)
    assert not t.in_hole(1, 1.5) and t.in_hole(1, 0.6)
    assert t.free_intervals(0, 0.0, 4.0) == [(0.0, 1.0), (2.0, 3.0), (3.5, 4.0)]
    assert t.forbidden_length(0, 1.5, 3.25) == pytest.approx(0.75)


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ([[1, 2]], "mapping"),
        ({"left": [[1, 2]], "up": []}, "unknown terrain key"),
        ({"left": [[2, 1]]}, "left[0]"),
        ({"right": [[0, 1], [0.5, 2]]}, "right[1]"),
        ({"left": [[0, "a"]]}, "left[0]"),
        ({"left": [[0, float("nan")]]}, "finite"),
        ({"left": [1, 2]}, "left[0]"),
        ({"left": "abc"}, "list"),
    ],
)
def test_bad_terrains_are_one_line_errors(data: object, words: str) -> None:
    with pytest.raises(TerrainError, match=re.escape(words)) as err:
        Terrain.from_dict(data)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("density", [0.1, 0.2, 0.3])
def test_generator_keeps_its_construction_rule(density: float) -> None:
    layout = TerrainLayout.of(GEO, 6.0, 6.0)
    for seed in range(20):
        rng = np.random.default_rng(seed)
        t = generate_terrain(
            rng, density=density, hole_min=0.1, hole_max=0.5, beta=0.9, geometry=GEO,
            warmup=6.0, window=6.0,
        )  # fmt: skip
        again = generate_terrain(
            np.random.default_rng(seed), density=density, hole_min=0.1, hole_max=0.5, beta=0.9,
            geometry=GEO, warmup=6.0, window=6.0,
        )  # fmt: skip
        assert t == again
        # replay the generator's draws: the reference crawl it protected
        rng = np.random.default_rng(seed)
        stride = longest_stride(0.9, GEO) * float(rng.uniform(0.7, 0.95))
        offset = float(rng.uniform(0.0, stride))
        keep = reference_crawl_footholds(stride, offset, 0.1, GEO, layout.end + 1.0)
        for k in (0, 1):
            covered = t.forbidden_length(k, layout.start, layout.end)
            assert covered == pytest.approx(density * (layout.end - layout.start), abs=1e-9)
            for a, b in t.holes[k]:
                assert layout.start <= a < b <= layout.end
                assert b - a <= 0.5 + 1e-12
                assert all(
                    not a - REFERENCE_CLEARANCE < p < b + REFERENCE_CLEARANCE for p in keep[k]
                )


def test_reference_crawl_footholds_are_the_eq38_crawl() -> None:
    # stride 2.1 at beta 0.9: Eq. 78, front feet land at 2 and hind feet at 0 (body x)
    keep = reference_crawl_footholds(2.1, 0.0, 0.1, GEO, 20.0)
    phases = (0.0, 0.5, 2.0 / 2.1, 2.0 / 2.1 - 0.5)
    for leg, land in zip((1, 2, 3, 4), (2.0, 2.0, 0.0, 0.0), strict=True):
        x = phases[leg - 1] * 2.1 + land
        track = keep[0 if leg % 2 else 1]
        assert min(abs((p - x) / 2.1 - round((p - x) / 2.1)) for p in track) < 1e-12


# -------------------------------------------------------------------- the env
def test_registered_and_checkers_pass_with_warnings_as_errors() -> None:
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make(TERRAIN_ENV_ID)
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(CreepingGaitTerrainEnv(), warn=True)
    assert isinstance(env.unwrapped, CreepingGaitTerrainEnv)


@pytest.mark.parametrize("n_legs", [4, 6])
def test_density_zero_is_the_walking_env(n_legs: int) -> None:
    rng = np.random.default_rng(n_legs)
    for seed in range(6):
        actions = rng.uniform(-1.0, 1.0, (300, 2)).astype(np.float32)
        actions[: 2 * n_legs] = 1.0  # long strides first, so some episodes get far
        walk = _run(CreepingGaitWalkEnv(n_legs=n_legs), seed, actions)
        terr = _run(CreepingGaitTerrainEnv(n_legs=n_legs, density=0.0), seed, actions)
        assert len(walk) == len(terr)
        dim = walk[0][0].shape[0]
        for w, t in zip(walk, terr, strict=True):
            assert np.array_equal(w[0], t[0][:dim]) and not t[0][dim:].any()
            info_w, info_t = w[-1], t[-1]
            assert info_t.pop("hole") == 0
            assert info_w.keys() == info_t.keys()
            assert all(np.array_equal(info_w[k], info_t[k]) for k in info_w)
            assert w[1:-1] == t[1:-1] if len(w) == 5 else True


def _stepping_terrain() -> tuple[Terrain, float]:
    """A terrain with a hole just where leg 1 lands under the corner policy from the
    start of seed 0, and that landing's world x."""
    env = CreepingGaitTerrainEnv(density=0.0, warmup=0.0)
    env.reset(seed=0)
    done = False
    while not done:
        before = int(env.walk.state.ecount[0])
        _, _, done, _, _ = env.step(np.ones(2, np.float32))
        for t, leg, kind, x in env.walk.state.ev[0, before : int(env.walk.state.ecount[0])]:
            if kind == 1 and leg == 1:
                return Terrain.from_dict({"left": [[x + t - 0.1, x + t + 0.1]]}), x + t
    raise AssertionError("leg 1 never landed")


def test_a_foot_in_a_hole_is_a_fall_with_the_floor() -> None:
    terrain, where = _stepping_terrain()
    env = CreepingGaitTerrainEnv(warmup=0.0)
    env.reset(seed=0, options={"terrain": terrain.to_dict()})
    total, done, info = 0.0, False, {}
    while not done:
        _, r, done, trunc, info = env.step(np.ones(2, np.float32))
        total += float(r)
        assert not trunc
    assert info["fell"] and info["hole"] == 1 and info["margin"] == -np.inf
    assert total == pytest.approx(-1.0, abs=1e-12) and env.score_so_far() == -1.0
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.ones(2, np.float32))
    # on the rim the foot stands
    rim = Terrain.from_dict({"left": [[where, where + 0.2]]})
    env.reset(seed=0, options={"terrain": rim})
    done = False
    while not done:
        _, _, done, _, info = env.step(np.ones(2, np.float32))
    assert info["hole"] == 0


def test_start_in_a_hole_is_refused() -> None:
    env = CreepingGaitTerrainEnv(start="center")
    with pytest.raises(TerrainError, match="leg 1 starts"):
        env.reset(options={"terrain": {"left": [[0.5, 1.5]]}})


def test_forbidden_map_is_the_hole_fraction_of_each_cell() -> None:
    env = CreepingGaitTerrainEnv(cells=8)
    obs, _ = env.reset(seed=3)
    for _ in range(12):
        obs, _, done, _, _ = env.step(env.action_space.sample())
        if done:
            break
    t = env.walk.t
    n, c = 4, 8
    maps = obs[6 * n + 4 :].reshape(n, c)
    for i in range(n):
        lo, hi = env.task.lo[i], env.task.hi[i]
        edges = np.linspace(t + lo, t + hi + (hi - lo), c + 1)
        for j in range(c):
            want = env.terrain.forbidden_length(i % 2, edges[j], edges[j + 1]) / (
                edges[1] - edges[0]
            )
            assert maps[i, j] == pytest.approx(want, abs=1e-6)


def test_observation_space_and_arguments_table() -> None:
    env = CreepingGaitTerrainEnv(n_legs=6, cells=5)
    assert env.observation_space.shape == (6 * 6 + 4 + 6 * 5,)
    for name in ("density", "hole_min", "hole_max", "cells", "beta", "warmup"):
        assert f"| {name} |" in ARGUMENTS_TABLE
        assert f"| {name} |" in (CreepingGaitTerrainEnv.__doc__ or "")
    assert "render_mode" not in ARGUMENTS_TABLE


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"density": 0.9}, "density"),
        ({"density": "a"}, "density"),
        ({"hole_min": 0.6, "hole_max": 0.5}, "hole_min"),
        ({"cells": 0}, "cells"),
        ({"cells": 1.5}, "cells"),
        ({"beta": 0.5}, "beta"),
    ],
)
def test_bad_settings_are_one_line_errors(kwargs: dict, words: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ValueError, match=words) as err:
        CreepingGaitTerrainEnv(**kwargs)
    assert "\n" not in str(err.value)


def test_pickled_mid_episode_continues_identically() -> None:
    env = CreepingGaitTerrainEnv()
    env.reset(seed=5)
    rng = np.random.default_rng(0)
    for _ in range(5):
        env.step(rng.uniform(-1, 1, 2).astype(np.float32))
    twin = pickle.loads(pickle.dumps(env))
    actions = rng.uniform(-1, 1, (40, 2)).astype(np.float32)
    for a in actions:
        s1, s2 = env.step(a), twin.step(a)
        assert np.array_equal(s1[0], s2[0]) and s1[1:4] == s2[1:4]
        if s1[2]:
            break
    assert env.reset(seed=9)[0].tolist() == twin.reset(seed=9)[0].tolist()


def test_seeded_terrains_differ_and_repeat() -> None:
    env = CreepingGaitTerrainEnv()
    env.reset(seed=1)
    first = env.terrain
    env.reset(seed=2)
    assert env.terrain != first
    env.reset(seed=1)
    assert env.terrain == first
    env.reset()
    assert env.terrain != first
