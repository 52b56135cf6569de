"""Run folders (after rl-baselines3-zoo's ``exp_manager``): one folder per run holds
everything needed to trace and rerun it.

Layout of a run folder::

    config.yaml        resolved config (re-loadable with ``creep train --config``)
    command.txt        the exact command line that started (or resumed) the run
    meta.json          versions, host, start time
    progress.csv       learning curve: one row per evaluation of the deterministic policy
    checkpoints/       step_<N>.zip + step_<N>.json (PPO), removed nowhere
    tb/                TensorBoard logs (PPO)
    model.zip          final model (PPO) or best_action.json (baselines)
    evaluation.json    final evaluation; written last and atomically: the run is
                       finished exactly when this file exists
    evaluation.md      the same as a table
    gait.png           the learned gait next to Eq. 78's gait

``evaluation.json`` is written through a temporary file and ``os.replace``, so a run
killed at any moment is either finished (complete file) or not (no file).
"""

from __future__ import annotations

import csv
import json
import os
import platform
import shlex
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "CURVE_FIELDS",
    "EVALUATION",
    "ProgressLog",
    "RunError",
    "atomic_write_json",
    "atomic_write_text",
    "find_runs",
    "is_finished",
    "read_curve",
    "read_evaluation",
    "write_header",
]

EVALUATION = "evaluation.json"

CURVE_FIELDS = (
    "env_steps",
    "wall_time",
    "train_reward_mean",
    "margin_mean",
    "ratio_min",
    "success",
    "sequences",
)
"""Columns of ``progress.csv``: env steps so far, seconds of training so far, mean
training reward since the last row (unscaled), mean margin of the deterministic
policy over the evaluation betas, its worst margin / (beta - 3/4), whether it is a
success at every evaluation beta, and its sequences ('/'-joined, one per beta)."""


class RunError(ValueError):
    """A run folder is missing, incomplete or inconsistent."""


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` so that readers see the old file or the new, never half."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_json(path: str | Path, data: Any) -> None:
    """``atomic_write_text`` of indented JSON."""
    atomic_write_text(path, json.dumps(data, indent=2, allow_nan=False) + "\n")


def is_finished(run_dir: str | Path) -> bool:
    """Whether the run's final evaluation has been written."""
    return (Path(run_dir) / EVALUATION).is_file()


def read_evaluation(run_dir: str | Path) -> dict[str, Any]:
    """The final evaluation of a finished run."""
    p = Path(run_dir) / EVALUATION
    try:
        data: dict[str, Any] = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RunError(f"{run_dir}: not a finished run (no {EVALUATION})") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise RunError(f"{p}: cannot read: {exc}") from None
    return data


def find_runs(paths: Sequence[str | Path]) -> list[Path]:
    """Finished run folders among ``paths`` and below them, sorted, without duplicates."""
    found: set[Path] = set()
    for p in map(Path, paths):
        if not p.exists():
            raise RunError(f"{p}: no such run folder")
        if is_finished(p):
            found.add(p.resolve())
        found.update(e.parent.resolve() for e in p.rglob(EVALUATION))
    return sorted(found)


def command_line(argv: Sequence[str] | None = None) -> str:
    """The current command as a shell-quoted line."""
    args = list(sys.argv if argv is None else argv)
    if args and Path(args[0]).name in ("creep", "__main__.py"):
        args[0] = "creep"
    return shlex.join(args)


def write_header(
    run_dir: Path, config: Mapping[str, Any], argv: Sequence[str] | None, *, resumed: bool
) -> None:
    """Write config.yaml, command.txt (appended on resume) and meta.json."""
    import yaml

    run_dir.mkdir(parents=True, exist_ok=True)
    if not resumed:
        atomic_write_text(run_dir / "config.yaml", yaml.safe_dump(dict(config), sort_keys=False))
    with open(run_dir / "command.txt", "a", encoding="utf-8") as fh:
        fh.write(("# resumed\n" if resumed else "") + command_line(argv) + "\n")
    meta_path = run_dir / "meta.json"
    meta: dict[str, Any] = {}
    if meta_path.exists():
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    versions: dict[str, str] = {"python": platform.python_version()}
    for mod in ("creep_env", "numpy", "gymnasium", "torch", "stable_baselines3", "cma"):
        m = sys.modules.get(mod)
        if m is not None:
            versions[mod] = str(getattr(m, "__version__", "?"))
    meta.setdefault("started", time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
    meta.setdefault("resumed", [])
    if resumed:
        meta["resumed"].append(time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
    meta["host"] = {"machine": platform.machine(), "cpus": os.cpu_count()}
    meta["versions"] = versions
    atomic_write_json(meta_path, meta)


class ProgressLog:
    """The learning-curve CSV; on resume, rows past the checkpoint are dropped."""

    def __init__(self, path: Path, resume_from_steps: int | None = None) -> None:
        self.path = path
        rows: list[dict[str, str]] = []
        if resume_from_steps is not None and path.exists():
            rows = [r for r in read_curve(path) if int(r["env_steps"]) <= resume_from_steps]
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.DictWriter(fh, fieldnames=CURVE_FIELDS)
            w.writeheader()
            w.writerows(rows)

    def append(self, row: Mapping[str, Any]) -> None:
        """Add one row (keys ``CURVE_FIELDS``)."""
        with open(self.path, "a", newline="", encoding="utf-8") as fh:
            csv.DictWriter(fh, fieldnames=CURVE_FIELDS).writerow(
                {k: row.get(k, "") for k in CURVE_FIELDS}
            )


def read_curve(path: str | Path) -> list[dict[str, str]]:
    """Rows of a ``progress.csv`` as dicts of strings."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))
