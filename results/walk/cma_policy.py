"""CMA-ES on a small policy for ``creep_env/CreepingGaitWalk-v0`` (a baseline of
results/walk/README.md), written to ``results/walk/cma.json``.

The policy is linear in the observation, clipped to the action box: ``a = clip(W o + b,
-1, 1)`` (2 x 28 + 2 = 58 parameters, all starting at 0, ``sigma0`` 0.5). The fitness
of a parameter vector is the discounted return ``sum_k gamma^k r_k`` of one episode
from the centre start (the PPO config's start and discount, ``gamma`` 0.99; the env is
deterministic from there): what PPO maximises, nothing else. With ``--gamma 1`` the
fitness is the plain return, which is the floor -1 for every policy that falls, so the
search starts on a plateau (a later fall is worth more only when discounted). Every
run is evaluated like the PPO runs (``agents.walk.evaluate_policy``: the centre start
scored, 16 random starts reported). The budget is counted in env
steps (decisions), as PPO's.

Run: ``python results/walk/cma_policy.py > results/walk/cma.json`` (``--budget``,
``--seeds``, ``--betas``).
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import numpy as np

from agents.walk import evaluate_policy
from creep_env.envs.walk import CreepingGaitWalkEnv


def linear_policy(theta: np.ndarray, obs_dim: int) -> Any:
    """``obs -> clip(W obs + b, -1, 1)`` of the flat parameters ``theta``."""
    w = theta[: 2 * obs_dim].reshape(2, obs_dim)
    b = theta[2 * obs_dim :]

    def act(obs: Any) -> np.ndarray:
        return np.clip(w @ np.asarray(obs, dtype=np.float64) + b, -1.0, 1.0).astype(np.float32)

    return act


def discounted(env: CreepingGaitWalkEnv, policy: Any, options: Any, gamma: float) -> tuple:
    """``(discounted return, return, steps)`` of one episode."""
    obs, _ = env.reset(options=options)
    disc, total, k, done = 0.0, 0.0, 0, False
    while not done:
        obs, r, done, _, _ = env.step(policy(obs))
        disc += gamma**k * float(r)
        total += float(r)
        k += 1
    return disc, total, k


def run(beta: float, seed: int, budget: int, popsize: int, gamma: float) -> dict[str, Any]:
    """One CMA-ES run of ``budget`` env steps at ``beta``; its best policy, evaluated."""
    import cma

    env = CreepingGaitWalkEnv(beta=beta)
    dim = env.task.obs_dim
    centre = {
        "positions": [0.5 * (lo + hi) for lo, hi in zip(env.task.lo, env.task.hi, strict=True)]
    }
    es = cma.CMAEvolutionStrategy(
        np.zeros(2 * dim + 2), 0.5, {"seed": seed + 1, "popsize": popsize, "verbose": -9}
    )
    steps, best, best_theta, t0 = 0, -np.inf, np.zeros(2 * dim + 2), time.process_time()
    best_fit = -np.inf
    curve = []
    while steps < budget:
        thetas = es.ask()
        fits = []
        for th in thetas:
            fit, ret, k = discounted(env, linear_policy(np.asarray(th), dim), centre, gamma)
            steps += k
            fits.append(fit)
            if fit > best_fit:
                best_fit, best, best_theta = fit, ret, np.asarray(th).copy()
        es.tell(thetas, [-f for f in fits])
        curve.append([steps, best])
    ev = evaluate_policy(
        linear_policy(best_theta, dim), {"beta": beta, "start": "center"}, success_fraction=0.95
    )
    centre_ep = ev["episodes"][0]
    return {
        "beta": beta,
        "seed": seed,
        "gamma": gamma,
        "env_steps": steps,
        "cpu_seconds": round(time.process_time() - t0, 1),
        "best_return": best,
        "optimum": ev["optimum"],
        "ratio_min": ev["ratio_min"],
        "success": ev["success"],
        "sequences": ev["sequences"],
        "centre": {k: centre_ep[k] for k in ("return", "sequence", "periodic", "fell", "period")},
        "random_starts": {
            "periodic_1423": sum(
                e["periodic"] and e["sequence"] == "1423" for e in ev["episodes"][1:]
            ),
            "fell": sum(e["fell"] for e in ev["episodes"][1:]),
            "episodes": len(ev["episodes"]) - 1,
        },
        "curve": curve[:: max(1, len(curve) // 50)],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--budget", type=int, default=5_000_000, help="env steps per run")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--betas", type=float, nargs="+", default=[0.85, 0.95])
    parser.add_argument("--popsize", type=int, default=16)
    parser.add_argument("--gamma", type=float, default=0.99, help="discount of the fitness")
    args = parser.parse_args()
    runs = [
        run(beta, seed, args.budget, args.popsize, args.gamma)
        for beta in args.betas
        for seed in range(args.seeds)
    ]
    print(
        json.dumps({"policy": "linear, clipped", "popsize": args.popsize, "runs": runs}, indent=1)
    )


if __name__ == "__main__":
    main()
