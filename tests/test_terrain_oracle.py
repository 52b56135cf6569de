"""The terrain oracle (``creep_env.terrain_oracle``): the flat-ground value, replay in the
env to 1e-9, brute force over a grid of decisions, and the ``creep terrain`` commands."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import numpy as np
import pytest

from creep_env.cli import main
from creep_env.envs.terrain import CreepingGaitTerrainEnv
from creep_env.envs.walk import GaitController
from creep_env.paper import eq78_gait
from creep_env.terrain import Terrain
from creep_env.terrain_oracle import OracleResult, replay_plan, solve_terrain


def _replay(res: OracleResult, terrain: Terrain, **settings: float) -> tuple[float, dict]:  # type: ignore[type-arg]
    env = CreepingGaitTerrainEnv(**settings)
    env.reset(options={"terrain": terrain, "positions": res.settings["start"]})
    return replay_plan(env, res.plan)


def test_flat_ground_from_eq78_is_the_walking_optimum() -> None:
    env = CreepingGaitTerrainEnv(density=0.0)
    start = GaitController(eq78_gait(2 / 2.1), env.task, 2.1).start()["positions"]
    res = solve_terrain(Terrain.flat(), start, warmup=0.0, window=2.0, steps=8)
    assert res.status == "optimal"
    assert res.value == pytest.approx((3 * 0.9 - 1) / 4, abs=1e-9)
    assert res.duality_gap < 1e-9
    ret, info = _replay(res, Terrain.flat(), warmup=0.0, window=2.0)
    assert ret == pytest.approx(res.value, abs=1e-9) and not info["fell"]


@pytest.mark.parametrize("seed", [3, 4])
def test_generated_terrain_replays_to_the_oracle_value(seed: int) -> None:
    env = CreepingGaitTerrainEnv(warmup=0.0, window=2.0)
    env.reset(seed=seed)
    start = [float(v) for v in env.walk.state.p[0]]
    res = solve_terrain(env.terrain, start, warmup=0.0, window=2.0, steps=8)
    assert res.status == "optimal" and res.value > 0.0
    assert any(env.terrain.holes)
    ret, info = _replay(res, env.terrain, warmup=0.0, window=2.0)
    assert ret == pytest.approx(res.value, abs=1e-9)
    assert info["hole"] == 0 and not info["fell"]


def _brute_force(env: CreepingGaitTerrainEnv, grid: list[tuple[float, float]]) -> float:
    """The best return of every decision sequence on ``grid`` (depth-first, copying the
    env at each decision)."""
    best = -np.inf
    stack = [(pickle.dumps(env), 0.0)]
    while stack:
        blob, total = stack.pop()
        for a in grid:
            e = pickle.loads(blob)
            _, r, done, _, _ = e.step(np.array(a, np.float32))
            if done:
                best = max(best, total + float(r))
            else:
                stack.append((pickle.dumps(e), total + float(r)))
    return best


@pytest.mark.slow
def test_oracle_bounds_brute_force_on_a_small_instance() -> None:
    # warmup 0: every walk with a positive score creeps, so the oracle bounds them all
    settings = {"beta": 0.8, "warmup": 0.0, "window": 0.5}
    terrain = Terrain.from_dict({"left": [[2.05, 2.3]], "right": [[1.9, 2.2]]})
    env = CreepingGaitTerrainEnv(**settings)
    env.reset(options={"terrain": terrain, "positions": [1.7, 1.2, -0.3, -0.8]})
    grid = [(a0, a1) for a0 in (-1.0, 0.0, 1.0) for a1 in (0.0, 1.0)]
    brute = _brute_force(env, grid)
    res = solve_terrain(terrain, [1.7, 1.2, -0.3, -0.8], steps=6, **settings)
    assert res.status == "optimal" and res.value > 0.0
    assert brute <= res.value + 1e-9
    assert brute > 0.0  # the grid finds a crossing too
    ret, _ = _replay(res, terrain, **settings)
    assert ret == pytest.approx(res.value, abs=1e-9)


def test_cli_generate_oracle_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    flags = ["--warmup", "0", "--window", "1.5"]
    assert main(["terrain", "generate", "--seed", "3", *flags]) == 0
    gen = tmp_path / "t.json"
    gen.write_text(capsys.readouterr().out)
    out = tmp_path / "o.json"
    assert main(["terrain", "oracle", str(gen), *flags, "--steps", "7", "--out", str(out)]) == 0
    assert "optimal" in capsys.readouterr().out
    assert main(["terrain", "replay", str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert abs(rep["difference"]) <= 1e-9 and not rep["fell"]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["terrain", "oracle", "missing.json"], "cannot read"),
        (["terrain", "replay", "bad.json"], "not JSON"),
        (["terrain", "oracle", "hole.json"], "left[0]"),
    ],
)
def test_cli_bad_input_is_one_line_and_exit_2(
    argv: list[str], words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.json").write_text("{")
    (tmp_path / "hole.json").write_text('{"left": [[2, 1]]}')
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and "\n" not in err
