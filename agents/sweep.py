"""Sweeps: a grid of runs, expanded to run specs and mapped over an executor.

The pipeline is ``load_sweep -> expand -> executor.map(run_one, specs)``:

* ``expand`` turns a sweep file into a list of ``RunSpec`` (config file, overrides,
  seed, run folder), one per run, with no two specs sharing a folder;
* ``run_one`` trains (or runs a baseline) and evaluates one spec in the current
  process, resuming a half-done folder from its last checkpoint and skipping a
  finished one (finished = ``evaluation.json`` exists; it is written atomically);
* an executor maps ``run_one`` over the specs. ``LocalExecutor`` is a process pool
  (one torch thread per worker); another backend (Ray, a cluster) only has to
  provide the same ``map``.

A sweep file (YAML)::

    out: runs/fixed_beta            # root of the run folders
    seeds: 10                       # seeds 0..9, or a list [0, 3, 7]
    groups:
      - config: configs/ppo_ordered.yaml
        grid: {env.beta: [0.80, 0.85, 0.90, 0.95]}
        set: {total_steps: 100000}  # optional fixed overrides
        seeds: 5                    # optional, overrides the top-level seeds

Run folders are ``<out>/<config name>/<grid label>/seed_<k>``, for example
``runs/fixed_beta/ppo_ordered/beta=0.8/seed_3``. Config paths are relative to the
current directory, or else to the sweep file's directory, or else name a shipped config
(``configs/benchmark/ppo.yaml`` outside a checkout; ``creep_env.config_files``).
"""

from __future__ import annotations

import itertools
import math
import os
import shutil
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from agents.config import RL_ALGOS, check_runnable, config_to_dict, load_config, read_yaml
from agents.preflight import check_budgets
from agents.runs import (
    RunError,
    atomic_write_json,
    config_hash,
    has_results,
    hold_lock,
    is_finished,
    lock_run,
    read_evaluation,
    recorded_config,
)
from agents.sweep_spec import RunResult, RunSpec, SweepError
from creep_env.config_files import find_config

__all__ = [
    "Executor",
    "LocalExecutor",
    "RunResult",
    "RunSpec",
    "SerialExecutor",
    "SweepError",
    "changed_runs",
    "expand",
    "load_sweep",
    "progress_line",
    "run_one",
    "run_sweep",
]

_SWEEP_KEYS = {"out", "seeds", "groups"}
_GROUP_KEYS = {"config", "grid", "set", "seeds"}


@dataclass
class Sweep:
    """A parsed sweep file."""

    path: Path
    out: Path
    groups: list[dict[str, Any]] = field(default_factory=list)


def _seeds(value: Any, where: str) -> list[int]:
    if isinstance(value, bool):
        raise SweepError(f"{where}: seeds must be a count or a list of ints, got {value!r}")
    if isinstance(value, int):
        if value < 1:
            raise SweepError(f"{where}: seeds must be >= 1, got {value}")
        return list(range(value))
    if (
        isinstance(value, list)
        and value
        and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in value)
    ):
        if len(set(value)) != len(value):
            raise SweepError(f"{where}: seeds has duplicates: {value}")
        return list(value)
    raise SweepError(f"{where}: seeds must be a count or a list of ints >= 0, got {value!r}")


def _group(p: Path, i: int, g: Any, top_seeds: list[int]) -> dict[str, Any]:
    """Group ``i`` of sweep file ``p``, checked, with its config path resolved."""
    where = f"{p}: groups[{i}]"
    if not isinstance(g, Mapping):
        raise SweepError(f"{where}: must be a mapping with key 'config'")
    bad = sorted(set(g) - _GROUP_KEYS)
    if bad:
        raise SweepError(
            f"{where}: unknown key '{bad[0]}' (known: {', '.join(sorted(_GROUP_KEYS))})"
        )
    cfg = g.get("config")
    if not isinstance(cfg, str):
        raise SweepError(f"{where}: key 'config' must be a path, got {cfg!r}")
    cfg_path = Path(cfg)
    if not cfg_path.exists() and (p.parent / cfg).exists():
        cfg_path = p.parent / cfg
    elif not cfg_path.exists():  # configs/NAME.yaml outside a checkout: the shipped file
        cfg_path = find_config(cfg) or cfg_path
    grid = g.get("grid") or {}
    fixed = g.get("set") or {}
    if not isinstance(grid, Mapping) or not all(isinstance(v, list) and v for v in grid.values()):
        raise SweepError(f"{where}: key 'grid' must map dotted keys to non-empty lists")
    if not isinstance(fixed, Mapping):
        raise SweepError(f"{where}: key 'set' must map dotted keys to values")
    bad_key = next((k for k in [*grid, *fixed] if not isinstance(k, str)), None)
    if bad_key is not None:
        raise SweepError(
            f"{where}: grid and set keys are dotted config keys (text), got the "
            f"{type(bad_key).__name__} {str(bad_key)[:40]}"
        )
    if "seed" in grid or "seed" in fixed:
        raise SweepError(f"{where}: set seeds with 'seeds', not in 'grid' or 'set'")
    seeds = _seeds(g["seeds"], f"{where}: key 'seeds'") if "seeds" in g else top_seeds
    return {"config": str(cfg_path), "grid": dict(grid), "set": dict(fixed), "seeds": seeds}


def load_sweep(path: str | Path) -> Sweep:
    """Read and check a sweep file (see the module docstring)."""
    p = Path(path)
    data = read_yaml(p)
    if not isinstance(data, Mapping):
        raise SweepError(f"{p}: the top level must be a mapping")
    unknown = sorted(set(data) - _SWEEP_KEYS)
    if unknown:
        raise SweepError(
            f"{p}: unknown key '{unknown[0]}' (known: {', '.join(sorted(_SWEEP_KEYS))})"
        )
    if not isinstance(data.get("out"), str):
        raise SweepError(f"{p}: key 'out' must be a folder path, got {data.get('out')!r}")
    groups = data.get("groups")
    if not isinstance(groups, list) or not groups:
        raise SweepError(f"{p}: key 'groups' must be a non-empty list")
    top_seeds = _seeds(data.get("seeds", 1), f"{p}: key 'seeds'")
    parsed = [_group(p, i, g, top_seeds) for i, g in enumerate(groups)]
    out = Path(data["out"])
    if out.exists() and not out.is_dir():
        raise SweepError(f"{p}: key 'out' is {out}, which is a file; give a folder")
    total = sum(math.prod(len(v) for v in g["grid"].values()) * len(g["seeds"]) for g in parsed)
    if total > MAX_SWEEP_RUNS:
        raise SweepError(
            f"{p}: {total:,} runs (the grid's product times the seeds); a sweep has at most "
            f"{MAX_SWEEP_RUNS:,} (MAX_SWEEP_RUNS): split it into several sweep files"
        )
    return Sweep(p, out, parsed)


MAX_SWEEP_RUNS = 10_000
"""Most runs one sweep file may expand to (checked before any config is built)."""


def _label_value(value: Any, where: str) -> str:
    if isinstance(value, list | tuple) and len(value) <= 16:
        return "-".join(_label_value(v, where) for v in value)
    if value is None or isinstance(value, bool | int | float | str):
        text = str(value)
        if len(text) <= 64:
            return text
    raise SweepError(
        f"{where}: grid values must be numbers, strings or short lists of them (they name "
        f"the run folders), got a {type(value).__name__}"
    )


def _label(assignment: Sequence[tuple[str, Any]], where: str = "sweep") -> str:
    """The folder name of one grid point (``beta=0.8,lr=0.001``): one path component,
    refused if it could leave the sweep's folder (``/``, ``\\``, ``..``) or hide itself."""
    if not assignment:
        return "default"
    parts = []
    for key, value in assignment:
        short = key.rsplit(".", 1)[-1]
        parts.append(f"{short}={_label_value(value, where)}")
    label = ",".join(parts)
    bad = next((c for c in ("/", "\\", "\0") if c in label), None)
    if bad is not None or label.startswith(".") or len(label) > 200:
        why = f"contains {bad!r}" if bad else "starts with '.'" if label[:1] == "." else "is long"
        raise SweepError(
            f"{where}: the grid label {label[:80]!r} {why}; run folders must stay inside 'out' "
            "(use grid values without path separators)"
        )
    return label


def expand(sweep: Sweep, *, check: bool = True) -> list[RunSpec]:
    """All runs of a sweep, checked and with distinct folders inside ``out``.

    Every config must load; with ``check`` each grid point's environment is also built
    once (``check_runnable``), so a bad value fails the sweep before any run starts."""
    specs: list[RunSpec] = []
    seen: dict[str, RunSpec] = {}
    root = sweep.out.resolve()
    for gi, group in enumerate(sweep.groups):
        keys = list(group["grid"])
        for values in itertools.product(*(group["grid"][k] for k in keys)):
            assignment = list(zip(keys, values, strict=True))
            overrides = tuple(assignment) + tuple(group["set"].items())
            label = _label(assignment, f"{sweep.path}: groups[{gi}]")
            checked = not check
            for seed in group["seeds"]:
                cfg = load_config(group["config"], {**dict(overrides), "seed": seed})
                if not checked:
                    check_runnable(cfg, f"{group['config']} (grid {label})")
                    check_budgets(cfg, f"{group['config']} (grid {label})")
                    checked = True
                run_dir = sweep.out / cfg.name / label / f"seed_{seed}"
                if not run_dir.resolve().is_relative_to(root):  # pragma: no cover - belt
                    raise SweepError(f"{sweep.path}: run folder {run_dir} is outside {sweep.out}")
                spec = RunSpec(group["config"], overrides, seed, str(run_dir), label)
                if str(run_dir) in seen:
                    raise SweepError(
                        f"{sweep.path}: two runs share the folder {run_dir} (give the configs "
                        "different names or the grids different values)"
                    )
                seen[str(run_dir)] = spec
                specs.append(spec)
    return specs


def run_one(spec: RunSpec) -> RunResult:
    """Run one spec to completion in this process (resume if half done, skip if done)."""
    t0 = time.perf_counter()
    run_dir = Path(spec.run_dir)
    try:
        if is_finished(run_dir):
            ev = read_evaluation(run_dir)
            return RunResult(spec.run_dir, "skipped", bool(ev.get("success")), 0.0)
        cfg = load_config(spec.config, spec.override_dict())
        # a half-done folder is resumed; train / run_baseline refuse one of another config
        resume = (run_dir / "config.yaml").exists()
        argv = spec.argv()
        if cfg.algo in RL_ALGOS:
            from agents.train import train

            train(cfg, run_dir, argv=argv, resume=resume, quiet=True)
        else:
            from agents.baselines import run_baseline

            run_baseline(cfg, run_dir, argv=argv, quiet=True)
        ev = read_evaluation(run_dir)
        return RunResult(spec.run_dir, "done", bool(ev.get("success")), time.perf_counter() - t0)
    except Exception as exc:  # one failed run must not stop the sweep; it is reported
        kind = "" if isinstance(exc, ValueError | OSError) else f"{type(exc).__name__}: "
        return RunResult(spec.run_dir, "failed", None, time.perf_counter() - t0, kind + str(exc))


class Executor(Protocol):
    """Maps a function over run specs, yielding results as runs finish (any order)."""

    def map(
        self, fn: Callable[[RunSpec], RunResult], specs: Sequence[RunSpec]
    ) -> Iterator[RunResult]:
        """Run ``fn`` on every spec."""
        ...


class SerialExecutor:
    """Runs the specs one after the other in this process."""

    def map(
        self, fn: Callable[[RunSpec], RunResult], specs: Sequence[RunSpec]
    ) -> Iterator[RunResult]:
        """Run ``fn`` on every spec, in order."""
        for spec in specs:
            yield fn(spec)


_PR_SET_PDEATHSIG = 1
_WATCH_EVERY_S = 0.5


def _die_with_parent(parent_pid: int) -> None:
    """Make this worker end when the sweep process ends, however it ends (kill -9 too):
    on Linux the kernel sends SIGKILL when the parent dies (``PR_SET_PDEATHSIG``);
    everywhere a daemon thread exits as soon as the parent pid changes (re-parenting)."""
    import signal
    import sys
    import threading

    if sys.platform.startswith("linux"):
        import ctypes

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no prctl: the thread suffices
            pass

    def watch() -> None:
        while True:
            if os.getppid() != parent_pid:
                os._exit(1)
            time.sleep(_WATCH_EVERY_S)

    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)
    threading.Thread(target=watch, name="creep-parent-watch", daemon=True).start()


def _init_worker(parent_pid: int | None = None) -> None:
    if parent_pid is not None:
        _die_with_parent(parent_pid)
    os.environ["OMP_NUM_THREADS"] = "1"
    os.environ["MKL_NUM_THREADS"] = "1"
    try:
        import torch
    except ModuleNotFoundError:  # pragma: no cover - baselines need no torch
        return
    torch.set_num_threads(1)


class LocalExecutor:
    """A process pool on this machine, ``max_parallel`` workers with one torch thread each.

    The workers die with the sweep process: if it is killed (any signal, kill -9
    included) each worker is killed by the kernel or exits by itself within a second
    (``_die_with_parent``); if the sweep stops on an exception or an interrupt, the
    workers are killed before ``map`` returns. The runs they leave half done resume from
    their last complete checkpoint on the next ``creep sweep``.
    """

    def __init__(self, max_parallel: int | None = None) -> None:
        cores = os.cpu_count() or 1
        if max_parallel is not None and max_parallel < 1:
            raise SweepError(f"--max-parallel must be >= 1, got {max_parallel}")
        self.max_parallel = max_parallel or cores

    def map(
        self, fn: Callable[[RunSpec], RunResult], specs: Sequence[RunSpec]
    ) -> Iterator[RunResult]:
        """Run ``fn`` on every spec in worker processes; yields as runs finish."""
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor, as_completed

        if not specs:
            return
        ctx = mp.get_context("spawn")
        workers = min(self.max_parallel, len(specs))
        pool = ProcessPoolExecutor(
            workers, mp_context=ctx, initializer=_init_worker, initargs=(os.getpid(),)
        )
        clean = False
        try:
            futures = [pool.submit(fn, s) for s in specs]
            for fut in as_completed(futures):
                yield fut.result()
            clean = True
        finally:
            if not clean:  # an exception, an interrupt or the caller stopped: kill the runs
                for proc in list(getattr(pool, "_processes", {}).values()):
                    proc.kill()
            pool.shutdown(wait=True, cancel_futures=True)


def make_executor(backend: str, max_parallel: int | None, address: str | None = None) -> Executor:
    """The executor of a backend name: 'local' (process pool; one worker runs in this
    process), 'serial' (this process) or 'ray' (``agents.sweep_ray``, optional)."""
    if address is not None and backend != "ray":
        raise SweepError("--address is for --backend ray")
    if backend == "local":
        if max_parallel == 1:
            return SerialExecutor()
        return LocalExecutor(max_parallel)
    if backend == "serial":
        return SerialExecutor()
    if backend == "ray":
        try:
            from agents.sweep_ray import RayExecutor
        except ModuleNotFoundError as exc:
            raise SweepError(f"--backend ray is not available ({exc.name} is missing)") from None
        executor: Executor = RayExecutor(address=address, max_parallel=max_parallel)
        return executor
    raise SweepError(f"unknown backend {backend!r}: use 'local' or 'ray'")


def run_sweep(
    sweep_path: str | Path,
    executor: Executor,
    *,
    log: Callable[[str], None] = print,
    compare: bool = True,
    rerun_changed: bool = False,
) -> list[RunResult]:
    """Expand a sweep, run what is not finished, write ``<out>/sweep.json`` and compare.

    Returns the results of every run (finished ones as 'skipped'). The sweep holds an
    exclusive lock on ``out`` (``.sweep.lock``) while it runs: a second sweep on the same
    folder is refused at once (``LockedError``, naming the first one's pid). A run folder
    made with another config than the sweep now gives (the sweep file or a config was
    edited) is refused before any run, or with ``rerun_changed`` removed and run again.
    """
    sweep = load_sweep(sweep_path)
    specs = expand(sweep)
    with hold_lock(sweep.out, "a sweep", SWEEP_LOCK):
        _check_changed(sweep, specs, rerun_changed, log)
        return _run_locked(sweep, specs, executor, log, compare)


SWEEP_LOCK = ".sweep.lock"
"""Lock file of a sweep's ``out`` folder, held while ``creep sweep`` runs."""


def changed_runs(specs: Sequence[RunSpec]) -> list[RunSpec]:
    """The specs whose folder holds results (``has_results``) of another resolved config
    than the spec's: a stale run of an edited sweep. A failed start of another config
    is not listed (the run replaces it, ``check_owner``)."""
    stale = []
    for spec in specs:
        if not has_results(spec.run_dir):
            continue
        try:
            old = recorded_config(spec.run_dir)
        except RunError:
            old = None  # a config.yaml that no longer loads is another config
        new = config_to_dict(load_config(spec.config, spec.override_dict()))
        if old != new:
            stale.append(spec)
    return stale


def _check_changed(
    sweep: Sweep, specs: Sequence[RunSpec], rerun_changed: bool, log: Callable[[str], None]
) -> None:
    stale = changed_runs(specs)
    if not stale:
        return
    if not rerun_changed:
        more = f" (and {len(stale) - 1} more)" if len(stale) > 1 else ""
        raise SweepError(
            f"run {stale[0].run_dir}{more} was made with another config: --rerun-changed to "
            f"replace it, or restore the sweep {sweep.path}"
        )
    for spec in stale:
        with lock_run(spec.run_dir):  # not while a `creep train --resume` trains in it
            for entry in Path(spec.run_dir).iterdir():
                if entry.name == ".lock":
                    continue
                if entry.is_dir() and not entry.is_symlink():
                    shutil.rmtree(entry)
                else:
                    entry.unlink()
        log(f"removed {spec.run_dir}: made with another config (--rerun-changed)")


def progress_line(finished: int, running: int, left: int, elapsed: float, done_now: int) -> str:
    """``finished 3/10, running 2, left 5, ETA 4 min``: the ETA extrapolates the rate at
    which this sweep process finished runs (``done_now`` in ``elapsed`` seconds; runs
    skipped as finished before do not count)."""
    total = finished + running + left
    text = f"finished {finished}/{total}, running {running}, left {left}"
    if done_now and running + left:
        eta = elapsed / done_now * (running + left)
        text += f", ETA {_duration(eta)}"
    return text


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _parallel(executor: Executor, n: int) -> int:
    """How many runs the executor runs at once (for the 'running' count)."""
    if isinstance(executor, SerialExecutor):
        return 1
    limit = getattr(executor, "max_parallel", None) or os.cpu_count() or 1
    return max(1, min(int(limit), n))


def _run_locked(
    sweep: Sweep,
    specs: list[RunSpec],
    executor: Executor,
    log: Callable[[str], None],
    compare: bool,
) -> list[RunResult]:
    todo = [s for s in specs if not is_finished(s.run_dir)]
    results = [
        RunResult(s.run_dir, "skipped", bool(read_evaluation(s.run_dir).get("success")), 0.0)
        for s in specs
        if is_finished(s.run_dir)
    ]
    log(f"sweep {sweep.path}: {len(specs)} runs, {len(results)} finished, {len(todo)} to run")
    t0 = time.perf_counter()
    workers = _parallel(executor, len(todo))
    for k, res in enumerate(executor.map(run_one, todo), 1):
        results.append(res)
        extra = f": {res.error}" if res.error else f" success={res.success}"
        left = len(todo) - k
        running = min(workers, left)
        status = progress_line(len(results), running, left - running, time.perf_counter() - t0, k)
        log(f"[{status}] {res.status} {res.run_dir} ({res.wall_time:.1f} s){extra}")
    sweep.out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(
        sweep.out / "sweep.json",
        {
            "sweep": str(sweep.path),
            "runs": [
                {
                    "run_dir": s.run_dir,
                    "command": " ".join(s.argv()),
                    "label": s.label,
                    "config_hash": config_hash(
                        config_to_dict(load_config(s.config, s.override_dict()))
                    ),
                }
                for s in specs
            ],
        },
    )
    failed = [r for r in results if r.status == "failed"]
    if compare and len(failed) < len(specs):
        from agents.compare import compare_runs

        compare_runs([sweep.out], sweep.out / "compare")
        log(f"comparison written to {sweep.out / 'compare'}")
    return results
