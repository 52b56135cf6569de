"""Budgets a config must keep before a run starts: the limits whose excess does not
fail but hangs (an evaluation over 10,000 duty factors, a CMA-ES population of
100 million, an initial step of 1e300 box widths), and the floats that pass a type
check but fail once training starts (a clip range of 1e308, a log std of -1000).

``check_budgets`` is called by ``train`` and ``run_baseline``, by the command line
before a run folder exists (``creep train``, ``creep baseline``, ``creep demo``) and by a
sweep's pre-check for every grid point, so an excess is one line naming the key, exit
2, within a second. The type and range checks of single keys stay in ``agents.config``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any

from agents.config import ConfigError, ExperimentConfig, config_to_dict

__all__ = [
    "LOG_STD_RANGE",
    "MAX_ABS_FLOAT",
    "MAX_CMA_POPSIZE",
    "MAX_CMA_SIGMA0",
    "MAX_EVAL_BETAS",
    "check_budgets",
    "check_numbers",
]

MAX_ABS_FLOAT = 1e6
"""Largest magnitude of any float a config sets: every float key of this package is a
step size, coefficient, clip, fraction or length of order 1, and a value like 1e308
passes a type check but overflows torch's float32 once training starts."""

LOG_STD_RANGE = (-20.0, 5.0)
"""The range of every log standard deviation key (``*log_std*``): ``exp(-1000)`` is a
zero std and ``exp(1000)`` an infinite one, both of which torch's Normal refuses
mid-run; SB3 clamps SAC's to [-20, 2]."""

MAX_EVAL_BETAS = 100
"""Most duty factors of an evaluation (``eval.betas`` or ``eval.n_grid``): every
learning-curve row evaluates the policy, and the final evaluation solves the oracle's
LPs, at each of them (12 by default)."""

MAX_CMA_POPSIZE = 10_000
"""Largest ``baseline.cma_popsize`` (candidates per CMA-ES generation)."""

MAX_CMA_SIGMA0 = 1.0
"""Largest ``baseline.cma_sigma0``, a fraction of the action box's width: a step wider
than the box only samples its clipped corners (1e300 overflows)."""


def _floats(data: Mapping[str, Any], prefix: str = "") -> Iterator[tuple[str, float]]:
    """Every float of a config dict, with its dotted key."""
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping):
            yield from _floats(value, f"{path}.")
        elif isinstance(value, list | tuple):
            for k, item in enumerate(value):
                if isinstance(item, float):
                    yield f"{path}[{k}]", item
        elif isinstance(value, float):
            yield path, value


def check_numbers(cfg: ExperimentConfig, where: str) -> None:
    """``ConfigError`` for the first float of ``cfg`` that is not finite, larger in
    magnitude than ``MAX_ABS_FLOAT``, or a log std outside ``LOG_STD_RANGE``."""
    lo, hi = LOG_STD_RANGE
    for key, value in _floats(config_to_dict(cfg)):
        if not math.isfinite(value) or abs(value) > MAX_ABS_FLOAT:
            raise ConfigError(
                f"{where}: key '{key}' is {value:g}; a float here is finite and at most "
                f"{MAX_ABS_FLOAT:g} in magnitude (MAX_ABS_FLOAT)"
            )
        if "log_std" in key.rsplit(".", 1)[-1] and not lo <= value <= hi:
            raise ConfigError(
                f"{where}: key '{key}' is {value:g}, outside [{lo:g}, {hi:g}] "
                f"(LOG_STD_RANGE: the std would be exp({value:g}))"
            )


def check_budgets(cfg: ExperimentConfig, source: str | None = None) -> None:
    """``ConfigError`` naming ``source`` and the key if ``cfg`` exceeds a budget above
    or sets a float no run can use (``check_numbers``)."""
    where = source or f"config '{cfg.name}'"
    check_numbers(cfg, where)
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
