"""Issue 10, run folders and configs: D2 (torn checkpoints, the learning curve checked
on resume), D4 (a folder belongs to one algorithm), D5 (YAML bombs, no unchecked value
formatted), D8 (everything validated before the folder exists), D9 (folders stay inside
their parent), D11 (empty or all-default configs), locks naming their holder, file
modes. The kill tests with real processes are in test_reliability_kill.py."""

from __future__ import annotations

import json
import os
import re
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from agents.config import ConfigError, config_from_dict, load_config
from agents.runs import (
    LockedError,
    ProgressLog,
    RunError,
    atomic_write_text,
    lock_run,
    read_curve,
    write_header,
)
from agents.sweep import expand, load_sweep
from creep_env.cli import main

TINY = tiny_yaml({"log.eval_every": 64, "log.checkpoint_every": 128})

BOMB = "".join(
    f"    {c}: &{c} [{', '.join([f'*{p}'] * 9) if p.strip() else ', '.join(['x'] * 9)}]\n"
    for p, c in zip(" abcdefgh", "abcdefghi", strict=True)
)


def write(tmp_path: Path, text: str, name: str = "exp.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def one_line_error(capsys: pytest.CaptureFixture[str], *needles: str) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err, err
    for n in needles:
        assert n in err, err
    return err


# ----------------------------------------------------------------- D5 bombs
def test_yaml_alias_bomb_is_refused_at_once(tmp_path: Path) -> None:
    f = write(tmp_path, "name: bomb\nenv:\n  beta: 0.9\n  kwargs:\n" + BOMB)
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match="aliases"):
        load_config(f)  # before: hung building an error message with {value!r}
    assert time.perf_counter() - t0 < 10


def test_no_unchecked_value_is_formatted() -> None:
    # 10**40 leaves through shared references: repr() would never finish
    big: list[object] = ["x"] * 10
    for _ in range(40):
        big = [big] * 10
    t0 = time.perf_counter()
    for data in (
        {"seed": big},
        {"name": big},
        {"env": {"kwargs": {"a": big}}},
        {"env": {"beta_range": big}},
        {"ppo": {"net_arch": big}},
    ):
        with pytest.raises(ConfigError) as exc:
            config_from_dict(data, "t.yaml")
        assert len(str(exc.value)) < 400
    assert time.perf_counter() - t0 < 10


def test_yaml_limits(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="nested too deeply"):
        load_config(write(tmp_path, "name: " + "[" * 20000 + "]" * 20000))
    with pytest.raises(ConfigError, match="larger than"):
        load_config(write(tmp_path, "name: x\n" + "#" * 2_000_000))
    (tmp_path / "latin1.yaml").write_bytes(b"name: caf\xe9\n")
    with pytest.raises(ConfigError, match=r"latin1\.yaml: not UTF-8"):
        load_config(tmp_path / "latin1.yaml")


# ------------------------------------------------------------ D11 empty
@pytest.mark.parametrize("text", ["", "# only a comment\n", "---\n", "name: default\n"])
def test_empty_or_all_default_config_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    f = write(tmp_path, text)
    out = tmp_path / "run"
    assert main(["train", "--config", str(f), "--out", str(out), "--quiet"]) == 2
    one_line_error(capsys, str(f), "default" if text.startswith("name") else "empty config")
    assert not out.exists()  # before: trained 100,000 default steps and exited 0


# ------------------------------------------------- D8 validated before the folder
@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--set", "eval.betas=[]"], "eval.betas"),
        (["--set", "env.kwargs.nope=1"], "env.kwargs.nope"),
        (["--set", "env.kwargs.margin_floor=5"], "margin_floor"),
        (["--set", "env.id=creep_env/Nope-v0"], "env.id"),
        (["--seed", str(2**64)], "seed"),
        (["--set", "eval.betas=[0.7]"], "eval.betas"),
    ],
)
def test_bad_values_fail_before_the_folder_exists(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], needle: str
) -> None:
    cfg = write(tmp_path, TINY)
    out = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--out", str(out), "--quiet", *extra]) == 2
    one_line_error(capsys, needle)
    assert not out.exists()  # before: the header was written, a corrected rerun refused


def test_baseline_validates_before_the_folder_exists(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = write(tmp_path, TINY)
    out = tmp_path / "run"
    argv = ["baseline", "random", "--config", str(cfg), "--out", str(out), "--quiet"]
    assert main([*argv, "--set", "env.kwargs.nope=1"]) == 2
    one_line_error(capsys, "env.kwargs.nope")
    assert not out.exists()


# ------------------------------------------------------- D9 folders stay inside
@pytest.mark.parametrize("name", ["..", ".", ".hidden", "a/b", "x" * 101])
def test_names_that_leave_runs_are_refused(name: str) -> None:
    with pytest.raises(ConfigError, match="name"):
        config_from_dict({"name": name})


@pytest.mark.parametrize(
    "grid",
    [
        "{env.kwargs.snap_tol: ['../../x']}",
        "{env.kwargs.snap_tol: ['a/b']}",
        "{env.kwargs.snap_tol: ['a\\\\b']}",
        "{env.kwargs.snap_tol: [{a: 1}]}",
        "{env.kwargs.a/b: [1]}",
    ],
)
def test_grid_values_that_leave_out_are_refused(tmp_path: Path, grid: str) -> None:
    write(tmp_path, TINY, "tiny.yaml")
    s = write(
        tmp_path,
        f"out: {tmp_path / 'out'}\ngroups:\n  - config: tiny.yaml\n    grid: {grid}\n",
        "s.yaml",
    )
    around = set(tmp_path.parent.iterdir())
    with pytest.raises(ConfigError, match="grid"):
        expand(load_sweep(s))
    assert not (tmp_path / "out").exists()
    assert set(tmp_path.parent.iterdir()) == around  # nothing made beside tmp_path


def test_grid_is_checked_before_any_run(tmp_path: Path) -> None:
    write(tmp_path, TINY, "tiny.yaml")
    grid = "{env.kwargs.margin_floor: [-1.0, 3.0]}"
    text = f"out: out\ngroups:\n  - config: tiny.yaml\n    grid: {grid}\n"
    s = write(tmp_path, text, "s.yaml")
    with pytest.raises(ConfigError, match="margin_floor"):
        expand(load_sweep(s))


# ------------------------------------------------------------ D4 one owner
def test_baseline_never_overwrites_a_ppo_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg_path = write(tmp_path, TINY)
    run = tmp_path / "run"
    cfg = load_config(cfg_path)
    from agents.config import config_to_dict

    write_header(run, config_to_dict(cfg), ["creep", "train"], resumed=False)
    log = ProgressLog(run / "progress.csv")
    log.append({"env_steps": 0, "wall_time": 0.0})
    before = {p.name: p.read_bytes() for p in run.iterdir() if p.is_file()}
    argv = ["baseline", "random", "--config", str(cfg_path), "--out", str(run), "--quiet"]
    assert main(argv) == 2
    one_line_error(capsys, "holds a ppo run", "does not overwrite")
    after = {p.name: p.read_bytes() for p in run.iterdir() if p.is_file() and p.name != ".lock"}
    assert after == before  # before: config.yaml and progress.csv were replaced
    # and the PPO run can still be resumed
    assert load_config(cfg_path).algo == "ppo"


def test_train_never_takes_over_a_baseline_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg_path = write(tmp_path, TINY)
    run = tmp_path / "run"
    argv = ["--config", str(cfg_path), "--out", str(run), "--quiet"]
    assert main(["baseline", "oracle", *argv]) == 0
    capsys.readouterr()
    (run / "evaluation.json").unlink()  # even half done
    assert main(["train", *argv]) == 2
    one_line_error(capsys, "oracle run")


# ----------------------------------------------------------------- locks
def _hold_lock_in_child(folder: Path) -> subprocess.Popen[str]:
    code = (
        "import sys, time\nfrom agents.runs import lock_run\n"
        f"with lock_run({str(folder)!r}):\n    print('locked', flush=True)\n    time.sleep(120)\n"
    )
    child = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=os.environ.copy()
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "locked"
    return child


def test_a_locked_run_folder_is_refused_with_the_holders_pid(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = write(tmp_path, TINY)
    run = tmp_path / "run"
    child = _hold_lock_in_child(run)
    try:
        with pytest.raises(LockedError, match=f"pid {child.pid}"), lock_run(run):
            pass
        argv = ["baseline", "random", "--config", str(cfg), "--out", str(run), "--quiet"]
        assert main(argv) == 2
        one_line_error(capsys, f"pid {child.pid}", "in use")
    finally:
        child.kill()
        child.wait(timeout=60)
        assert child.stdout is not None
        child.stdout.close()
    with lock_run(run):  # released by the kernel when the holder died (kill -9)
        pass


# ------------------------------------------------------------ D2 checkpoints
def _train(tmp_path: Path, run: Path, *extra: str) -> None:
    cfg = write(tmp_path, TINY)
    assert main(["train", "--config", str(cfg), "--out", str(run), "--quiet", *extra]) == 0


def _steps(run: Path) -> list[int]:
    return [int(r["env_steps"]) for r in read_curve(run / "progress.csv")]


def _unfinish(run: Path, keep: int) -> None:
    """The run as if killed after checkpoint ``keep``: later checkpoints, model and
    evaluation gone, the curve as long as it was."""
    for f in ("evaluation.json", "evaluation.md", "model.zip"):
        (run / f).unlink(missing_ok=True)
    for f in (run / "checkpoints").glob("step_*"):
        if int(f.name.split(".")[0].split("_")[1]) > keep:
            f.unlink()


@pytest.mark.train
def test_torn_checkpoints_are_skipped_and_resume_is_exact(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ref = tmp_path / "ref"
    _train(tmp_path, ref)
    run = tmp_path / "run"
    _train(tmp_path, run)
    _unfinish(run, 256)
    ck = run / "checkpoints"
    (ck / "step_384.zip").write_bytes(b"")  # the kill of the issue: 0 bytes, no manifest
    (ck / "step_448.zip").write_bytes((ck / "step_256.zip").read_bytes())
    (ck / "step_448.rng.pt").write_bytes((ck / "step_256.rng.pt").read_bytes())
    (ck / "step_448.json").write_text(
        (ck / "step_256.json").read_text().replace('"env_steps": 256', '"env_steps": 448')
    )  # a manifest whose parts do not match it
    for steps, edit in ((512, '"wall_time": NaN'), (576, '"wall": 1.0')):  # hand-edited
        for part in (".zip", ".rng.pt"):
            (ck / f"step_{steps}{part}").write_bytes((ck / f"step_256{part}").read_bytes())
        text = (
            (ck / "step_256.json").read_text().replace('"env_steps": 256', f'"env_steps": {steps}')
        )
        (ck / f"step_{steps}.json").write_text(re.sub(r'"wall_time": [0-9.e+-]+', edit, text))
    capsys.readouterr()
    assert main(["train", "--resume", str(run), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "skipping torn checkpoint step_448" in err and "skipping torn checkpoint step_384" in err
    assert "step_512 (unreadable manifest: NaN is not a JSON number)" in err
    assert "step_576 (unreadable manifest: key 'wall_time' is missing" in err
    assert _steps(run) == _steps(ref)  # nothing lost, nothing counted twice
    ev_ref = json.loads((ref / "evaluation.json").read_text())
    ev = json.loads((run / "evaluation.json").read_text())
    assert [p["gait"] for p in ev["points"]] == [p["gait"] for p in ev_ref["points"]]


@pytest.mark.train
def test_checkpoint_files_are_complete_and_readable(tmp_path: Path) -> None:
    run = tmp_path / "run"
    _train(tmp_path, run)
    ck = run / "checkpoints"
    for m in ck.glob("step_*.json"):
        meta = json.loads(m.read_text())
        assert set(meta["files"]) == {m.stem + ".zip", m.stem + ".rng.pt"}
        assert meta["progress_rows"] == sum(1 for s in _steps(run) if s <= meta["env_steps"])
    mask = os.umask(0)
    os.umask(mask)
    for f in [*ck.iterdir(), *run.iterdir()]:
        if f.is_file():
            assert stat.S_IMODE(f.stat().st_mode) == 0o666 & ~mask, f
    assert not list(run.rglob("*.tmp"))


@pytest.mark.train
def test_resume_refuses_a_gap_in_the_learning_curve(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "run"
    _train(tmp_path, run)
    _unfinish(run, 256)
    lines = (run / "progress.csv").read_text().splitlines(keepends=True)
    (run / "progress.csv").write_text("".join(lines[:2] + lines[3:]))  # one row lost
    before = (run / "progress.csv").read_text()
    capsys.readouterr()
    assert main(["train", "--resume", str(run), "--quiet"]) == 2
    one_line_error(capsys, "gap")
    assert (run / "progress.csv").read_text() == before  # nothing changed


@pytest.mark.train
def test_resume_drops_rows_past_the_checkpoint_and_a_torn_last_line(tmp_path: Path) -> None:
    ref = tmp_path / "ref"
    _train(tmp_path, ref)
    run = tmp_path / "run"
    _train(tmp_path, run)
    _unfinish(run, 256)
    with open(run / "progress.csv", "a") as fh:
        fh.write("51")  # a row cut by the kill
    assert main(["train", "--resume", str(run), "--quiet"]) == 0
    assert _steps(run) == _steps(ref)


def test_progress_log_refuses_duplicates(tmp_path: Path) -> None:
    p = tmp_path / "progress.csv"
    log = ProgressLog(p)
    for s in (0, 64, 128, 64, 128):  # two writers
        log.append({"env_steps": s})
    with pytest.raises(RunError, match="two writers"):
        ProgressLog(p, resume_from_steps=128, expect_rows=3)


def test_atomic_files_get_the_usual_mode(tmp_path: Path) -> None:
    mask = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "a.txt", "x")
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o666 & ~mask
