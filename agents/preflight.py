"""Budgets a config must keep before a run starts: the limits whose excess does not
fail but hangs (an evaluation over 10,000 duty factors, a CMA-ES population of
100 million, an initial step of 1e300 box widths).

``check_budgets`` is called by the command line before a run folder exists (``creep
train``, ``creep baseline``, ``creep demo``) and by a sweep's pre-check for every grid
point, so an excess is one line naming the key, exit 2, within a second. The type and
range checks of single keys stay in ``agents.config``; these are the limits of cost.
"""

from __future__ import annotations

from agents.config import ConfigError, ExperimentConfig

__all__ = ["MAX_CMA_POPSIZE", "MAX_CMA_SIGMA0", "MAX_EVAL_BETAS", "check_budgets"]

MAX_EVAL_BETAS = 100
"""Most duty factors of an evaluation (``eval.betas`` or ``eval.n_grid``): every
learning-curve row evaluates the policy, and the final evaluation solves the oracle's
LPs, at each of them (12 by default)."""

MAX_CMA_POPSIZE = 10_000
"""Largest ``baseline.cma_popsize`` (candidates per CMA-ES generation)."""

MAX_CMA_SIGMA0 = 1.0
"""Largest ``baseline.cma_sigma0``, a fraction of the action box's width: a step wider
than the box only samples its clipped corners (1e300 overflows)."""


def check_budgets(cfg: ExperimentConfig, source: str | None = None) -> None:
    """``ConfigError`` naming ``source`` and the key if ``cfg`` exceeds a budget above."""
    where = source or f"config '{cfg.name}'"
    n_betas = len(cfg.eval.betas) if cfg.eval.betas is not None else None
    if n_betas is not None and n_betas > MAX_EVAL_BETAS:
        raise ConfigError(
            f"{where}: eval.betas lists {n_betas:,} duty factors, more than "
            f"{MAX_EVAL_BETAS} (MAX_EVAL_BETAS)"
        )
    if cfg.eval.betas is None and cfg.contextual and cfg.eval.n_grid > MAX_EVAL_BETAS:
        raise ConfigError(
            f"{where}: eval.n_grid {cfg.eval.n_grid:,} is more than {MAX_EVAL_BETAS} "
            "(MAX_EVAL_BETAS): each evaluation visits every grid point"
        )
    if cfg.algo == "cma":
        pop = cfg.baseline.cma_popsize
        if pop is not None and pop > MAX_CMA_POPSIZE:
            raise ConfigError(
                f"{where}: baseline.cma_popsize {pop:,} is more than {MAX_CMA_POPSIZE:,} "
                "(MAX_CMA_POPSIZE)"
            )
        if not cfg.baseline.cma_sigma0 <= MAX_CMA_SIGMA0:
            raise ConfigError(
                f"{where}: baseline.cma_sigma0 {cfg.baseline.cma_sigma0:g} is more than "
                f"{MAX_CMA_SIGMA0:g} (a fraction of the action box's width)"
            )
