"""agents.leaderboard: rliable's statistics, matching runs to ids, the outputs."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from agents.leaderboard import bootstrap_ci, iqm, main, task_of
from creep_env.envs import CONTEXT_ENV_ID, ENV_ID, HEXAPOD_ENV_ID, RAW_ENV_ID
from creep_env.scores import score_refs


def test_iqm_is_the_mean_of_the_middle_half() -> None:
    assert iqm([0, 1, 2, 3, 100]) == pytest.approx(2.0)  # trims one of five at each end
    assert iqm([1, 2, 3, 4, 5, 6, 7, 8]) == pytest.approx(4.5)
    assert iqm([0.3]) == pytest.approx(0.3)


def test_bootstrap_interval_covers_and_is_stratified() -> None:
    rng = np.random.default_rng(0)
    x = rng.normal(0.5, 0.1, size=50)
    lo, hi = bootstrap_ci([x])
    assert lo < iqm(x) < hi and hi - lo < 0.1
    assert bootstrap_ci([[1.0] * 5, [0.0] * 5]) == (pytest.approx(0.5), pytest.approx(0.5))
    assert bootstrap_ci([[0.2, 0.4]]) == bootstrap_ci([[0.2, 0.4]])  # fixed seed


def test_bootstrap_is_scipys_percentile_bootstrap_with_strata() -> None:
    """The same resamples as ``scipy.stats.bootstrap`` (one sample per stratum, drawn in
    order from the same generator), so the same interval; ours also takes one-run strata."""
    from scipy.stats import bootstrap, trim_mean

    def pooled_iqm(*groups: NDArray[np.float64], axis: int = -1) -> NDArray[np.float64]:
        return np.asarray(trim_mean(np.concatenate(groups, axis=axis), 0.25, axis=axis))

    rng = np.random.default_rng(1)
    for sizes in ([5], [5, 5, 5], [3, 7], [2, 10, 4]):
        groups = [rng.uniform(0.0, 1.0, n) for n in sizes]
        ref = bootstrap(groups, pooled_iqm, n_resamples=2000, method="percentile",
                        rng=np.random.default_rng(7), vectorized=True, paired=False)  # fmt: skip
        ci = ref.confidence_interval
        assert bootstrap_ci(groups, n_boot=2000, seed=7) == (
            pytest.approx(ci.low, abs=1e-15),
            pytest.approx(ci.high, abs=1e-15),
        )
    with pytest.raises(ValueError, match="two or more observations"):
        bootstrap([[0.3], [0.2, 0.4]], pooled_iqm, method="percentile", vectorized=True)
    lo, hi = bootstrap_ci([[0.3], [0.2, 0.4]])
    assert 0.2 <= lo <= hi <= 0.4


@pytest.mark.parametrize(
    ("env", "expected"),
    [
        ({"beta": 0.9, "encoding": "ordered", "n_legs": 4}, ENV_ID),
        ({"beta": 0.9, "encoding": "raw", "n_legs": 4}, RAW_ENV_ID),
        (
            {"beta": None, "beta_range": [0.76, 0.98], "encoding": "ordered", "n_legs": 4},
            CONTEXT_ENV_ID,
        ),
        ({"beta": 0.9, "encoding": "ordered", "n_legs": 6}, HEXAPOD_ENV_ID),
        ({"beta": 0.85, "encoding": "ordered", "n_legs": 4}, None),
        ({"beta": 0.9, "encoding": "ordered", "n_legs": 4, "kwargs": {"margin_floor": -2}}, None),
    ],
)
def test_task_of(env: dict[str, Any], expected: str | None) -> None:
    assert task_of({"env": env}) == expected


def _fake_run(root: Path, name: str, algo: str, seed: int, reward: float, ok: bool) -> None:
    run = root / name / "default" / f"seed_{seed}"
    run.mkdir(parents=True)
    data = {
        "algo": algo, "seed": seed, "success": ok, "ratio_min": reward / 0.15,
        "env_steps": 1000, "wall_time": 2.0, "steps_to_success": 500 if ok else None,
        "wall_to_success": 1.0 if ok else None, "sequences": ["1423"],
        "config": {"env": {"beta": 0.9, "encoding": "ordered", "n_legs": 4}},
        "points": [{"beta": 0.9, "reward": reward}],
    }  # fmt: skip
    (run / "evaluation.json").write_text(json.dumps(data))


def test_end_to_end_tables(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for seed, r in enumerate([0.15, 0.15, 0.149, 0.10, 0.15]):
        _fake_run(tmp_path / "runs", "g.ppo", "ppo", seed, r, r > 0.149)
    rnd = score_refs()[ENV_ID].random[0]
    for seed in range(3):
        _fake_run(tmp_path / "runs", "g.random", "random", seed, rnd, False)
    assert main([str(tmp_path / "runs"), "--out", str(tmp_path / "out")]) == 0
    summary = json.loads((tmp_path / "out" / "leaderboard.json").read_text())
    cell = next(c for c in summary["cells"] if c["algo"] == "ppo")
    assert cell["n_seeds"] == 5 and cell["n_success"] == 3 and cell["iqm"] < 1.0
    assert cell["steps_to_99_median"] == 500
    rcell = next(c for c in summary["cells"] if c["algo"] == "random")
    assert rcell["iqm"] == pytest.approx(0.0, abs=1e-12)
    assert (tmp_path / "out" / "leaderboard.png").stat().st_size > 1000
    assert "| `creep_env/CreepingGait-v0` | ppo | 5 |" in capsys.readouterr().out
    assert main([str(tmp_path / "nope"), "--out", str(tmp_path / "o")]) == 2


def test_benchmark_sweep_covers_every_formula_id_and_algorithm(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """configs/benchmark/sweep.yaml: 5 seeds of every algorithm on every formula-based id
    (the searches on the fixed-beta ones), each run on its id's configuration."""
    from agents.config import config_to_dict, load_config
    from agents.sweep import expand, load_sweep
    from creep_env.envs import ENV_IDS, MUJOCO_ENV_ID

    repo = Path(__file__).resolve().parents[1]
    monkeypatch.chdir(repo)
    specs = expand(load_sweep("configs/benchmark/sweep.yaml"))
    seen: dict[tuple[str, str], set[int]] = {}
    for spec in specs:
        cfg = load_config(spec.config, {**dict(spec.overrides), "seed": spec.seed})
        env_id = task_of(config_to_dict(cfg))
        assert env_id is not None and cfg.name == f"{env_id.removeprefix('creep_env/')}.{cfg.algo}"
        seen.setdefault((env_id, cfg.algo), set()).add(spec.seed)
    for env_id in ENV_IDS:
        if env_id == MUJOCO_ENV_ID:
            continue
        for algo in ("ppo", "a2c", "sac", "td3", "cma", "random"):
            if algo in ("cma", "random") and env_id == CONTEXT_ENV_ID:
                assert (env_id, algo) not in seen
                continue
            assert seen[(env_id, algo)] == set(range(5)), (env_id, algo)
