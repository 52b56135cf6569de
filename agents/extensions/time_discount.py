"""The semi-Markov discount (``ppo.discount_per_time``): ``gamma`` per unit of env
time for PPO and A2C (``agents.time_discount`` has the formula, the rollout buffer
and the callback that feeds it each step's ``info["dt"]``). The buffer holds nothing
across rollouts, so the extension has no checkpoint state."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

from agents.extensions import Clock, Extension, ModelSpec

if TYPE_CHECKING:
    from agents.config import ExperimentConfig

__all__ = ["EXTENSION", "TimeDiscount", "from_config"]


class TimeDiscount(Extension):
    """SB3's rollout buffer replaced by ``TimeDiscountRolloutBuffer``, fed by
    ``TimeDiscountCallback``."""

    name: ClassVar[str] = "time_discount"
    options: ClassVar[tuple[str, ...]] = ("ppo.discount_per_time",)

    def adjust(self, spec: ModelSpec) -> None:
        from agents.time_discount import TimeDiscountRolloutBuffer

        spec.kwargs["rollout_buffer_class"] = TimeDiscountRolloutBuffer

    def callbacks(self) -> list[Any]:
        from agents.time_discount import TimeDiscountCallback

        return [TimeDiscountCallback()]


EXTENSION = TimeDiscount


def from_config(cfg: ExperimentConfig, clock: Clock) -> TimeDiscount | None:
    """The extension when ``ppo.discount_per_time`` is on (PPO, A2C)."""
    return TimeDiscount() if cfg.algo in ("ppo", "a2c") and cfg.ppo.discount_per_time else None
