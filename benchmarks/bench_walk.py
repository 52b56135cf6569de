"""Speed of ``creep_env/CreepingGaitWalk-v0``: one step vs one CartPole step, and the native
vector env vs ``SyncVectorEnv`` of the same environment, measured in one run.

Run ``python benchmarks/bench_walk.py`` (``--quick`` for a shorter run). It prints the
numbers, the goals and pass/fail; it is not part of the test suite.

Both comparisons are taken in interleaved rounds (every round times each case once, as
the best of three short runs), so a change of machine load hits all cases of a round
alike; the table shows medians over rounds. Times are the CPU time of this process
(``time.process_time``, one thread): env steps per second are per second of one core.
Actions are the full-stroke corner ``(1, 1)`` plus Gaussian noise (std 0.3), clipped:
the machine walks for a while, sometimes falls, and restarts, as during training.

Goals (issue 12):

* one step through ``gym.make`` costs at most two ``CartPole-v1`` steps through
  ``gym.make`` (ratio <= 2), both with their wrappers;
* the native vector env with 1024 sub-environments runs >= 1e6 env steps per second on
  one core and is >= 50x faster than ``SyncVectorEnv`` of the same environment.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
import timeit
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import creep_env  # noqa: F401  (registers the ids)
from creep_env.envs import WALK_ENV_ID


def best_time(fn: Callable[[], Any], number: int) -> float:
    """Best mean CPU seconds of this process per call over 3 runs of ``number`` calls
    (``time.process_time``: the time the process ran, on one core, not the time other
    processes of a shared machine took from it)."""
    timer = timeit.Timer(fn, timer=time.process_time)
    return min(timer.repeat(number=number, repeat=3)) / number


def _actions(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    return np.clip(1.0 + 0.3 * rng.normal(size=shape), -1.0, 1.0).astype(np.float32)


def _step_fn(env: gym.Env[Any, Any], acts: list[Any]) -> Callable[[], None]:
    """One step of ``env`` per call, cycling through the 256 ``acts`` (resets when done)."""
    env.reset(seed=0)
    it = iter(range(10**12))

    def step() -> None:
        _, _, terminated, truncated, _ = env.step(acts[next(it) % 256])
        if terminated or truncated:
            env.reset()

    return step


def walk_step_fn(beta: float) -> Callable[[], None]:
    """One step of the walking env through ``gym.make`` (resets when the episode ends)."""
    env = gym.make(WALK_ENV_ID, beta=beta)
    return _step_fn(env, list(_actions(np.random.default_rng(0), (256, 2))))


def cartpole_step_fn() -> Callable[[], None]:
    """One ``CartPole-v1`` step through ``gym.make`` (resets when done)."""
    env = gym.make("CartPole-v1")
    return _step_fn(env, np.random.default_rng(0).integers(0, 2, 256).tolist())


def vector_fn(mode: str, num_envs: int, steps: int, beta: float) -> Callable[[], None]:
    """``steps`` steps of ``gym.make_vec`` in ``mode``."""
    venv = gym.make_vec(WALK_ENV_ID, num_envs=num_envs, vectorization_mode=mode, beta=beta)
    venv.reset(seed=0)
    acts = _actions(np.random.default_rng(1), (8, num_envs, 2))

    def run() -> None:
        for k in range(steps):
            venv.step(acts[k % 8])

    return run


def main(argv: list[str] | None = None) -> int:
    """Run the benchmarks and print the table; exit status 0 (it reports, never fails)."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer rounds and steps")
    parser.add_argument("--beta", type=float, default=0.9)
    args = parser.parse_args(argv)
    rounds = 3 if args.quick else 7
    n = 1024
    print(
        f"gymnasium {gym.__version__}, numpy {np.__version__}, Python "
        f"{platform.python_version()}, load average {os.getloadavg()[0]:.1f}"
    )
    walk, cart = walk_step_fn(args.beta), cartpole_step_fn()
    native = vector_fn("vector_entry_point", n, 10, args.beta)
    sync = vector_fn("sync", n, 1, args.beta)
    t_walk: list[float] = []
    t_cart: list[float] = []
    r_native: list[float] = []
    r_sync: list[float] = []
    for _ in range(rounds):
        t_cart.append(best_time(cart, 2000))
        t_walk.append(best_time(walk, 2000))
        r_native.append(10 * n / best_time(native, 1))
        r_sync.append(n / best_time(sync, 1))
    ratios = [w / c for w, c in zip(t_walk, t_cart, strict=True)]
    speedups = [a / b for a, b in zip(r_native, r_sync, strict=True)]
    med = statistics.median
    print(f"\nsingle environment through gym.make, median of {rounds} interleaved rounds")
    print(f"  CartPole-v1 step                {med(t_cart) * 1e6:8.2f} us")
    ok = med(ratios) <= 2.0
    print(
        f"  CreepingGaitWalk-v0 step        {med(t_walk) * 1e6:8.2f} us   ratio "
        f"{med(ratios):5.2f} (goal <= 2)  {'PASS' if ok else 'FAIL'}"
    )
    print(f"\nvector environments, {n} envs, median of {rounds} interleaved rounds")
    print(f"  SyncVectorEnv                   {med(r_sync):12,.0f} env steps/s")
    ok_rate, ok_speed = med(r_native) >= 1e6, med(speedups) >= 50.0
    print(
        f"  native (vector_entry_point)     {med(r_native):12,.0f} env steps/s "
        f"(goal >= 1e6)  {'PASS' if ok_rate else 'FAIL'}"
    )
    print(
        f"  speed-up over SyncVectorEnv     {med(speedups):12.1f}x (goal >= 50)  "
        f"{'PASS' if ok_speed else 'FAIL'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
