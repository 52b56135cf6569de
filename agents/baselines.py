"""Baselines on the same environment and budget as PPO: uniform random search, CMA-ES
(the ``cma`` package) and the exact oracle.

The searches see the environment exactly as PPO does: batches of actions go through
the native vector environment (``gym.make_vec(..., vectorization_mode=
"vector_entry_point")``), one env step per evaluated action, and the reward is the
environment's. A search's "policy" is the best action found so far; its learning
curve, final evaluation and run folder have the same form as a PPO run's, so
``creep compare`` treats them alike. The budget is ``total_steps`` env steps.

CMA-ES searches the unbounded space and evaluates the clipped point (the environment
clips too); a quadratic penalty on the distance outside the box keeps the mean near
it without moving the optimum, which lies on the box edge. When ``cma`` reports a
stop criterion before the budget is spent, the search restarts from a new random
point (same population size) and the best action over all restarts is kept.

The oracle needs no environment steps: at every evaluation beta it solves the LP of
``creep_env.oracle`` over all creeping sequences (Table I for the quadruped).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from agents.config import RL_ALGOS, ExperimentConfig, check_runnable, config_to_dict
from agents.evaluate import ActionSource, OracleSource, curve_point, final_evaluation, make_task
from agents.runs import (
    ProgressLog,
    RunError,
    atomic_write_json,
    check_owner,
    is_finished,
    lock_run,
    write_header,
)
from creep_env.extras import needs_extra

__all__ = ["run_baseline"]

FloatArray = NDArray[np.float64]


class _Search:
    """Budget accounting, best-so-far and the learning curve shared by the searches."""

    def __init__(self, cfg: ExperimentConfig, run_dir: Path, quiet: bool) -> None:
        with needs_extra("train", "the progress bar"):
            from tqdm import tqdm

        self.cfg = cfg
        self.task = make_task(cfg)
        self.betas = cfg.eval_betas()
        self.log = ProgressLog(run_dir / "progress.csv")
        self.steps = 0
        self.best_reward = -np.inf
        self.best_action: FloatArray | None = None
        self.t0 = time.perf_counter()
        self.next_eval = 0
        self.first_success: tuple[int, float] | None = None
        self.reward_sum = 0.0
        self.reward_n = 0
        self.logger: Any = None
        if cfg.log.tensorboard:  # the learning-curve metrics, as `creep train` logs them
            from agents.callbacks import tensorboard_logger
            from agents.scoring import curve_scorer

            self.logger = tensorboard_logger(run_dir / "tb" / f"{cfg.algo.upper()}_1", 0)
            self.scorer = curve_scorer(cfg)
        import sys

        self.bar = tqdm(
            total=cfg.total_steps,
            unit="step",
            desc=f"{cfg.name} ({cfg.algo})",
            disable=quiet or not sys.stderr.isatty(),
            dynamic_ncols=True,
        )

    @property
    def remaining(self) -> int:
        return self.cfg.total_steps - self.steps

    def wall(self) -> float:
        return time.perf_counter() - self.t0

    def record(self, actions: FloatArray, rewards: FloatArray) -> None:
        """Account for one evaluated batch."""
        k = int(np.argmax(rewards))
        if rewards[k] > self.best_reward:
            self.best_reward = float(rewards[k])
            self.best_action = np.clip(actions[k], -1.0, 1.0).copy()
        self.steps += len(rewards)
        self.reward_sum += float(np.sum(rewards))
        self.reward_n += len(rewards)
        self.bar.update(len(rewards))
        if self.steps >= self.next_eval or self.remaining <= 0:
            self.curve_row()
            every = self.cfg.log.eval_every
            self.next_eval = (self.steps // every + 1) * every

    def curve_row(self) -> None:
        if self.best_action is None:
            return
        row = curve_point(ActionSource(self.best_action), self.task, self.betas, self.cfg)
        wall = self.wall()
        row.update(
            env_steps=self.steps,
            wall_time=round(wall, 3),
            train_reward_mean=self.reward_sum / self.reward_n if self.reward_n else "",
        )
        if self.logger is not None:
            from agents.callbacks import record_curve

            mean = self.reward_sum / self.reward_n if self.reward_n else math.nan
            record_curve(self.logger, row, mean, self.steps, self.scorer)
        self.reward_sum, self.reward_n = 0.0, 0
        self.log.append(row)
        if row["success"] and self.first_success is None:
            self.first_success = (self.steps, wall)
        self.bar.set_postfix(ratio=f"{row['ratio_min']:.3f}", seq=row["sequences"])


def _vector_env(cfg: ExperimentConfig, n: int) -> Any:
    import gymnasium as gym

    import creep_env  # noqa: F401  (registers the ids)

    return gym.make_vec(cfg.env.id, num_envs=n, vectorization_mode="vector_entry_point",
                        **cfg.env_kwargs())  # fmt: skip


def _evaluate(venv: Any, actions: FloatArray) -> FloatArray:
    _, rewards, _, _, _ = venv.step(actions.astype(np.float32))
    out: FloatArray = np.asarray(rewards, dtype=np.float64)
    return out


def random_search(search: _Search) -> None:
    """Uniform samples in the action box, ``baseline.batch_size`` per env step."""
    cfg = search.cfg
    rng = np.random.default_rng(cfg.seed)
    bsz = min(cfg.baseline.batch_size, cfg.total_steps)
    venv = _vector_env(cfg, bsz)
    venv.reset(seed=cfg.seed)
    dim = int(venv.single_action_space.shape[0])
    while search.remaining > 0:
        n = min(bsz, search.remaining)
        acts = rng.uniform(-1.0, 1.0, size=(bsz, dim))
        rewards = _evaluate(venv, acts)
        search.record(acts[:n], rewards[:n])
    venv.close()


def cma_search(search: _Search) -> None:
    """CMA-ES with restarts until the budget is spent (see the module docstring)."""
    with needs_extra("train", "the cma baseline"):
        import cma

    cfg = search.cfg
    rng = np.random.default_rng(cfg.seed)
    dim = int(search.task.encoding.dim)
    opts: dict[str, Any] = {"verbose": -9, "seed": cfg.seed + 1}
    if cfg.baseline.cma_popsize is not None:
        opts["popsize"] = cfg.baseline.cma_popsize
    sigma0 = 2.0 * cfg.baseline.cma_sigma0
    venv = None
    restart = 0
    while search.remaining > 0:
        x0 = rng.uniform(-1.0, 1.0, size=dim)
        es = cma.CMAEvolutionStrategy(x0, sigma0, {**opts, "seed": cfg.seed + 1 + 1000 * restart})
        pop = int(es.popsize)
        if venv is None:
            venv = _vector_env(cfg, pop)
            venv.reset(seed=cfg.seed)
        while search.remaining > 0 and not es.stop():
            xs = np.array(es.ask(), dtype=np.float64)
            clipped = np.clip(xs, -1.0, 1.0)
            rewards = _evaluate(venv, clipped)
            outside = np.sum((xs - clipped) ** 2, axis=1)
            es.tell(list(xs), list(-rewards + outside))
            n = min(pop, search.remaining)
            search.record(clipped[:n], rewards[:n])
        restart += 1
    if venv is not None:
        venv.close()


def run_baseline(
    cfg: ExperimentConfig,
    run_dir: str | Path,
    *,
    argv: Sequence[str] | None = None,
    quiet: bool = False,
) -> dict[str, Any]:
    """Run the baseline ``cfg.algo`` into ``run_dir``; returns the final evaluation.

    A half-done baseline folder of the same config (no evaluation.json) is started
    over: the searches take seconds and keep no checkpoints. A folder of another
    algorithm or config is never touched (``RunError``); the config and the environment
    are checked before the folder is created, and the folder is locked while the
    search runs.
    """
    if cfg.algo in RL_ALGOS:
        raise RunError(f"config algo is {cfg.algo!r}; use `creep train`")
    if cfg.walking:
        raise RunError(
            "the baselines search gait formulas; the walking env's baselines are "
            "results/walk/baselines.py"
        )
    check_runnable(cfg)
    from agents.preflight import check_budgets

    check_budgets(cfg)  # before the folder exists, as for `creep train`
    run = Path(run_dir)
    if is_finished(run):
        raise RunError(f"{run} already holds a finished run; choose another --out")
    with lock_run(run):
        if is_finished(run):
            raise RunError(f"{run} already holds a finished run; choose another --out")
        check_owner(run, config_to_dict(cfg), restart=True)
        return _run_baseline_locked(cfg, run, argv, quiet)


def _run_baseline_locked(
    cfg: ExperimentConfig, run: Path, argv: Sequence[str] | None, quiet: bool
) -> dict[str, Any]:
    write_header(run, config_to_dict(cfg), argv, resumed=False)
    t0 = time.perf_counter()
    if cfg.algo == "oracle":
        log = ProgressLog(run / "progress.csv")
        task = make_task(cfg)
        row = curve_point(OracleSource(), task, cfg.eval_betas(), cfg)
        row.update(env_steps=0, wall_time=round(time.perf_counter() - t0, 3))
        log.append(row)
        first = (0, row["wall_time"]) if row["success"] else None
        return final_evaluation(
            cfg, run, OracleSource(), env_steps=0, wall_time=time.perf_counter() - t0,
            first_success=first, figure=cfg.eval.figure,
        )  # fmt: skip
    search = _Search(cfg, run, quiet)
    if cfg.algo == "random":
        random_search(search)
    elif cfg.algo == "cma":
        cma_search(search)
    else:  # pragma: no cover - the config's Literal type rules it out
        raise RunError(f"unknown baseline {cfg.algo!r}")
    search.bar.close()
    if search.logger is not None:
        search.logger.close()
    assert search.best_action is not None
    atomic_write_json(
        run / "best_action.json",
        {"action": search.best_action.tolist(), "reward": search.best_reward},
    )
    wall = search.wall()
    return final_evaluation(
        cfg, run, ActionSource(search.best_action), env_steps=search.steps, wall_time=wall,
        first_success=search.first_success,
        extra={"best_reward": search.best_reward}, figure=cfg.eval.figure,
    )  # fmt: skip


def best_action(run_dir: Path) -> list[float]:
    """The action a search baseline settled on."""
    data = json.loads((run_dir / "best_action.json").read_text(encoding="utf-8"))
    return list(data["action"])
