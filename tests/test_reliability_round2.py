"""Issue 24, reliability second round: a failed start never poisons its folder, a
changed sweep never reuses stale runs, planted symlinks are not followed, the guarded
readers of run files, bounded numeric flags, outputs written as one set. Kill and pipe
tests with real processes are marked slow."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from agents.config import config_to_dict, load_config
from agents.runs import (
    RunError,
    check_owner,
    has_results,
    lock_run,
    read_evaluation,
    read_json,
    write_header,
)
from creep_env.cli import main

TINY = tiny_yaml({"log.eval_every": 64, "log.checkpoint_every": 128})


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


# ------------------------------------------------------------ item 1: failed starts
def _failed_start(tmp_path: Path, overrides: dict[str, object]) -> Path:
    """A folder as a run that failed after its header leaves it (no checkpoint)."""
    run = tmp_path / "run"
    cfg = load_config(write(tmp_path, TINY), overrides)
    write_header(run, config_to_dict(cfg), ["creep", "train"], resumed=False)
    (run / "progress.csv").write_text("env_steps\n0\n", encoding="utf-8")
    (run / "tb").mkdir()
    (run / "tb" / "events").write_bytes(b"stale")
    return run


def test_a_failed_start_of_another_config_is_replaced_saying_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = _failed_start(tmp_path, {"ppo.clip_range": 1e30})
    (run / "notes.txt").write_text("mine", encoding="utf-8")  # not a run file: kept
    assert not has_results(run)
    cfg = load_config(tmp_path / "exp.yaml")
    with lock_run(run):
        assert check_owner(run, config_to_dict(cfg), restart=False) is False
    assert "replacing a failed start" in capsys.readouterr().err
    assert sorted(p.name for p in run.iterdir()) == [".lock", "notes.txt"]


def test_a_folder_with_a_checkpoint_of_another_config_is_still_refused(tmp_path: Path) -> None:
    run = _failed_start(tmp_path, {"ppo.clip_range": 1e30})
    (run / "checkpoints").mkdir()
    (run / "checkpoints" / "step_128.json").write_text("{}", encoding="utf-8")
    assert has_results(run)
    cfg = load_config(tmp_path / "exp.yaml")
    with lock_run(run), pytest.raises(RunError, match="another config"):
        check_owner(run, config_to_dict(cfg), restart=True)
    assert (run / "tb" / "events").exists()


@pytest.mark.train
def test_the_corrected_baseline_runs_after_a_failed_start(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = _failed_start(tmp_path, {"env.beta": 0.9})  # a ppo run that failed
    cfg = write(tmp_path, tiny_yaml({"algo": "oracle", "ppo": None}), "oracle.yaml")
    assert main(["baseline", "oracle", "--config", str(cfg), "--out", str(run)]) == 2
    one_line_error(capsys, "holds a ppo run")  # another algorithm: never taken over
    fresh = tmp_path / "b"  # an oracle baseline of another beta that failed after its header
    write_header(fresh, config_to_dict(load_config(cfg, {"env.beta": 0.9})), None, resumed=False)
    assert main(["baseline", "oracle", "--config", str(cfg), "--out", str(fresh), "--quiet"]) == 0
    assert "replacing a failed start" in capsys.readouterr().err
    assert read_evaluation(fresh)["success"] is True
    assert (fresh / "command.txt").read_text(encoding="utf-8").count("\n") == 1


# ------------------------------------------------------------ item 5: symlinks
def test_a_planted_lock_symlink_is_not_followed(tmp_path: Path) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n", encoding="utf-8")
    run = tmp_path / "run"
    run.mkdir()
    (run / ".lock").symlink_to(victim)
    with pytest.raises(RunError, match="symbolic link"), lock_run(run):
        pass  # pragma: no cover
    assert victim.read_text(encoding="utf-8") == "precious\n"


def test_a_planted_command_symlink_is_not_appended_to(tmp_path: Path) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n", encoding="utf-8")
    run = tmp_path / "run"
    run.mkdir()
    (run / "command.txt").symlink_to(victim)
    cfg = load_config(write(tmp_path, TINY))
    with pytest.raises(RunError, match="symbolic link"):
        write_header(run, config_to_dict(cfg), ["creep", "train"], resumed=True)
    assert victim.read_text(encoding="utf-8") == "precious\n"


@pytest.mark.parametrize("name", ["checkpoints", "tb", "progress.csv", "evaluation.json"])
def test_a_planted_link_among_the_run_files_is_refused(tmp_path: Path, name: str) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    run = tmp_path / "run"
    run.mkdir()
    (run / name).symlink_to(elsewhere)
    cfg = load_config(write(tmp_path, TINY))
    with pytest.raises(RunError, match=f"{name} is a symbolic link"):
        write_header(run, config_to_dict(cfg), ["creep", "train"], resumed=False)
    with lock_run(run), pytest.raises(RunError, match=f"{name} is a symbolic link"):
        check_owner(run, config_to_dict(cfg), restart=True)  # the first thing a run does
    assert list(elsewhere.iterdir()) == []


# ------------------------------------------------------------ guarded JSON reader
@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("[1, 2]", "must be a JSON object"),
        ('{"success": true}', "key 'ratio_min' is missing"),
        ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
        ('{"x": NaN}', "NaN is not a JSON number"),
        ("\xff", "not UTF-8"),
        ("{", "not valid JSON"),
    ],
)
def test_a_bad_evaluation_is_one_line_naming_the_file(
    tmp_path: Path, text: str, needle: str
) -> None:
    (tmp_path / "evaluation.json").write_bytes(text.encode("latin-1"))
    with pytest.raises(RunError, match=needle) as info:
        read_evaluation(tmp_path)
    assert "evaluation.json" in str(info.value) and "\n" not in str(info.value)


def test_schema_checks_types_and_ranges(tmp_path: Path) -> None:
    from agents.runs import FLOAT_GE0, INT_GE0

    p = tmp_path / "m.json"
    for bad, why in [(-1, "integer >= 0"), (1.5, "integer >= 0"), (True, "integer >= 0")]:
        p.write_text(json.dumps({"env_steps": bad, "wall": 0.0}), encoding="utf-8")
        with pytest.raises(RunError, match=f"key 'env_steps' must be an {why}"):
            read_json(p, {"env_steps": INT_GE0, "wall": FLOAT_GE0})
    p.write_text(json.dumps({"env_steps": 3, "wall": 2.5}), encoding="utf-8")
    assert read_json(p, {"env_steps": INT_GE0, "wall": FLOAT_GE0}) == {"env_steps": 3, "wall": 2.5}
    os.symlink(p, tmp_path / "link.json")
    with pytest.raises(RunError, match="symbolic link"):
        read_json(tmp_path / "link.json")


# ------------------------------------------------------------ item 2: a changed sweep
def _sweep(tmp_path: Path, fixed: str = "{baseline.batch_size: 64}") -> Path:
    from test_sweep import base

    (tmp_path / "base.yaml").write_text(base("s_random", "random"), encoding="utf-8")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"out: {tmp_path / 'out'}\nseeds: 1\ngroups:\n  - config: base.yaml\n"
        f"    grid: {{env.beta: [0.8, 0.9]}}\n    set: {fixed}\n",
        encoding="utf-8",
    )
    return sweep


def test_a_changed_sweep_refuses_its_stale_runs_and_reruns_them_when_asked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sweep = _sweep(tmp_path)
    assert main(["sweep", str(sweep), "--max-parallel", "1", "--no-compare"]) == 0
    capsys.readouterr()
    runs = sorted((tmp_path / "out" / "s_random").glob("*/seed_0"))
    before = {r: (r / "evaluation.json").read_bytes() for r in runs}
    _sweep(tmp_path, "{baseline.batch_size: 32}")  # the user edits the sweep's `set`
    assert main(["sweep", str(sweep), "--max-parallel", "1", "--no-compare"]) == 2
    one_line_error(capsys, "was made with another config", "--rerun-changed", "(and 1 more)")
    assert {r: (r / "evaluation.json").read_bytes() for r in runs} == before  # untouched
    argv = ["sweep", str(sweep), "--max-parallel", "1", "--rerun-changed"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.count("made with another config (--rerun-changed)") == 2
    assert "finished 2/2, running 0, left 0" in out
    for r in runs:
        assert read_evaluation(r)["config"]["baseline"]["batch_size"] == 32
    table = (tmp_path / "out" / "compare" / "compare.md").read_text(encoding="utf-8")
    assert "config hash" in table
    recorded = json.loads((tmp_path / "out" / "sweep.json").read_text(encoding="utf-8"))
    csv_rows = (tmp_path / "out" / "compare" / "runs.csv").read_text(encoding="utf-8")
    assert all(r["config_hash"] in csv_rows for r in recorded["runs"])


def test_progress_line_counts_and_extrapolates() -> None:
    from agents.sweep import progress_line

    assert progress_line(3, 2, 5, 60.0, 3) == "finished 3/10, running 2, left 5, ETA 2 min"
    assert progress_line(3, 0, 0, 60.0, 3) == "finished 3/3, running 0, left 0"
    assert progress_line(1, 1, 0, 0.0, 0) == "finished 1/2, running 1, left 0"  # no rate yet


@pytest.mark.parametrize(
    ("grid", "needle"),
    [
        ("{1: [0.8]}", "got the int 1"),
        ("{env.beta: [" + ", ".join(["0.8"] * 200) + "], env.n_legs: ["
         + ", ".join(["4"] * 100) + "]}", "20,000 runs"),
    ],
)  # fmt: skip
def test_sweep_grid_keys_and_size_are_checked_at_once(
    tmp_path: Path, grid: str, needle: str
) -> None:
    from agents.sweep import SweepError, load_sweep

    sweep = _sweep(tmp_path)
    sweep.write_text(
        f"out: {tmp_path / 'out'}\ngroups:\n  - config: base.yaml\n    grid: {grid}\n",
        encoding="utf-8",
    )
    with pytest.raises(SweepError, match=needle):
        load_sweep(sweep)


def test_a_sweep_out_that_is_a_file_is_refused(tmp_path: Path) -> None:
    from agents.sweep import SweepError, load_sweep

    sweep = _sweep(tmp_path)
    (tmp_path / "out").write_text("a file", encoding="utf-8")
    with pytest.raises(SweepError, match="which is a file"):
        load_sweep(sweep)


def test_an_unreachable_ray_address_fails_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("ray")
    sweep = _sweep(tmp_path)
    argv = ["sweep", str(sweep), "--backend", "ray", "--address", "127.0.0.1:1"]
    assert main(argv) == 2
    one_line_error(capsys, "127.0.0.1:1", "no Ray cluster answers")
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------ compare: guarded readers
def _finished_oracle(tmp_path: Path) -> Path:
    cfg = write(tmp_path, tiny_yaml({"algo": "oracle", "ppo": None}), "oracle.yaml")
    run = tmp_path / "runs" / "o"
    assert main(["baseline", "oracle", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    return run


@pytest.mark.parametrize(
    ("name", "text", "needle"),
    [
        ("config.yaml", "name: bomb\nenv:\n  kwargs:\n    a: &a [x, x]\n    b: [*a, *a]\n",
         "aliases"),
        ("evaluation.json", "[1]", "must be a JSON object"),
        ("evaluation.json", '{"success": true}', "'ratio_min' is missing"),
        ("progress.csv", "env_steps,wall_time,ratio_min\nx,y,z\n", "column 'env_steps'"),
        ("progress.csv", "\x00\x01garbage\n\n", "column 'env_steps'"),
    ],
)  # fmt: skip
def test_compare_of_an_edited_run_is_one_line_naming_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, text: str, needle: str
) -> None:
    run = _finished_oracle(tmp_path)
    capsys.readouterr()
    (run / name).write_text(text, encoding="utf-8")
    assert main(["compare", str(tmp_path / "runs"), "--out", str(tmp_path / "cmp")]) == 2
    one_line_error(capsys, name, needle)


def test_compare_writes_its_outputs_as_one_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import agents.compare as compare

    _finished_oracle(tmp_path)
    out = tmp_path / "cmp"
    compare.compare_runs([tmp_path / "runs"], out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert set(compare.FIGURES) <= set(before)

    def killed(*args: object) -> None:
        raise KeyboardInterrupt  # a kill while the second figure is drawn

    monkeypatch.setattr(compare, "plot_learning_curves", killed)
    (tmp_path / "runs" / "o" / "evaluation.json").write_text(
        (tmp_path / "runs" / "o" / "evaluation.json")
        .read_text(encoding="utf-8")
        .replace('"wall_time": ', '"wall_time": 1'),
        encoding="utf-8",
    )
    with pytest.raises(KeyboardInterrupt):
        compare.compare_runs([tmp_path / "runs"], out)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # the old set, whole


# ------------------------------------------------------------ item 3, 9: nothing lost
def test_demo_with_a_typo_keeps_the_previous_demo(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "demo"
    out.mkdir()
    (out / ".creep-demo").write_text("written by creep demo\n", encoding="utf-8")
    (out / "ppo").mkdir()
    (out / "ppo" / "evaluation.json").write_text("{}", encoding="utf-8")
    for bad in (
        ["--config", str(tmp_path / "defualt.yaml")],
        ["--config", str(write(tmp_path, tiny_yaml({"env.beta": 0.5})))],
    ):
        assert main(["demo", "--out", str(out), *bad]) == 2
        one_line_error(capsys)
        assert (out / "ppo" / "evaluation.json").read_text(encoding="utf-8") == "{}"


@pytest.mark.parametrize("text", ["", "name: default\n"])
def test_an_emptied_run_config_is_refused_by_evaluate_and_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    run = _finished_oracle(tmp_path)
    capsys.readouterr()
    (run / "config.yaml").write_text(text, encoding="utf-8")
    assert main(["evaluate", str(run), "--no-figure"]) == 2
    one_line_error(capsys, "config.yaml", "is missing")
    assert main(["train", "--resume", str(run), "--quiet"]) == 2
    one_line_error(capsys, "config.yaml", "is missing")


@pytest.mark.parametrize("text", ["", '{"reward": 1}', "[1, 2"])
def test_evaluate_of_a_torn_best_action_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    cfg = write(
        tmp_path, tiny_yaml({"algo": "random", "ppo": None, "total_steps": 64}), "random.yaml"
    )
    run = tmp_path / "r"
    assert main(["baseline", "random", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    capsys.readouterr()
    (run / "best_action.json").write_text(text, encoding="utf-8")
    assert main(["evaluate", str(run), "--no-figure"]) == 2
    one_line_error(capsys, "best_action.json", "cannot be loaded")


def test_evaluate_writes_its_outputs_as_one_set(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = _finished_oracle(tmp_path)
    assert main(["evaluate", str(run)]) == 0
    assert sorted(p.name for p in (run / "evaluate").iterdir()) == [
        "evaluate.json",
        "evaluate.md",
        "gait.png",
    ]
    assert main(["evaluate", str(run), "--no-figure"]) == 0  # no stale figure beside it
    assert sorted(p.name for p in (run / "evaluate").iterdir()) == ["evaluate.json", "evaluate.md"]


# ------------------------------------------------------------ item 7-9: numeric flags
def _gait_file(tmp_path: Path, beta: float) -> str:
    from creep_env.paper import eq78_gait

    p = tmp_path / f"crawl_{beta}.json"
    p.write_text(eq78_gait(beta).to_json(), encoding="utf-8")
    return str(p)


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--cycles", "1e12"], "--cycles 1e+12 is outside [0.01, 1000]"),
        (["--cycles", "1e-300"], "--cycles 1e-300 is outside"),
        (["--period", "1e12"], "--period 1e+12 is outside"),
        (["--period", "1e-300"], "--period 1e-300 is outside"),
        (["--stride", "1e300"], "--stride 1e+300 is outside"),
        (["--video", "x.gif", "--fps", "1e9"], "--fps 1e+09 is outside"),
        (["--video", "x.gif", "--speed", "1e-9"], "--speed 1e-09 is outside"),
        (["--video", "x.gif", "--width", "0"], "--width 0 is outside"),
        (["--video", "/nonexistent/x.gif"], "does not exist"),
        (["--video", "DIR/"], "must be a .mp4 or a .gif"),
        (["--video", "x.gif", "--cycles", "100", "--speed", "0.1"], "100,000 frames"),
        (["--cycles", "1000", "--period", "3600"], "MAX_SIM_STEPS"),
        (["--robot", "ant", "--geometry", "g.json"], "--geometry is for the ideal machine"),
        (["--robot", "ant", "--stride", "1e300"], "--stride 1e+300 is outside"),
    ],
)
def test_walk_flags_have_ranges_checked_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    pytest.importorskip("mujoco")
    argv = [str(tmp_path) + "/" if a == "DIR/" else a for a in argv]
    assert main(["walk", _gait_file(tmp_path, 0.9), *argv]) == 2
    one_line_error(capsys, needle)
    assert not list(tmp_path.glob("*.gif"))


@pytest.mark.parametrize("beta", [0.99999, 0.9999999999])
def test_walk_near_beta_one_is_refused_with_its_step_count(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], beta: float
) -> None:
    pytest.importorskip("mujoco")
    assert main(["walk", _gait_file(tmp_path, beta)]) == 2
    one_line_error(capsys, "MAX_SIM_STEPS", f"duty factor {beta:.12g}")


@pytest.mark.parametrize("t", ["1e300", "-0.5", "nan"])
def test_probe_time_outside_one_cycle_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], t: str
) -> None:
    pytest.importorskip("mujoco")
    assert main(["probe", _gait_file(tmp_path, 0.9), "--t", t]) == 2
    one_line_error(capsys, "--t", "outside [0, 1]")


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--cycles", "1000000"], "outside [1, 5,000]"),
        (["--cycles", "1000000000"], "outside [1, 5,000]"),
        (["--stride", "1e300"], "--stride 1e+300 is outside"),
    ],
)
def test_replay_flags_are_bounded(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    assert main(["replay", _gait_file(tmp_path, 0.9), *argv]) == 2
    one_line_error(capsys, needle)


def test_replay_near_beta_one_is_refused_not_allocated(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["replay", _gait_file(tmp_path, 0.9999999999), "--cycles", "3"]) == 2
    one_line_error(capsys, "MAX_REPLAY_EVENTS")


def test_geometry_nested_deeply_or_not_utf8_names_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("mujoco")
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 10_000 + "]" * 10_000, encoding="utf-8")
    bad = tmp_path / "latin.json"
    bad.write_bytes(b'{"hip_x": "\xff"}')
    for geo, needle in ((deep, "nested too deeply"), (bad, "not UTF-8")):
        assert main(["probe", _gait_file(tmp_path, 0.9), "--t", "0.5", "--geometry", str(geo)]) == 2
        one_line_error(capsys, str(geo), needle)


def test_a_video_is_renamed_into_place_only_when_complete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("imageio")
    pytest.importorskip("mujoco")
    import numpy as np

    from creep_env.physics import render

    frames = [np.zeros((16, 16, 3), dtype=np.uint8)] * 3
    out = tmp_path / "v.gif"
    render.write_video(frames, out, 10.0)
    good = out.read_bytes()

    def torn(frames: object, path: Path, suffix: str, fps: float) -> None:
        path.write_bytes(b"GIF8")  # half a file, then the kill
        raise KeyboardInterrupt

    monkeypatch.setattr(render, "_encode", torn)
    with pytest.raises(KeyboardInterrupt):
        render.write_video(frames, out, 10.0)
    assert out.read_bytes() == good
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.gif"]  # no temporary left


# ------------------------------------------------------------ item 10: closed streams
def test_closed_stdin_and_stdout_are_one_line_and_non_zero(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("sys.stdin", None)
    assert main(["margin", "-"]) == 2
    one_line_error(capsys, "stdin is closed")
    monkeypatch.setattr("sys.stdout", None)
    assert main(["table"]) == 141
    one_line_error(capsys, "output lost", "standard output is closed")


# ------------------------------------------------------------ manifests and selections
GOOD_MANIFEST = {
    "wall_time": 1.5,
    "first_success": None,
    "progress_rows": 2,
    "env_steps": 128,
    "files": {"step_128.zip": {"bytes": 10, "sha256": "ab"}},
}


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"wall_time": None}, "key 'wall_time' must be a finite number >= 0"),
        ({"wall_time": -1.0}, "key 'wall_time' must be a finite number >= 0"),
        ({"env_steps": 1.5}, "key 'env_steps' must be an integer >= 0"),
        ({"env_steps": -128}, "key 'env_steps' must be an integer >= 0"),
        ({"files": 3}, "key 'files' must be an object"),
        ({"files": {"step_128.zip": {"bytes": 10}}}, "files.step_128.zip: key 'sha256'"),
        ({"first_success": [1]}, "key 'first_success' must be null or"),
    ],
)
def test_an_edited_manifest_is_one_line_naming_the_key(
    tmp_path: Path, change: dict[str, object], needle: str
) -> None:
    from agents.runs import read_manifest_checked

    p = tmp_path / "step_128.json"
    p.write_text(json.dumps({**GOOD_MANIFEST, **change}), encoding="utf-8")
    with pytest.raises(RunError, match=needle.replace("(", r"\(").replace("[", r"\[")):
        read_manifest_checked(p)
    data = {k: v for k, v in GOOD_MANIFEST.items() if k != "files"}
    p.write_text(json.dumps(data), encoding="utf-8")  # an older manifest, without files
    assert read_manifest_checked(p)["env_steps"] == 128


def test_a_manifest_with_nan_wall_time_is_refused(tmp_path: Path) -> None:
    from agents.runs import read_manifest_checked

    p = tmp_path / "step_128.json"
    p.write_text(json.dumps(GOOD_MANIFEST).replace("1.5", "NaN"), encoding="utf-8")
    with pytest.raises(RunError, match="NaN is not a JSON number"):
        read_manifest_checked(p)


def test_a_selection_naming_an_unknown_seed_is_refused(tmp_path: Path) -> None:
    from agents.runs import read_selection

    rows = [{"seed": s, "env_steps": 64, "wall_time": 1.0, "margin_mean": 0.1} for s in (0, 1)]
    p = tmp_path / "selection.json"
    p.write_text(json.dumps({"kept_seed": 1, "candidates": rows}), encoding="utf-8")
    assert read_selection(p, [0, 1])["kept_seed"] == 1
    p.write_text(json.dumps({"kept_seed": 7, "candidates": rows}), encoding="utf-8")
    with pytest.raises(RunError, match="'kept_seed' is 7, not one of"):
        read_selection(p, [0, 1])
    p.write_text(json.dumps({"kept_seed": 0, "candidates": rows[:1]}), encoding="utf-8")
    with pytest.raises(RunError, match="does not list the seeds"):
        read_selection(p, [0, 1])


# ------------------------------------------------------------ item 4: pipes (slow)
def _shell(cmd: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``cmd`` in bash with this tree first on the path; ``PIPESTATUS`` of its first part
    is printed last on stdout."""
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[1]), "OMP_NUM_THREADS": "1"}
    return subprocess.run(
        ["bash", "-c", cmd + '; echo "status=${PIPESTATUS[0]}"'],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip


@pytest.mark.slow
def test_a_piped_sweep_finishes_its_work_and_exits_non_zero(tmp_path: Path) -> None:
    sweep = _sweep(tmp_path)
    sweep.write_text(
        sweep.read_text(encoding="utf-8").replace("[0.8, 0.9]", "[0.8, 0.85, 0.9]"),
        encoding="utf-8",
    )
    creep = f"{sys.executable} -m creep_env.cli"
    res = _shell(f"{creep} sweep {sweep} --max-parallel 1 | head -1", tmp_path)
    assert res.stdout.strip().endswith("status=141"), (res.stdout, res.stderr)
    assert "output lost (Broken pipe)" in res.stderr
    out = tmp_path / "out"
    assert len(json.loads((out / "sweep.json").read_text(encoding="utf-8"))["runs"]) == 3
    assert len(list(out.rglob("evaluation.json"))) == 3
    assert (out / "compare" / "compare.md").is_file()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("cmd", "status", "needle"),
    [
        ("table >&-", 141, "output lost"),
        ("table > /dev/full", 1, "No space left on device"),
        ("margin - <&-", 2, "stdin is closed"),
    ],
)
def test_closed_streams_end_with_a_non_zero_status(
    tmp_path: Path, cmd: str, status: int, needle: str
) -> None:
    res = _shell(f"{sys.executable} -m creep_env.cli {cmd}", tmp_path)
    assert res.stdout.strip().endswith(f"status={status}"), (res.stdout, res.stderr)
    assert needle in res.stderr and "Traceback" not in res.stderr


@pytest.mark.slow
@pytest.mark.ray
def test_sigterm_during_a_ray_sweep_exits_130_quietly(tmp_path: Path) -> None:
    import signal
    import time

    pytest.importorskip("ray")
    write(tmp_path, tiny_yaml({"total_steps": 8192}), "t.yaml")
    sweep = write(
        tmp_path,
        "out: out\nseeds: 2\ngroups:\n  - config: t.yaml\n    grid: {env.beta: [0.8, 0.85]}\n",
        "s.yaml",
    )
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[1]), "OMP_NUM_THREADS": "1"}
    argv = [sys.executable, "-m", "creep_env.cli", "sweep", str(sweep), "--backend", "ray"]
    proc = subprocess.Popen(
        [*argv, "--max-parallel", "2", "--no-compare"],
        cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    t0 = time.monotonic()
    while not list((tmp_path / "out").rglob("config.yaml")):  # a Ray task has started
        assert proc.poll() is None and time.monotonic() - t0 < 300, proc.communicate()[0]
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130, out
    assert "SIGTERM received" not in out and out.strip().endswith("creep: interrupted"), out


# ------------------------------------------------------------ item 7: config budgets
@pytest.mark.parametrize(
    ("cmd", "changes", "needle"),
    [
        (["baseline", "oracle"], {"env.beta": None, "env.beta_range": [0.8, 0.95],
                                  "eval.n_grid": 2000}, "MAX_EVAL_BETAS"),
        (["train"], {"env.beta": None, "env.beta_range": [0.8, 0.95],
                     "eval.n_grid": 100_000_000}, "eval.n_grid 100,000,000"),
        (["baseline", "cma"], {"baseline.cma_popsize": 100_000_000}, "MAX_CMA_POPSIZE"),
        (["baseline", "cma"], {"baseline.cma_sigma0": 1e300}, "baseline.cma_sigma0"),
        # item 1: values that pass the types but fail once training starts
        (["train"], {"ppo.clip_range": 1e308}, "'ppo.clip_range' is 1e+308"),
        (["train"], {"ppo.vf_learning_rate": 1e300}, "MAX_ABS_FLOAT"),
        (["train"], {"ppo.log_std_final": 1000.0}, "LOG_STD_RANGE"),
        (["train"], {"ppo.log_std_init": -1000.0}, "LOG_STD_RANGE"),
        (["train"], {"ppo.n_steps": 100_000_000}, "GiB"),
        (["train"], {"env.id": "creep_env/CreepingGaitHexapod-v0"}, "batched"),
    ],
)  # fmt: skip
def test_config_budgets_are_checked_before_the_folder_exists(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    cmd: list[str],
    changes: dict[str, object],
    needle: str,
) -> None:
    cfg = write(tmp_path, tiny_yaml(changes))
    out = tmp_path / "run"
    assert main([*cmd, "--config", str(cfg), "--out", str(out), "--quiet"]) == 2
    one_line_error(capsys, needle)
    assert not out.exists()


def test_a_sweep_pre_check_applies_the_budgets(tmp_path: Path) -> None:
    from agents.sweep import expand, load_sweep

    sweep = _sweep(tmp_path, "{baseline.batch_size: 64, eval.betas: [" + "0.9, " * 150 + "0.9]}")
    with pytest.raises(ValueError, match="MAX_EVAL_BETAS"):
        expand(load_sweep(sweep))


def test_a_geometry_reaching_beyond_the_coordinate_limit_is_refused_by_the_loader(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    geo = tmp_path / "g.json"
    geo.write_text('{"hip_x": [1e6, 1e6, -1e6, -1e6], "reach": 1e6}', encoding="utf-8")
    assert main(["table", "--geometry", str(geo)]) == 2
    one_line_error(capsys, "g.json", "COORD_LIMIT")


def test_a_sweep_whose_runs_failed_after_starting_reruns_once_corrected(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("mujoco")
    sweep = _sweep(tmp_path, "{baseline.batch_size: 64, env.id: creep_env/CreepingGaitMujoco-v0}")
    assert main(["sweep", str(sweep), "--max-parallel", "1", "--no-compare"]) == 2
    capsys.readouterr()
    folders = sorted((tmp_path / "out").rglob("config.yaml"))
    assert len(folders) == 2  # each run failed after its folder was made
    _sweep(tmp_path)  # the corrected sweep
    assert main(["sweep", str(sweep), "--max-parallel", "1", "--no-compare"]) == 0
    assert capsys.readouterr().err.count("replacing a failed start") == 2
    assert len(list((tmp_path / "out").rglob("evaluation.json"))) == 2


@pytest.mark.slow
@pytest.mark.physics
def test_killing_render_while_it_encodes_keeps_the_previous_video(tmp_path: Path) -> None:
    import signal
    import time

    pytest.importorskip("mujoco")
    pytest.importorskip("imageio")
    gait = _gait_file(tmp_path, 0.9)
    out = tmp_path / "v.gif"
    args = [sys.executable, "-m", "creep_env.cli", "render", gait, "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[1]), "OMP_NUM_THREADS": "1"}
    subprocess.run([*args, "--cycles", "0.5"], env=env, check=True, capture_output=True)
    good = out.read_bytes()
    proc = subprocess.Popen([*args, "--cycles", "3", "--fps", "50"], env=env)
    t0 = time.monotonic()
    while not list(tmp_path.glob(".v.*.part.gif")):  # encoding has begun
        assert proc.poll() is None and time.monotonic() - t0 < 300
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert out.read_bytes() == good  # before: a 0-byte file where the good GIF was


def test_every_ranged_flag_documents_its_range_in_the_help() -> None:
    import argparse

    from creep_env.cli import build_parser
    from creep_env.cli.physics import LIMITS

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for command in ("walk", "render", "probe"):
        parser = sub.choices[command]
        for action in parser._actions:
            flag = next((o for o in action.option_strings if o in LIMITS), None)
            if flag is not None:
                lo, hi = LIMITS[flag]
                assert f"{lo:g}-{hi:g}" in (action.help or ""), (command, flag, action.help)


@pytest.mark.slow
@pytest.mark.train
def test_a_piped_demo_runs_the_oracle_and_the_comparison_and_exits_non_zero(
    tmp_path: Path,
) -> None:
    cfg = write(tmp_path, TINY)
    creep = f"{sys.executable} -m creep_env.cli"
    res = _shell(f"{creep} demo --config {cfg} --out {tmp_path / 'd'} --quiet | head -1", tmp_path)
    status = int(res.stdout.strip().rsplit("status=", 1)[1])
    assert status in (1, 141), (res.stdout, res.stderr)  # 1: the tiny run fails, unpiped too
    assert "output lost" in res.stderr
    assert (tmp_path / "d" / "oracle" / "evaluation.json").is_file()
    assert (tmp_path / "d" / "compare" / "compare.md").is_file()
