"""The value net's own step size (``ppo.vf_learning_rate``, ``ppo.vf_lr_schedule``):
PPO's optimizer gets two parameter groups and the value group follows its own
schedule on the run's clock (``agents.value_lr`` holds the policy and algorithm
classes, where saved models find them)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

from agents.extensions import Clock, ClockedSchedule, Extension, ModelSpec

if TYPE_CHECKING:
    from agents.config import ExperimentConfig

__all__ = ["EXTENSION", "ValueLearningRate", "from_config"]


class ValueLearningRate(Extension):
    """``ValueLRPPO`` with the two-group version of the chosen policy."""

    name: ClassVar[str] = "value_lr"
    options: ClassVar[tuple[str, ...]] = ("ppo.vf_learning_rate", "ppo.vf_lr_schedule")

    def __init__(self, value: float, kind: str, clock: Clock) -> None:
        from stable_baselines3.common.utils import LinearSchedule

        fn: Any = LinearSchedule(value, 0.0, 1.0) if kind == "linear" else (lambda _: value)
        self.schedule = ClockedSchedule(fn, clock)

    def adjust(self, spec: ModelSpec) -> None:
        from agents.policies import BoundedMeanPolicy
        from agents.value_lr import SplitBoundedMeanPolicy, SplitPolicy, ValueLRPPO

        spec.algorithm = ValueLRPPO
        spec.policy = SplitBoundedMeanPolicy if spec.policy is BoundedMeanPolicy else SplitPolicy
        spec.kwargs["vf_lr_schedule"] = self.schedule

    def configure(self, model: Any) -> None:
        model.vf_lr_schedule = self.schedule


EXTENSION = ValueLearningRate


def from_config(cfg: ExperimentConfig, clock: Clock) -> ValueLearningRate | None:
    """The extension when ``ppo.vf_learning_rate`` is set (PPO only)."""
    p = cfg.ppo
    if cfg.algo != "ppo" or p.vf_learning_rate is None:
        return None
    return ValueLearningRate(p.vf_learning_rate, p.vf_lr_schedule, clock)
