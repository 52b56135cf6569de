"""``creep_env/CreepingGaitWalk-v0``: checkers, docs, exact reward, the optimum, replay."""

from __future__ import annotations

import ast
import dataclasses
import inspect
import math
import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import creep_env  # noqa: F401  (registers the ids)
from creep_env.envs import WALK_ENV_ID
from creep_env.envs.encodings import make_encoding
from creep_env.envs.walk import (
    CreepingGaitWalkEnv,
    GaitController,
    cycle_summary,
    replay_gait,
    walk_optimum,
)
from creep_env.envs.walk_vector import CreepingGaitWalkVectorEnv
from creep_env.gait import GaitError, GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.margins import longitudinal_margin, min_longitudinal_margin
from creep_env.oracle import rank_sequences
from creep_env.paper import eq5_gait, eq78_gait
from creep_env.spec import SettingError, WalkSpec

GEO = LegGeometry.default(4)
INFO_KEYS = {
    "time",
    "leg",
    "margin",
    "margin_now",
    "optimum",
    "fell",
    "sequence",
    "periodic",
    "period",
    "duty_factor",
    "gait",
}


def _run(
    env: CreepingGaitWalkEnv, rng: np.random.Generator, std: float = 0.3
) -> tuple[float, dict]:
    total, done, info = 0.0, False, {}
    while not done:
        a = np.clip(np.array([1.0, 1.0]) + std * rng.normal(size=2), -1, 1).astype(np.float32)
        _, r, done, trunc, info = env.step(a)
        assert not trunc
        total += float(r)
    return total, info


# ----------------------------------------------------------------- checkers
def test_registered_and_checkers_pass_with_warnings_as_errors() -> None:
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make(WALK_ENV_ID, render_mode="rgb_array")
        check_env(env.unwrapped)
        sb3_check_env(CreepingGaitWalkEnv(), warn=True)
    assert isinstance(env.unwrapped, CreepingGaitWalkEnv)


def test_spaces_are_sb3_ready() -> None:
    env = CreepingGaitWalkEnv()
    assert env.action_space.shape == (2,) and env.action_space.dtype == np.float32
    assert float(env.action_space.low.min()) == -1.0 and float(env.action_space.high.max()) == 1.0
    obs, _ = env.reset(seed=0)
    assert obs.shape == (28,) and env.observation_space.contains(obs)


# ------------------------------------------------------------ exact reward
@pytest.mark.parametrize("beta", [0.8, 0.85, 0.95])
def test_return_is_the_floored_minimum_margin_over_the_window(beta: float) -> None:
    env = CreepingGaitWalkEnv(beta=beta, warmup=2.0, window=4.0)
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    survived = 0
    for _ in range(60):
        env.reset()
        total, info = _run(env, rng, std=0.2)
        if info["fell"]:
            assert total == pytest.approx(-1.0, abs=1e-12)
        else:
            survived += 1
            assert math.isfinite(info["margin"])
            assert info["time"] == pytest.approx(6.0)
            assert total == pytest.approx(max(info["margin"], -1.0), abs=1e-12)
    assert survived > 0


def _dense_minimum(env: CreepingGaitWalkEnv, lifts: list[tuple[float, int]]) -> float:
    """Brute force: the margin at many instants of the scored window, from the event log."""
    events = sorted(env.events)
    task = env.task
    ts = np.linspace(task.warmup, task.horizon, 4001)
    # rebuild the support at each instant: a foot is down from touchdown to lift-off
    best = math.inf
    for t in ts:
        pts = []
        for i in range(task.n_legs):
            anchor = lifts[i][0]
            down = lifts[i][1] == 1
            for time, leg, kind, x in events:
                if leg == i + 1 and time <= t:
                    down = kind == 1
                    anchor = x + time if kind == 1 else anchor
            if down:
                pts.append((anchor - t, task.delta[i]))
        best = min(best, longitudinal_margin(pts))
    return best


def test_reward_matches_dense_sampling_of_the_margin() -> None:
    rng = np.random.default_rng(3)
    env = CreepingGaitWalkEnv(beta=0.9, warmup=1.0, window=3.0)
    checked = 0
    for seed in range(40):
        env.reset(seed=seed)
        start = [(env.p[i], 1) for i in range(4)]
        total, info = _run(env, rng, std=0.15)
        if info["fell"]:
            continue
        dense = _dense_minimum(env, start)
        # sampling can only miss the minimum (never go below it), by at most a step
        assert info["margin"] <= dense + 1e-12
        assert info["margin"] >= dense - 3.0 / 4000 - 1e-12
        assert total == pytest.approx(max(info["margin"], -1.0), abs=1e-12)
        checked += 1
    assert checked >= 5


def test_fall_when_both_feet_of_one_side_are_in_the_air() -> None:
    env = CreepingGaitWalkEnv(beta=0.9, warmup=0.0, window=2.0)
    env.reset(options={"positions": [1.0, 1.0, -1.0, -1.0]})
    env.step(np.array([-1.0, 1.0], np.float32))  # leg 1 lifts at once
    env.step(np.array([1.0, 1.0], np.float32))
    env.step(np.array([-1.0, 1.0], np.float32))  # leg 3 (same side) too
    _, r, done, _, info = env.step(np.array([1.0, 1.0], np.float32))
    assert done and info["fell"] and r == -1.0
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.array([0.0, 0.0], np.float32))


def test_rear_end_is_binding_no_stance_leaves_the_workspace() -> None:
    rng = np.random.default_rng(5)
    env = CreepingGaitWalkEnv(beta=0.95)
    for seed in range(20):
        env.reset(seed=seed)
        done = False
        while not done:
            a = rng.uniform(-1.5, 1.5, 2).astype(np.float32)
            *_, done, _, _ = env.step(a)
            for i in range(4):
                if env.down[i]:
                    assert env.p[i] - env.t >= env.task.lo[i] - 1e-9
                    assert env.p[i] - env.lift_x[i] >= env.t - 1e-9 or i in env.queue


def test_seeded_episodes_repeat() -> None:
    a = CreepingGaitWalkEnv()
    b = CreepingGaitWalkEnv()
    oa, _ = a.reset(seed=7)
    ob, _ = b.reset(seed=7)
    assert np.array_equal(oa, ob)
    for k in range(30):
        act = np.array([math.sin(k), math.cos(k)], np.float32)
        ra, rb = a.step(act), b.step(act)
        assert np.array_equal(ra[0], rb[0]) and ra[1:3] == rb[1:3]
        if ra[2]:
            break


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"beta": 1.0}, "beta"),
        ({"beta": float("nan")}, "beta"),
        ({"n_legs": 5}, "even"),
        ({"warmup": -1.0}, "warmup"),
        ({"window": 0.0}, "window"),
        ({"start": "lying"}, "start"),
        ({"margin_floor": 0.5}, "margin_floor"),
        ({"full_info": 1}, "full_info"),
        ({"render_mode": "human"}, "render_mode"),
        ({"geometry": LegGeometry([0.5, 0.5, -0.5, -0.5], 1.0)}, "overlap"),
    ],
)
def test_bad_arguments_raise(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        CreepingGaitWalkEnv(**kwargs)


def test_bad_actions_and_states_raise() -> None:
    env = CreepingGaitWalkEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0], np.float32))
    with pytest.raises(ValueError, match="2 entries"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(ValueError, match="workspace"):
        env.reset(options={"positions": [3.0, 1.0, -1.0, -1.0]})
    with pytest.raises(ValueError, match="swing_left"):
        env.reset(options={"positions": [1.0, 1.0, -1.0, -1.0], "swing_left": [0.5, 0, 0, 0]})


# ----------------------------------------------------------------- optimum
@pytest.mark.parametrize("beta", [0.76, 0.8, 0.85, 0.9, 0.95, 0.99])
def test_optimum_is_eq78_with_the_longest_stroke(beta: float) -> None:
    best = walk_optimum(beta, GEO)
    assert best is not None
    margin, period = best
    assert margin == pytest.approx((3 * beta - 1) / 4, abs=1e-12)
    assert period == pytest.approx(3 - beta, abs=1e-12)
    beta_gait = 1 - (1 - beta) / period
    res = replay_gait(eq78_gait(beta_gait), stride=period)
    assert res.episode_return == pytest.approx(margin, abs=1e-9)
    assert res.sequence == "1423" and res.periodic and not res.fell
    assert CreepingGaitWalkEnv(beta=beta).task.optimum == margin


def test_optimum_upper_bound_via_the_oracle_over_the_period() -> None:
    """Certified check: at every period T the oracle's best regular creeping gait in the
    workspaces scaled to stride T has absolute margin <= T/4 - (1 - beta), equality
    where Eq. 38 fits, and no gait fits a period above 3 - beta."""
    from creep_env.oracle import best_creeping_gait

    beta = 0.9
    swing = 1 - beta
    opt, t_max = walk_optimum(beta, GEO) or (0.0, 0.0)
    for period in np.linspace(4 * swing + 1e-3, t_max, 9):
        b = 1 - swing / period
        res = best_creeping_gait(4, b, GEO.scaled(1 / period))
        assert res.status == "optimal" and res.certificate_ok()
        assert res.margin * period <= period / 4 - swing + 1e-9
        assert res.margin * period == pytest.approx(period / 4 - swing, abs=1e-9)
    over = t_max + 1e-3
    res = best_creeping_gait(4, 1 - swing / over, GEO.scaled(1 / over))
    assert res.status == "infeasible"
    assert opt == pytest.approx(t_max / 4 - swing)


def test_optimum_of_other_geometries() -> None:
    assert walk_optimum(0.9, LegGeometry.default(6)) is None
    # front strokes of 1 fit an Eq. 38 crawl with A = 1.5: T = 1.1, T/4 - 0.1
    short_front = LegGeometry([1.5, 1.5, -1.0, -1.0], [0.5, 0.5, 1.0, 1.0])
    assert walk_optimum(0.9, short_front) == pytest.approx((0.175, 1.1))
    # hind workspaces too far back for any Eq. 38 crawl of the longest stroke: unknown
    far_hind = LegGeometry([1.0, 1.0, -2.5, -2.5], [1.0, 1.0, 0.5, 0.5])
    assert walk_optimum(0.9, far_hind) is None


# ------------------------------------------------------------------ replay
@pytest.mark.parametrize("beta", [0.76, 0.8, 0.85, 0.9, 0.95, 0.999])
def test_replay_of_the_oracle_optima_of_all_six_sequences(beta: float) -> None:
    results = rank_sequences(4, beta, GEO)
    assert len(results) == 6
    for r in results:
        assert r.gait is not None
        res = replay_gait(r.gait)
        assert res.episode_return == pytest.approx(max(r.margin, -1.0), abs=1e-9)
        assert res.margin_longitudinal == pytest.approx(min_longitudinal_margin(r.gait))
        assert res.sequence == r.sequence and res.periodic and not res.fell


def test_replay_of_eq5_and_eq78() -> None:
    res = replay_gait(eq5_gait())
    assert res.episode_return == pytest.approx(1 / 24, abs=1e-9) and res.periodic
    res = replay_gait(eq78_gait(0.9), cycles=5)
    assert res.episode_return == pytest.approx(0.15, abs=1e-9)
    d = res.to_dict()
    assert set(d) >= {"return", "margin_longitudinal", "sequence", "periodic"}


_ENC = make_encoding("ordered", 4, GEO)


@settings(max_examples=60, deadline=None)
@given(
    beta=st.floats(0.75, 0.999),
    action=st.lists(st.floats(-1.0, 1.0), min_size=11, max_size=11),
)
def test_replay_of_random_creeping_gaits(beta: float, action: list[float]) -> None:
    gait = _ENC.decode(np.array(action), beta)
    assert gait.is_creeping
    res = replay_gait(gait)
    expected = max(min_longitudinal_margin(gait), -1.0)
    assert res.episode_return == pytest.approx(expected, abs=1e-9)
    if expected > -1.0:
        assert res.sequence == gait.sequence and res.periodic


def test_replay_rejects_gaits_that_do_not_fit() -> None:
    wide = GaitFormula(0.9, [2.5, 0.9, 0.0, 0.0], [0.25, -0.25, 0.25, -0.25], [0, 0.5, 0.9, 0.4])
    with pytest.raises(GaitError, match="workspace"):
        replay_gait(wide)
    with pytest.raises(GaitError, match="swing"):
        GaitController(eq78_gait(0.9), CreepingGaitWalkEnv(beta=0.8).task)


def test_cycle_summary_of_a_replayed_crawl_is_its_gait() -> None:
    gait = eq78_gait(0.9)
    env = CreepingGaitWalkEnv(beta=0.9, warmup=0.0, window=4.0)
    ctl = GaitController(gait, env.task)
    env.reset(options=ctl.start())
    done = False
    while not done:
        *_, done, _, info = env.step_exact(*ctl.act(env))
    summary = cycle_summary(env.events, 4, env.task.swing, env.task.delta)
    assert summary["sequence"] == "1423" and summary["periodic"]
    assert summary["period"] == pytest.approx(1.0) and summary["duty_factor"] == pytest.approx(0.9)
    again = GaitFormula.from_dict(summary["gait"])
    assert min_longitudinal_margin(again) == pytest.approx(0.15, abs=1e-9)
    assert info["sequence"] == "1423"


# ---------------------------------------------------------------- rendering
def test_render_rgb_array() -> None:
    env = CreepingGaitWalkEnv(render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.array([1.0, 1.0], np.float32))
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.shape[2] == 3
    assert frame.std() > 0


# ------------------------------------------------------------------ docstring
def _table(doc: str, header: str) -> list[list[str]]:
    lines = [ln.strip() for ln in doc.splitlines()]
    start = next(i for i, ln in enumerate(lines) if ln.startswith(header))
    rows = []
    for ln in lines[start + 2 :]:
        if not ln.startswith("|"):
            break
        rows.append([c.strip() for c in re.split(r"(?<!\\)\|", ln.strip("|"))])
    return rows


def test_docstring_sections() -> None:
    doc = inspect.getdoc(CreepingGaitWalkEnv) or ""
    headings = re.findall(r"^## (.+)$", doc, flags=re.M)
    assert headings == [
        "Description",
        "Action Space",
        "Observation Space",
        "Rewards",
        "Starting State",
        "Episode End",
        "Info",
        "Arguments",
        "Version History",
    ]


def test_docstring_tables_match_the_spaces() -> None:
    doc = inspect.getdoc(CreepingGaitWalkEnv) or ""
    env = CreepingGaitWalkEnv()
    obs_rows = _table(doc, "| Index | Observation")
    space = env.observation_space
    assert len(obs_rows) == space.shape[0]
    named = {"margin_floor": env.task.margin_floor, "M": env.task.margin_bound}
    for k, (index, _, lo, hi) in enumerate(obs_rows):
        assert int(index) == k
        assert named.get(lo, None if lo in named else float(lo)) == space.low[k]
        assert named.get(hi, None if hi in named else float(hi)) == space.high[k]
    act_rows = _table(doc, "| Index | Action")
    assert len(act_rows) == env.action_space.shape[0]
    for k, (index, _, lo, hi) in enumerate(act_rows):
        assert int(index) == k
        assert float(lo) == env.action_space.low[k] and float(hi) == env.action_space.high[k]


def test_docstring_info_keys_match_info() -> None:
    doc = inspect.getdoc(CreepingGaitWalkEnv) or ""
    section = doc.split("## Info", 1)[1].split("## Arguments", 1)[0]
    documented: set[str] = set()
    for line in section.splitlines():
        if line.startswith("* "):
            documented |= set(re.findall(r"``(\w+)``", line.split(":", 1)[0]))
    env = CreepingGaitWalkEnv()
    _, info0 = env.reset(seed=0)
    _, _, _, _, info = env.step(env.action_space.sample())
    assert documented == INFO_KEYS
    assert set(info) == set(info0) == INFO_KEYS - {"gait"}  # gait: only once computed


def test_sync_vector_env_batches_the_infos_across_episode_ends() -> None:
    # the info keys keep one type (gait: a dict or absent), so SyncVectorEnv can batch
    # them when some episodes end with a full cycle and others without one
    venv = gym.make_vec(WALK_ENV_ID, num_envs=8, vectorization_mode="sync", warmup=1.0, window=2.0)
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    with_gait = ended = 0
    for _ in range(120):
        a = np.clip(1.0 + 0.3 * rng.normal(size=(8, 2)), -1, 1).astype(np.float32)
        _, _, term, _, info = venv.step(a)
        ended += int(term.sum())
        with_gait += int(info.get("_gait", np.zeros(8, bool)).sum())
    assert ended > 10 and with_gait > 0


def test_docstring_arguments_table_is_the_spec() -> None:
    doc = inspect.getdoc(CreepingGaitWalkEnv) or ""
    rows = _table(doc, "| Parameter")
    spec_fields = {f.name: f for f in dataclasses.fields(WalkSpec)}
    assert [r[0] for r in rows] == [*spec_fields, "render_mode"]
    for name, typ, default, _ in rows[:-1]:
        assert spec_fields[name].default == ast.literal_eval(default), name
        assert typ == spec_fields[name].metadata["type"], name
    with pytest.raises(ValueError, match="no setting 'bet'; known: beta, n_legs"):
        CreepingGaitWalkEnv(bet=0.9)
    with pytest.raises(ValueError, match="no setting 'bet'"):
        CreepingGaitWalkVectorEnv(2, bet=0.9)


@pytest.mark.parametrize(
    ("kw", "setting"),
    [
        ({"beta": 1.0}, "beta"),
        ({"beta": "x"}, "beta"),
        ({"n_legs": 5}, "n_legs"),
        ({"warmup": -1.0}, "warmup"),
        ({"window": 0.0}, "window"),
        ({"start": "left"}, "start"),
        ({"margin_floor": 0.5}, "margin_floor"),
        ({"full_info": 1}, "full_info"),
        ({"geometry": LegGeometry.default(6)}, "geometry"),
    ],
)
def test_walk_spec_names_the_bad_setting(kw: dict, setting: str) -> None:
    with pytest.raises(SettingError) as err:
        WalkSpec(**kw)
    assert err.value.setting == setting and "\n" not in str(err.value)
    assert WalkSpec(**WalkSpec().kwargs()) == WalkSpec()


def test_docs_walk_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "walk.md").read_text(encoding="utf-8")
    (block, *_) = re.findall(r"```python\n(.*?)```", doc, flags=re.S)
    exec(compile(block, "docs/walk.md", "exec"), {})
    assert "optimum +0.4250" in capsys.readouterr().out
