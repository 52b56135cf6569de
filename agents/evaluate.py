"""Turn a policy (or a baseline's answer) into gaits and evaluate them.

A *gait source* gives one gait per duty factor: the deterministic PPO policy (its
clipped mean action for the observation ``[beta]``, decoded by the environment's
encoding), a fixed action (random search, CMA-ES), or the exact oracle. Each gait is
scored by the environment's own ``GaitTask.evaluate_gait`` (the reward and the info
of ``creep_env/CreepingGait-v0``) and compared with the optimum of the environment's
legs and body (``task.optimum``: ``beta - 3/4`` for the paper's quadruped, Theorem 6;
the LP oracle otherwise) and with Table I's value of the gait's own footfall sequence
(quadrupeds).

Success at one beta: the sequence is one of the oracle's best sequences for the
environment's number of legs, body and beta (``oracle_best``: the crawl 1423 for the
quadruped; ties within 1e-9 all count) and the margin is at least ``success_fraction``
(0.99) of the optimum. A run succeeds when it does at every evaluation beta.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from agents.config import RL_ALGOS, ExperimentConfig, config_to_dict
from agents.runs import EVALUATION, atomic_write_json, atomic_write_text
from creep_env.extras import needs_extra
from creep_env.gait import GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.margins import min_longitudinal_margin

__all__ = [
    "ActionSource",
    "GaitSource",
    "OracleBest",
    "OracleSource",
    "PolicySource",
    "curve_point",
    "evaluate_points",
    "final_evaluation",
    "load_model",
    "load_source",
    "make_task",
    "markdown_points",
    "oracle_best",
    "plot_gaits",
]

CRAWL = "1423"
TIE_TOL = 1e-9
"""Sequences whose optimum is within this of the best one all count as the best (as in
``creep table``'s ``best`` flag)."""
RATIO_FLOOR = -1.0
"""Ratios (margin / optimum) below this (including -inf margins) count as this in
statistics, so one gait off the axis does not turn a mean into -inf."""


class GaitSource(Protocol):
    """Something that proposes one gait per duty factor."""

    def gaits(self, task: Any, betas: Sequence[float]) -> list[GaitFormula]:
        """One gait per beta, for the environment task ``task`` (``GaitTask``)."""
        ...


class PolicySource:
    """The deterministic policy of an SB3 model: clipped mean action for ``[beta]``."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def actions(self, betas: Sequence[float]) -> NDArray[np.float32]:
        """``(len(betas), d)`` deterministic actions."""
        obs = np.asarray(betas, dtype=np.float32).reshape(-1, 1)
        act, _ = self.model.predict(obs, deterministic=True)
        out: NDArray[np.float32] = np.asarray(act, dtype=np.float32)
        return out

    def gaits(self, task: Any, betas: Sequence[float]) -> list[GaitFormula]:
        """Decode the policy's actions with the task's encoding."""
        acts = self.actions(betas)
        return [task.encoding.decode(a, float(b)) for a, b in zip(acts, betas, strict=True)]


class ActionSource:
    """One fixed action (a search baseline's best), decoded at every beta."""

    def __init__(self, action: ArrayLike) -> None:
        self.action = np.asarray(action, dtype=np.float32)

    def gaits(self, task: Any, betas: Sequence[float]) -> list[GaitFormula]:
        """The same action at each beta."""
        return [task.encoding.decode(self.action, float(b)) for b in betas]


class OracleSource:
    """The exact optimum (``creep_env.oracle.best_creeping_gait``) in the task's geometry."""

    def gaits(self, task: Any, betas: Sequence[float]) -> list[GaitFormula]:
        """The oracle's optimal gait at each beta."""
        from creep_env.oracle import best_creeping_gait

        out = []
        for b in betas:
            res = best_creeping_gait(task.n_legs, float(b), task.geometry)
            if res.gait is None:
                raise ValueError(f"the oracle found no optimum at beta = {b}: {res.message}")
            out.append(res.gait)
        return out


def make_task(cfg: ExperimentConfig) -> Any:
    """The environment's ``GaitTask`` for a config (built through ``gym.make``), with
    ``full_info`` on whatever the config says: evaluation reports each gait's
    ``sequence_optimum`` even when training skipped the oracle's optima (a contextual
    hexapod policy would otherwise solve 120 LPs per episode for its info)."""
    import gymnasium as gym

    import creep_env  # noqa: F401  (registers the ids)

    env = gym.make(cfg.env.id, **{**cfg.env_kwargs(), "full_info": True})
    task = env.unwrapped.task  # type: ignore[attr-defined]
    env.close()
    return task


class OracleBest(NamedTuple):
    """The oracle's answer for one (legs, body, beta): every best sequence and its margin."""

    sequences: tuple[str, ...]
    """The footfall sequences whose LP optimum is within ``TIE_TOL`` of the best, in the
    order of ``creep_env.oracle.rank_sequences``; empty when no sequence has an optimum."""
    margin: float | None
    """The best optimum (strides), None when there is none."""


@functools.lru_cache(maxsize=1024)
def oracle_best(n_legs: int, geometry: LegGeometry | None, beta: float) -> OracleBest:
    """The best creeping sequences of ``n_legs`` legs in ``geometry`` at ``beta`` and
    their optimum (all ``(n - 1)!`` LPs of ``rank_sequences`` once; cached)."""
    from creep_env.oracle import rank_sequences

    ranked = rank_sequences(n_legs, beta, geometry)
    margins = [r.margin for r in ranked if r.status == "optimal" and r.margin is not None]
    if not margins or ranked[0].status == "unbounded":
        return OracleBest((), None)
    best = margins[0]
    seqs = tuple(
        r.sequence
        for r in ranked
        if r.status == "optimal" and r.margin is not None and best - r.margin <= TIE_TOL
    )
    return OracleBest(seqs, best)


def _optimum(task: Any, beta: float) -> float:
    opt = task.optimum(beta)
    if opt is None or not opt > 0.0:
        raise ValueError(f"no positive optimum at beta = {beta}: success is undefined there")
    return float(opt)


def best_sequences(task: Any, beta: float) -> tuple[str, ...]:
    """The oracle's best sequences for the task's legs and body at ``beta``."""
    return oracle_best(task.n_legs, task.geometry, float(beta)).sequences


def _is_success(task: Any, beta: float, seq: str, margin: float, opt: float, frac: float) -> bool:
    return seq in best_sequences(task, beta) and margin >= frac * opt


def _feasible_margin(task: Any, gait: GaitFormula) -> float:
    """The gait's minimum longitudinal margin, ``-inf`` where it interferes (Eq. 50-51)
    in a body whose same-side workspaces overlap: the environment's reward, unfloored
    (``GaitTask.check_interference``), so that a curve row, a restart's selection and
    "steps to 99%" never credit an infeasible gait."""
    m = min_longitudinal_margin(gait)
    if getattr(task, "check_interference", False) and task.interferes(
        gait.beta[0], list(gait.gamma), list(gait.phi)
    ):
        return -math.inf
    return m


def curve_point(
    source: GaitSource, task: Any, betas: Sequence[float], cfg: ExperimentConfig
) -> dict[str, Any]:
    """One learning-curve row (without env_steps / wall_time): cheap, the oracle's
    answers at these betas are cached after the first row."""
    gaits = source.gaits(task, betas)
    margins, ratios, seqs, ok = [], [], [], True
    for b, g in zip(betas, gaits, strict=True):
        m = _feasible_margin(task, g)
        opt = _optimum(task, float(b))
        margins.append(max(m, task.margin_floor))
        ratios.append(max(m / opt, RATIO_FLOOR))
        seqs.append(g.sequence)
        ok = ok and _is_success(task, float(b), g.sequence, m, opt, cfg.eval.success_fraction)
    return {
        "margin_mean": float(np.mean(margins)),
        "ratio_min": float(min(ratios)),
        "success": int(ok),
        "sequences": "/".join(seqs),
    }


def evaluate_points(
    source: GaitSource, task: Any, betas: Sequence[float], success_fraction: float = 0.99
) -> list[dict[str, Any]]:
    """Full per-beta records of a gait source (keys listed in docs/agents.md)."""
    from creep_env.paper import TABLE_I

    out = []
    for b, gait in zip(betas, source.gaits(task, betas), strict=True):
        beta = float(b)
        reward, info = task.evaluate_gait(gait)
        m = info["margin_longitudinal"]
        margin = -math.inf if m is None else float(m)
        opt = _optimum(task, beta)
        seq = info["sequence"]
        table_i = TABLE_I[seq](beta) if task.n_legs == 4 and seq in TABLE_I else None
        out.append(
            {
                "beta": beta,
                "sequence": seq,
                "gait_name": info["gait_name"],
                "margin": None if m is None else margin,
                "reward": float(reward),
                "optimum": opt,
                "gap_optimum": None if m is None else opt - margin,
                "ratio": None if m is None else margin / opt,
                "table_i": table_i,
                "gap_table_i": None if table_i is None or m is None else table_i - margin,
                "sequence_optimum": info["sequence_optimum"],
                "best_sequences": list(best_sequences(task, beta)),
                "success": _is_success(task, beta, seq, margin, opt, success_fraction),
                "creeping": info["creeping"],
                "singular": info["singular"],
                "interference": info["interference"],
                "floored": info["floored"],
                "gait": info["gait"],
            }
        )
    return out


def summary_of(points: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Run-level fields from the per-beta records."""
    ratios = [RATIO_FLOOR if p["ratio"] is None else max(p["ratio"], RATIO_FLOOR) for p in points]
    return {
        "success": all(p["success"] for p in points),
        "n_success_betas": sum(bool(p["success"]) for p in points),
        "ratio_min": min(ratios),
        "ratio_mean": float(np.mean(ratios)),
        "sequences": sorted({p["sequence"] for p in points}),
    }


def _fmt(x: float | None, spec: str = "+.5f") -> str:
    return "-inf" if x is None else format(x, spec)


def markdown_points(points: Sequence[dict[str, Any]]) -> str:
    """The per-beta records as a Markdown table (quadrupeds: against ``beta - 3/4`` and
    Table I; more legs: against the oracle's best sequences and optimum)."""
    if points and len(points[0]["gait"]["beta"]) != 4:
        return _markdown_points_oracle(points)
    head = (
        "| beta | sequence | gait | margin | beta - 3/4 | gap to optimum | margin / optimum "
        "| Table I (its sequence) | gap to Table I | success |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for p in points:
        rows.append(
            f"| {p['beta']:.4f} | {p['sequence']} | {p['gait_name']} | {_fmt(p['margin'])} "
            f"| {p['optimum']:+.5f} | {_fmt(p['gap_optimum'])} | {_fmt(p['ratio'], '.4f')} "
            f"| {_fmt(p['table_i'])} | {_fmt(p['gap_table_i'])} "
            f"| {'yes' if p['success'] else 'no'} |"
        )
    return head + "\n".join(rows) + "\n"


def _markdown_points_oracle(points: Sequence[dict[str, Any]]) -> str:
    head = (
        "| beta | sequence | margin | oracle's best sequence(s) | optimum | gap to optimum "
        "| margin / optimum | its sequence's optimum | success |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for p in points:
        best = p["best_sequences"]
        rows.append(
            f"| {p['beta']:.4f} | {p['sequence']} | {_fmt(p['margin'])} | {', '.join(best)} "
            f"| {p['optimum']:+.5f} | {_fmt(p['gap_optimum'])} | {_fmt(p['ratio'], '.4f')} "
            f"| {'-' if p['sequence_optimum'] is None else format(p['sequence_optimum'], '+.5f')} "
            f"| {'yes' if p['success'] else 'no'} |"
        )
    return head + "\n".join(rows) + "\n"


def plot_gaits(
    task: Any, points: Sequence[dict[str, Any]], path: Path, *, max_rows: int = 3
) -> None:
    """The learned gait (left) next to Eq. 78's crawl (right; for other than four legs the
    oracle's best gait in the task's body, e.g. the hexapod wave gait 164253) at up to
    ``max_rows`` betas, each drawn by the environment's renderer."""
    with needs_extra("train", "drawing figures"):
        import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from creep_env.envs.render import render_gait
    from creep_env.paper import eq78_gait

    n = len(points)
    idx = sorted({0, n // 2, n - 1})[:max_rows] if n > 1 else [0]
    fig, axes = plt.subplots(len(idx), 2, figsize=(16, 4.8 * len(idx)), squeeze=False)
    for row, k in enumerate(idx):
        p = points[k]
        learned = GaitFormula.from_dict(p["gait"])
        reward, info = task.evaluate_gait(learned)
        axes[row, 0].imshow(render_gait(learned, info, reward))
        axes[row, 0].set_title(f"learned, beta = {p['beta']:.4f}", fontsize=11)
        if task.n_legs == 4 and 0.75 <= p["beta"] < 1.0:
            ref = eq78_gait(p["beta"])
            r_ref, i_ref = task.evaluate_gait(ref)
            axes[row, 1].imshow(render_gait(ref, i_ref, r_ref))
            axes[row, 1].set_title(f"Eq. 78 crawl, beta = {p['beta']:.4f}", fontsize=11)
        elif task.n_legs != 4:
            from creep_env.oracle import optimise_sequence

            best = best_sequences(task, p["beta"])
            res = optimise_sequence(best[0], p["beta"], task.geometry) if best else None
            if res is not None and res.gait is not None:
                r_ref, i_ref = task.evaluate_gait(res.gait)
                axes[row, 1].imshow(render_gait(res.gait, i_ref, r_ref))
                axes[row, 1].set_title(
                    f"oracle's best {best[0]}, beta = {p['beta']:.4f}", fontsize=11
                )
        for ax in axes[row]:
            ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def final_evaluation(
    cfg: ExperimentConfig,
    run_dir: Path,
    source: GaitSource,
    *,
    env_steps: int,
    wall_time: float,
    first_success: tuple[int, float] | None,
    extra: dict[str, Any] | None = None,
    figure: bool = True,
) -> dict[str, Any]:
    """Evaluate at the config's betas, write evaluation.md, gait.png and (last, atomically)
    evaluation.json, which marks the run finished. Returns the evaluation."""
    task = make_task(cfg)
    points = evaluate_points(source, task, cfg.eval_betas(), cfg.eval.success_fraction)
    ev: dict[str, Any] = {
        "name": cfg.name,
        "algo": cfg.algo,
        "seed": cfg.seed,
        "encoding": cfg.env.encoding,
        "contextual": cfg.contextual,
        "env_steps": env_steps,
        "wall_time": round(wall_time, 3),
        **summary_of(points),
        "steps_to_success": None if first_success is None else first_success[0],
        "wall_to_success": None if first_success is None else round(first_success[1], 3),
        "points": points,
        "config": config_to_dict(cfg),
    }
    if extra:
        ev.update(extra)
    md = (
        f"# {cfg.name}: {cfg.algo}, {cfg.env.encoding} encoding, seed {cfg.seed}\n\n"
        f"{env_steps:,} env steps, {wall_time:.1f} s; success: {ev['success']} "
        f"({ev['n_success_betas']}/{len(points)} betas)\n\n" + markdown_points(points)
    )
    atomic_write_text(run_dir / "evaluation.md", md)
    if figure:
        plot_gaits(task, points, run_dir / "gait.png")
    atomic_write_json(run_dir / EVALUATION, ev)
    return ev


def _no_step_size(_progress: float) -> float:
    return 0.0


def load_model(algo: str, path: Path) -> Any:
    """The SB3 model of ``algo`` saved at ``path``, to be evaluated: its step-size
    schedules are replaced (they do not act in an evaluation, and those of models saved
    before issue 22 name a class that moved, ``agents.train.LateStdLR``)."""
    with needs_extra("train", "evaluating a trained model"):
        import stable_baselines3 as sb3

    custom = {"learning_rate": 0.0, "lr_schedule": _no_step_size}
    return getattr(sb3, algo.upper()).load(str(path), device="cpu", custom_objects=custom)


def load_source(run_dir: Path, cfg: ExperimentConfig) -> GaitSource:
    """The gait source of a run folder: model.zip (PPO), best_action.json or the oracle."""
    import json

    if cfg.algo in RL_ALGOS:
        path = run_dir / "model.zip"
        if not path.exists():
            raise ValueError(f"{run_dir}: no model.zip (is the run finished?)")
        return PolicySource(load_model(cfg.algo, path))
    if cfg.algo == "oracle":
        return OracleSource()
    path = run_dir / "best_action.json"
    if not path.exists():
        raise ValueError(f"{run_dir}: no best_action.json (is the run finished?)")
    return ActionSource(json.loads(path.read_text(encoding="utf-8"))["action"])
