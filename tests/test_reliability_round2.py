"""Issue 24, reliability second round: a failed start never poisons its folder, a
changed sweep never reuses stale runs, planted symlinks are not followed, the guarded
readers of run files, bounded numeric flags, outputs written as one set. Kill and pipe
tests with real processes are marked slow."""

from __future__ import annotations

import json
import os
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
    cfg = write(tmp_path, tiny_yaml({"algo": "oracle"}), "oracle.yaml")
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
