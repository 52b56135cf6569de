"""The normalised score (``creep_env.scores``) of a run's learning curve, where one
applies: the run's environment has the settings of a registered, scored, fixed-beta id.

A contextual run draws beta per episode and each episode is normalised at its own beta,
which the curve's mean margin over the evaluation betas does not keep, so it gets no
score; nor does a setting that no registered id has (another beta, body or encoding).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from agents.config import ExperimentConfig

__all__ = ["curve_scorer", "scored_id"]

_INFO_ONLY = ("full_info", "static_info")
"""Settings that change only what ``info`` carries, never a return."""


def _settings(entry_point: Any, kwargs: dict[str, Any]) -> Any:
    """The validated settings of an environment's keywords (None: not a spec'd env)."""
    from creep_env.spec import TaskSpec, WalkSpec

    cls: Any = {"CreepingGaitEnv": TaskSpec, "CreepingGaitWalkEnv": WalkSpec}.get(
        str(entry_point).rsplit(":", 1)[-1]
    )
    if cls is None:
        return None
    try:
        spec = cls.from_kwargs({k: v for k, v in kwargs.items() if k not in _INFO_ONLY})
    except ValueError:
        return None
    return spec.kwargs(exclude=_INFO_ONLY)


def scored_id(cfg: ExperimentConfig) -> str | None:
    """The registered fixed-beta id whose scores apply to ``cfg``'s environment, or None."""
    import gymnasium as gym

    import creep_env  # noqa: F401  (registers the ids)
    from creep_env.scores import score_refs

    mine = gym.spec(cfg.env.id)
    settings = _settings(mine.entry_point, cfg.env_kwargs())
    if settings is None:
        return None
    for env_id, ref in score_refs().items():
        theirs = gym.spec(env_id)
        if ref.contextual or theirs.entry_point != mine.entry_point:
            continue
        if _settings(theirs.entry_point, dict(theirs.kwargs)) == settings:
            return env_id
    return None


def curve_scorer(cfg: ExperimentConfig) -> Callable[[dict[str, Any]], float] | None:
    """``row -> score`` of a learning-curve row (its ``margin_mean``: the deterministic
    policy's return at the run's one beta), or None where no score applies."""
    env_id = scored_id(cfg)
    if env_id is None:
        return None
    from creep_env.scores import score

    return lambda row: score(env_id, float(row["margin_mean"]))
