"""Does CreepingGaitMujoco-v0 rank gaits like the kinematic CreepingGait-v0?

For each duty factor, ``--gaits`` random actions of the ordered encoding (random
creeping gaits, the same actions for both environments) are scored by
CreepingGaitMujoco-v0 (one cycle walked in MuJoCo, 4 s) and by CreepingGait-v0 (the
exact minimum margin of the formula); the table gives Spearman's rank correlation,
how many crawl episodes hit the floor, and whether any tipping gait scored above its
kinematic margin.

    python results/physics/reward_rank.py --out results/physics/reward_rank

writes reward_rank.md and reward_rank.json (a few minutes on one core).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from scipy.stats import spearmanr

import creep_env  # noqa: F401  (registers the ids)
from creep_env.paper import eq78_gait

BETAS = [0.8, 0.9, 0.95, 0.98]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/physics/reward_rank", help="output stem")
    ap.add_argument("--gaits", type=int, default=60, help="random gaits per beta")
    ap.add_argument(
        "--stable-gaits", type=int, default=30, help="random gaits with a positive margin per beta"
    )
    ap.add_argument("--crawls", type=int, default=30, help="crawl episodes over [0.76, 0.99]")
    ap.add_argument("--seed", type=int, default=14)
    args = ap.parse_args(argv)
    phys = gym.make("creep_env/CreepingGaitMujoco-v0").unwrapped
    kine = gym.make("creep_env/CreepingGait-v0").unwrapped
    rng = np.random.default_rng(args.seed)
    per_beta: list[dict[str, Any]] = []
    episodes: list[dict[str, Any]] = []
    perverse = 0
    for beta in BETAS:
        for population, count in (("random", args.gaits), ("stable", args.stable_gaits)):
            ph, ki = [], []
            n_stable = 0
            while len(ph) < count:
                action = rng.uniform(-1.0, 1.0, phys.action_space.shape).astype(np.float32)
                kine.reset(options={"beta": beta})
                _, rk, _, _, _ = kine.step(action)
                if population == "stable" and not float(rk) > 0.0:
                    continue  # rejection: a random gait with a positive kinematic margin
                phys.reset(options={"beta": beta})
                _, rp, _, _, info = phys.step(action)
                kin_margin = info["kinematic_margin_longitudinal"]
                unstable = not info["stable"]
                perverse += bool(unstable and kin_margin is not None and float(rp) > kin_margin)
                n_stable += bool(info["stable"])
                ph.append(float(rp))
                ki.append(float(rk))
                episodes.append(
                    {"beta": beta, "population": population, "physics": float(rp),
                     "kinematic": float(rk), "tipped": info["tipped"],
                     "stable": info["stable"], "floored": info["floored"]}
                )  # fmt: skip
                print(f"beta={beta} {population} {len(ph)}/{count}", file=sys.stderr, flush=True)
            per_beta.append(
                {
                    "beta": beta,
                    "population": population,
                    "gaits": count,
                    "spearman": float(spearmanr(ph, ki).statistic),
                    "stable_in_physics": n_stable,
                    "max_abs_difference": float(np.max(np.abs(np.array(ph) - np.array(ki)))),
                }
            )
    crawl_rows = []
    for beta in np.linspace(0.76, 0.99, args.crawls):
        gait = eq78_gait(float(beta))
        phys.reset(options={"beta": float(beta)})
        reward, info = phys.score(gait)
        crawl_rows.append(
            {"beta": float(beta), "reward": reward, "floored": info["floored"],
             "kinematic": info["kinematic_margin_longitudinal"], "tipped": info["tipped"]}
        )  # fmt: skip
    floored = sum(r["floored"] for r in crawl_rows)
    summary = {
        "seed": args.seed,
        "per_beta": per_beta,
        "unstable_above_kinematic": perverse,
        "crawl_episodes": len(crawl_rows),
        "crawl_floored": floored,
        "crawl_min_reward": min(r["reward"] for r in crawl_rows),
        "crawl_max_abs_difference": max(abs(r["reward"] - r["kinematic"]) for r in crawl_rows),
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(
        json.dumps({"summary": summary, "episodes": episodes, "crawl": crawl_rows}, indent=1)
    )
    lines = [
        "# CreepingGaitMujoco-v0 against CreepingGait-v0",
        "",
        f"`python results/physics/reward_rank.py --out {args.out}` (seed {args.seed}; "
        "random actions of the ordered encoding, one cycle of 4 s each).",
        "",
        "| beta | gaits | Spearman rho | stable in MuJoCo | max abs(physics - kinematic) |",
        "|---|---|---|---|---|",
        *(
            f"| {r['beta']:g} | {r['gaits']} {r['population']} | {r['spearman']:.4f} "
            f"| {r['stable_in_physics']} | {r['max_abs_difference']:.4f} |"
            for r in per_beta
        ),
        "",
        "random: random actions of the ordered encoding; stable: random actions whose "
        "kinematic margin is positive (rejection sampling).",
        "",
        f"Unstable gaits (tipped or rocked) scoring above their kinematic margin: {perverse}.",
        f"Crawl (Eq. 78) episodes over beta in [0.76, 0.99]: {len(crawl_rows)}, floored: "
        f"{floored}, lowest reward {summary['crawl_min_reward']:+.4f}, largest "
        f"abs(physics - kinematic) {summary['crawl_max_abs_difference']:.4f} strides.",
        "",
    ]
    out.with_suffix(".md").write_text("\n".join(lines))
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
