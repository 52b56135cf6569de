"""Speed of ``creep_env/CreepingGait-v0``: one episode vs one CartPole step, and the native
vector environment vs ``SyncVectorEnv`` of the same environment.

Run ``python benchmarks/bench_env.py`` (add ``--quick`` for a shorter run). It prints
the measured numbers, the goals and pass/fail; they are not part of the test suite.

Single-environment timings are taken in interleaved rounds: every round times each
case (CartPole included) once, as the best of three short runs (``timeit`` style), so
a change of machine load hits all cases of a round alike. The table shows the median
over rounds of each case's time and of its ratio to the same round's CartPole step.

Goals (issue 3):

* one episode (``reset`` + ``step``) through ``gym.make`` costs no more than one step
  of ``CartPole-v1`` through ``gym.make`` (ratio <= 1.0), both with their wrappers;
* the native vector env with 1024 sub-environments is >= 50x faster than
  ``SyncVectorEnv`` of the same environment and runs >= 1e6 env steps per second.
"""

from __future__ import annotations

import argparse
import platform
import timeit
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import creep_env
from creep_env.envs import ENV_ID


def best_time(fn: Callable[[], Any], number: int, repeat: int) -> float:
    """Best mean seconds per call over ``repeat`` runs of ``number`` calls."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def interleaved(
    cases: dict[str, tuple[Callable[[], Any], int]], rounds: int
) -> dict[str, list[float]]:
    """Seconds per call of every case, one value per round; each round times every case
    once (best of three runs of ``number`` calls), in the order given."""
    out: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(rounds):
        for name, (fn, number) in cases.items():
            out[name].append(best_time(fn, number, 3))
    return out


def episode_fn(**kwargs: Any) -> Callable[[], None]:
    """One episode (reset + step) through ``gym.make``, cycling through 256 actions."""
    env = gym.make(ENV_ID, **kwargs)
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(256)]
    it = iter(range(10**12))

    def episode() -> None:
        env.reset()
        env.step(actions[next(it) % 256])

    return episode


def single_episode(number: int, repeat: int, **kwargs: Any) -> float:
    """Seconds per episode (reset + step) through ``gym.make``."""
    return best_time(episode_fn(**kwargs), number, repeat)


class _NullEnv(gym.Env[np.ndarray, np.ndarray]):
    """Same spaces as ours, no work: the cost of gym.make's wrappers and two arrays."""

    observation_space = gym.spaces.Box(0.0, 1.0, (1,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (11,), np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        return np.array([0.9], np.float32), {"beta": 0.9}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        return np.array([0.9], np.float32), 0.0, True, False, {"beta": 0.9}


def null_fn() -> Callable[[], None]:
    """Reset + step of ``_NullEnv`` through ``gym.make`` (the floor)."""
    if "bench/Null-v0" not in gym.registry:
        gym.register("bench/Null-v0", entry_point=_NullEnv, max_episode_steps=None)
    env = gym.make("bench/Null-v0")
    env.reset(seed=0)
    action = env.action_space.sample()

    def episode() -> None:
        env.reset()
        env.step(action)

    return episode


def null_episode(number: int, repeat: int) -> float:
    """Seconds per reset + step of ``_NullEnv`` through ``gym.make`` (the floor)."""
    return best_time(null_fn(), number, repeat)


def cartpole_fn() -> Callable[[], None]:
    """One ``CartPole-v1`` step through ``gym.make`` (resets when done)."""
    env = gym.make("CartPole-v1")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 2, 256).tolist()
    it = iter(range(10**12))

    def step() -> None:
        _, _, terminated, truncated, _ = env.step(actions[next(it) % 256])
        if terminated or truncated:
            env.reset()

    return step


def cartpole_step(number: int, repeat: int) -> float:
    """Seconds per ``CartPole-v1`` step through ``gym.make`` (resets when done)."""
    return best_time(cartpole_fn(), number, repeat)


def vector_fn(mode: str, num_envs: int, steps: int, **kwargs: Any) -> Callable[[], None]:
    """``steps`` steps of ``gym.make_vec`` in ``mode`` (8 batches of uniform actions)."""
    venv = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode=mode, **kwargs)
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, (8, *venv.action_space.shape)).astype(np.float32)

    def run() -> None:
        for k in range(steps):
            venv.step(acts[k % 8])

    run()  # warm up (buffers, caches)
    return run


def vector_rounds(
    num_envs: int, rounds: int, quick: bool, **kwargs: Any
) -> dict[str, tuple[list[float], int]]:
    """Env steps per second of SyncVectorEnv and the native vector env (ordered with a
    fixed beta, ordered with ``beta_range``, raw), one value per interleaved round (each
    the best of three runs), so a change of load hits all cases of a round alike."""
    sync_steps = 3 if quick else 6
    native_steps = 20 if quick else 50
    specs: dict[str, tuple[str, int, dict[str, Any]]] = {
        "sync": ("sync", sync_steps, {}),
        "native, ordered": ("vector_entry_point", native_steps, {}),
        "native, ordered, beta_range": (
            "vector_entry_point",
            native_steps,
            {"beta_range": (0.76, 0.99)},
        ),
        "native, raw": ("vector_entry_point", native_steps, {"encoding": "raw"}),
    }
    fns = {
        name: (vector_fn(mode, num_envs, steps, **kwargs, **extra), steps)
        for name, (mode, steps, extra) in specs.items()
    }
    cases = {name: (fn, 1) for name, (fn, _) in fns.items()}
    times = interleaved(cases, rounds)
    return {name: (times[name], fns[name][1]) for name in fns}


def med(xs: list[float]) -> float:
    """Median as a float."""
    return float(np.median(xs))


def single_env_table(number: int, rounds: int) -> None:
    """Time the single-environment cases in interleaved rounds and print the table."""
    slow = max(20, number // 40)
    cases: dict[str, tuple[Callable[[], Any], int]] = {
        "cartpole": (cartpole_fn(), number),
        "null": (null_fn(), number),
        "default": (episode_fn(), number),
        "full_info=False": (episode_fn(full_info=False), number),
        "beta_range=(0.76, 0.99), lean": (
            episode_fn(beta_range=(0.76, 0.99), full_info=False),
            number,
        ),
        "raw, full_info=False": (episode_fn(encoding="raw", full_info=False), number // 10),
        "static_info=True": (episode_fn(static_info=True), slow),
    }
    times = interleaved(cases, rounds)
    cart = times["cartpole"]

    print()
    print(f"single environment through gym.make, median of {rounds} interleaved rounds "
          "(goal: episode / CartPole step <= 1.0)")  # fmt: skip
    print(f"  CartPole-v1 step                      {med(cart) * 1e6:8.2f} us")
    null = times["null"]
    null_ratio = med([a / c for a, c in zip(null, cart, strict=True)])
    print(f"  episode of an env doing nothing       {med(null) * 1e6:8.2f} us   "
          f"ratio {null_ratio:5.2f}  (floor: wrappers)")  # fmt: skip
    for name, ts in times.items():
        if name in ("cartpole", "null"):
            continue
        ratio = med([t / c for t, c in zip(ts, cart, strict=True)])
        verdict = "PASS" if ratio <= 1.0 else "FAIL"
        print(f"  episode, {name:<28} {med(ts) * 1e6:8.2f} us   ratio {ratio:5.2f}  {verdict}")


def main(argv: list[str] | None = None) -> int:
    """Run the benchmarks and print the table; exit status 0 (it reports, never fails)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer rounds")
    parser.add_argument("--num-envs", type=int, default=1024)
    parser.add_argument("--rounds", type=int, default=None, help="interleaved rounds")
    parser.add_argument("--vector-only", action="store_true", help="only the vector part")
    args = parser.parse_args(argv)
    number = 2000 if args.quick else 10000
    rounds = args.rounds or (3 if args.quick else 9)
    n = args.num_envs

    versions = f"creep_env {creep_env.__version__}, gymnasium {gym.__version__}"
    print(f"{versions}, numpy {np.__version__}, Python {platform.python_version()}")
    if not args.vector_only:
        single_env_table(number, rounds)
    vrounds = 3 if args.quick else 7
    vec = vector_rounds(n, vrounds, args.quick, full_info=False)
    sync_t, sync_steps = vec["sync"]
    sync_rate = [n * sync_steps / t for t in sync_t]
    print()
    print(f"vector environments, {n} envs, full_info=False, median of {vrounds} interleaved "
          "rounds (goals: native >= 50x sync and >= 1e6 env steps/s)")  # fmt: skip
    print(f"  SyncVectorEnv                         {med(sync_rate):12,.0f} env steps/s")
    for name, (ts, steps) in vec.items():
        if name == "sync":
            continue
        rate = [n * steps / t for t in ts]
        speedup = med([r / sr for r, sr in zip(rate, sync_rate, strict=True)])
        ok = speedup >= 50 and med(rate) >= 1e6
        print(f"  {name:<37} {med(rate):12,.0f} env steps/s   {speedup:6.1f}x sync  "
              f"{'PASS' if ok else 'FAIL'}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
