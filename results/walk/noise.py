"""What PPO optimises: the return of its *stochastic* policy. Written to ``noise.json``.

For each run folder, the deterministic policy (the clipped mean) from the centre start
with Gaussian noise of ``scale`` times the policy's own learned action std added to its
actions (``scale`` 0: the evaluation's deterministic policy; 1: the policy PPO samples
from when it trains), and the scripted Eq. 78 crawl (the optimum, ``a = (1, 1)`` from
its own start) with the same noise: mean return, share of falls, median, over
``--episodes`` episodes each.

With ``--std S0 S1`` the noise is ``scale`` times that fixed std (stance fraction,
landing spot) instead of each policy's own, so that policies whose std was annealed
are compared under the exploration noise they were learned with (``--scales`` picks
the scales).

Run: ``python results/walk/noise.py runs/walk/b95_s0 [...] > results/walk/noise.json``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from agents.config import load_config
from creep_env.envs.walk import CreepingGaitWalkEnv, GaitController
from creep_env.paper import eq78_gait

SCALES = (0.0, 0.25, 0.5, 1.0)


def _stats(rets: list[float]) -> dict[str, float]:
    r = np.array(rets)
    return {
        "mean": float(r.mean()),
        "falls": float(np.mean(r <= -1.0)),
        "median": float(np.median(r)),
    }


def _episodes(env: CreepingGaitWalkEnv, act: Any, options: Any, n: int) -> list[float]:
    out = []
    for _ in range(n):
        obs, _ = env.reset(options=options)
        total, done = 0.0, False
        while not done:
            obs, r, done, _, _ = env.step(act(obs))
            total += float(r)
        out.append(total)
    return out


def one_run(
    run: Path, episodes: int, fixed_std: Any = None, scales: Any = SCALES
) -> dict[str, Any]:
    """The noise table of one run folder and of Eq. 78 at its beta."""
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)
    cfg = load_config(run / "config.yaml")
    kw = {k: v for k, v in cfg.env_kwargs().items() if k != "start"}
    env = CreepingGaitWalkEnv(**kw)
    model = PPO.load(str(run / "model.zip"), device="cpu")
    std = np.exp(model.policy.log_std.detach().numpy().astype(np.float64))
    if fixed_std is not None:
        std = np.asarray(fixed_std, dtype=np.float64)
    rng = np.random.default_rng(0)
    centre = {
        "positions": [0.5 * (lo + hi) for lo, hi in zip(env.task.lo, env.task.hi, strict=True)]
    }
    period = env.task.optimum_period
    assert period is not None
    ctl = GaitController(eq78_gait(1 - env.task.swing / period), env.task, period)
    out: dict[str, Any] = {"run": run.name, "beta": kw["beta"], "action_std": std.tolist()}
    for scale in scales:

        def ppo(obs: Any, s: float = scale) -> Any:
            a = model.predict(obs, deterministic=True)[0]
            return np.clip(a + s * std * rng.normal(size=2), -1, 1).astype(np.float32)

        def eq78(_obs: Any, s: float = scale) -> Any:
            return np.clip(1.0 + s * std * rng.normal(size=2), -1, 1).astype(np.float32)

        out[f"ppo_x{scale}"] = _stats(_episodes(env, ppo, centre, episodes))
        out[f"eq78_x{scale}"] = _stats(_episodes(env, eq78, ctl.start(), episodes))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--episodes", type=int, default=400)
    parser.add_argument("--std", type=float, nargs=2, default=None, help="a fixed action std")
    parser.add_argument("--scales", type=float, nargs="+", default=list(SCALES))
    args = parser.parse_args()
    rows = [
        one_run(Path(r), args.episodes, args.std, args.scales)
        for r in args.runs
        if (Path(r) / "model.zip").exists()
    ]
    print(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
