"""Issue 10, kills with real processes (D1, D2, D3): ``creep sweep`` and ``creep train``
run as subprocesses, are killed by pid (SIGKILL / SIGTERM) at a moment found by polling
the run folders, and must leave nothing running, nothing lost and nothing counted twice.
Every wait is a poll with a time-out, so a loaded machine only makes them slower."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

pytest.importorskip("yaml")
pytest.importorskip("stable_baselines3")

from train_configs import tiny_yaml

from agents.runs import read_curve
from creep_env.cli import main

pytestmark = [pytest.mark.slow, pytest.mark.train]

if not Path("/proc/self/task").is_dir():  # pragma: no cover
    pytest.skip("needs /proc (Linux) to find the workers", allow_module_level=True)

TIMEOUT = 600.0
"""Seconds any one wait may take (a generous bound for a loaded 2-core machine)."""


def tiny(steps: int, every: int) -> str:
    """The tiny config with ``steps`` total steps and a checkpoint every ``every``."""
    return tiny_yaml({"total_steps": steps, "log.checkpoint_every": every})


def wait_for(cond: Callable[[], bool], what: str, timeout: float = TIMEOUT) -> None:
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            pytest.fail(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(0.2)


def descendants(pid: int) -> set[int]:
    out: set[int] = set()
    todo = [pid]
    while todo:
        p = todo.pop()
        for task in Path(f"/proc/{p}/task").glob("*"):
            try:
                kids = (task / "children").read_text().split()
            except OSError:
                continue
            for k in map(int, kids):
                if k not in out:
                    out.add(k)
                    todo.append(k)
    return out


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


def creep(*args: str, cwd: Path, log: Path) -> subprocess.Popen[bytes]:
    with open(log, "wb") as fh:
        return subprocess.Popen(
            [sys.executable, "-m", "creep_env.cli", *args],
            cwd=cwd, stdout=fh, stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip


def cleanup(proc: subprocess.Popen[bytes], pids: set[int]) -> None:
    for p in [proc.pid, *pids]:
        if alive(p):
            os.kill(p, signal.SIGKILL)
    proc.wait(timeout=60)


def steps(run: Path) -> list[int]:
    return [int(r["env_steps"]) for r in read_curve(run / "progress.csv")]


def gaits(run: Path) -> list[object]:
    return [p["gait"] for p in json.loads((run / "evaluation.json").read_text())["points"]]


def manifests(root: Path) -> list[Path]:
    return list(root.rglob("checkpoints/step_*.json"))


def write_sweep(tmp_path: Path, steps_: int, every: int) -> Path:
    (tmp_path / "tiny.yaml").write_text(tiny(steps_, every))
    s = tmp_path / "sweep.yaml"
    s.write_text(
        f"out: {tmp_path / 'out'}\nseeds: 2\ngroups:\n  - config: {tmp_path / 'tiny.yaml'}\n"
        "    grid: {env.beta: [0.85, 0.9]}\n"
    )
    return s


def reference(tmp_path: Path, steps_: int, every: int, beta: float, seed: int) -> Path:
    cfg = tmp_path / "ref.yaml"
    cfg.write_text(tiny(steps_, every))
    ref = tmp_path / f"ref_{beta}_{seed}"
    argv = ["train", "--config", str(cfg), "--out", str(ref), "--quiet", "--seed", str(seed)]
    assert main([*argv, "--set", f"env.beta={beta}"]) == 0
    return ref


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_killed_sweep_leaves_no_worker_and_a_rerun_finishes_exactly_what_is_missing(
    tmp_path: Path, sig: signal.Signals
) -> None:
    s = write_sweep(tmp_path, 1024, 128)
    out = tmp_path / "out"
    proc = creep("sweep", str(s), "--max-parallel", "2", "--no-compare",
                 cwd=tmp_path, log=tmp_path / "sweep1.log")  # fmt: skip
    workers: set[int] = set()
    try:
        wait_for(lambda: len(manifests(out)) >= 2, "checkpoints of the running sweep")
        workers = descendants(proc.pid)
        assert len(workers) >= 2, workers  # two pool workers (and the resource tracker)
        os.kill(proc.pid, sig)
        proc.wait(timeout=TIMEOUT)
        # D1: before, both workers went on training and then waited forever on a futex
        wait_for(lambda: not any(alive(w) for w in workers), "the workers to die", 60.0)
    finally:
        cleanup(proc, workers)
    finished = [p.parent for p in out.rglob("evaluation.json")]
    assert len(finished) < 4, "the kill came too late to test anything"
    if sig == signal.SIGTERM:  # unwound: the sweep says so; the rerun is as for SIGKILL
        assert "interrupted" in (tmp_path / "sweep1.log").read_text()
        assert proc.returncode == 130
        return

    rerun = subprocess.run(
        [sys.executable, "-m", "creep_env.cli", "sweep", str(s), "--max-parallel", "2",
         "--no-compare"], cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT,
    )  # fmt: skip
    assert rerun.returncode == 0, rerun.stdout + rerun.stderr
    assert f"{len(finished)} finished, {4 - len(finished)} to run" in rerun.stdout
    runs = sorted(p.parent for p in out.rglob("evaluation.json"))
    assert len(runs) == 4
    ref = reference(tmp_path, 1024, 128, 0.9, 1)
    for run in runs:
        assert steps(run) == steps(ref), run  # nothing lost, nothing counted twice
    same = out / "tiny" / "beta=0.9" / "seed_1"
    assert gaits(same) == gaits(ref)  # the interrupted run ends as the uninterrupted one


def test_two_sweeps_on_one_out_and_train_on_a_busy_folder_are_refused(tmp_path: Path) -> None:
    s = write_sweep(tmp_path, 4096, 512)
    out = tmp_path / "out"
    first = creep("sweep", str(s), "--max-parallel", "2", "--no-compare",
                  cwd=tmp_path, log=tmp_path / "first.log")  # fmt: skip
    workers: set[int] = set()
    try:
        lock = out / ".sweep.lock"
        wait_for(
            lambda: lock.exists() and lock.read_text().strip() == str(first.pid),
            "the first sweep's lock",
        )
        second = subprocess.run(
            [sys.executable, "-m", "creep_env.cli", "sweep", str(s), "--no-compare"],
            cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT,
        )  # fmt: skip
        # D3: before, the second sweep trained beta=0.9 too, and duplicated rows
        assert second.returncode == 2
        assert second.stderr.count("\n") == 1 and f"pid {first.pid}" in second.stderr
        assert "to run" not in second.stdout
        wait_for(lambda: len(manifests(out)) >= 1, "a checkpoint of the first sweep")
        busy = manifests(out)[0].parent.parent
        holder = (busy / ".lock").read_text().strip()
        workers = descendants(first.pid)
        assert int(holder) in workers
        resume = subprocess.run(
            [sys.executable, "-m", "creep_env.cli", "train", "--resume", str(busy), "--quiet"],
            cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT,
        )  # fmt: skip
        if not (busy / "evaluation.json").exists():  # still training: refused
            assert resume.returncode == 2, resume.stderr
            assert f"pid {holder}" in resume.stderr and "in use" in resume.stderr
        os.kill(first.pid, signal.SIGKILL)
        first.wait(timeout=TIMEOUT)
        wait_for(lambda: not any(alive(w) for w in workers), "the workers to die", 60.0)
    finally:
        cleanup(first, workers)
    for run in {p.parent.parent for p in manifests(out)}:
        st = steps(run)
        assert st == sorted(set(st)), run  # one writer per folder


def test_train_killed_while_checkpointing_resumes_exactly(tmp_path: Path) -> None:
    # D2: a checkpoint every rollout, so the kill very likely lands in or near a save
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(tiny(2048, every=64))
    run = tmp_path / "run"
    proc = creep("train", "--config", str(cfg), "--out", str(run), "--quiet",
                 cwd=tmp_path, log=tmp_path / "train.log")  # fmt: skip
    try:
        wait_for(lambda: len(manifests(run)) >= 4, "checkpoints of the training")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=TIMEOUT)
    finally:
        cleanup(proc, set())
    assert not (run / "evaluation.json").exists()
    resumed = subprocess.run(
        [sys.executable, "-m", "creep_env.cli", "train", "--resume", str(run), "--quiet"],
        cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT,
    )  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr
    ref = tmp_path / "ref"
    assert main(["train", "--config", str(cfg), "--out", str(ref), "--quiet"]) == 0
    assert steps(run) == steps(ref)
    assert gaits(run) == gaits(ref)
