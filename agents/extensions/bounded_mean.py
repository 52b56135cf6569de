"""The bounded mean (``ppo.bounded_mean``): PPO's and A2C's Gaussian mean passed
through ``tanh``, so it stays in the action box (``agents.policies.BoundedMeanPolicy``,
where the reason is told; the class stays there because saved models name it)."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from agents.extensions import Clock, Extension, ModelSpec

if TYPE_CHECKING:
    from agents.config import ExperimentConfig

__all__ = ["EXTENSION", "BoundedMean", "from_config"]


class BoundedMean(Extension):
    """Chooses ``BoundedMeanPolicy`` as the policy class."""

    name: ClassVar[str] = "bounded_mean"
    options: ClassVar[tuple[str, ...]] = ("ppo.bounded_mean",)

    def adjust(self, spec: ModelSpec) -> None:
        from agents.policies import BoundedMeanPolicy

        spec.policy = BoundedMeanPolicy


EXTENSION = BoundedMean


def from_config(cfg: ExperimentConfig, clock: Clock) -> BoundedMean | None:
    """The extension when ``ppo.bounded_mean`` is on (PPO, A2C)."""
    return BoundedMean() if cfg.algo in ("ppo", "a2c") and cfg.ppo.bounded_mean else None
