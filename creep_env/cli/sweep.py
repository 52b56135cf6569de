"""``creep sweep``: a grid of train/baseline runs on a process pool (see ``agents.sweep``)."""

from __future__ import annotations

import argparse
import signal
from types import FrameType
from typing import Any

__all__ = ["MAX_PARALLEL", "register"]

MAX_PARALLEL = 1024
"""Largest ``--max-parallel`` (worker processes or Ray CPUs)."""


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt


def _cmd_sweep(args: argparse.Namespace) -> int:
    from creep_env.extras import require

    require("train", "creep sweep", "yaml")
    if args.backend == "ray" and not args.dry_run:
        require("ray", "--backend ray", "ray")
    from agents.sweep import expand, load_sweep, make_executor, run_sweep
    from creep_env.config_files import find_config

    args.sweep = str(find_config(args.sweep) or args.sweep)  # a path, or a shipped name
    if args.dry_run:
        specs = expand(load_sweep(args.sweep))
        for s in specs:
            print(" ".join(s.argv()))
        print(f"{len(specs)} runs")
        return 0
    if args.max_parallel is not None and not 1 <= args.max_parallel <= MAX_PARALLEL:
        raise ValueError(
            f"--max-parallel must be >= 1 and at most {MAX_PARALLEL}, got {args.max_parallel}"
        )
    executor = make_executor(args.backend, args.max_parallel, args.address)
    signal.signal(signal.SIGTERM, _interrupt)  # unwind: the pool kills its workers
    results = run_sweep(
        args.sweep, executor, compare=not args.no_compare, rerun_changed=args.rerun_changed
    )
    failed = [r for r in results if r.status == "failed"]
    if failed:
        raise ValueError(
            f"{len(failed)} run(s) failed, first: {failed[0].run_dir}: {failed[0].error}"
        )
    return 0


def register(sub: Any) -> None:
    """Add ``sweep`` to the ``creep`` parser."""
    p = sub.add_parser(
        "sweep",
        help="run a grid of experiments (resumable; finished runs are skipped)",
        description="Expand a sweep file into runs (each a train or baseline run plus its "
        "evaluation, with its own seed and overrides) and run them in a process pool. A run "
        "is finished when its evaluation.json exists; a half-done run resumes from its last "
        "checkpoint. Writes OUT/sweep.json and OUT/compare/.",
    )
    p.add_argument("sweep", help="sweep file (YAML), or a shipped one's name (benchmark/sweep)")
    p.add_argument(
        "--backend",
        choices=("local", "ray"),
        default="local",
        help="executor: a process pool on this machine (default) or Ray",
    )
    p.add_argument("--address", default=None, help="--backend ray: cluster address (or auto)")
    p.add_argument(
        "--max-parallel",
        type=int,
        default=None,
        help=f"worker processes, 1-{MAX_PARALLEL} (default: cores)",
    )
    p.add_argument("--no-compare", action="store_true", help="skip creep compare at the end")
    p.add_argument(
        "--rerun-changed",
        action="store_true",
        help="remove and run again the runs whose folder was made with another config "
        "(an edited sweep file or config); without it such a sweep is refused",
    )
    p.add_argument("--dry-run", action="store_true", help="list the runs' commands and stop")
    p.set_defaults(handler=_cmd_sweep)
