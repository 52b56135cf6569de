"""Run folders (after rl-baselines3-zoo's ``exp_manager``): one folder per run holds
everything needed to trace and rerun it.

Layout of a run folder::

    config.yaml        resolved config (re-loadable with ``creep train --config``)
    command.txt        the exact command line that started (or resumed) the run
    meta.json          versions, host, start time
    progress.csv       learning curve: one row per evaluation of the deterministic policy
    checkpoints/       step_<N>.zip, step_<N>.rng.pt and the manifest step_<N>.json
                       (PPO; the manifest written last), removed nowhere
    .lock              held (flock) by the process training in the folder; its pid
    tb/                TensorBoard logs (PPO)
    model.zip          final model (PPO) or best_action.json (baselines)
    evaluation.json    final evaluation; written last and atomically: the run is
                       finished exactly when this file exists
    evaluation.md      the same as a table
    gait.png           the learned gait next to Eq. 78's gait

``evaluation.json`` is written through a temporary file and ``os.replace``, so a run
killed at any moment is either finished (complete file) or not (no file). Every file of
a checkpoint is written the same way, its manifest ``step_<N>.json`` last (see
``agents.train``). While a process trains in a folder it holds an exclusive lock on
``.lock`` there (``lock_run``); a second process is refused with the holder's pid. A
folder belongs to the algorithm of its ``config.yaml``: no other command writes into it
(``check_owner``). docs/guarantees.md lists what survives which fault.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import platform
import shlex
import sys
import tempfile
import time
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from creep_env.extras import needs_extra

__all__ = [
    "CURVE_FIELDS",
    "EVALUATION",
    "LockedError",
    "ProgressLog",
    "RunError",
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "check_owner",
    "curve_text",
    "find_runs",
    "is_finished",
    "lock_path",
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


class LockedError(RunError):
    """A run folder or a sweep's folder is in use by another process."""


def _file_mode() -> int:
    """0o666 less the umask (the mode ``open`` gives a new file; 0o644 usually)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


_FILE_MODE = _file_mode()


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - a platform without directory fds
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers (and a rerun after a kill or a power
    cut) see the old file or the new, never half: a temporary file in the same folder,
    fsync, rename, fsync of the folder. The file gets the usual mode (0o644 with the
    usual umask), not ``mkstemp``'s 0o600."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            os.fchmod(fh.fileno(), _FILE_MODE)
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(p.parent)


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` so that readers see the old file or the new, never half."""
    atomic_write_bytes(path, text.encode("utf-8"))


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


LOCK = ".lock"
"""Lock file of a run folder (``lock_run``) and of a sweep's folder (``.sweep.lock``)."""


def lock_path(folder: str | Path, name: str = LOCK) -> Path:
    """The lock file of ``folder``."""
    return Path(folder) / name


@contextlib.contextmanager
def hold_lock(folder: str | Path, what: str, name: str = LOCK) -> Iterator[None]:
    """Hold an exclusive ``flock`` on ``folder/name`` (created with the folder) for the
    duration; ``LockedError`` naming the holder's pid if another process holds it.

    The lock belongs to the open file: it is released when the process ends, however it
    ends (kill -9 included), so a stale lock file never blocks a rerun."""
    import fcntl

    path = lock_path(folder, name)
    path.parent.mkdir(parents=True, exist_ok=True)
    fh: IO[str] = open(path, "a+", encoding="utf-8")  # noqa: SIM115  (held across the yield)
    try:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read(32).strip() or "?"
            raise LockedError(
                f"{folder} is in use: {what} by pid {holder} holds {path}; wait for it to "
                "end or stop it"
            ) from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        yield
    finally:
        fh.close()


def lock_run(run_dir: str | Path) -> contextlib.AbstractContextManager[None]:
    """The exclusive lock of a run folder while a process trains or searches in it."""
    return hold_lock(run_dir, "a run")


def check_owner(run_dir: str | Path, config: Mapping[str, Any], *, restart: bool) -> bool:
    """Whether ``run_dir`` already holds a run of ``config`` (its ``config.yaml``).

    A folder belongs to the algorithm and config it was started with: a folder of
    another algorithm, or of another config, raises ``RunError`` (nothing is
    overwritten). With ``restart`` (a baseline, which keeps no checkpoints) a half-done
    folder of the same config may be started over; otherwise an existing run must be
    resumed, not started again."""
    from agents.config import ConfigError, config_from_dict, config_to_dict, read_yaml

    run = Path(run_dir)
    cfg_path = run / "config.yaml"
    if not cfg_path.exists():
        return False
    try:
        old = config_to_dict(config_from_dict(read_yaml(cfg_path), str(cfg_path)))
    except ConfigError as exc:
        raise RunError(f"{exc}; this folder is not reused, choose another --out") from None
    old_algo, new_algo = old.get("algo"), config.get("algo")
    if old_algo != new_algo:
        what = "train" if new_algo == "ppo" else f"baseline {new_algo}"
        raise RunError(
            f"{run} holds a {old_algo} run; `creep {what}` does not overwrite it, choose "
            "another --out"
        )
    if dict(old) != dict(config):
        raise RunError(f"{run} holds a run with another config; choose another --out")
    if not restart:
        raise RunError(f"{run} already holds a run; use --resume {run} or another --out")
    return True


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
    with needs_extra("train", "writing run folders"):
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


def curve_text(rows: Sequence[Mapping[str, Any]]) -> str:
    """``progress.csv`` text of ``rows``: the header and one line per row (``CURVE_FIELDS``)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CURVE_FIELDS, lineterminator="\n")
    w.writeheader()
    w.writerows({k: r.get(k, "") for k in CURVE_FIELDS} for r in rows)
    return buf.getvalue()


def _step_of(row: Mapping[str, Any]) -> int | None:
    try:
        return int(str(row.get("env_steps")))
    except ValueError:
        return None


class ProgressLog:
    """The learning-curve CSV, one row per evaluation.

    On resume from a checkpoint taken at ``resume_from_steps`` env steps after
    ``expect_rows`` rows, the rows past the checkpoint (logged by the interrupted run
    after it, a torn last line included) are dropped, and the rows up to it must be
    exactly the ``expect_rows`` the checkpoint saw, in increasing order: a missing row
    (a truncated file) or a duplicate (a second writer) raises ``RunError`` instead of
    leaving a gap or counting a step twice.
    """

    def __init__(
        self,
        path: Path,
        resume_from_steps: int | None = None,
        expect_rows: int | None = None,
    ) -> None:
        self.path = path
        rows: list[dict[str, str]] = []
        if resume_from_steps is not None:
            rows = self._rows_up_to(resume_from_steps, expect_rows)
        atomic_write_text(path, curve_text(rows))
        self.rows = len(rows)
        """Rows in the file (those kept on resume and those appended)."""

    def _rows_up_to(self, steps: int, expect: int | None) -> list[dict[str, str]]:
        path = self.path
        try:
            text = path.read_text(encoding="utf-8")
            if not text.endswith("\n"):  # the torn last line of a killed run
                text = text[: text.rfind("\n") + 1]
            all_rows = list(csv.DictReader(io.StringIO(text, newline="")))
        except FileNotFoundError:
            all_rows = []
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            raise RunError(f"{path}: cannot read the learning curve: {exc}") from None
        kept: list[dict[str, str]] = []
        for k, r in enumerate(all_rows):
            s = _step_of(r)
            if s is None or None in r.values():
                raise RunError(f"{path}: row {k + 1} is not a learning-curve row")
            if s > steps:
                break
            if kept and s <= int(kept[-1]["env_steps"]):
                raise RunError(
                    f"{path}: env_steps {s} after {kept[-1]['env_steps']} (row {k + 1}): two "
                    "writers or an edited file; the curve cannot be resumed, start a new run"
                )
            kept.append(r)
        if expect is not None and len(kept) != expect:
            raise RunError(
                f"{path}: {len(kept)} rows up to env step {steps}, but the checkpoint there "
                f"was taken after {expect}: the learning curve has a gap (a truncated or "
                "edited file); start a new run"
            )
        return kept

    def append(self, row: Mapping[str, Any]) -> None:
        """Add one row (keys ``CURVE_FIELDS``)."""
        with open(self.path, "a", newline="", encoding="utf-8") as fh:
            csv.DictWriter(fh, fieldnames=CURVE_FIELDS, lineterminator="\n").writerow(
                {k: row.get(k, "") for k in CURVE_FIELDS}
            )
        self.rows += 1

    def sync(self) -> None:
        """Flush the file to disk (before a checkpoint that counts its rows)."""
        with open(self.path, "rb") as fh:
            os.fsync(fh.fileno())


def read_curve(path: str | Path) -> list[dict[str, str]]:
    """Rows of a ``progress.csv`` as dicts of strings (a torn row has None values)."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))
