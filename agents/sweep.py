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
current directory, or else to the sweep file's directory.
"""

from __future__ import annotations

import itertools
import os
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from agents.config import config_to_dict, load_config, read_yaml
from agents.runs import RunError, atomic_write_json, is_finished, read_evaluation
from agents.sweep_spec import RunResult, RunSpec, SweepError

__all__ = [
    "Executor",
    "LocalExecutor",
    "RunResult",
    "RunSpec",
    "SerialExecutor",
    "SweepError",
    "expand",
    "load_sweep",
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
    parsed: list[dict[str, Any]] = []
    for i, g in enumerate(groups):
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
        grid = g.get("grid") or {}
        fixed = g.get("set") or {}
        if not isinstance(grid, Mapping) or not all(
            isinstance(v, list) and v for v in grid.values()
        ):
            raise SweepError(f"{where}: key 'grid' must map dotted keys to non-empty lists")
        if not isinstance(fixed, Mapping):
            raise SweepError(f"{where}: key 'set' must map dotted keys to values")
        if "seed" in grid or "seed" in fixed:
            raise SweepError(f"{where}: set seeds with 'seeds', not in 'grid' or 'set'")
        seeds = _seeds(g["seeds"], f"{where}: key 'seeds'") if "seeds" in g else top_seeds
        parsed.append(
            {"config": str(cfg_path), "grid": dict(grid), "set": dict(fixed), "seeds": seeds}
        )
    return Sweep(p, Path(data["out"]), parsed)


def _label(assignment: Sequence[tuple[str, Any]]) -> str:
    if not assignment:
        return "default"
    parts = []
    for key, value in assignment:
        short = key.rsplit(".", 1)[-1]
        if isinstance(value, list | tuple):
            value = "-".join(str(v) for v in value)
        parts.append(f"{short}={value}")
    return ",".join(parts)


def expand(sweep: Sweep) -> list[RunSpec]:
    """All runs of a sweep, checked (each config loads) and with distinct folders."""
    specs: list[RunSpec] = []
    seen: dict[str, RunSpec] = {}
    for group in sweep.groups:
        keys = list(group["grid"])
        for values in itertools.product(*(group["grid"][k] for k in keys)):
            assignment = list(zip(keys, values, strict=True))
            overrides = tuple(assignment) + tuple(group["set"].items())
            label = _label(assignment)
            for seed in group["seeds"]:
                cfg = load_config(group["config"], {**dict(overrides), "seed": seed})
                run_dir = sweep.out / cfg.name / label / f"seed_{seed}"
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
        resume = (run_dir / "config.yaml").exists()
        if resume:
            from agents.config import config_from_dict

            old = config_from_dict(read_yaml(run_dir / "config.yaml"), str(run_dir))
            if config_to_dict(old) != config_to_dict(cfg):
                raise RunError(
                    f"{run_dir} holds a run with another config; remove it or change 'out'"
                )
        argv = spec.argv()
        if cfg.algo == "ppo":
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


def _init_worker() -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    os.environ["MKL_NUM_THREADS"] = "1"
    try:
        import torch
    except ModuleNotFoundError:  # pragma: no cover - baselines need no torch
        return
    torch.set_num_threads(1)


class LocalExecutor:
    """A process pool on this machine, ``max_parallel`` workers with one torch thread each."""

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
        pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=_init_worker)
        try:
            futures = [pool.submit(fn, s) for s in specs]
            for fut in as_completed(futures):
                yield fut.result()
        finally:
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
) -> list[RunResult]:
    """Expand a sweep, run what is not finished, write ``<out>/sweep.json`` and compare.

    Returns the results of every run (finished ones as 'skipped').
    """
    sweep = load_sweep(sweep_path)
    specs = expand(sweep)
    todo = [s for s in specs if not is_finished(s.run_dir)]
    results = [
        RunResult(s.run_dir, "skipped", bool(read_evaluation(s.run_dir).get("success")), 0.0)
        for s in specs
        if is_finished(s.run_dir)
    ]
    log(f"sweep {sweep.path}: {len(specs)} runs, {len(results)} finished, {len(todo)} to run")
    for k, res in enumerate(executor.map(run_one, todo), 1):
        results.append(res)
        extra = f": {res.error}" if res.error else f" success={res.success}"
        log(f"[{k}/{len(todo)}] {res.status} {res.run_dir} ({res.wall_time:.1f} s){extra}")
    sweep.out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(
        sweep.out / "sweep.json",
        {
            "sweep": str(sweep.path),
            "runs": [
                {"run_dir": s.run_dir, "command": " ".join(s.argv()), "label": s.label}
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
