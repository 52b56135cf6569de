"""Speed of the registered tasks: one episode of each id against one CartPole step.

Run ``python benchmarks/bench_suite.py [--quick]``. For every formula-based id (the
MuJoCo one walks a machine, ~0.1 s an episode, and is left out) it times one episode
(``reset`` + ``step`` through ``gym.make(id)``, the id's own configuration) against one
``CartPole-v1`` step through ``gym.make``, in interleaved rounds (every round times each
case once, best of three short runs; medians over rounds of the per-round ratios), so
load on a shared machine hits both sides of a ratio alike.

Goals (issue 13): every id fast by default, no LP per episode; the contextual task
``CreepingGaitContext-v0`` within 2 CartPole steps (ratio <= 2).
"""

from __future__ import annotations

import argparse
import statistics
import timeit
from collections.abc import Callable
from typing import Any

import gymnasium as gym

import creep_env  # noqa: F401  (registers the ids)
from creep_env.envs import CONTEXT_ENV_ID, ENV_IDS, MUJOCO_ENV_ID

GOALS = {CONTEXT_ENV_ID: 2.0}


def episode_fn(env_id: str) -> Callable[[], None]:
    """One episode (reset + step), cycling through 256 sampled actions."""
    env = gym.make(env_id)
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(256)]
    for a in actions:  # warm the per-beta / per-sequence caches of fixed-beta tasks
        env.reset()
        env.step(a)
    state = {"k": 0}

    def episode() -> None:
        env.reset()
        env.step(actions[state["k"] & 255])
        state["k"] += 1

    return episode


def cartpole_fn() -> Callable[[], None]:
    env = gym.make("CartPole-v1")
    env.reset(seed=0)

    def step() -> None:
        _, _, term, trunc, _ = env.step(0)
        if term or trunc:
            env.reset()

    return step


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--quick", action="store_true", help="fewer rounds and calls")
    args = p.parse_args()
    rounds, number = (3, 2000) if args.quick else (7, 10000)
    cases: dict[str, Callable[[], Any]] = {"CartPole-v1": cartpole_fn()}
    for env_id in ENV_IDS:
        if env_id != MUJOCO_ENV_ID:
            cases[env_id] = episode_fn(env_id)
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(rounds):
        for name, fn in cases.items():
            times[name].append(min(timeit.repeat(fn, number=number, repeat=3)) / number)
    base = times["CartPole-v1"]
    print("| case | time per episode | ratio to a CartPole step | goal | verdict |")
    print("| --- | --- | --- | --- | --- |")
    for name, ts in times.items():
        ratio = statistics.median(t / b for t, b in zip(ts, base, strict=True))
        goal = GOALS.get(name)
        verdict = "" if goal is None else ("PASS" if ratio <= goal else "FAIL")
        print(
            f"| {name} | {statistics.median(ts) * 1e6:.1f} us | {ratio:.2f} | "
            f"{'' if goal is None else f'<= {goal:g}'} | {verdict} |"
        )


if __name__ == "__main__":
    main()
