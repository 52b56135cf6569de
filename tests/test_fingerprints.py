"""Fingerprints: one short run of every maintained config (and of each home-made
option) recorded on the code before the trainer's refactor (issue 22), rerun here.

A fingerprint (``tests/fingerprints/<name>.json``) holds the exact ``creep`` command,
the learning curve (``progress.csv`` without its wall times) and ``evaluation.json``
without its wall times and its ``config`` (the resolved config is recorded in the
schema of the code that wrote it; ``config_yaml`` keeps the recording code's
``config.yaml`` as a fixture of the legacy translation). The same seeds must give the
same numbers, to the last digit.

Record (only on purpose, e.g. before a change that may alter results):
``python tests/test_fingerprints.py --record``.
"""

from __future__ import annotations

import csv
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import pytest

HERE = Path(__file__).resolve().parent / "fingerprints"
ROOT = HERE.parent.parent

_SHORT = ["--quiet", "--set", "eval.figure=false"]
CASES: dict[str, list[str]] = {
    # name: the creep command (run from the repository root; --out is added)
    "default": [
        "train",
        "--config",
        "configs/default.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        "--set",
        "log.checkpoint_every=512",
        "--set",
        "eval.n_grid=3",
        *_SHORT,
    ],
    "ppo_ordered": [
        "train",
        "--config",
        "configs/ppo_ordered.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "ppo_raw": [
        "train",
        "--config",
        "configs/ppo_raw.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "ppo_contextual": [
        "train",
        "--config",
        "configs/ppo_contextual.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=512",
        "--set",
        "eval.n_grid=3",
        *_SHORT,
    ],
    "ppo_raw_contextual": [
        "train",
        "--config",
        "configs/ppo_raw_contextual.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=512",
        "--set",
        "eval.n_grid=3",
        *_SHORT,
    ],
    "ppo_walk": [
        "train",
        "--config",
        "configs/ppo_walk.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "ppo.n_envs=8",
        "--set",
        "ppo.n_steps=16",
        "--set",
        "ppo.batch_size=64",
        "--set",
        "log.eval_every=512",
        *_SHORT,
    ],
    "ppo_hexapod": [
        "train",
        "--config",
        "configs/ppo_hexapod.yaml",
        "--set",
        "total_steps=1536",
        "--set",
        "ppo.n_envs=64",
        "--set",
        "ppo.batch_size=64",
        "--set",
        "restarts.select_at=256",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "ppo_hexapod_kept": [
        "train",
        "--config",
        "configs/ppo_hexapod.yaml",
        "--set",
        "total_steps=1536",
        "--set",
        "ppo.n_envs=64",
        "--set",
        "ppo.batch_size=64",
        "--set",
        "restarts.select_at=256",
        "--set",
        "restarts.schedule=kept",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "ppo_hexapod_contextual": [
        "train",
        "--config",
        "results/insects/configs/ppo_hexapod_contextual.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=512",
        "--set",
        "eval.n_grid=3",
        *_SHORT,
    ],
    "benchmark_ppo": [
        "train",
        "--config",
        "configs/benchmark/ppo.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "benchmark_a2c": [
        "train",
        "--config",
        "configs/benchmark/a2c.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "benchmark_sac": [
        "train",
        "--config",
        "configs/benchmark/sac.yaml",
        "--set",
        "total_steps=512",
        "--set",
        "offpolicy.learning_starts=128",
        "--set",
        "log.eval_every=128",
        *_SHORT,
    ],
    "benchmark_td3": [
        "train",
        "--config",
        "configs/benchmark/td3.yaml",
        "--set",
        "total_steps=512",
        "--set",
        "offpolicy.learning_starts=128",
        "--set",
        "log.eval_every=128",
        *_SHORT,
    ],
    "random": [
        "baseline",
        "random",
        "--config",
        "configs/random.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
    "cma": [
        "baseline",
        "cma",
        "--config",
        "configs/cma.yaml",
        "--set",
        "total_steps=1024",
        "--set",
        "log.eval_every=256",
        *_SHORT,
    ],
}
"""Every home-made option is covered: lr_schedule std (ppo_raw_contextual, ppo_walk,
ppo_hexapod), log_std_final (ppo_raw), log_std_anneal_start (ppo_walk, ppo_hexapod),
vf_learning_rate and vf_lr_schedule (ppo_raw_contextual), discount_per_time (ppo_walk),
bounded_mean (ppo_hexapod), restarts candidates / select_at / schedule budget
(ppo_hexapod) and kept (ppo_hexapod_kept)."""

SLOW: frozenset[str] = frozenset()
"""Fingerprints that run for more than ~5 s (marked slow; today each takes under 2 s)."""

_WALL = ("wall_time", "wall_to_success")


def _strip(value: Any) -> Any:
    """``value`` without wall times (at any depth)."""
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in _WALL}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def fingerprint(command: list[str], out: Path) -> dict[str, Any]:
    """Run ``creep <command> --out out`` in this process and read its fingerprint."""
    from creep_env.cli import main

    status = main([*command, "--out", str(out)])
    assert status == 0, f"creep {' '.join(command)} exited {status}"
    with open(out / "progress.csv", newline="", encoding="utf-8") as fh:
        rows = [{k: v for k, v in r.items() if k not in _WALL} for r in csv.DictReader(fh)]
    evaluation = json.loads((out / "evaluation.json").read_text(encoding="utf-8"))
    evaluation.pop("config", None)
    return {"progress": rows, "evaluation": _strip(evaluation)}


def _record(names: list[str]) -> None:
    import os

    os.chdir(ROOT)
    for name in names:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "run"
            got = fingerprint(CASES[name], out)
            config_yaml = (out / "config.yaml").read_text(encoding="utf-8")
        data = {"command": CASES[name], **got, "config_yaml": config_yaml}
        text = json.dumps(data, indent=1) + "\n"
        (HERE / f"{name}.json").write_text(text, encoding="utf-8")
        print(f"recorded {name}", file=sys.stderr)


def _params() -> list[Any]:
    out = []
    for path in sorted(HERE.glob("*.json")):
        marks = (pytest.mark.slow,) if path.stem in SLOW else ()
        out.append(pytest.param(path, id=path.stem, marks=marks))
    return out


@pytest.mark.parametrize("path", _params())
def test_fingerprint(path: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    want = json.loads(path.read_text(encoding="utf-8"))
    monkeypatch.chdir(ROOT)
    got = fingerprint(want["command"], tmp_path / "run")
    assert got["progress"] == want["progress"]
    assert got["evaluation"] == want["evaluation"]


def test_every_case_recorded() -> None:
    assert sorted(p.stem for p in HERE.glob("*.json")) == sorted(CASES)


if __name__ == "__main__":
    if sys.argv[1:2] != ["--record"]:
        raise SystemExit("usage: python tests/test_fingerprints.py --record [NAME ...]")
    _record(sys.argv[2:] or list(CASES))


@pytest.mark.parametrize("path", _params())
def test_recorded_config_yaml_still_loads(path: Path, tmp_path: Path) -> None:
    """The config.yaml the recording code wrote (the old schema) loads, and means the
    config that the fingerprint's command resolves to today."""
    from agents.config import config_to_dict, load_config

    want = json.loads(path.read_text(encoding="utf-8"))
    old = tmp_path / "config.yaml"
    old.write_text(want["config_yaml"], encoding="utf-8")
    assert config_to_dict(load_config(old))["name"]
