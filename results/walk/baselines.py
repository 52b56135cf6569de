"""Baselines of the walking experiment (results/walk/README.md), written to baselines.json.

* ``random``: uniform random actions in the box (1000 episodes per start);
* ``corner``: the constant full-stroke action ``(1, 1)`` (the optimum's action, which
  keeps the start's phases; 1000 episodes from random starts, one from the centre);
* ``eq78``: the scripted Eq. 78 crawl at its longest stroke (``replay_gait``), the optimum.

Run: ``python results/walk/baselines.py > results/walk/baselines.json``.
"""

from __future__ import annotations

import json

import numpy as np

from agents.walk import run_episode
from creep_env.envs.walk import CreepingGaitWalkEnv, replay_gait
from creep_env.paper import eq78_gait


def _stats(returns: list[float], opt: float) -> dict[str, float | int]:
    r = np.array(returns)
    return {
        "episodes": len(r),
        "survived": int((r > -1.0).sum()),
        "mean_return": float(r.mean()),
        "best_return": float(r.max()),
        "best_ratio": float(r.max() / opt),
        "at_least_0.95_optimum": int((r >= 0.95 * opt).sum()),
    }


def main() -> None:
    out = []
    for beta in (0.85, 0.95):
        env = CreepingGaitWalkEnv(beta=beta)
        opt = env.task.optimum
        period = env.task.optimum_period
        assert opt is not None and period is not None
        rng = np.random.default_rng(0)
        centre = {"positions": [1.0, 1.0, -1.0, -1.0]}

        def uniform(_o: object, rng: np.random.Generator = rng) -> np.ndarray:
            return rng.uniform(-1, 1, 2).astype(np.float32)

        def corner(_o: object) -> np.ndarray:
            return np.ones(2, np.float32)

        row = {"beta": beta, "optimum": opt}
        row["random_from_random_starts"] = _stats(
            [run_episode(env, uniform, None, k)["return"] for k in range(1000)], opt
        )
        row["random_from_centre"] = _stats(
            [run_episode(env, uniform, centre, k)["return"] for k in range(1000)], opt
        )
        row["corner_from_random_starts"] = _stats(
            [run_episode(env, corner, None, k)["return"] for k in range(1000)], opt
        )
        row["corner_from_centre"] = run_episode(env, corner, centre, 0)["return"]
        res = replay_gait(eq78_gait(1 - (1 - beta) / period), stride=period, cycles=6)
        row["eq78_scripted"] = {"return": res.episode_return, "sequence": res.sequence}
        out.append(row)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
