"""Ray backend of ``creep sweep``: each run a Ray task with its own CPU request.

``RayExecutor`` has the same ``map`` as ``agents.sweep.LocalExecutor``: the sweep
logic (grid expansion, skipping finished runs, resuming half-done ones) stays in
``agents.sweep``; Ray only decides where each run executes.

* Without ``address`` a local Ray instance is started for the sweep (``num_cpus``
  = ``max_parallel`` or the machine's cores) and shut down afterwards.
* With ``address`` (``ray://head:10001`` or ``auto``) the sweep joins an existing
  cluster. The project directory is shipped to the workers as Ray's
  ``working_dir`` (without ``.venv``, ``.git`` and ``runs``), so configs resolve
  there; workers need ``creep_env`` installed (see docs/agents.md).

On a local instance the tasks share the driver's file system and write their
run folders in place. On a cluster each task runs in its own copy of the working
directory on whichever node Ray picks: it receives the run folder's files so far
(so a half-done run resumes from its checkpoint), and returns the folder as a tar
archive that the driver unpacks into the sweep's folder. Only a run whose
``evaluation.json`` arrived counts as finished, exactly as with the local backend.
"""

from __future__ import annotations

import io
import os
import tarfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from agents.runs import is_finished
from agents.sweep_spec import RunResult, RunSpec, SweepError
from creep_env.extras import needs_extra

__all__ = ["RayExecutor"]

_EXCLUDES = [".venv", ".git", "runs", ".mypy_cache", ".pytest_cache", ".hypothesis"]


def _pack(run_dir: Path) -> bytes:
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz") as tar:
        tar.add(run_dir, arcname=".")
    return buf.getvalue()


def _unpack(data: bytes, run_dir: Path) -> None:
    run_dir.mkdir(parents=True, exist_ok=True)
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        tar.extractall(run_dir, filter="data")


def _run_packed(
    fn: Callable[[RunSpec], RunResult], spec: RunSpec, local_dir: str | None, seed: bytes
) -> tuple[RunResult, bytes]:
    """The Ray task: one torch thread; run ``fn``, in a scratch folder seeded with the
    run's files so far when ``local_dir`` is given, and return the folder's files."""
    os.environ["OMP_NUM_THREADS"] = "1"
    try:
        import torch

        torch.set_num_threads(1)
    except ModuleNotFoundError:  # pragma: no cover - baselines need no torch
        pass
    if local_dir is None:  # same file system as the driver: run in place
        return fn(spec), b""
    if seed:
        _unpack(seed, Path(local_dir))
    result = fn(replace(spec, run_dir=local_dir))
    packed = _pack(Path(local_dir)) if Path(local_dir).is_dir() else b""
    return replace(result, run_dir=spec.run_dir), packed


REACH_TIMEOUT_S = 5.0
"""How long ``check_reachable`` waits for a Ray head to accept a connection."""


def check_reachable(address: str) -> None:
    """Refuse at once (``SweepError``, one line) a ``HOST:PORT`` or ``ray://HOST:PORT``
    address that accepts no TCP connection within ``REACH_TIMEOUT_S``: ``ray.init``
    would retry it for minutes. ``auto`` and addresses without a port are left to Ray."""
    import socket

    hostport = address.removeprefix("ray://")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit() or not host:
        return
    if not 0 < int(port) < 65536:
        raise SweepError(f"--address {address}: port {port} is outside 1-65535")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), REACH_TIMEOUT_S):
            pass
    except OSError as exc:
        why = exc.strerror or type(exc).__name__
        raise SweepError(
            f"--address {address}: no Ray cluster answers there ({why}); start one with "
            "`ray start --head` or give its address"
        ) from None


class RayExecutor:
    """Runs the specs as Ray tasks (one CPU each by default)."""

    def __init__(
        self,
        address: str | None = None,
        max_parallel: int | None = None,
        cpus_per_run: float = 1.0,
    ) -> None:
        if max_parallel is not None and max_parallel < 1:
            raise SweepError(f"--max-parallel must be >= 1, got {max_parallel}")
        if cpus_per_run <= 0:
            raise SweepError(f"cpus_per_run must be > 0, got {cpus_per_run}")
        if address is not None:
            check_reachable(address)
        self.address = address
        self.max_parallel = max_parallel
        self.cpus_per_run = cpus_per_run

    def _init(self, ray: Any) -> bool:
        """Start or join Ray; True when this executor started it (and must stop it)."""
        if ray.is_initialized():
            return False
        if self.address is None:
            ray.init(
                num_cpus=self.max_parallel or os.cpu_count() or 1,
                _node_ip_address="127.0.0.1",  # a local instance talks over loopback only
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
            )
        else:
            ray.init(
                address=self.address,
                runtime_env={"working_dir": os.getcwd(), "excludes": _EXCLUDES},
                log_to_driver=False,
            )
        return True

    def _init_keeping_sigterm(self, ray: Any) -> bool:
        """``_init``, then the SIGTERM handler the sweep had (``ray.init`` installs a
        crash handler that prints a stack dump instead of letting the sweep unwind and
        exit 130, as the local backend does)."""
        import signal
        import threading

        main = threading.current_thread() is threading.main_thread()
        previous = signal.getsignal(signal.SIGTERM) if main else None
        started = self._init(ray)
        if main and previous is not None:
            signal.signal(signal.SIGTERM, previous)
        return started

    def map(
        self, fn: Callable[[RunSpec], RunResult], specs: Sequence[RunSpec]
    ) -> Iterator[RunResult]:
        """Submit every spec as a task; yield results as they finish (any order)."""
        if not specs:
            return
        with needs_extra("ray", "--backend ray"):
            import ray
        started = self._init_keeping_sigterm(ray)
        task = ray.remote(num_cpus=self.cpus_per_run, max_retries=0)(_run_packed)
        pending: dict[Any, RunSpec] = {}
        for k, spec in enumerate(specs):
            if self.address is None:  # a local instance shares this file system
                local = replace(
                    spec,
                    config=os.path.abspath(spec.config),
                    run_dir=os.path.abspath(spec.run_dir),
                )
                pending[task.remote(fn, local, None, b"")] = spec
                continue
            run_dir = Path(spec.run_dir)
            seed = _pack(run_dir) if run_dir.is_dir() else b""
            scratch = os.path.join("runs", ".ray", f"task_{k}")
            pending[task.remote(fn, spec, scratch, seed)] = spec
        try:
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                spec = pending.pop(done[0])
                result, packed = ray.get(done[0])
                run_dir = Path(spec.run_dir)
                if packed and not is_finished(run_dir):
                    _unpack(packed, run_dir)
                if result.status != "failed" and not is_finished(run_dir):
                    result = replace(
                        result, status="failed", error="the run's evaluation did not arrive"
                    )
                yield result
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)
            if started:
                ray.shutdown()
