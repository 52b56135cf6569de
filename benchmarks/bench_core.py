"""Speed of the exact margin evaluators against the goals of issues 2 and 9 (a script, not
a test).

Run: ``.venv/bin/python benchmarks/bench_core.py [--size B] [--repeat R]``.

One core: the BLAS/OpenMP thread counts are set to 1 before numpy is imported (unless
already set), and the process is pinned to one CPU where the OS allows it. Times are
best-of-R; throughput is reported from CPU time of this thread (robust when other jobs
share the machine, and what the goals are judged on) and from wall time.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import functools  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402

from creep_env.arrays import FloatArray  # noqa: E402
from creep_env.batch import (  # noqa: E402
    as_gait_arrays,
    batch_min_longitudinal_margin,
    batch_min_static_margin,
)
from creep_env.engine import min_longitudinal_rows  # noqa: E402
from creep_env.gait import GaitFormula  # noqa: E402
from creep_env.margins import min_longitudinal_margin, min_static_margin  # noqa: E402

SINGLE_GOAL_US = 20.0
BATCH_GOAL_MPS = 5.0


def pin_one_core() -> str:
    """Pin this process to one CPU (Linux); say which."""
    if hasattr(os, "sched_setaffinity"):
        cpus = sorted(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpus[-1]})
        return f"pinned to CPU {cpus[-1]} of {len(cpus)} allowed"
    return "not pinned (no sched_setaffinity)"


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def best(fn: Callable[[], object], repeat: int, inner: int = 1) -> tuple[float, float]:
    """Best (CPU seconds, wall seconds) per call over ``repeat`` rounds of ``inner`` calls."""
    cpu, wall = np.inf, np.inf
    for _ in range(repeat):
        c0, w0 = time.thread_time(), time.perf_counter()
        for _ in range(inner):
            fn()
        cpu = min(cpu, (time.thread_time() - c0) / inner)
        wall = min(wall, (time.perf_counter() - w0) / inner)
    return cpu, wall


def random_quadrupeds(size: int, seed: int = 0) -> tuple[FloatArray, ...]:
    """Random quadruped gaits as an environment proposes them: standard sides, beta >= 0.5."""
    rng = np.random.default_rng(seed)
    beta = rng.uniform(0.5, 1.0, (size, 4))
    gamma = rng.uniform(-1.0, 1.0, (size, 4))
    delta = rng.uniform(0.05, 0.5, (size, 4)) * np.array([1.0, -1.0, 1.0, -1.0])
    phi = rng.random((size, 4))
    phi[:, 0] = 0.0
    return beta, gamma, delta, phi


def eq38_batch(size: int, seed: int = 1) -> tuple[FloatArray, ...]:
    """The singular optimal crawls of Eq. 38 (coincident events: the clustered path)."""
    rng = np.random.default_rng(seed)
    beta = rng.uniform(0.76, 0.99, size)
    a = beta * rng.uniform(0.5, 1.0, size)
    h = beta / 2
    gamma = np.stack([a + h, a + h, h - a, h - a], axis=1)
    delta = np.full((size, 4), 0.25) * np.array([1.0, -1.0, 1.0, -1.0])
    phi = np.stack([np.zeros(size), np.full(size, 0.5), beta, beta - 0.5], axis=1)
    return beta, gamma, delta, phi


def first_call_seconds() -> tuple[tuple[float, float], tuple[float, float]]:
    """Seconds of the first calls in a fresh interpreter, ``(compile into an empty numba
    cache, load from that cache)``: of the batched engine (both routes) and of the first
    ``gym.make`` episode of the default environment (imports included)."""
    import subprocess
    import tempfile

    code = (
        "import time; t0 = time.perf_counter(); import numpy as np\n"
        "from creep_env.batch import batch_min_longitudinal_margin as f\n"
        "a = np.full((1, 4), 0.9); f(a, a, a, np.zeros((1, 4))); t1 = time.perf_counter()\n"
        "import gymnasium as gym, creep_env; env = gym.make('creep_env/CreepingGait-v0')\n"
        "env.reset(seed=0); env.step(env.action_space.sample())\n"
        "print(t1 - t0, time.perf_counter() - t1)"
    )
    out: list[list[float]] = []
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        for _ in range(2):
            res = subprocess.run(
                [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
            )
            out.append([float(x) for x in res.stdout.split()])
    return (out[0][0], out[1][0]), (out[0][1], out[1][1])


def main() -> None:
    """Print machine facts and the table of times against the goals."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", type=int, default=1_000_000, help="gaits per batch")
    parser.add_argument("--repeat", type=int, default=5, help="rounds per measurement")
    args = parser.parse_args()
    pinned = pin_one_core()

    print("creep_env core benchmark (exact margins)")
    print(f"  cpu      : {cpu_model()}, os.cpu_count() = {os.cpu_count()}, {pinned}")
    print(f"  python   : {sys.version.split()[0]}, numpy {np.__version__}")
    if hasattr(os, "getloadavg"):
        print(f"  load avg : {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min)")
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_CORETYPE"):
        print(f"  {var:<21}= {os.environ.get(var, '(unset)')}")
    print()

    rows: list[tuple[str, str, str, str]] = []

    # Single gait: the Eq. 5 crawl and 200 random quadrupeds.
    crawl = GaitFormula(11 / 12, [1, 1, 0, 0], [0.25, -0.25, 0.25, -0.25], [0, 0.5, 0.75, 0.25])
    cpu, _ = best(lambda: min_longitudinal_margin(crawl), args.repeat, 2000)
    ok = cpu * 1e6 <= SINGLE_GOAL_US
    rows.append(
        (
            "single longitudinal, Eq. 5 crawl",
            f"{cpu * 1e6:8.2f} us",
            f"<= {SINGLE_GOAL_US} us",
            "PASS" if ok else "FAIL",
        )
    )
    rand = [
        GaitFormula(*r) for r in zip(*(a.tolist() for a in random_quadrupeds(200)), strict=True)
    ]
    cpu, _ = best(lambda: [min_longitudinal_margin(g) for g in rand], args.repeat, 10)
    per = cpu / len(rand)
    ok = per * 1e6 <= SINGLE_GOAL_US
    rows.append(
        (
            "single longitudinal, random quadruped",
            f"{per * 1e6:8.2f} us",
            f"<= {SINGLE_GOAL_US} us",
            "PASS" if ok else "FAIL",
        )
    )
    cpu, _ = best(lambda: [min_static_margin(g) for g in rand], args.repeat, 3)
    rows.append(("single static, random quadruped", f"{cpu / len(rand) * 1e6:8.2f} us", "-", "-"))

    # Batches.
    size = args.size
    quad = random_quadrupeds(size)
    for label, validate in (("batch, random quadrupeds", True), ("  same, validate=False", False)):
        cpu, wall = best(
            functools.partial(batch_min_longitudinal_margin, *quad, validate=validate), args.repeat
        )
        mps = size / cpu / 1e6
        rows.append(
            (
                label,
                f"{mps:6.2f} M/s ({size / wall / 1e6:.2f} wall)",
                f">= {BATCH_GOAL_MPS} M/s",
                "PASS" if mps >= BATCH_GOAL_MPS else "FAIL",
            )
        )
    fast_cpu, _ = best(lambda: batch_min_longitudinal_margin(*quad, validate=False), args.repeat)
    small = size // 10
    arrays = as_gait_arrays(*(a[:small] for a in quad))
    ref_cpu, _ = best(lambda: min_longitudinal_rows(*arrays, reference=True), args.repeat)
    ref_mps = small / ref_cpu / 1e6
    rows.append(("  phase route only (the reference's algorithm)", f"{ref_mps:6.2f} M/s", "-", "-"))
    rows.append(
        (
            "  engine / phase route, same run",
            f"{ref_cpu / small / (fast_cpu / size):6.1f} x",
            "-",
            "-",
        )
    )
    sing = eq38_batch(small)
    cpu, _ = best(lambda: batch_min_longitudinal_margin(*sing), args.repeat)
    rows.append(("batch, singular Eq. 38 (phase route)", f"{small / cpu / 1e6:6.2f} M/s", "-", "-"))
    sq = tuple(a[: small // 2] for a in quad)
    cpu, _ = best(lambda: batch_min_static_margin(*sq), args.repeat)
    rows.append(("batch static, random quadrupeds", f"{len(sq[0]) / cpu / 1e6:6.2f} M/s", "-", "-"))
    rng = np.random.default_rng(2)
    hexa = (
        rng.uniform(0.5, 1.0, (small, 6)),
        rng.uniform(-1.0, 1.0, (small, 6)),
        np.tile([0.3, -0.3], 3) * np.ones((small, 1)),
        np.concatenate([np.zeros((small, 1)), rng.random((small, 5))], axis=1),
    )
    cpu, _ = best(lambda: batch_min_longitudinal_margin(*hexa), args.repeat)
    rows.append(("batch, random hexapods", f"{small / cpu / 1e6:6.2f} M/s", "-", "-"))

    (compile_s, load_s), (make_s, make_cached_s) = first_call_seconds()
    rows.append(
        ("engine first call: compile / cached", f"{compile_s:.1f} s / {load_s:.2f} s", "-", "-")
    )
    rows.append(
        (
            "first gym.make episode: compile / cached",
            f"{make_s:.1f} s / {make_cached_s:.2f} s",
            "-",
            "-",
        )
    )

    w = [max(len(r[k]) for r in rows) for k in range(4)]
    head = ("measurement", "result", "goal", "verdict")
    w = [max(a, len(b)) for a, b in zip(w, head, strict=True)]
    line = "  ".join(f"{h:<{k}}" for h, k in zip(head, w, strict=True))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(f"{c:<{k}}" for c, k in zip(r, w, strict=True)))
    print()
    print(f"Batch of {size} gaits, best of {args.repeat}; M/s = million gaits per CPU-second")
    print("of this thread (wall-clock rate in brackets). LP oracle: see bench_oracle.py.")


if __name__ == "__main__":
    main()
