"""Pilot: one PPO policy for every body (issue 26, item 3), and what it gives a designer
(item 4). A script beside its results, not a config: ``creep train`` runs only
``CreepingGait-v0`` until the trainer's new schema takes the body ids.

Run from the repository root::

    .venv/bin/python results/bodies/rounds/body_pilot.py --legs 6 --seed 0 \
        --out runs/bodies/body6_s0

Training: ``CreepingGaitBodySB3VecEnv`` (split "train", free keys), PPO with the
settings of ``configs/ppo_hexapod.yaml``'s starts (512 envs x 1 step, batch 512, 10
epochs, lr 3e-3, gamma = gae_lambda = 0, tanh-bounded mean, log_std learned from -0.5
for the first 10% of the steps, then annealed linearly in log to -6 with the step size
proportional to the std), 983,040 env steps. The reward is the env's margin; nothing
from the oracle. Evaluation (after training, deterministic policy): 100 test bodies
(i.i.d. from the training law, seed 1001) and 100 held-out bodies (seed 1002) of
``creep_env.envs.body.evaluation_bodies``, each against ``body_optimum`` (the oracle's
best sequences at that body's beta): success = one of the best sequences at >= 0.99 of
the optimum. Also the time per body of one forward pass and of the oracle's ranking.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

from agents.policies import BoundedMeanPolicy
from creep_env.envs.body import CreepingGaitBodyEnv, body_optimum, evaluation_bodies
from creep_env.envs.body_sb3 import CreepingGaitBodySB3VecEnv

TOTAL = 983_040
N_ENVS = 512
LR = 3e-3
LOG_STD_INIT, LOG_STD_FINAL, ANNEAL_START = -0.5, -6.0, 0.1
TEST_SEED, HELDOUT_SEED, N_EVAL = 1001, 1002, 100
DEFAULT_FAMILY = {4: "1423", 6: "164253"}


class StdAnneal(BaseCallback):
    """Learned log_std until ``ANNEAL_START`` of the steps, then linear in log to
    ``LOG_STD_FINAL`` (not learned); ``scale`` (for the step size) follows the std."""

    def __init__(self, total: int) -> None:
        super().__init__()
        self.total = total
        self.start: torch.Tensor | None = None
        self.scale = 1.0

    def _on_rollout_start(self) -> None:
        frac = self.num_timesteps / self.total
        log_std = self.model.policy.log_std
        if frac < ANNEAL_START:
            return
        if self.start is None:
            self.start = log_std.detach().clone()
            log_std.requires_grad_(False)
        t = (frac - ANNEAL_START) / (1.0 - ANNEAL_START)
        new = self.start + (LOG_STD_FINAL - self.start) * t
        log_std.data.copy_(new)
        self.scale = float(torch.exp(new - self.start).mean())

    def _on_step(self) -> bool:
        return True


def train(legs: int, seed: int, out: Path, total: int) -> PPO:
    venv = CreepingGaitBodySB3VecEnv(num_envs=N_ENVS, n_legs=legs, key_actions="free")
    venv.seed(seed)
    anneal = StdAnneal(total)
    model = PPO(
        BoundedMeanPolicy,
        venv,
        learning_rate=lambda _: LR * anneal.scale,
        n_steps=1,
        batch_size=N_ENVS,
        n_epochs=10,
        gamma=0.0,
        gae_lambda=0.0,
        target_kl=0.02,
        policy_kwargs={"net_arch": [64, 64], "log_std_init": LOG_STD_INIT},
        seed=seed,
        device="cpu",
        verbose=0,
    )
    t0 = time.process_time()
    model.learn(total, callback=anneal)
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "model.zip", exclude=["lr_schedule", "learning_rate"])
    (out / "train.json").write_text(
        json.dumps(
            {"legs": legs, "seed": seed, "env_steps": total, "cpu_s": time.process_time() - t0}
        )
    )
    return model


def evaluate(model: PPO, legs: int, split: str, seed: int, n: int) -> list[dict[str, Any]]:
    env = CreepingGaitBodyEnv(n_legs=legs, key_actions="free")
    env.reset(seed=0)
    rows = []
    for beta, body in evaluation_bodies(legs, split, n, seed):  # type: ignore[arg-type]
        obs, _ = env.reset(options={"beta": beta, "body": body.to_dict()})
        t0 = time.perf_counter()
        action, _ = model.predict(obs[None, :], deterministic=True)
        t_policy = time.perf_counter() - t0
        _, _, _, _, info = env.step(action[0])
        body_optimum.cache_clear()
        t0 = time.perf_counter()
        best = body_optimum(legs, body, beta)
        t_oracle = time.perf_counter() - t0
        m = info["margin_longitudinal"]
        margin = -math.inf if m is None else float(m)
        assert best.margin is not None and best.margin > 0
        rows.append(
            {
                "beta": beta,
                "body": body.to_dict(),
                "sequence": info["sequence"],
                "margin": m,
                "optimum": best.margin,
                "best": list(best.sequences),
                "ratio": margin / best.margin if m is not None else None,
                "success": info["sequence"] in best.sequences and margin >= 0.99 * best.margin,
                "default_family": DEFAULT_FAMILY[legs] in best.sequences,
                "t_policy_s": t_policy,
                "t_oracle_s": t_oracle,
            }
        )
    return rows


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    def share(sub: list[dict[str, Any]]) -> str:
        return f"{sum(r['success'] for r in sub)}/{len(sub)}"

    ratios = [max(r["ratio"], -1.0) if r["ratio"] is not None else -1.0 for r in rows]
    other = [r for r in rows if not r["default_family"]]
    return {
        "success": share(rows),
        "success_default_family": share([r for r in rows if r["default_family"]]),
        "success_other_family": share(other),
        "ratio_median": float(np.median(ratios)),
        "ratio_min": float(min(ratios)),
        "policy_ms_median": 1e3 * float(np.median([r["t_policy_s"] for r in rows])),
        "oracle_ms_median": 1e3 * float(np.median([r["t_oracle_s"] for r in rows])),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--legs", type=int, choices=(4, 6), default=6)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--steps", type=int, default=TOTAL, help="env steps (smoke tests)")
    ap.add_argument("--n-eval", type=int, default=N_EVAL, help="bodies per split")
    args = ap.parse_args()
    torch.set_num_threads(1)
    model = train(args.legs, args.seed, args.out, args.steps)
    result = {}
    for split, seed in (("train", TEST_SEED), ("heldout", HELDOUT_SEED)):
        rows = evaluate(model, args.legs, split, seed, args.n_eval)
        (args.out / f"eval_{split}.json").write_text(json.dumps(rows, indent=1))
        result[split] = summary(rows)
    (args.out / "summary.json").write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
