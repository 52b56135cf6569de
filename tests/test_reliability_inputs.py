"""Issue 10, bad input: D6 (one limit on legs), D7 (bounded coordinates, strict JSON),
D12 (numbers checked as numbers) and the minor input items (deep JSON, non-UTF-8 files,
one-line usage errors). Each defect is replayed as the issue describes it."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from creep_env.cli import main
from creep_env.enumeration import creeping_sequences
from creep_env.gait import COORD_LIMIT, MAX_LEGS, GaitError, GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.margins import min_longitudinal_margin
from creep_env.oracle import rank_sequences

CRAWL = {"beta": 0.9, "gamma": [0.9, 0.9, 0.0, 0.0], "phi": [0.0, 0.5, 0.9, 0.4]}


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse
        rc = int(exc.code or 0)
    out, err = capsys.readouterr()
    return rc, out, err


def _one_line_error(rc: int, err: str, *needles: str) -> None:
    assert rc == 2
    assert err.count("\n") == 1, err
    assert "Traceback" not in err and "internal error" not in err
    for n in needles:
        assert n in err, err


# ------------------------------------------------------------------ D6 legs
def _gait_of(n: int) -> dict[str, list[float]]:
    return {
        "beta": [0.999] * n,
        "gamma": [0.5] * n,
        "delta": [0.25, -0.25] * (n // 2),
        "phi": [0.0] + [k / n for k in range(1, n)],
    }


@pytest.mark.parametrize("n", [10, 1000, pytest.param(10**6, marks=pytest.mark.slow)])
def test_margin_refuses_too_many_legs_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], n: int
) -> None:
    f = tmp_path / "many.json"
    f.write_text(json.dumps(_gait_of(n)))
    t0 = time.perf_counter()
    rc, _, err = _run(["margin", str(f)], capsys)
    if f.stat().st_size > 1_000_000:  # the guarded reader refuses the file before its legs
        _one_line_error(rc, err, "many.json", "larger than 1,000,000 bytes")
    else:
        _one_line_error(rc, err, f"at most {MAX_LEGS}", "MAX_LEGS")
    assert time.perf_counter() - t0 < 30  # before: 1000 legs never finished


@pytest.mark.parametrize("legs", ["10", "2000", "1000000", "9" * 5000])
def test_table_refuses_too_many_legs_without_computing(
    capsys: pytest.CaptureFixture[str], legs: str
) -> None:
    rc, _, err = _run(["table", "--legs", legs], capsys)
    _one_line_error(rc, err, f"stops at {MAX_LEGS} legs")  # before: 4300 digits / factorial


def test_max_legs_is_enforced_everywhere() -> None:
    from agents.config import ConfigError, config_from_dict
    from creep_env.envs.creeping_gait import GaitTask

    n = MAX_LEGS + 2
    with pytest.raises(GaitError, match="MAX_LEGS"):
        GaitFormula(**_gait_of(n))
    with pytest.raises(GaitError, match="MAX_LEGS"):
        LegGeometry([0.0] * n, 1.0)
    with pytest.raises(GaitError, match="MAX_LEGS"):
        LegGeometry.default(n)
    with pytest.raises(GaitError, match="MAX_LEGS"):
        rank_sequences(n, 0.95)
    with pytest.raises(GaitError, match="MAX_LEGS"):
        creeping_sequences(n)
    with pytest.raises(ValueError, match="MAX_LEGS"):
        GaitTask(n_legs=n, beta=0.95)
    with pytest.raises(ConfigError, match=r"env\.n_legs"):
        config_from_dict({"env": {"n_legs": n, "beta": 0.95}})
    # the limit itself is accepted
    GaitFormula(**_gait_of(MAX_LEGS))
    LegGeometry.default(MAX_LEGS)


# ------------------------------------------------------------ D7 coordinates
def test_huge_delta_is_refused_not_a_wrong_margin(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "huge.json"
    f.write_text(json.dumps({**CRAWL, "delta": [1e308, -1e308, 1e308, -1e308]}))
    for extra in ([], ["--json"]):
        rc, out, err = _run(["margin", str(f), *extra], capsys)
        _one_line_error(rc, err, "delta[0]", "outside")
        assert out == ""  # before: a bare NaN in --json, margin 0 or -0.15 instead of +0.15


@pytest.mark.parametrize("d", [1e-3, 0.25, 1e3, COORD_LIMIT])
def test_margin_is_exact_up_to_the_coordinate_limit(d: float) -> None:
    gait = GaitFormula(delta=[d, -d, d, -d], **CRAWL)
    assert min_longitudinal_margin(gait) == pytest.approx(0.15, abs=1e-12)


def test_every_coordinate_is_bounded() -> None:
    with pytest.raises(GaitError, match="gamma"):
        GaitFormula(beta=0.9, gamma=[2 * COORD_LIMIT, 0, 0, 0], delta=[1, -1, 1, -1], phi=[0] * 4)
    with pytest.raises(GaitError, match="hip_x"):
        LegGeometry([2 * COORD_LIMIT, 0.0, 0.0, 0.0], 1.0)
    with pytest.raises(GaitError, match="reach"):
        LegGeometry([0.0] * 4, 2 * COORD_LIMIT)
    with pytest.raises(GaitError, match="half_width"):
        LegGeometry([0.0] * 4, 1.0, 2 * COORD_LIMIT)


def test_json_out_is_strict(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "gait.json"
    f.write_text(json.dumps({**CRAWL, "delta": [COORD_LIMIT, -COORD_LIMIT] * 2}))
    rc, out, _ = _run(["margin", str(f), "--json"], capsys)
    assert rc == 0
    json.loads(out, parse_constant=lambda c: pytest.fail(f"non-standard JSON constant {c}"))


# --------------------------------------------------------- D12 numbers
@pytest.mark.parametrize(
    ("geometry", "needle"),
    [
        ({"hip_x": "1234", "reach": 1}, "hip_x must be a list of numbers"),
        ({"hip_x": [1, 1, -1, -1], "reach": "1"}, "reach must be a list of numbers"),
        ({"hip_x": [1, 1, -1, -1], "reach": True}, "reach must be a list of numbers"),
        ({"hip_x": [1, 1, -1, "-1"], "reach": 1}, "hip_x[3] must be a number"),
        ({"hip_x": [1, 1, -1, [-1]], "reach": 1}, "hip_x[3] must be a number"),
        ({"hip_x": {"a": 1, "b": 2, "c": 3}, "reach": 1}, "hip_x must be a list of numbers"),
        ({"hip_x": [1, 1, -1, -1], "reach": [1, 1, 1, False]}, "reach[3] must be a number"),
        ({"hip_x": [1, 1, -1, -1], "reach": 1, "half_width": "0.25"}, "half_width[0] must be"),
        ({"hip_x": [1, 1, -1, -1]}, "missing key(s) reach"),
        ([1, 2, 3], "must be a JSON object"),
    ],
)
def test_geometry_numbers_are_numbers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], geometry: object, needle: str
) -> None:
    f = tmp_path / "geo.json"
    f.write_text(json.dumps(geometry))
    rc, _, err = _run(["table", "--geometry", str(f)], capsys)
    _one_line_error(rc, err, str(f), needle)  # before: "1234" was read as [1, 2, 3, 4]


@pytest.mark.parametrize(
    ("key", "value"),
    [("gamma", "0.9"), ("gamma", [0.9, 0.9, 0.0, "0"]), ("gamma", [0.9, 0.9, 0.0, True]),
     ("phi", [0.0, 0.5, 0.9, [0.4]]), ("delta", {"a": 1, "b": 2, "c": 3, "d": 4}),
     ("beta", "0.9"), ("beta", True), ("beta", [0.9, 0.9, 0.9, None])],
)  # fmt: skip
def test_gait_numbers_are_numbers(key: str, value: object) -> None:
    data = {**CRAWL, "delta": [0.25, -0.25, 0.25, -0.25], key: value}
    with pytest.raises(GaitError, match=key):
        GaitFormula.from_dict(data)


def test_numpy_numbers_still_accepted() -> None:
    g = GaitFormula(
        np.float32(0.9), np.array([0.9, 0.9, 0.0, 0.0]), (0.25, -0.25, 0.25, -0.25),
        [np.float64(0), 0.5, 0.9, 0.4],
    )  # fmt: skip
    assert g.sequence == "1423"
    assert LegGeometry(np.array([1.0, 1.0, -1.0, -1.0]), np.int64(1)).reach == (1.0,) * 4


# ------------------------------------------------------------- minor items
def test_deep_json_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "deep.json"
    f.write_text("[" * 100_000 + "]" * 100_000)
    rc, _, err = _run(["margin", str(f)], capsys)
    _one_line_error(rc, err, str(f), "nested too deeply")
    rc, _, err = _run(["table", "--geometry", str(f)], capsys)
    _one_line_error(rc, err, str(f), "nested too deeply")


def test_non_utf8_error_names_the_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "latin1.json"
    f.write_bytes(b'{"beta": 0.9, "x": "\xe9"}')
    rc, _, err = _run(["margin", str(f)], capsys)
    _one_line_error(rc, err, str(f), "not UTF-8")
    rc, _, err = _run(["table", "--geometry", str(f)], capsys)
    _one_line_error(rc, err, str(f), "not UTF-8")


@pytest.mark.parametrize(
    "argv", [["margin", "--nope"], ["table", "--legs"], ["nocommand"], [], ["train", "--seed", "x"]]
)
def test_usage_errors_are_one_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    rc, out, err = _run(argv, capsys)
    _one_line_error(rc, err, "error:", "--help")
    assert out == ""


def test_usage_error_one_line_from_the_installed_command() -> None:
    res = subprocess.run(
        [sys.executable, "-m", "creep_env.cli", "table", "--legs"],
        capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "expected one argument" in res.stderr


# --------------------------------------------------- D10 and the env's minor items
def test_beta_one_is_refused_by_the_environments() -> None:
    import gymnasium as gym

    import creep_env.envs  # noqa: F401

    for kwargs in ({"beta": 1.0}, {"beta": 1.0, "encoding": "raw"}):
        with pytest.raises(ValueError, match="no foot is ever lifted"):
            gym.make("creep_env/CreepingGait-v0", **kwargs)
    env = gym.make("creep_env/CreepingGait-v0", beta_range=(0.8, 0.9))
    with pytest.raises(ValueError, match="no foot is ever lifted"):
        env.reset(seed=0, options={"beta": 1.0})
    # a range up to 1 never draws beta = 1: before, random search at beta = 1 was paid
    # 1.10, more than any creeping gait (optimum None, creeping True)
    from creep_env.envs.creeping_gait import GaitTask

    task = GaitTask(beta_range=(1.0 - 1e-7, 1.0), encoding="raw")
    rng = np.random.default_rng(0)
    assert all(task.sample_beta(rng) < 1.0 for _ in range(2000))
    assert (task.sample_betas(rng, 5000) < 1.0).all()


def test_step_after_the_episode_ended_needs_a_reset() -> None:
    import gymnasium as gym

    import creep_env.envs  # noqa: F401

    env = gym.make("creep_env/CreepingGait-v0")
    env.reset(seed=0)
    *_, terminated, _, _ = env.step(env.action_space.sample())
    assert terminated
    with pytest.raises(gym.error.ResetNeeded, match="reset"):
        env.step(env.action_space.sample())  # before: evaluated again
    env.reset()
    env.step(env.action_space.sample())


@pytest.mark.parametrize("action", [0.5, np.float32(0.5), np.array(0.5), 1])
def test_scalar_action_is_a_shape_error(action: object) -> None:
    import gymnasium as gym

    import creep_env.envs  # noqa: F401

    env = gym.make("creep_env/CreepingGait-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(11,\)"):  # before: TypeError not iterable
        env.step(action)
