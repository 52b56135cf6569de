"""Evaluation on ``creep_env/CreepingGaitWalk-v0`` (walking step by step): the walking
env's side of ``creep train`` / ``creep evaluate`` / ``creep compare``.

A walking config is an ``ExperimentConfig`` with ``env.id:
creep_env/CreepingGaitWalk-v0`` (``configs/ppo_walk.yaml``); ``agents.train`` trains it
like any other (run folder, checkpoints, resume) and calls ``curve_point`` for the
learning curve and ``final_evaluation`` at the end.

The evaluation runs the deterministic policy in the single env from the centre start
and from ``EVAL_SEEDS`` seeded random starts. The scored episodes are those of the
config's ``start`` (the centre episode for ``start: center``, the random ones
otherwise); an episode succeeds when its last complete cycle is a periodic 1423 and its
return is at least ``eval.success_fraction`` of the optimum. ``evaluation.json`` has the
keys of the gait-design runs: ``sequences`` (the scored episodes' steady-cycle
sequences), ``ratio_min`` (the smallest return / optimum), ``success`` (every scored
episode succeeds), ``points`` (one record per scored episode: ``beta``, ``sequence``,
``margin``, ``optimum``, ``ratio``, ``success``, ``periodic``, ``fell``, ``gait``) and
``episodes`` (every evaluation episode).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from agents.config import ExperimentConfig, config_to_dict
from agents.runs import EVALUATION, atomic_write_json, atomic_write_text

__all__ = [
    "EVAL_SEEDS",
    "curve_point",
    "episodes_markdown",
    "evaluate_policy",
    "evaluate_run",
    "final_evaluation",
    "model_policy",
    "random_baseline",
    "run_episode",
]

EVAL_SEEDS = 16
"""Random starts of the final evaluation (seeds 10000, 10001, ...)."""
CRAWL = "1423"

Policy = Callable[[Any], Any]


def model_policy(model: Any) -> Policy:
    """The deterministic policy (clipped mean action) of an SB3 model."""
    return lambda obs: model.predict(obs, deterministic=True)[0]


def run_episode(
    env: Any, policy: Policy, options: dict[str, Any] | None, seed: int | None
) -> dict[str, Any]:
    """One episode of ``policy`` (obs -> action) in the single walking env."""
    obs, _ = env.reset(seed=seed, options=options)
    total, done, info, steps = 0.0, False, {}, 0
    while not done:
        obs, r, done, _, info = env.step(policy(obs))
        total += float(r)
        steps += 1
    opt = info["optimum"]
    return {
        "return": total,
        "steps": steps,
        "ratio": total / opt if opt else None,
        "sequence": info["sequence"],
        "periodic": bool(info["periodic"]),
        "period": info["period"],
        "duty_factor": info["duty_factor"],
        "fell": bool(info["fell"]),
        "gait": info.get("gait"),
    }


def evaluate_policy(
    policy: Policy,
    env_kwargs: dict[str, Any],
    seeds: int = EVAL_SEEDS,
    success_fraction: float = 0.95,
) -> dict[str, Any]:
    """Episodes of ``policy`` from the centre start and ``seeds`` random starts (see the
    module); the keys ``sequences``, ``ratio_min``, ``success``, ``optimum``,
    ``scored_starts``, ``points`` and ``episodes``."""
    from creep_env.envs.walk import CreepingGaitWalkEnv

    env = CreepingGaitWalkEnv(**{k: v for k, v in env_kwargs.items() if k != "start"})
    task = env.task
    centre = [0.5 * (lo + hi) for lo, hi in zip(task.lo, task.hi, strict=True)]
    episodes = [{"start": "center", **run_episode(env, policy, {"positions": centre}, None)}]
    for s in range(seeds):
        episodes.append({"start": f"random seed {s}", **run_episode(env, policy, None, 10_000 + s)})
    by_centre = env_kwargs.get("start", "random") == "center"
    scored = episodes[:1] if by_centre else episodes[1:]
    points = []
    for e in scored:
        ratio = -math.inf if e["ratio"] is None else e["ratio"]
        ok = e["periodic"] and e["sequence"] == CRAWL and ratio >= success_fraction
        points.append(
            {
                "beta": task.beta,
                "start": e["start"],
                "sequence": e["sequence"] or "",
                "margin": None if e["fell"] else e["return"],
                "return": e["return"],
                "optimum": task.optimum,
                "ratio": e["ratio"],
                "success": bool(ok),
                "periodic": e["periodic"],
                "fell": e["fell"],
                "gait": e["gait"],
            }
        )
    ratios = [-math.inf if p["ratio"] is None else p["ratio"] for p in points]
    return {
        "sequences": [p["sequence"] for p in points],
        "ratio_min": min(ratios) if ratios else -math.inf,
        "success": bool(points) and all(p["success"] for p in points),
        "optimum": task.optimum,
        "scored_starts": "center" if by_centre else "random",
        "points": points,
        "episodes": episodes,
    }


def curve_point(model: Any, cfg: ExperimentConfig) -> dict[str, Any]:
    """One learning-curve row (the keys of ``agents.evaluate.curve_point``): the
    deterministic policy's scored episodes (the centre start, or 4 random starts)."""
    ev = evaluate_policy(
        model_policy(model),
        cfg.env_kwargs(),
        seeds=0 if cfg.env_kwargs().get("start") == "center" else 4,
        success_fraction=cfg.eval.success_fraction,
    )
    floor = float(cfg.env_kwargs().get("margin_floor", -1.0))
    margins = [max(p["return"], floor) for p in ev["points"]]
    return {
        "margin_mean": float(np.mean(margins)),
        "ratio_min": max(float(ev["ratio_min"]), -1.0),
        "success": int(ev["success"]),
        "sequences": "/".join(ev["sequences"]),
    }


def final_evaluation(
    cfg: ExperimentConfig,
    run_dir: Path,
    model: Any,
    *,
    env_steps: int,
    wall_time: float,
    first_success: tuple[int, float] | None,
) -> dict[str, Any]:
    """Evaluate the deterministic policy, write evaluation.md and (last, atomically)
    evaluation.json, which marks the run finished. Returns the evaluation."""
    ev = evaluate_policy(
        model_policy(model), cfg.env_kwargs(), success_fraction=cfg.eval.success_fraction
    )
    out: dict[str, Any] = {
        "name": cfg.name,
        "algo": cfg.algo,
        "seed": cfg.seed,
        "env_id": cfg.env.id,
        "beta": cfg.env.beta,
        "env_steps": env_steps,
        "wall_time": round(wall_time, 3),
        "n_success_betas": int(ev["success"]),
        "ratio_mean": float(np.mean([max(p["ratio"] or -1.0, -1.0) for p in ev["points"]])),
        "steps_to_success": None if first_success is None else first_success[0],
        "wall_to_success": None if first_success is None else round(first_success[1], 3),
        **ev,
        "config": config_to_dict(cfg),
    }
    head = (
        f"# {cfg.name}: {cfg.algo} on {cfg.env.id}, beta {cfg.env.beta}, seed {cfg.seed}\n\n"
        f"{env_steps:,} env steps, {wall_time:.1f} s; success: {ev['success']} (scored: "
        f"{ev['scored_starts']} starts; optimum {ev['optimum']:+.4f})\n\n"
    )
    atomic_write_text(run_dir / "evaluation.md", head + episodes_markdown(ev))
    atomic_write_json(run_dir / EVALUATION, out)
    return out


def evaluate_run(run_dir: Path, cfg: ExperimentConfig, out: Path) -> dict[str, Any]:
    """``creep evaluate`` of a walking run: its model's evaluation (``evaluate_policy``),
    written to ``out/evaluate.json`` and ``out/evaluate.md``; returns it."""
    from agents.evaluate import load_model

    path = run_dir / "model.zip"
    if not path.exists():
        raise ValueError(f"{run_dir}: no model.zip (is the run finished?)")
    model = load_model(cfg.algo, path)
    ev = evaluate_policy(
        model_policy(model), cfg.env_kwargs(), success_fraction=cfg.eval.success_fraction
    )
    data = {"run_dir": str(run_dir), **ev}
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(out / "evaluate.json", data)
    atomic_write_text(out / "evaluate.md", episodes_markdown(ev))
    return data


def episodes_markdown(ev: dict[str, Any]) -> str:
    """The evaluation episodes as a Markdown table."""
    lines = [
        "| start | sequence | periodic | fell | return | return / optimum |",
        "|---|---|---|---|---|---|",
    ]
    for e in ev["episodes"]:
        ratio = "" if e["ratio"] is None else f"{e['ratio']:.3f}"
        lines.append(
            f"| {e['start']} | {e['sequence'] or ''} | {e['periodic']} | {e['fell']} | "
            f"{e['return']:+.4f} | {ratio} |"
        )
    return "\n".join(lines) + "\n"


def random_baseline(beta: float, episodes: int, start: str) -> dict[str, Any]:
    """Uniform random actions in the box: how many episodes do not fall, their returns."""
    from creep_env.envs.walk import CreepingGaitWalkEnv

    env = CreepingGaitWalkEnv(beta=beta, start=start)
    rng = np.random.default_rng(0)

    def uniform(_obs: Any) -> Any:
        return rng.uniform(-1, 1, 2).astype(np.float32)

    r = np.array([run_episode(env, uniform, None, k)["return"] for k in range(episodes)])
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
