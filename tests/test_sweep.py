"""``creep sweep``: grid expansion, the process pool, skipping and resuming."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from agents.sweep import (
    LocalExecutor,
    RunResult,
    RunSpec,
    SerialExecutor,
    SweepError,
    expand,
    load_sweep,
    run_one,
    run_sweep,
)
from creep_env.cli import main


def base(name: str, algo: str) -> str:
    """The sweep's base config: the tiny one without a seed or discounting settings."""
    changes: dict[str, Any] = {"name": name, "algo": algo, "seed": None, "total_steps": 256}
    if algo == "random":  # a config holds the sections its algorithm reads
        changes |= {"ppo": None, "baseline.batch_size": 64}
    else:
        changes |= {"ppo.gamma": None, "ppo.gae_lambda": None}
    return tiny_yaml({**changes, "log.checkpoint_every": 0})


def setup(tmp_path: Path, algo: str = "random") -> Path:
    (tmp_path / "base.yaml").write_text(base(f"s_{algo}", algo))
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"out: {tmp_path / 'out'}\n"
        "seeds: 2\n"
        "groups:\n"
        "  - config: base.yaml\n"
        "    grid: {env.beta: [0.8, 0.9]}\n"
    )
    return sweep


def gaits(run_dir: str | Path) -> list[dict]:  # type: ignore[type-arg]
    ev = json.loads((Path(run_dir) / "evaluation.json").read_text())
    return [p["gait"] for p in ev["points"]]


def test_expand_a_grid(tmp_path: Path) -> None:
    specs = expand(load_sweep(setup(tmp_path)))
    assert len(specs) == 4
    dirs = {Path(s.run_dir).relative_to(tmp_path / "out").as_posix() for s in specs}
    assert dirs == {f"s_random/beta={b}/seed_{k}" for b in (0.8, 0.9) for k in (0, 1)}
    assert all(s.argv()[:3] == ["creep", "baseline", "random"] for s in specs)


@pytest.mark.parametrize(
    ("text", "msg"),
    [
        ("out: o\ngroups: []\n", "non-empty list"),
        ("out: o\nseeds: 0\ngroups: [{config: base.yaml}]\n", "seeds must be >= 1"),
        ("out: o\ngroups: [{config: base.yaml, grid: {seed: [1]}}]\n", "with 'seeds'"),
        ("out: o\ngroups: [{config: base.yaml, gird: {}}]\n", "unknown key 'gird'"),
        ("out: o\nextra: 1\ngroups: [{config: base.yaml}]\n", "unknown key 'extra'"),
        ("out: o\ngroups: [{config: base.yaml, grid: {env.beta: [0.5]}}]\n", "env.beta"),
    ],
)
def test_bad_sweep_files(tmp_path: Path, text: str, msg: str) -> None:
    setup(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    with pytest.raises(ValueError, match=msg):
        expand(load_sweep(bad))


def test_two_runs_in_one_folder_is_an_error(tmp_path: Path) -> None:
    setup(tmp_path)
    bad = tmp_path / "dup.yaml"
    bad.write_text("out: o\ngroups:\n  - config: base.yaml\n  - config: base.yaml\n")
    with pytest.raises(SweepError, match="share the folder"):
        expand(load_sweep(bad))


@pytest.mark.slow  # ~14 s (a process pool): with the slow tests (make test)
@pytest.mark.parametrize(
    "algo", ["random", pytest.param("ppo", marks=[pytest.mark.train, pytest.mark.slow])]
)
def test_pool_gives_the_same_runs_as_one_by_one(tmp_path: Path, algo: str) -> None:
    sweep = setup(tmp_path, algo)
    results = run_sweep(sweep, LocalExecutor(2), log=lambda _: None, compare=False)
    assert sorted(r.status for r in results) == ["done"] * 4
    specs = expand(load_sweep(sweep))
    for spec in specs:
        alone = tmp_path / "alone" / Path(spec.run_dir).relative_to(tmp_path / "out")
        assert main([*spec.argv(str(alone))[1:], "--quiet"]) == 0
        assert gaits(alone) == gaits(spec.run_dir)
    listed = json.loads((tmp_path / "out" / "sweep.json").read_text())["runs"]
    assert len(listed) == 4


class CrashAfter:
    """An executor that runs ``n`` specs and then fails like a killed process."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.ran: list[str] = []

    def map(self, fn, specs):  # type: ignore[no-untyped-def]
        for k, spec in enumerate(specs):
            if k == self.n:
                # a half-written run: header and curve, no evaluation
                Path(spec.run_dir).mkdir(parents=True)
                (Path(spec.run_dir) / "progress.csv").write_text("env_steps\n")
                raise KeyboardInterrupt
            self.ran.append(spec.run_dir)
            yield fn(spec)


class Recording(SerialExecutor):
    def __init__(self) -> None:
        self.ran: list[str] = []

    def map(self, fn, specs):  # type: ignore[no-untyped-def]
        for spec in specs:
            self.ran.append(spec.run_dir)
            yield fn(spec)


def test_interrupted_sweep_resumes_without_repeating(tmp_path: Path) -> None:
    sweep = setup(tmp_path)
    first = CrashAfter(2)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(sweep, first, log=lambda _: None)
    assert len(first.ran) == 2
    again = Recording()
    results = run_sweep(sweep, again, log=lambda _: None)
    assert not set(again.ran) & set(first.ran), "finished runs are not run again"
    assert len(again.ran) == 2
    assert sorted(r.status for r in results) == ["done", "done", "skipped", "skipped"]
    third = Recording()
    run_sweep(sweep, third, log=lambda _: None)
    assert third.ran == []


def test_run_one_refuses_a_folder_with_another_config(tmp_path: Path) -> None:
    sweep = setup(tmp_path)
    spec = expand(load_sweep(sweep))[0]
    other = RunSpec(spec.config, (("env.beta", 0.95),), spec.seed, spec.run_dir)
    Path(spec.run_dir).mkdir(parents=True)
    from agents.config import dump_config, load_config

    dump_config(load_config(spec.config, other.override_dict()), Path(spec.run_dir) / "config.yaml")
    (Path(spec.run_dir) / "best_action.json").write_text("{}")  # a result: never overwritten
    res = run_one(spec)
    assert isinstance(res, RunResult) and res.status == "failed"
    assert "another config" in res.error
    (Path(spec.run_dir) / "best_action.json").unlink()  # only a failed start: replaced
    assert run_one(spec).status == "done"


def test_sweep_cli_dry_run_and_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep = setup(tmp_path)
    assert main(["sweep", str(sweep), "--dry-run"]) == 0
    assert "4 runs" in capsys.readouterr().out
    assert main(["sweep", str(sweep), "--max-parallel", "0"]) == 2
    assert "--max-parallel must be >= 1" in capsys.readouterr().err
    assert main(["sweep", str(tmp_path / "nope.yaml")]) == 2
    assert "cannot read" in capsys.readouterr().err
