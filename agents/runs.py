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
import math
import os
import platform
import shlex
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from creep_env.extras import needs_extra

__all__ = [
    "CURVE_FIELDS",
    "EVALUATION",
    "INCOMPLETE",
    "LockedError",
    "OutputSet",
    "ProgressLog",
    "RunError",
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "check_no_links",
    "check_owner",
    "check_schema",
    "clear_failed_start",
    "config_hash",
    "curve_text",
    "find_runs",
    "has_results",
    "is_finished",
    "lock_path",
    "read_curve",
    "read_evaluation",
    "read_json",
    "read_manifest_checked",
    "read_selection",
    "recorded_config",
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


MAX_JSON_BYTES = 64_000_000
"""Largest run file read as JSON (a manifest, an evaluation, a selection, meta.json)."""

Check = Callable[[Any], str | None]
"""A value check of a ``read_json`` schema: ``None`` if fine, else what it must be."""


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_number(v: Any) -> bool:
    return (_is_int(v) or isinstance(v, float)) and math.isfinite(v)


def INT_GE0(v: Any) -> str | None:
    """An int >= 0."""
    return None if _is_int(v) and v >= 0 else "an integer >= 0"


def FLOAT_GE0(v: Any) -> str | None:
    """A finite number >= 0."""
    return None if _is_number(v) and v >= 0 else "a finite number >= 0"


def NUMBER(v: Any) -> str | None:
    """A finite number."""
    return None if _is_number(v) else "a finite number"


def BOOL(v: Any) -> str | None:
    """true or false."""
    return None if isinstance(v, bool) else "true or false"


def STR(v: Any) -> str | None:
    """A string."""
    return None if isinstance(v, str) else "a string"


def LIST(v: Any) -> str | None:
    """A list."""
    return None if isinstance(v, list) else "a list"


def DICT(v: Any) -> str | None:
    """An object."""
    return None if isinstance(v, dict) else "an object"


def optional(check: Check) -> Check:
    """``check`` or null."""

    def opt(v: Any) -> str | None:
        why = check(v)
        return None if v is None or why is None else f"{why} or null"

    return opt


def list_of(check: Check, min_len: int = 0) -> Check:
    """A list of at least ``min_len`` items, each passing ``check``."""

    def items(v: Any) -> str | None:
        if not isinstance(v, list) or len(v) < min_len or any(check(x) for x in v):
            probe = check(None) or "items"
            return f"a list of {min_len} or more ({probe})"
        return None

    return items


def may_be_absent(check: Check) -> Check:
    """``check`` for a key that older files may lack (``check_schema`` skips it then)."""

    def maybe(v: Any) -> str | None:
        return check(v)

    maybe.absent_ok = True  # type: ignore[attr-defined]
    return maybe


def check_schema(data: Any, schema: Mapping[str, Check], where: str) -> None:
    """``RunError`` naming ``where`` and the first key that is missing or of the wrong
    type or range (``schema``: key -> check; keys not in it are not checked)."""
    if not isinstance(data, dict):
        raise RunError(f"{where}: must be a JSON object, got a {type(data).__name__}")
    for key, check in schema.items():
        if key not in data:
            if getattr(check, "absent_ok", False):
                continue
            raise RunError(f"{where}: key '{key}' is missing (an edited or foreign file)")
        why = check(data[key])
        if why is not None:
            raise RunError(f"{where}: key '{key}' must be {why}, got a {type(data[key]).__name__}")


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def read_json(path: str | Path, schema: Mapping[str, Check] | None = None) -> Any:
    """The guarded reader of a JSON run file a user can edit: not through a symlink, at
    most ``MAX_JSON_BYTES``, UTF-8, strict JSON (no NaN), not nested beyond Python's
    recursion, and with ``schema`` an object with those keys of those types; every
    error is one ``RunError`` line naming the file (and the key)."""
    p = Path(path)
    try:
        fd = open_in_folder(p, os.O_RDONLY)
    except FileNotFoundError:
        raise RunError(f"{p}: no such file") from None
    except OSError as exc:
        raise RunError(f"cannot read {p}: {exc.strerror}") from None
    with os.fdopen(fd, "rb") as fh:
        raw = fh.read(MAX_JSON_BYTES + 1)
    if len(raw) > MAX_JSON_BYTES:
        raise RunError(f"{p}: larger than {MAX_JSON_BYTES:,} bytes; not a run file")
    try:
        data = json.loads(raw.decode("utf-8"), parse_constant=_no_constant)
    except UnicodeDecodeError as exc:
        raise RunError(f"{p}: not UTF-8 text (byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise RunError(f"{p}: not valid JSON: {exc.msg} at line {exc.lineno}") from None
    except RecursionError:
        raise RunError(f"{p}: the JSON is nested too deeply") from None
    except ValueError as exc:
        raise RunError(f"{p}: {exc}") from None
    if schema is not None:
        check_schema(data, schema, str(p))
    return data


EVALUATION_SCHEMA: dict[str, Check] = {
    "success": BOOL,
    "ratio_min": NUMBER,
    "sequences": LIST,
    "points": list_of(DICT),
    "env_steps": INT_GE0,
    "wall_time": FLOAT_GE0,
    "steps_to_success": optional(INT_GE0),
    "wall_to_success": optional(FLOAT_GE0),
}
"""What ``creep compare`` and a sweep read from ``evaluation.json``."""


INCOMPLETE = "INCOMPLETE"
"""Marker of a folder whose set of outputs is being replaced (``OutputSet``)."""


class OutputSet:
    """The files of one result set (a comparison's tables and figures, an evaluation's
    report), written as one: each to a hidden temporary name in ``folder`` (``path``,
    ``text``, ``json``), then, once all are written, ``commit`` writes the ``INCOMPLETE``
    marker, renames them all into place, removes ``stale`` names of the old set that the
    new one lacks, and removes the marker. A kill while the files are drawn leaves the
    old set untouched (and hidden temporaries only); a kill during the renames, a window
    of microseconds, leaves the marker. ``discard`` (on an error) removes the
    temporaries."""

    def __init__(self, folder: str | Path, stale: Sequence[str] = ()) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.stale = list(stale)
        self._staged: dict[Path, Path] = {}

    def path(self, name: str) -> Path:
        """A temporary file to write ``name`` to (same suffix, for writers that read it)."""
        final = self.folder / name
        fd, tmp = tempfile.mkstemp(
            prefix=f".{final.stem}.", suffix=f".part{final.suffix}", dir=self.folder
        )
        os.close(fd)
        self._staged[final] = Path(tmp)
        return Path(tmp)

    def text(self, name: str, text: str) -> None:
        """Stage ``name`` with ``text``."""
        self.path(name).write_text(text, encoding="utf-8")

    def json(self, name: str, data: Any) -> None:
        """Stage ``name`` with indented strict JSON."""
        self.text(name, json.dumps(data, indent=2, allow_nan=False) + "\n")

    def commit(self) -> None:
        """Put the staged files in place as one set (see the class docstring)."""
        for tmp in self._staged.values():
            fd = os.open(tmp, os.O_RDONLY)
            try:
                os.fchmod(fd, _FILE_MODE)
                os.fsync(fd)
            finally:
                os.close(fd)
        marker = self.folder / INCOMPLETE
        names = ", ".join(p.name for p in self._staged)
        atomic_write_text(marker, f"being replaced: {names}; if this file stays, rerun\n")
        for final, tmp in self._staged.items():
            os.replace(tmp, final)
        for name in self.stale:
            p = self.folder / name
            if p not in self._staged and (p.is_file() or p.is_symlink()):
                p.unlink()
        _fsync_dir(self.folder)
        marker.unlink()
        _fsync_dir(self.folder)
        self._staged.clear()

    def discard(self) -> None:
        """Remove the staged temporaries (the old set stays as it was)."""
        for tmp in self._staged.values():
            tmp.unlink(missing_ok=True)
        self._staged.clear()


def _pair_or_null(v: Any) -> str | None:
    ok = v is None or (
        isinstance(v, list) and len(v) == 2 and INT_GE0(v[0]) is None and FLOAT_GE0(v[1]) is None
    )
    return None if ok else "null or [env steps, seconds]"


MANIFEST_SCHEMA: dict[str, Check] = {
    "env_steps": INT_GE0,
    "wall_time": FLOAT_GE0,
    "progress_rows": may_be_absent(optional(INT_GE0)),
    "first_success": may_be_absent(_pair_or_null),
    "files": may_be_absent(DICT),
}
"""A checkpoint manifest ``step_<N>.json`` (``agents.train.save_checkpoint``)."""


def read_manifest_checked(path: str | Path) -> dict[str, Any]:
    """A checkpoint manifest through the guarded reader: ``env_steps`` and
    ``progress_rows`` integers >= 0, ``wall_time`` finite and >= 0 (a NaN or negative
    one would make every resume fail at its next checkpoint), ``files`` mapping each part
    to ``{"bytes": int, "sha256": str}``. ``RunError`` names the file and the key."""
    meta: dict[str, Any] = read_json(path, MANIFEST_SCHEMA)
    for name, digest in meta.get("files", {}).items():
        check_schema(digest, {"bytes": INT_GE0, "sha256": STR}, f"{path}: files.{name}")
    return meta


def read_selection(path: str | Path, seeds: Sequence[int]) -> dict[str, Any]:
    """A restarts run's ``selection.json`` through the guarded reader: ``kept_seed`` one
    of ``seeds`` (the config's candidates), ``candidates`` one row per seed with its
    stop step, seconds and margin. ``RunError`` names the file and the key."""
    where = str(path)
    data: dict[str, Any] = read_json(path, {"kept_seed": INT_GE0, "candidates": list_of(DICT, 1)})
    if data["kept_seed"] not in seeds:
        raise RunError(
            f"{where}: key 'kept_seed' is {data['kept_seed']}, not one of the config's "
            f"candidate seeds {list(seeds)}: an edited file; restore it or start a new run"
        )
    row_schema = {"seed": INT_GE0, "env_steps": INT_GE0, "wall_time": FLOAT_GE0,
                  "margin_mean": NUMBER}  # fmt: skip
    for k, row in enumerate(data["candidates"]):
        check_schema(row, row_schema, f"{where}: candidates[{k}]")
    if sorted(r["seed"] for r in data["candidates"]) != sorted(seeds):
        raise RunError(f"{where}: key 'candidates' does not list the seeds {list(seeds)}")
    return data


def is_finished(run_dir: str | Path) -> bool:
    """Whether the run's final evaluation has been written."""
    return (Path(run_dir) / EVALUATION).is_file()


def read_evaluation(run_dir: str | Path) -> dict[str, Any]:
    """The final evaluation of a finished run (``read_json`` with ``EVALUATION_SCHEMA``)."""
    p = Path(run_dir) / EVALUATION
    if not p.is_file():
        raise RunError(f"{run_dir}: not a finished run (no {EVALUATION})")
    data: dict[str, Any] = read_json(p, EVALUATION_SCHEMA)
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


def open_in_folder(path: str | Path, flags: int) -> int:
    """``os.open`` of a run file without following a symlink (``O_NOFOLLOW``), so a
    planted link never makes a run write outside its folder; ``RunError`` names it."""
    try:
        return os.open(path, flags | os.O_NOFOLLOW | os.O_CLOEXEC, _FILE_MODE)
    except OSError:
        if Path(path).is_symlink():
            raise RunError(
                f"{path} is a symbolic link; a run writes only its own files, remove the link"
            ) from None
        raise


def append_text(path: str | Path, text: str) -> None:
    """Append ``text`` to a run file (``command.txt``), never through a symlink."""
    fd = open_in_folder(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
    with os.fdopen(fd, "a", encoding="utf-8") as fh:
        fh.write(text)


@contextlib.contextmanager
def hold_lock(folder: str | Path, what: str, name: str = LOCK) -> Iterator[None]:
    """Hold an exclusive ``flock`` on ``folder/name`` (created with the folder) for the
    duration; ``LockedError`` naming the holder's pid if another process holds it.

    The lock belongs to the open file: it is released when the process ends, however it
    ends (kill -9 included), so a stale lock file never blocks a rerun. The file is
    opened without following a symlink (``open_in_folder``)."""
    # flock, not the filelock package (4.7): measured 15 us vs 730 us per lock, and
    # filelock opens the file itself (no O_NOFOLLOW, no pid to name); same line count.
    import fcntl

    path = lock_path(folder, name)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = open_in_folder(path, os.O_RDWR | os.O_CREAT)
    fh: IO[str] = os.fdopen(fd, "r+", encoding="utf-8")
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


RUN_FILES = (
    "config.yaml", "command.txt", "meta.json", "progress.csv", "evaluation.md", "gait.png",
    "model.zip", "best_action.json", "selection.json", "tb", "checkpoints", "candidates",
)  # fmt: skip
"""What a run writes into its folder (besides ``.lock`` and ``evaluation.json``)."""


def has_results(run_dir: str | Path) -> bool:
    """Whether ``run_dir`` holds anything a rerun could keep: a final evaluation, a
    checkpoint manifest (its own or a restart candidate's), a restart selection or a
    baseline's best action. A folder with a ``config.yaml`` and none of these is a
    *failed start*: its process ended before its first checkpoint (a late error, a
    kill), and a resume would start it over from nothing anyway."""
    run = Path(run_dir)
    if any((run / f).exists() for f in (EVALUATION, "selection.json", "best_action.json")):
        return True
    return any(run.glob("checkpoints/step_*.json")) or any(
        run.glob("candidates/*/checkpoints/step_*.json")
    )


def clear_failed_start(run_dir: str | Path) -> None:
    """Remove what a failed start wrote (``RUN_FILES``; nothing else in the folder), so
    the next run starts clean (no stale TensorBoard events, command lines or rows)."""
    import shutil

    run = Path(run_dir)
    if has_results(run):  # pragma: no cover - the callers check first
        raise RunError(f"{run} holds results; it is not a failed start")
    for name in RUN_FILES:
        p = run / name
        if p.is_dir() and not p.is_symlink():
            shutil.rmtree(p)
        elif p.exists() or p.is_symlink():
            p.unlink()


def check_no_links(run_dir: str | Path) -> None:
    """``RunError`` if a file or folder a run writes (``RUN_FILES``, ``evaluation.json``)
    is a symbolic link: a planted ``checkpoints`` or ``tb`` link would make the run write
    outside its folder. (The run folder itself may be a link, e.g. to another disk.)"""
    run = Path(run_dir)
    for name in (*RUN_FILES, EVALUATION):
        if (run / name).is_symlink():
            raise RunError(
                f"{run / name} is a symbolic link; a run writes only inside its folder, "
                "remove the link"
            )


def _recorded_algo(cfg_path: Path) -> Any:
    """The ``algo`` of a config.yaml that may not load any more (None if unreadable)."""
    from agents.config import ConfigError, read_yaml

    try:
        data = read_yaml(cfg_path)
    except ConfigError:
        return None
    return data.get("algo", "ppo") if isinstance(data, Mapping) else None


def recorded_config(run_dir: str | Path) -> dict[str, Any] | None:
    """The resolved config a run folder was made with (its ``config.yaml``, loaded and
    resolved again as ``creep train`` would), or None without one; ``RunError`` if it does
    not load."""
    from agents.config import ConfigError, config_from_dict, config_to_dict, read_yaml

    cfg_path = Path(run_dir) / "config.yaml"
    if not cfg_path.exists():
        return None
    try:
        data = read_yaml(cfg_path)
        missing = [k for k in RECORDED_KEYS if not isinstance(data, Mapping) or k not in data]
        if missing:
            raise ConfigError(
                f"{cfg_path}: key '{missing[0]}' is missing: not the resolved config a run "
                "writes (an emptied or edited file)"
            )
        return config_to_dict(config_from_dict(data, str(cfg_path)))
    except ConfigError as exc:
        raise RunError(str(exc)) from None


RECORDED_KEYS = ("name", "algo", "seed", "total_steps", "env")
"""Keys every run's ``config.yaml`` holds (it is the resolved config): a file without
them was emptied or hand-written, and is refused rather than read as the defaults."""


def config_hash(config: Mapping[str, Any]) -> str:
    """A short, stable hash of a resolved config (12 hex digits of SHA-256 of its sorted
    JSON), which tells the runs of different configs apart (``creep compare``)."""
    import hashlib

    text = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:12]


def check_owner(run_dir: str | Path, config: Mapping[str, Any], *, restart: bool) -> bool:
    """Whether ``run_dir`` already holds a run of ``config`` (its ``config.yaml``).

    The caller holds the folder's lock. A folder belongs to the algorithm and config it
    was started with: a folder of another algorithm, or one with results
    (``has_results``) of another config, raises ``RunError`` (nothing is overwritten).
    A *failed start* of the same algorithm (no results: its process failed or was
    killed before its first checkpoint, so nothing could be resumed) is cleared and
    replaced, with one line on stderr, and False returned. With ``restart`` (a resume)
    a folder with results of the same config is continued; otherwise it must be
    resumed, not started again."""
    run = Path(run_dir)
    check_no_links(run)  # before anything in the folder is read or replaced
    cfg_path = run / "config.yaml"
    if not cfg_path.exists():
        return False
    new_algo = config.get("algo")
    results = has_results(run)
    try:
        old = recorded_config(run)
    except RunError as exc:
        if results or _recorded_algo(cfg_path) not in (None, new_algo):
            raise RunError(f"{exc}; this folder is not reused, choose another --out") from None
        old = None
    old_algo = None if old is None else old.get("algo")
    if old is not None and old_algo != new_algo:
        what = "train" if new_algo == "ppo" else f"baseline {new_algo}"
        raise RunError(
            f"{run} holds a {old_algo} run; `creep {what}` does not overwrite it, choose "
            "another --out"
        )
    same = old is not None and dict(old) == dict(config)
    if not results:
        print(
            f"creep: {run}: replacing a failed start (it ended before its first checkpoint)",
            file=sys.stderr,
        )
        clear_failed_start(run)
        return False
    if not same:
        raise RunError(
            f"{run} holds a run with another config; choose another --out (its config is "
            f"{cfg_path})"
        )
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
    check_no_links(run_dir)
    if not resumed:
        atomic_write_text(run_dir / "config.yaml", yaml.safe_dump(dict(config), sort_keys=False))
    append_text(
        run_dir / "command.txt", ("# resumed\n" if resumed else "") + command_line(argv) + "\n"
    )
    meta_path = run_dir / "meta.json"
    meta: dict[str, Any] = {}
    if meta_path.exists():
        meta = read_json(meta_path, {"started": STR, "resumed": LIST})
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
        fd = open_in_folder(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
        with os.fdopen(fd, "a", newline="", encoding="utf-8") as fh:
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
