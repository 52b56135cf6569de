"""The exploration schedule (``ppo.log_std_final``, ``ppo.log_std_anneal_start``,
``ppo.lr_schedule: std``) of PPO and A2C.

The Gaussian policy's log std is learned (SB3's default) for the first
``log_std_anneal_start`` fraction of the horizon, then frozen (no gradient, so Adam
leaves it alone) and moved linearly to ``log_std_final`` at the horizon, from
``log_std_init`` (a schedule from the start) or from the log std learned so far (a
late one; that origin is this extension's checkpoint state). With ``lr_schedule:
std`` the step size follows the scheduled std: constant while the std is learned, then
proportional to it (the geometric mean over the action dimensions), so a tiny std
gets tiny steps. Everything runs on the run's ``Clock``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from creep_env.extras import needs_extra

with needs_extra("train", "training"):
    from stable_baselines3.common.callbacks import BaseCallback

from agents.config import sb3_value
from agents.extensions import Clock, ClockedSchedule, Extension, ModelSpec

if TYPE_CHECKING:
    from agents.config import ExperimentConfig

__all__ = [
    "EXTENSION",
    "ExplorationSchedule",
    "LateStdLR",
    "LogStdScheduleCallback",
    "anneal_start_steps",
    "from_config",
    "scheduled_log_std",
]


def anneal_start_steps(cfg: ExperimentConfig) -> float:
    """The step count at which the schedule starts (``log_std_anneal_start * total_steps``)."""
    return cfg.ppo.log_std_anneal_start * cfg.total_steps


def scheduled_log_std(cfg: ExperimentConfig, env_steps: int, origin: Any = None) -> Any:
    """The log std that ``ppo.log_std_final`` prescribes after ``env_steps`` steps, or
    None while it is learned (no schedule, or before ``anneal_start_steps``): linear from
    ``origin`` at ``anneal_start_steps`` to ``ppo.log_std_final`` at ``total_steps``.
    ``origin`` (a float or one value per action dimension) is the learned log std at
    the start of the schedule; None: ``ppo.log_std_init``."""
    p = cfg.ppo
    if p.log_std_final is None or cfg.algo not in ("ppo", "a2c"):
        return None
    s0 = anneal_start_steps(cfg)
    if env_steps < s0:
        return None
    start = float(sb3_value(cfg, "log_std_init")) if origin is None else origin
    frac = min(1.0, (env_steps - s0) / (cfg.total_steps - s0))
    return start + (p.log_std_final - start) * frac


class LateStdLR:
    """``lr_schedule: std`` under a late schedule: ``value`` while the log std is learned,
    then ``value`` times the scheduled std over the std at the schedule's start (the
    geometric mean of ``schedule.anneal_from``, read when called, so a resumed run uses
    its restored origin). Called with SB3's progress remaining on the run's clock."""

    def __init__(self, value: float, cfg: ExperimentConfig, schedule: ExplorationSchedule) -> None:
        self.value, self.cfg, self.schedule = value, cfg, schedule

    def __call__(self, remaining: float) -> float:
        origin = self.schedule.anneal_from
        cfg = self.cfg
        steps = (1.0 - remaining) * cfg.total_steps
        s0 = anneal_start_steps(cfg)
        if origin is None or steps < s0 or cfg.ppo.log_std_final is None:
            return self.value
        frac = min(1.0, (steps - s0) / (cfg.total_steps - s0))
        span = cfg.ppo.log_std_final - float(np.mean(origin))
        return self.value * math.exp(span * frac)


class ExplorationSchedule(Extension):
    """The schedule's state (the late schedule's origin), its step size and its callback."""

    name: ClassVar[str] = "exploration"
    options: ClassVar[tuple[str, ...]] = ("ppo.log_std_final", "ppo.log_std_anneal_start")
    """And ``ppo.lr_schedule: std``, a value of a general key."""

    def __init__(self, cfg: ExperimentConfig, clock: Clock) -> None:
        self.cfg, self.clock = cfg, clock
        self.anneal_from: np.ndarray | None = None
        """The learned log std when a late schedule started (None: not yet, or not late)."""

    def learning_rate(self) -> Any:
        """``lr_schedule: std``: the step size proportional to the scheduled std."""
        p = self.cfg.ppo
        rate = float(sb3_value(self.cfg, "learning_rate"))
        if p.log_std_anneal_start > 0.0:
            return ClockedSchedule(LateStdLR(rate, self.cfg, self), self.clock)
        assert p.log_std_final is not None
        value, span = rate, p.log_std_final - float(sb3_value(self.cfg, "log_std_init"))
        return ClockedSchedule(lambda r: value * math.exp(span * (1.0 - r)), self.clock)

    def adjust(self, spec: ModelSpec) -> None:
        if self.cfg.ppo.lr_schedule == "std":
            spec.kwargs["learning_rate"] = self.learning_rate()

    def apply(self, model: Any) -> None:
        """From the schedule's start on, freeze the log std at its value for the model's
        step count (a late schedule first keeps the learned value as its origin)."""
        import torch

        steps = int(model.num_timesteps)
        if scheduled_log_std(self.cfg, steps) is None:
            return
        log_std = model.policy.log_std
        if self.cfg.ppo.log_std_anneal_start > 0.0 and self.anneal_from is None:
            self.anneal_from = log_std.detach().cpu().numpy().astype(np.float64).copy()
        value = scheduled_log_std(self.cfg, steps, self.anneal_from)
        log_std.requires_grad_(False)
        if isinstance(value, float):
            log_std.data.fill_(value)
        else:
            log_std.data.copy_(torch.as_tensor(value, dtype=log_std.dtype))

    def callbacks(self) -> list[Any]:
        return [LogStdScheduleCallback(self)]

    def state_dict(self) -> dict[str, Any]:
        return {"anneal_from": None if self.anneal_from is None else self.anneal_from.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        origin = state.get("anneal_from")
        self.anneal_from = None if origin is None else np.array(origin, dtype=np.float64)


class LogStdScheduleCallback(BaseCallback):
    """Applies the schedule at every rollout boundary: before each rollout (the
    parameters are those after the last update) and where a run stops before its
    horizon (so the checkpoint there holds the scheduled value)."""

    def __init__(self, schedule: ExplorationSchedule) -> None:
        super().__init__()
        self.schedule = schedule

    def _on_rollout_start(self) -> None:
        self.schedule.apply(self.model)

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        if self.num_timesteps < self.schedule.clock.horizon:
            self.schedule.apply(self.model)


EXTENSION = ExplorationSchedule


def from_config(cfg: ExperimentConfig, clock: Clock) -> ExplorationSchedule | None:
    """The extension when ``ppo.log_std_final`` is set (PPO, A2C)."""
    if cfg.algo not in ("ppo", "a2c") or cfg.ppo.log_std_final is None:
        return None
    return ExplorationSchedule(cfg, clock)
