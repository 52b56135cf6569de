"""PPO on ``creep_env/CreepingGaitWalk-v0`` (walking step by step), and its evaluation.

``creep train`` runs the gait-design env only; this module is the walking env's path,
driven by ``configs/walk/ppo_walk.yaml``::

    python -m agents.walk train --config configs/walk/ppo_walk.yaml --seed 0 --beta 0.95 \
        --out runs/walk/b95_s0
    python -m agents.walk evaluate runs/walk/b95_s0
    python -m agents.walk random --beta 0.95          # the random-policy baseline

A run folder gets ``config.json``, ``curve.csv`` (steps, seconds, training return,
share of training episodes that did not fall, and the deterministic policy's return,
sequence and periodicity from the evaluation start), ``model.zip`` and
``evaluation.json``. The evaluation runs the deterministic policy from the centre start
and from 16 seeded random starts in the single env; ``evaluation.json`` has the keys of
``creep evaluate`` (``sequences``: the steady cycle's sequence per episode,
``ratio_min``: the smallest return / optimum, ``success``) and per-episode details.
Success: every evaluation episode walks a periodic 1423 with return >= 0.95 optimum.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["evaluate_policy", "load_walk_config", "train"]

SUCCESS_FRACTION = 0.95
EVAL_SEEDS = 16


def load_walk_config(path: str | Path) -> dict[str, Any]:
    """The YAML config: ``env`` (env keywords), ``ppo`` (PPO keywords), ``total_steps``,
    ``n_envs``, ``eval_every``."""
    import yaml

    with open(path, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    if not isinstance(data, dict):
        raise ValueError(f"{path}: a config is a mapping")
    unknown = set(data) - {"name", "env", "ppo", "total_steps", "n_envs", "eval_every"}
    if unknown:
        raise ValueError(f"{path}: unknown key(s) {', '.join(sorted(unknown))}")
    return data


def _episode(
    env: Any, policy: Any, options: dict[str, Any] | None, seed: int | None
) -> dict[str, Any]:
    obs, _ = env.reset(seed=seed, options=options)
    total, done, info = 0.0, False, {}
    while not done:
        action = policy(obs)
        obs, r, done, _, info = env.step(action)
        total += float(r)
    opt = info["optimum"]
    return {
        "return": total,
        "ratio": total / opt if opt else None,
        "sequence": info["sequence"],
        "periodic": bool(info["periodic"]),
        "period": info["period"],
        "duty_factor": info["duty_factor"],
        "fell": bool(info["fell"]),
        "gait": info.get("gait"),
    }


def evaluate_policy(
    policy: Any, env_kwargs: dict[str, Any], seeds: int = EVAL_SEEDS
) -> dict[str, Any]:
    """Episodes of ``policy`` (obs -> action) from the centre start and ``seeds`` random ones."""
    from creep_env.envs.walk import CreepingGaitWalkEnv

    kw = {k: v for k, v in env_kwargs.items() if k != "start"}
    env = CreepingGaitWalkEnv(**kw)
    centre = [0.5 * (lo + hi) for lo, hi in zip(env.task.lo, env.task.hi, strict=True)]
    episodes = [dict(start="center", **_episode(env, policy, {"positions": centre}, None))]
    for s in range(seeds):
        episodes.append(dict(start=f"random seed {s}", **_episode(env, policy, None, 10_000 + s)))
    main = episodes[0] if env_kwargs.get("start", "random") == "center" else None
    scored = [main] if main is not None else episodes[1:]
    ratios = [e["ratio"] if e["ratio"] is not None else -math.inf for e in scored]
    ok = [
        e["periodic"] and e["sequence"] == "1423" and r >= SUCCESS_FRACTION
        for e, r in zip(scored, ratios, strict=True)
    ]
    return {
        "sequences": [e["sequence"] for e in scored],
        "ratio_min": min(ratios),
        "success": all(ok),
        "optimum": env.task.optimum,
        "scored_starts": "center" if main is not None else "random",
        "episodes": episodes,
    }


def train(cfg: dict[str, Any], seed: int, out: Path, beta: float | None) -> dict[str, Any]:
    """Train PPO as configured; write the run folder; return the final evaluation."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    from creep_env.envs.walk_sb3 import CreepingGaitWalkSB3VecEnv

    torch.set_num_threads(1)
    env_kwargs = dict(cfg.get("env", {}))
    if beta is not None:
        env_kwargs["beta"] = beta
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.json").write_text(
        json.dumps({"config": cfg, "seed": seed, "env": env_kwargs}, indent=2), encoding="utf-8"
    )
    venv = CreepingGaitWalkSB3VecEnv(num_envs=int(cfg.get("n_envs", 64)), **env_kwargs)
    venv.seed(seed)
    ppo = dict(cfg.get("ppo", {}))
    policy_kwargs = {
        "net_arch": ppo.pop("net_arch", [64, 64]),
        "log_std_init": ppo.pop("log_std_init", 0.0),
    }
    model = PPO("MlpPolicy", venv, seed=seed, policy_kwargs=policy_kwargs, device="cpu", **ppo)
    every = int(cfg.get("eval_every", 100_000))
    curve = out / "curve.csv"

    def policy(obs: Any) -> Any:
        return model.predict(obs, deterministic=True)[0]

    class Curve(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.returns: list[float] = []
            self.falls: list[bool] = []
            self.next = 0
            self.t0 = time.time()
            self.fh = open(curve, "w", newline="", encoding="utf-8")  # noqa: SIM115
            self.w = csv.writer(self.fh)
            self.w.writerow(
                ["steps", "seconds", "train_return", "train_survival", "eval_return",
                 "eval_sequence", "eval_periodic"]
            )  # fmt: skip

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode_return" in info:
                    self.returns.append(info["episode_return"])
                    self.falls.append(info["fell"])
            if self.num_timesteps >= self.next:
                self.next += every
                e = evaluate_policy(policy, env_kwargs, seeds=0)["episodes"][0]
                tail = self.returns[-2000:]
                row = [
                    self.num_timesteps,
                    round(time.time() - self.t0, 1),
                    float(np.mean(tail)) if tail else "",
                    float(1 - np.mean(self.falls[-2000:])) if tail else "",
                    e["return"],
                    e["sequence"] or "",
                    e["periodic"],
                ]
                self.w.writerow(row)
                self.fh.flush()
                print(" ".join(str(v) for v in row), flush=True)
            return True

        def _on_training_end(self) -> None:
            self.fh.close()

    t0 = time.time()
    model.learn(int(cfg.get("total_steps", 1_000_000)), callback=Curve())
    model.save(out / "model.zip")
    ev = evaluate_policy(policy, env_kwargs)
    ev.update(seed=seed, beta=env_kwargs.get("beta", 0.9), seconds=time.time() - t0)
    (out / "evaluation.json").write_text(json.dumps(ev, indent=2), encoding="utf-8")
    return ev


def _random_baseline(beta: float, episodes: int, start: str) -> dict[str, Any]:
    """Uniform random actions in the box: the share of episodes that do not fall, returns."""
    from creep_env.envs.walk import CreepingGaitWalkEnv

    env = CreepingGaitWalkEnv(beta=beta, start=start)
    rng = np.random.default_rng(0)
    rets = []
    for k in range(episodes):
        rets.append(
            _episode(env, lambda _o: rng.uniform(-1, 1, 2).astype(np.float32), None, k)["return"]
        )
    r = np.array(rets)
    return {
        "policy": "uniform random",
        "beta": beta,
        "start": start,
        "episodes": episodes,
        "survived": int((r > env.task.margin_floor).sum()),
        "mean_return": float(r.mean()),
        "best_return": float(r.max()),
        "optimum": env.task.optimum,
    }


def main(argv: list[str] | None = None) -> int:
    """``python -m agents.walk {train,evaluate,random}`` (see the module docstring)."""
    parser = argparse.ArgumentParser(prog="python -m agents.walk", description=__doc__)
    sub = parser.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("train")
    t.add_argument("--config", required=True)
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--beta", type=float)
    t.add_argument("--out", required=True)
    e = sub.add_parser("evaluate")
    e.add_argument("run")
    r = sub.add_parser("random")
    r.add_argument("--beta", type=float, default=0.9)
    r.add_argument("--episodes", type=int, default=1000)
    r.add_argument("--start", default="random")
    args = parser.parse_args(argv)
    if args.cmd == "train":
        ev = train(load_walk_config(args.config), args.seed, Path(args.out), args.beta)
    elif args.cmd == "evaluate":
        from stable_baselines3 import PPO

        run = Path(args.run)
        kw = json.loads((run / "config.json").read_text(encoding="utf-8"))["env"]
        model = PPO.load(run / "model.zip", device="cpu")
        ev = evaluate_policy(lambda o: model.predict(o, deterministic=True)[0], kw)
    else:
        ev = _random_baseline(args.beta, args.episodes, args.start)
    summary = {k: v for k, v in ev.items() if k != "episodes"}
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
