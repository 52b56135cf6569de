"""The body-conditioned ids (issue 26): the distribution, the held-out split, the info,
the optimum kept out of ``step``, check_env, pickling, the manual's table."""

from __future__ import annotations

import pickle
import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import creep_env  # noqa: F401  (registers the ids)
from creep_env.envs import BODY_ENV_ID, BODY_ENV_IDS, BODY_HEXAPOD_ENV_ID
from creep_env.envs.body import (
    HEXAPOD_BODIES,
    QUADRUPED_BODIES,
    Body,
    CreepingGaitBodyEnv,
    body_optimum,
    evaluation_bodies,
)
from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.geometry import LegGeometry

TIGHT = Body(0.5, 0.5, 0.25)
"""results/hexapod/geometry_tight.json as a Body."""


@pytest.mark.parametrize("env_id", BODY_ENV_IDS)
def test_check_env_without_warnings(env_id: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id).unwrapped)


@pytest.mark.parametrize("env_id", BODY_ENV_IDS)
def test_pickle_round_trip_keeps_the_episode(env_id: str) -> None:
    env = gym.make(env_id).unwrapped
    env.reset(seed=5)
    clone = pickle.loads(pickle.dumps(env))
    action = env.action_space.sample()
    a = env.step(action)
    b = clone.step(action)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1] and a[4] == b[4]
    assert np.array_equal(clone.reset(seed=9)[0], env.reset(seed=9)[0])


def test_tight_hexapod_body_is_the_results_geometry() -> None:
    geo = TIGHT.geometry(6)
    assert geo.hip_x == (0.5, 0.5, 0.0, 0.0, -0.5, -0.5)
    assert geo.reach == (0.5,) * 6 and TIGHT.overlap == 0.5
    assert Body(2.0, 1.0, 0.25).geometry(4).workspace(1) == (0.0, 2.0)
    assert Body(2.0, 1.0, 0.25).geometry(6) == LegGeometry.default(6)


def test_step_equals_the_one_body_env_and_carries_the_body() -> None:
    env = CreepingGaitBodyEnv(n_legs=6, key_actions="free")
    env.reset(seed=0, options={"beta": 0.9, "body": TIGHT.to_dict()})
    ref = CreepingGaitEnv(
        n_legs=6, beta=0.9, geometry=TIGHT.geometry(6), key_actions="free", full_info=False
    )
    ref.reset()
    rng = np.random.default_rng(1)
    for _ in range(20):
        action = rng.uniform(-1, 1, 17).astype(np.float32)
        env.reset(options={"beta": 0.9, "body": TIGHT.to_dict()})
        _, r, _, _, info = env.step(action)
        ref.reset()
        _, r_ref, _, _, info_ref = ref.step(action)
        assert r == r_ref
        assert info["body"] == TIGHT.to_dict() and info["geometry"] == TIGHT.geometry(6).to_dict()
        assert {k: info[k] for k in info_ref} == info_ref


def test_optimum_is_not_computed_in_step_by_default(monkeypatch: pytest.MonkeyPatch) -> None:
    import creep_env.oracle as oracle

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the oracle ran inside step")

    monkeypatch.setattr(oracle, "rank_sequences", refuse)
    monkeypatch.setattr(oracle, "best_creeping_gait", refuse)
    monkeypatch.setattr(oracle, "optimise_sequence", refuse)
    env = gym.make(BODY_HEXAPOD_ENV_ID).unwrapped
    env.reset(seed=0)
    for _ in range(50):
        env.reset()
        _, _, _, _, info = env.step(env.action_space.sample())
        assert info["optimum"] is None and info["sequence_optimum"] is None


def test_full_info_gives_the_oracle_optimum() -> None:
    env = CreepingGaitBodyEnv(n_legs=6, full_info=True)
    env.reset(seed=0, options={"beta": 0.9, "body": TIGHT.to_dict()})
    _, _, _, _, info = env.step(env.action_space.sample())
    best = body_optimum(6, TIGHT, 0.9)
    assert info["optimum"] == pytest.approx(0.2) and best.margin == pytest.approx(0.2)
    assert best.sequences == ("143625", "152634", "154326", "162345")


def test_winning_family_changes_inside_the_hexapod_distribution() -> None:
    wave = body_optimum(6, Body(2.0, 1.0, 0.25), 0.9)
    assert wave.sequences == ("164253",)
    assert "164253" not in body_optimum(6, Body(0.45, 0.55, 0.25), 0.9).sequences
    for d, r in ((0.45, 0.55), (2.0, 1.0)):
        assert HEXAPOD_BODIES.hip_spacing.contains(d) and HEXAPOD_BODIES.reach.contains(r)


@pytest.mark.parametrize("dist", [QUADRUPED_BODIES, HEXAPOD_BODIES])
def test_train_split_never_draws_a_heldout_body(dist: object) -> None:
    n = dist.n_legs  # type: ignore[attr-defined]
    env = CreepingGaitBodyEnv(n_legs=n)
    env.reset(seed=0)
    drawn = []
    for _ in range(2000):
        _, info = env.reset()
        assert not info["heldout"]
        drawn.append(Body(**info["body"]))
    overlap = np.array([b.overlap for b in drawn])
    assert (overlap > 0).any() and (overlap < 0).any()  # both kinds of body occur
    held = CreepingGaitBodyEnv(n_legs=n, split="heldout")
    held.reset(seed=0)
    assert all(held.reset()[1]["heldout"] for _ in range(200))


def test_evaluation_bodies_are_fixed_and_split() -> None:
    test = evaluation_bodies(6, "train", 100, seed=1)
    assert test == evaluation_bodies(6, "train", 100, seed=1)
    assert not any(HEXAPOD_BODIES.is_heldout(b) for _, b in test)
    held = evaluation_bodies(6, "heldout", 100, seed=2)
    assert all(HEXAPOD_BODIES.is_heldout(b) for _, b in held)
    assert all(HEXAPOD_BODIES.beta.contains(beta) for beta, _ in test + held)


def test_observation_is_the_normalised_context() -> None:
    env = CreepingGaitBodyEnv(n_legs=4)
    body = Body(QUADRUPED_BODIES.hip_spacing.hi, QUADRUPED_BODIES.reach.lo, 0.25)
    obs, _ = env.reset(seed=0, options={"beta": 0.76, "body": body.to_dict()})
    assert obs.dtype == np.float32 and obs.shape == (4,)
    assert obs[0] == 0.0 and obs[1] == 1.0 and obs[2] == 0.0 and obs[3] == pytest.approx(0.5)
    seen = np.array([env.reset()[0] for _ in range(500)])
    assert (seen.std(axis=0) > 0.1).all()  # every input varies


def test_manual_table_matches_the_observation_space() -> None:
    doc = CreepingGaitBodyEnv.__doc__ or ""
    section = doc.split("## Observation Space")[1].split("## Rewards")[0]
    rows = re.findall(r"^\s*\|\s*(\d+)\s*\|", section, flags=re.M)
    space = CreepingGaitBodyEnv().observation_space
    assert [int(r) for r in rows] == list(range(space.shape[0]))
    assert re.search(r"Box\(0, 1, \(4,\), float32\)", section)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_legs": 8}, "4 or 6 legs"),
        ({"split": "test"}, "split"),
        ({"geometry": None}, "no setting 'geometry'"),
        ({"beta": 0.9}, "no setting 'beta'"),
    ],
)
def test_bad_arguments_say_what_is_wrong(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        CreepingGaitBodyEnv(**kwargs)  # type: ignore[arg-type]


def test_bad_body_option_is_one_line() -> None:
    env = CreepingGaitBodyEnv(n_legs=6)
    with pytest.raises(ValueError, match="reach"):
        env.reset(options={"body": {"hip_spacing": 1.0, "reach": -1.0, "half_width": 0.2}})
    with pytest.raises(ValueError, match="keys"):
        env.reset(options={"body": {"hip_spacing": 1.0}})


def test_ids_are_registered() -> None:
    assert BODY_ENV_ID in gym.registry and BODY_HEXAPOD_ENV_ID in gym.registry
    assert gym.make(BODY_HEXAPOD_ENV_ID).unwrapped.n_legs == 6  # type: ignore[attr-defined]
