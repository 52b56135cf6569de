"""``creep_env/CreepingGait-v0``: registration, checkers, keywords, reward, info, docs."""

from __future__ import annotations

import ast
import dataclasses
import importlib.util
import inspect
import json
import math
import re
import typing
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import creep_env
from creep_env import GaitFormula, interference, min_longitudinal_margin, min_static_margin
from creep_env.envs import ENV_ID, ENV_IDS, MUJOCO_ENV_ID
from creep_env.envs.creeping_gait import CreepingGaitEnv, GaitTask
from creep_env.envs.encodings import make_encoding
from creep_env.geometry import LegGeometry
from creep_env.spec import TaskSpec

INFO_KEYS = {
    "beta",
    "gait",
    "sequence",
    "gait_name",
    "creeping",
    "singular",
    "interference",
    "margin_longitudinal",
    "margin_static",
    "floored",
    "optimum",
    "sequence_optimum",
    "table_i",
    "regret",
}

CONFIGS: list[dict[str, Any]] = [
    {"encoding": "ordered"},
    {"encoding": "raw"},
    {"encoding": "ordered", "beta_range": (0.76, 0.99)},
    {"encoding": "raw", "beta_range": (0.5, 1.0), "reward": "static"},
    {"encoding": "ordered", "stride_length": 0.4},
]
CONFIGS_6 = [{"encoding": "ordered", "n_legs": 6}, {"encoding": "raw", "n_legs": 6}]


def _mujoco_ready() -> bool:
    if importlib.util.find_spec("mujoco") is None:
        return False
    try:
        importlib.import_module("creep_env.envs.mujoco")
    except Exception:
        return False
    return True


def _wrapper_names(env: gym.Env[Any, Any]) -> list[str]:
    names = []
    while isinstance(env, gym.Wrapper):
        names.append(type(env).__name__)
        env = env.env
    return names


# ------------------------------------------------------------------ registration
def test_ids_registered_on_import() -> None:
    assert creep_env.__version__
    for env_id in ENV_IDS:
        assert env_id in gym.registry
    spec = gym.spec(ENV_ID)
    assert spec.max_episode_steps is None
    assert spec.vector_entry_point == "creep_env.envs.vector:CreepingGaitVectorEnv"
    assert gym.spec(MUJOCO_ENV_ID).entry_point == "creep_env.envs.mujoco:CreepingGaitMujocoEnv"


@pytest.mark.parametrize("env_id", [ENV_ID, f"creep_env:{ENV_ID}"])
def test_make_adds_no_time_limit(env_id: str) -> None:
    env = gym.make(env_id)
    names = _wrapper_names(env)
    assert "TimeLimit" not in names
    assert names == ["OrderEnforcing", "PassiveEnvChecker"]
    assert isinstance(env.unwrapped, CreepingGaitEnv)


@pytest.mark.parametrize("kwargs", CONFIGS + CONFIGS_6, ids=str)
def test_gymnasium_check_env(kwargs: dict[str, Any]) -> None:
    check_env(gym.make(ENV_ID, **kwargs).unwrapped)


@pytest.mark.parametrize("kwargs", CONFIGS + CONFIGS_6, ids=str)
def test_sb3_check_env(kwargs: dict[str, Any]) -> None:
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    sb3_checker.check_env(gym.make(ENV_ID, **kwargs).unwrapped, warn=True)


def test_check_env_with_render_modes() -> None:
    for mode in ("rgb_array", "ansi"):
        check_env(gym.make(ENV_ID, render_mode=mode).unwrapped)


@pytest.mark.slow  # ~3 s; test_physics_env checks the MuJoCo env by default
def test_mujoco_id_check_env() -> None:
    if not _mujoco_ready():
        pytest.skip("mujoco or creep_env.envs.mujoco not importable")
    check_env(gym.make(MUJOCO_ENV_ID).unwrapped)
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    sb3_checker.check_env(gym.make(MUJOCO_ENV_ID).unwrapped, warn=True)


# ---------------------------------------------------------------------- keywords
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"beta": 0.0}, r"beta = 0.0 must be in \(0, 1\)"),
        ({"beta": 1.2}, r"must be in \(0, 1\)"),
        ({"beta": 1.0}, r"must be in \(0, 1\).*no foot is ever lifted"),  # issue 10, D10
        ({"beta": math.nan}, "must be finite"),
        ({"beta": "0.9"}, "must be a number"),
        ({"beta": 0.7}, "ordered encoding builds creeping gaits"),
        ({"beta_range": (0.9, 0.8)}, "empty or inverted"),
        ({"beta_range": (0.8, 0.8)}, "empty or inverted"),
        ({"beta_range": (0.8,)}, "must be a pair"),
        ({"beta_range": (0.8, 1.1)}, r"must lie in \(0, 1\]"),
        ({"beta_range": (0.0, 0.9), "encoding": "raw"}, r"must lie in \(0, 1\]"),
        ({"beta_range": (0.6, 0.9)}, "ordered encoding"),
        ({"encoding": "sorted"}, "unknown encoding 'sorted'"),
        ({"n_legs": 5}, "even number >= 4"),
        ({"n_legs": 2}, "even number >= 4"),
        ({"n_legs": 4.0}, "must be an int"),
        ({"reward": "energy"}, "reward = 'energy'"),
        ({"margin_floor": -math.inf}, "must be finite"),
        ({"margin_floor": 0.5}, "must be <= 0"),
        ({"stride_length": 0.0}, "must be > 0"),
        ({"stride_length": -1.0}, "must be > 0"),
        ({"geometry": LegGeometry.default(6)}, "geometry has 6 legs"),
        ({"geometry": LegGeometry([0.5, 0.5, -0.5, -0.5], 0.4)}, "shorter than the stroke"),
        ({"geometry": LegGeometry([0.0, 0.0, 0.5, 0.5], 1.0)}, "reaches ahead"),
        ({"geometry": "default"}, "must be a LegGeometry"),
        ({"encoding": "raw", "snap_tol": -1e-6}, "snap_tol"),
        ({"full_info": 1}, "full_info must be a bool"),
        ({"static_info": None}, "static_info must be a bool"),
    ],
)
def test_bad_keywords_raise_at_construction(kwargs: dict[str, Any], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        gym.make(ENV_ID, **kwargs)


def test_bad_render_mode_raises() -> None:
    with pytest.raises(ValueError, match="render_mode = 'video'"):
        CreepingGaitEnv(render_mode="video")


def test_raw_encoding_allows_low_beta_but_not_creeping() -> None:
    env = gym.make(ENV_ID, encoding="raw", beta=0.6)
    env.reset(seed=0)
    for _ in range(20):
        env.reset()
        _, reward, *_, info = env.step(env.action_space.sample())
        assert not info["creeping"]
        assert info["optimum"] is None and info["regret"] is None
        assert float(reward) < 0.0


def test_reset_options_beta() -> None:
    env = gym.make(ENV_ID, beta_range=(0.8, 0.9))
    obs, info = env.reset(seed=0, options={"beta": 0.95})
    assert info["beta"] == 0.95 and obs[0] == np.float32(0.95)
    with pytest.raises(ValueError, match="creeping threshold"):
        env.reset(options={"beta": 0.5})


# ---------------------------------------------------------------------- actions
def test_non_finite_action_raises() -> None:
    env = gym.make(ENV_ID)
    env.reset(seed=0)
    for bad in (np.nan, np.inf, -np.inf):
        action = np.zeros(11, dtype=np.float32)
        action[3] = bad
        with pytest.raises(ValueError, match="non-finite"):
            env.step(action)
    with pytest.raises(ValueError, match=r"shape \(11,\)"):
        env.step(np.zeros(7, dtype=np.float32))


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
def test_out_of_box_action_is_clipped(encoding: str) -> None:
    env = CreepingGaitEnv(encoding=encoding)
    rng = np.random.default_rng(3)
    for _ in range(50):
        env.reset(seed=1)
        big = rng.uniform(-3.0, 3.0, env.action_space.shape).astype(np.float32)
        _, r_big, *_, i_big = env.step(big)
        env.reset(seed=1)
        _, r_clip, *_, i_clip = env.step(np.clip(big, -1.0, 1.0))
        assert r_big == r_clip
        assert i_big["gait"] == i_clip["gait"]


# --------------------------------------------------------------- reward and info
@pytest.mark.parametrize(
    "kwargs",
    [
        {"encoding": "ordered", "beta_range": (0.75, 1.0)},
        {"encoding": "raw", "beta_range": (0.75, 1.0)},
        {"encoding": "raw", "beta_range": (0.3, 1.0)},
    ],
    ids=str,
)
@pytest.mark.parametrize("static_info", [False, True])
def test_reward_is_exact_margin_of_info_gait(kwargs: dict[str, Any], static_info: bool) -> None:
    env = gym.make(ENV_ID, static_info=static_info, **kwargs)
    env.reset(seed=11)
    env.action_space.seed(11)
    n_floored = 0
    for _ in range(150):
        env.reset()
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert terminated and not truncated
        gait = GaitFormula.from_dict(info["gait"])
        exact = min_longitudinal_margin(gait)
        assert reward == max(exact, -1.0)
        assert info["floored"] == (exact < -1.0)
        n_floored += info["floored"]
        assert not interference(gait).interferes
        assert info["interference"] is False
        assert info["creeping"] == gait.is_creeping
        assert info["singular"] == gait.is_singular
        assert info["sequence"] == gait.sequence
        assert info["margin_longitudinal"] == (exact if math.isfinite(exact) else None)
        if static_info:
            static = min_static_margin(gait)
            assert info["margin_static"] == (static if math.isfinite(static) else None)
        else:  # not computed by default (the longitudinal reward does not need it)
            assert info["margin_static"] is None
        if kwargs["encoding"] == "ordered":
            assert info["creeping"]
    if kwargs["beta_range"][0] < 0.75:
        assert n_floored > 0  # low duty factors lift two feet of one side


def test_info_is_plain_json_and_documented_keys() -> None:
    env = gym.make(ENV_ID, encoding="raw", beta=0.8)
    env.reset(seed=0)
    seen_floored = False
    for _ in range(60):
        env.reset()
        *_, info = env.step(env.action_space.sample())
        assert set(info) == INFO_KEYS
        json.dumps(info, allow_nan=False)
        seen_floored |= info["margin_longitudinal"] is None
        if info["margin_longitudinal"] is None:  # -inf: not straddling the axis
            assert info["floored"]
        else:
            assert info["floored"] == (info["margin_longitudinal"] < -1.0)
        for key in ("creeping", "singular", "floored", "interference"):
            assert type(info[key]) is bool
        assert all(type(v) is float for vs in info["gait"].values() for v in vs)
    assert seen_floored


def test_optimum_and_regret() -> None:
    env = gym.make(ENV_ID, beta=0.9)
    env.reset(seed=0)
    *_, reward, _, _, info = env.step(env.action_space.sample())
    assert info["optimum"] == pytest.approx(0.15, abs=1e-12)
    assert info["regret"] == pytest.approx(info["optimum"] - float(reward), abs=1e-15)
    assert info["regret"] >= -1e-12
    assert info["table_i"] is not None


def test_sequence_optimum_vs_table_i() -> None:
    """With one-stride workspaces 1342 cannot reach Table I's 3/2 beta - 5/4 (the oracle
    gives 3/4 beta - 5/8 at beta = 0.9); two-stride ones can. The info keeps both."""
    one = LegGeometry([0.5, 0.5, -0.5, -0.5], 0.5)
    two = LegGeometry([1.0, 1.0, -1.0, -1.0], 1.0)
    keys = {"1423": (0.0, 1.0, -1.0), "1342": (1.0, -1.0, 0.0)}
    expected = {(one, "1423"): 0.15, (one, "1342"): 0.05, (two, "1423"): 0.15, (two, "1342"): 0.1}
    for geometry in (one, two):
        env = CreepingGaitEnv(beta=0.9, geometry=geometry)
        env.reset(seed=0)
        for seq, k in keys.items():
            action = np.array([*k, 0, 0, 0, 0, 0, 0, 0, 0], dtype=np.float32)
            assert env.encoding.decode(action, 0.9).sequence == seq
            env.reset()
            *_, info = env.step(action)
            assert info["sequence"] == seq
            assert info["table_i"] == pytest.approx({"1423": 0.15, "1342": 0.1}[seq])
            assert info["sequence_optimum"] == pytest.approx(expected[geometry, seq], abs=1e-9)
            assert info["optimum"] == pytest.approx(0.15, abs=1e-15)


def test_optimum_from_oracle_when_eq38_does_not_fit() -> None:
    """Front workspace [0, 0.95], hind [-1.5, -0.55]: Eq. 38 would need a <= 0.5 (front)
    and a >= 1 (hind) at beta = 0.9; the oracle decides (and finds less than 0.15)."""
    geometry = LegGeometry([0.475, 0.475, -1.025, -1.025], 0.475)
    env = CreepingGaitEnv(beta=0.9, geometry=geometry)
    assert not env.task.closed_form
    env.reset(seed=0)
    *_, info = env.step(env.action_space.sample())
    from creep_env.oracle import best_creeping_gait

    best = best_creeping_gait(4, 0.9, geometry)
    assert best.margin is not None and best.margin < 0.15
    assert info["optimum"] == pytest.approx(best.margin, abs=1e-12)


def test_static_reward_and_stride_length() -> None:
    lam = 0.4
    env_s = gym.make(ENV_ID, reward="static", encoding="raw")
    env_l = gym.make(ENV_ID, stride_length=lam, encoding="raw")
    env_s.reset(seed=2)
    env_l.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(40):
        a = rng.uniform(-1, 1, 7).astype(np.float32)
        env_s.reset()
        env_l.reset()
        _, r_s, *_, i_s = env_s.step(a)
        _, r_l, *_, i_l = env_l.step(a)
        gait = GaitFormula.from_dict(i_s["gait"])
        assert r_s == max(min_static_margin(gait), -1.0)
        assert i_s["regret"] is None
        assert r_l == pytest.approx(lam * max(min_longitudinal_margin(gait), -1.0), abs=1e-15)
        assert i_l["regret"] == pytest.approx(lam * i_l["optimum"] - float(r_l), abs=1e-15)


def test_lean_info() -> None:
    env = gym.make(ENV_ID, full_info=False)
    env.reset(seed=0)
    *_, info = env.step(env.action_space.sample())
    assert set(info) == INFO_KEYS
    assert info["margin_static"] is None and info["interference"] is False
    assert info["optimum"] == pytest.approx(0.15)  # closed form, no LP needed


@pytest.mark.parametrize("n_legs", [4, 6])
def test_task_evaluate_matches_library(n_legs: int) -> None:
    rng = np.random.default_rng(9)
    raw = make_encoding("raw", n_legs)
    ordered = make_encoding("ordered", n_legs)
    tasks = [
        GaitTask(n_legs=n_legs, encoding=e, static_info=True, full_info=False)
        for e in ("ordered", "raw")
    ]
    n_singular = 0
    for k in range(400):
        if k % 2:
            beta = float(rng.uniform(0.2, 1.0))
            gait = raw.decode(rng.uniform(-1, 1, raw.dim), beta)
        else:
            beta = float(rng.uniform(1 - 1 / n_legs, 1.0))
            a = rng.uniform(-1, 1, ordered.dim)
            a[n_legs - 1 : 2 * n_legs - 1][rng.random(n_legs) < 0.5] = -1.0  # singular gaps
            gait = ordered.decode(a, beta)
        task = tasks[k % 2]
        _, info = task.evaluate(beta, list(gait.gamma), list(gait.delta), list(gait.phi))
        m, st = min_longitudinal_margin(gait), min_static_margin(gait)
        assert info["margin_longitudinal"] == (m if math.isfinite(m) else None)
        assert info["margin_static"] == (st if math.isfinite(st) else None)
        assert info["creeping"] == gait.is_creeping
        assert info["singular"] == gait.is_singular
        assert info["sequence"] == gait.sequence
        n_singular += info["singular"]
    assert n_singular > 50


# ------------------------------------------------------------ dm_control-style
def test_same_seed_same_episodes() -> None:
    def run(seed: int) -> list[Any]:
        env = gym.make(ENV_ID, beta_range=(0.76, 0.99), encoding="raw")
        env.action_space.seed(seed)
        out: list[Any] = []
        obs, _ = env.reset(seed=seed)
        for _ in range(20):
            obs2, reward, *_, info = env.step(env.action_space.sample())
            out.append((obs.tolist(), obs2.tolist(), reward, info["gait"]))
            obs, _ = env.reset()
        return out

    assert run(5) == run(5)
    assert run(5) != run(6)


def test_observations_vary_with_beta_range_and_are_exact_contexts() -> None:
    env = gym.make(ENV_ID, beta_range=(0.76, 0.99))
    betas = []
    obs, info = env.reset(seed=0)
    for _ in range(50):
        assert env.observation_space.contains(obs)
        assert float(obs[0]) == info["beta"]  # float32 draw: the observation is the context
        assert 0.76 <= info["beta"] <= 0.99
        betas.append(info["beta"])
        obs, info = env.reset()
    assert len(set(betas)) == 50
    fixed = gym.make(ENV_ID, beta=0.8)
    assert {float(fixed.reset(seed=s)[0][0]) for s in range(5)} == {np.float32(0.8)}


def test_returned_arrays_do_not_share_memory() -> None:
    env = gym.make(ENV_ID, render_mode="ansi")
    obs0, _ = env.reset(seed=0)
    action = env.action_space.sample()
    obs1, _, _, _, info = env.step(action)
    assert not np.shares_memory(obs0, obs1)
    obs0[0] = -5.0
    obs1[0] = -5.0
    info["gait"]["phi"][1] = 0.123
    env.reset()
    obs2, *_, info2 = env.step(action)
    assert obs2[0] == np.float32(0.9)
    assert info2["gait"]["phi"][1] != 0.123
    assert "phi" in env.render()


# ------------------------------------------------------------------ rendering
def test_render_rgb_array() -> None:
    env = gym.make(ENV_ID, render_mode="rgb_array")
    env.reset(seed=0)
    blank = env.render()
    env.step(env.action_space.sample())
    frame = env.render()
    for img in (blank, frame):
        assert isinstance(img, np.ndarray) and img.dtype == np.uint8
        assert img.ndim == 3 and img.shape[2] == 3
    assert frame.std() > 10  # drawn, not empty


def test_render_ansi_summary() -> None:
    env = gym.make(ENV_ID, render_mode="ansi", beta=0.9)
    env.reset(seed=0)
    action = np.array([0, 1, -1, 0, -1, 0, -1, 0, 0, 0, 0], dtype=np.float32)
    env.step(action)
    text = env.render()
    assert isinstance(text, str)
    assert "1423 (crawl)" in text and "+0.150000" in text


# ------------------------------------------------------------------ docstring
def _table(doc: str, header: str) -> list[list[str]]:
    """Rows (cells stripped) of the Markdown table whose header row starts with ``header``."""
    lines = [ln.strip() for ln in doc.splitlines()]
    start = next(i for i, ln in enumerate(lines) if ln.startswith(header))
    rows = []
    for ln in lines[start + 2 :]:
        if not ln.startswith("|"):
            break
        cells = re.split(r"(?<!\\)\|", ln.strip("|"))
        rows.append([c.strip() for c in cells])
    return rows


def test_docstring_has_gymnasium_sections() -> None:
    doc = inspect.getdoc(CreepingGaitEnv) or ""
    headings = re.findall(r"^## (.+)$", doc, flags=re.M)
    expected = ["Description", "Action Space", "Observation Space", "Rewards"]
    expected += ["Starting State", "Episode End", "Info", "Arguments", "Version History"]
    assert headings == expected


def test_docstring_info_keys_match_info() -> None:
    doc = inspect.getdoc(CreepingGaitEnv) or ""
    section = doc.split("## Info", 1)[1].split("## Arguments", 1)[0]
    documented = set()
    for line in section.splitlines():
        if line.startswith("* "):
            documented |= set(re.findall(r"``(\w+)``", line.split(":", 1)[0]))
    env = CreepingGaitEnv()
    env.reset(seed=0)
    *_, info = env.step(env.action_space.sample())
    assert documented == set(info) == INFO_KEYS


def test_docstring_observation_table_matches_space() -> None:
    doc = inspect.getdoc(CreepingGaitEnv) or ""
    rows = _table(doc, "| Index | Observation")
    space = CreepingGaitEnv().observation_space
    assert len(rows) == space.shape[0]
    for k, (index, meaning, lo, hi) in enumerate(rows):
        assert int(index) == k
        assert "beta" in meaning
        assert float(lo) == space.low[k] and float(hi) == space.high[k]


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
def test_docstring_action_tables_match_encodings(encoding: str) -> None:
    doc = inspect.getdoc(CreepingGaitEnv) or ""
    section = doc.split(f'``encoding="{encoding}"``', 1)[1]
    rows = _table(section, "| Index | Action")
    enc = make_encoding(encoding, 4)
    assert [r[1] for r in rows] == enc.labels()
    assert [int(r[0]) for r in rows] == list(range(enc.dim))
    assert all(float(r[2]) == -1.0 and float(r[3]) == 1.0 for r in rows)
    assert enc.action_space.low.min() == -1.0 and enc.action_space.high.max() == 1.0


def test_docstring_arguments_table_matches_the_spec_and_signature() -> None:
    doc = inspect.getdoc(CreepingGaitEnv) or ""
    rows = _table(doc, "| Parameter")
    params = inspect.signature(CreepingGaitEnv.__init__, eval_str=True).parameters
    hints = typing.get_type_hints(TaskSpec)
    settings = {f.name: (f.default, hints[f.name]) for f in dataclasses.fields(TaskSpec)}
    settings["render_mode"] = (params["render_mode"].default, params["render_mode"].annotation)
    assert [p for p in params if p != "self"] == ["render_mode", "settings"]
    assert [r[0] for r in rows] == list(settings)
    for name, typ, default, _ in rows:
        value, annotation = settings[name]
        assert value == ast.literal_eval(default)
        if typ == "str" and typing.get_origin(annotation) is typing.Literal:
            assert all(isinstance(a, str) for a in typing.get_args(annotation))
            assert value in typing.get_args(annotation)
        else:
            documented = eval(typ.replace("\\|", "|"), {"LegGeometry": LegGeometry})
            assert documented == annotation, name


def test_core_import_needs_no_torch_sb3_or_matplotlib() -> None:
    import subprocess
    import sys

    code = (
        "import sys, gymnasium as gym, creep_env;"
        "env = gym.make('creep_env/CreepingGait-v0'); env.reset(seed=0);"
        "env.step(env.action_space.sample());"
        "v = gym.make_vec('creep_env/CreepingGait-v0', num_envs=2,"
        " vectorization_mode='vector_entry_point'); v.reset(seed=0);"
        "bad = [m for m in ('torch', 'stable_baselines3', 'matplotlib', 'mujoco')"
        " if m in sys.modules]; print(bad)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
