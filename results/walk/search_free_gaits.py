"""Can an aperiodic free gait beat the steady-state optimum over the scored window?

A (1+1) hill climb with sparse mutations over open-loop decision sequences of
``creep_env/CreepingGaitWalk-v0``: the k-th step's action is ``x[2k : 2k + 2]``, whatever
happened before, so every free gait the env can express from the given start is in the
search space (a sequence longer than the episode is cut). Each evaluation is one exact
episode; the best return found is compared with ``info["optimum"]`` (the best periodic
gait, docs/walk.md). Starts: Eq. 78's crawl at its longest stroke in mid-cycle (from
there the all-ones sequence, full strokes, *is* that crawl: the search tries to beat
it), the centre posture and two seeded random postures; each search starts from the
full-stroke corner (all ones) and from ``a = 0.5`` everywhere.

Run: ``python results/walk/search_free_gaits.py [--evals N] [--out FILE]`` (writes JSON).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from creep_env.envs.walk import CreepingGaitWalkEnv, GaitController
from creep_env.paper import eq78_gait

STEPS = 64
"""Decisions per sequence; an episode that takes more repeats the last one (rare: a
walk of full strokes takes about 30)."""


def episode(
    env: CreepingGaitWalkEnv, start: dict[str, list[float]], x: np.ndarray
) -> tuple[float, int]:
    env.reset(options=start)
    total, k, done = 0.0, 0, False
    while not done:
        j = 2 * min(k, STEPS - 1)
        _, r, done, _, _ = env.step(x[j : j + 2])
        total += r
        k += 1
    return total, k


def hill_climb(
    env: CreepingGaitWalkEnv, start: dict[str, list[float]], x0: np.ndarray, evals: int, seed: int
) -> tuple[float, np.ndarray, int]:
    """(1+1) search with sparse Gaussian mutations (1, 2 or 4 coordinates, scale 0.3 to
    0.003), accepting ties: ``(best return, its sequence, most steps an episode took)``."""
    rng = np.random.default_rng(seed)
    x = x0.copy()
    best, most = episode(env, start, x)
    for _ in range(evals - 1):
        y = x.copy()
        idx = rng.choice(x.size, int(rng.choice([1, 2, 4])), replace=False)
        y[idx] = np.clip(y[idx] + rng.normal(0.0, rng.choice([0.3, 0.1, 0.03, 0.003])), -1, 1)
        r, k = episode(env, start, y)
        most = max(most, k)
        if r >= best:
            best, x = r, y
    return best, x, most


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--evals", type=int, default=3000)
    parser.add_argument("--out", default="results/walk/search_free_gaits.json")
    args = parser.parse_args()
    rows = []
    for beta in (0.85, 0.95):
        env = CreepingGaitWalkEnv(beta=beta)
        opt = env.task.optimum
        period = env.task.optimum_period
        assert opt is not None and period is not None
        crawl = GaitController(eq78_gait(1 - env.task.swing / period), env.task, period)
        starts = {"eq78": crawl.start(), "center": {"positions": [1.0, 1.0, -1.0, -1.0]}}
        rng = np.random.default_rng(0)
        for s in range(2):
            env.reset(seed=int(rng.integers(1 << 30)))
            starts[f"random{s}"] = {"positions": [env.p[i] for i in range(4)]}
        for name, start in starts.items():
            for x0 in (1.0, 0.5):
                first, _ = episode(env, start, np.full(2 * STEPS, x0))
                best, _, most = hill_climb(env, start, np.full(2 * STEPS, x0), args.evals, 1)
                rows.append(
                    {
                        "beta": beta,
                        "start": name,
                        "x0": x0,
                        "evals": args.evals,
                        "most_steps": most,
                        "first_return": first,
                        "best_return": best,
                        "optimum": opt,
                        "ratio": best / opt,
                    }
                )
                print(json.dumps(rows[-1]), flush=True)
    with open(args.out, "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=2)


if __name__ == "__main__":
    main()
