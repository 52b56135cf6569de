"""Restarts (``restarts.candidates``): best of several starts within one budget.

The kept candidate must be trained exactly as its uninterrupted run would have been,
the choice must follow the reward at the selection step, the budget must count every
candidate's steps, and a killed run must resume at any stage without training a
stopped candidate again.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from agents.config import ConfigError, config_from_dict, dump_config, load_config
from agents.runs import read_curve
from creep_env.cli import main

RESTARTS = {
    "restarts.candidates": 3,
    "restarts.select_at": 128,
    "env.encoding": "ordered",
    "log.checkpoint_every": 64,  # a candidate killed on its way to 128 has one to resume
}


def _config(tmp_path: Path, **changes: object) -> Path:
    p = tmp_path / "restarts.yaml"
    p.write_text(tiny_yaml({**RESTARTS, **changes}), encoding="utf-8")
    return p


def _evaluation(run: Path) -> dict:  # type: ignore[type-arg]
    return json.loads((run / "evaluation.json").read_text(encoding="utf-8"))


def _gaits(run: Path) -> list[dict]:  # type: ignore[type-arg]
    return [p["gait"] for p in _evaluation(run)["points"]]


def test_candidate_seeds_are_distinct_and_reproducible() -> None:
    from agents.restarts import candidate_config, candidate_seeds

    restarts = {"candidates": 4, "select_at": 256}
    ppo = {"n_steps": 4}  # rollouts of 64 * 4 = 256 env steps
    cfg = config_from_dict({"restarts": restarts, "seed": 7, "ppo": ppo})
    seeds = candidate_seeds(cfg)
    assert seeds == candidate_seeds(cfg) and len(set(seeds)) == 4
    assert all(0 <= s < 2**32 for s in seeds)
    assert candidate_seeds(config_from_dict({"restarts": restarts, "ppo": ppo})) != seeds
    sub = candidate_config(cfg, seeds[1])
    assert sub.seed == seeds[1] and sub.restarts.candidates == 1
    assert sub.total_steps == cfg.total_steps - 3 * 256


@pytest.mark.parametrize(
    ("restarts", "needle"),
    [
        ({"candidates": 2, "select_at": 0}, "must be > 0"),
        ({"candidates": 4, "select_at": 128}, "candidates * select_at = 512 must be < total_steps"),
        ({"candidates": 2, "select_at": 100}, "not a whole number of rollouts"),
        ({"candidates": 0, "select_at": 64}, "restarts.candidates"),
    ],
)
def test_bad_restarts_are_one_line_config_errors(restarts: dict, needle: str) -> None:  # type: ignore[type-arg]
    data = {"total_steps": 512, "ppo": {"n_envs": 16, "n_steps": 4, "batch_size": 32}}
    with pytest.raises(ConfigError, match="restarts") as exc:
        config_from_dict({**data, "restarts": restarts}, "x.yaml")
    assert needle in str(exc.value) and "\n" not in str(exc.value)


def test_restarts_are_for_trained_algorithms() -> None:
    with pytest.raises(ConfigError, match="restarts are for trained algorithms"):
        config_from_dict({"algo": "cma", "restarts": {"candidates": 2, "select_at": 256}})


@pytest.mark.train
def test_the_best_candidate_is_kept_and_trained_as_its_own_run(tmp_path: Path) -> None:
    from agents.restarts import candidate_config

    cfg_path = _config(tmp_path)
    run = tmp_path / "run"
    assert (
        main(["train", "--config", str(cfg_path), "--seed", "5", "--out", str(run), "--quiet"]) == 0
    )
    sel = json.loads((run / "selection.json").read_text(encoding="utf-8"))
    margins = {c["seed"]: c["margin_mean"] for c in sel["candidates"]}
    assert len(margins) == 3 and all(c["env_steps"] == 128 for c in sel["candidates"])
    kept = sel["kept_seed"]
    assert margins[kept] == max(margins.values())
    for seed, margin in margins.items():  # each margin is its candidate's curve at 128
        rows = read_curve(run / "candidates" / f"seed_{seed}" / "progress.csv")
        assert float(next(r for r in rows if r["env_steps"] == "128")["margin_mean"]) == margin
        steps = [int(r["env_steps"]) for r in rows]
        assert (max(steps) > 128) == (seed == kept), "only the kept one trains past 128"

    # the kept candidate, trained uninterrupted as an ordinary run, learns the same gait
    alone = tmp_path / "alone.yaml"
    cfg = candidate_config(load_config(cfg_path, overrides=["seed=5"]), kept)
    dump_config(cfg, alone)
    single = tmp_path / "single"
    assert main(["train", "--config", str(alone), "--out", str(single), "--quiet"]) == 0
    assert _gaits(run) == _gaits(single)

    ev = _evaluation(run)
    assert ev["env_steps"] == 512 == 2 * 128 + _evaluation(single)["env_steps"]
    shifted = [int(r["env_steps"]) for r in read_curve(run / "progress.csv")]
    own = [int(r["env_steps"]) for r in read_curve(single / "progress.csv")]
    assert shifted == [s + 256 for s in own], "the curve counts the other candidates first"

    # the run's model is the kept candidate's, for creep evaluate
    assert main(["evaluate", str(run), "--out", str(tmp_path / "ev")]) == 0
    again = json.loads((tmp_path / "ev" / "evaluate.json").read_text())
    assert [p["gait"] for p in again["points"]] == _gaits(run)

    # compare sees one run, not its candidates
    assert main(["compare", str(run), "--out", str(tmp_path / "cmp")]) == 0
    groups = json.loads((tmp_path / "cmp" / "compare.json").read_text())["groups"]
    assert [g["n_runs"] for g in groups] == [1]


@pytest.mark.train
@pytest.mark.slow  # three tiny runs: with the slow tests (make test)
def test_a_killed_restarts_run_resumes_at_every_stage(tmp_path: Path) -> None:
    cfg_path = _config(tmp_path)
    full = tmp_path / "full"
    args = ["--config", str(cfg_path), "--seed", "2", "--quiet"]
    assert main(["train", *args, "--out", str(full)]) == 0
    sel = json.loads((full / "selection.json").read_text(encoding="utf-8"))
    kept = sel["kept_seed"]

    # killed after the selection, while the kept candidate trained on
    after = tmp_path / "after"
    assert main(["train", *args, "--out", str(after)]) == 0
    for f in ("evaluation.json", "model.zip", "progress.csv"):
        (after / f).unlink(missing_ok=True)
    stopped = {p: p.stat().st_mtime_ns for p in (after / "candidates").rglob("step_128.zip")}
    assert main(["train", "--resume", str(after), "--quiet"]) == 0
    assert _gaits(after) == _gaits(full)
    assert {p: p.stat().st_mtime_ns for p in stopped} == stopped, "no candidate retrained"

    # killed before the selection: the last candidate never started, the second was
    # on its way (a checkpoint at 64, none at 128)
    before = tmp_path / "before"
    assert main(["train", *args, "--out", str(before)]) == 0
    last, second = sel["candidates"][-1]["seed"], sel["candidates"][1]["seed"]
    for f in ("evaluation.json", "model.zip", "progress.csv", "selection.json"):
        (before / f).unlink(missing_ok=True)
    shutil.rmtree(before / "candidates" / f"seed_{last}")
    for seed in {kept, second} - {last}:  # back to the stop (kept) or to 64 (second)
        keep = "step_64." if seed == second else "step_128."
        for ck in (before / "candidates" / f"seed_{seed}" / "checkpoints").iterdir():
            if int(ck.name.split(".")[0][5:]) > int(keep[5:-1]):
                ck.unlink()
    assert main(["train", "--resume", str(before), "--quiet"]) == 0
    again = json.loads((before / "selection.json").read_text(encoding="utf-8"))
    assert again["kept_seed"] == kept
    key = ("seed", "env_steps", "margin_mean")  # not the seconds
    assert [[c[k] for k in key] for c in again["candidates"]] == [
        [c[k] for k in key] for c in sel["candidates"]
    ]
    assert _gaits(before) == _gaits(full)


@pytest.mark.train
def test_on_the_budget_schedule_the_kept_candidate_is_its_run_cut_short(tmp_path: Path) -> None:
    from agents.restarts import candidate_config, kept_steps

    cfg_path = _config(tmp_path, **{"restarts.schedule": "budget"})
    run = tmp_path / "run"
    assert (
        main(["train", "--config", str(cfg_path), "--seed", "1", "--out", str(run), "--quiet"]) == 0
    )
    kept = json.loads((run / "selection.json").read_text(encoding="utf-8"))["kept_seed"]
    cfg = load_config(cfg_path, overrides=["seed=1"])
    alone, single = tmp_path / "alone.yaml", tmp_path / "single"
    dump_config(candidate_config(cfg, kept), alone)  # the whole 512 steps, uninterrupted
    assert main(["train", "--config", str(alone), "--out", str(single), "--quiet"]) == 0
    stop = kept_steps(cfg)
    assert stop == 256 and _evaluation(run)["env_steps"] == 512

    def curve(path: Path, upto: int) -> list[tuple[str, str]]:
        rows = read_curve(path / "progress.csv")
        return [(r["env_steps"], r["margin_mean"]) for r in rows if int(r["env_steps"]) <= upto]

    assert curve(run / "candidates" / f"seed_{kept}", stop) == curve(single, stop)
    assert curve(run / "candidates" / f"seed_{kept}", 10**9)[-1][0] == str(stop)
    final = float(curve(single, stop)[-1][1])  # the run's gait is the single run's at 256
    assert _evaluation(run)["points"][0]["margin"] == pytest.approx(final, abs=1e-12)


@pytest.mark.train
def test_a_restarts_run_is_not_started_over_without_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg_path = _config(tmp_path, **{"restarts.candidates": 2})
    run = tmp_path / "run"
    assert main(["train", "--config", str(cfg_path), "--out", str(run), "--quiet"]) == 0
    (run / "evaluation.json").unlink()
    capsys.readouterr()
    assert main(["train", "--config", str(cfg_path), "--out", str(run), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
