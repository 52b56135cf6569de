"""A separate Adam step size for PPO's value net (``ppo.vf_learning_rate``).

SB3's PPO steps the policy and the value net with one Adam optimizer and one learning
rate. Under ``lr_schedule: std`` the policy's step shrinks with the exploration std, as
it must once the std is tiny, but the value net then stops learning too, and with
``gamma: 0`` its error in ``V(beta)`` enters every advantage ``r - V(beta)``
(results/README.md, "The raw encoding": a critic misfit 10-30 times the reward spread
of the action noise). Here the optimizer gets two parameter groups, the value net's
with its own schedule.

``SplitPolicy`` (and ``SplitBoundedMeanPolicy``) build the two groups; they are saved
with the model, so ``PPO.load`` (`creep evaluate`) reads such a model as any other.
``ValueLRPPO`` sets the value group's step size at every update (training and resume).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from stable_baselines3 import PPO
from stable_baselines3.common.policies import ActorCriticPolicy

from agents.policies import BoundedMeanPolicy

__all__ = ["SplitBoundedMeanPolicy", "SplitPolicy", "ValueLRPPO", "value_parameters"]


def value_parameters(policy: ActorCriticPolicy) -> list[Any]:
    """The value net's parameters: its hidden layers and its output layer."""
    return [*policy.mlp_extractor.value_net.parameters(), *policy.value_net.parameters()]


class _Split:
    """Mixin: Adam over two groups, ``[everything else, value net]``."""

    def _build(self, lr_schedule: Callable[[float], float]) -> None:
        super()._build(lr_schedule)  # type: ignore[misc]
        policy: Any = self
        critic = value_parameters(policy)
        ids = {id(p) for p in critic}
        rest = [p for p in policy.parameters() if id(p) not in ids]
        policy.optimizer = policy.optimizer_class(
            [{"params": rest}, {"params": critic}],
            lr=lr_schedule(1.0),
            **policy.optimizer_kwargs,
        )


class SplitPolicy(_Split, ActorCriticPolicy):
    """SB3's ``MlpPolicy`` with the two-group optimizer."""


class SplitBoundedMeanPolicy(_Split, BoundedMeanPolicy):
    """``BoundedMeanPolicy`` with the two-group optimizer."""


class ValueLRPPO(PPO):
    """PPO whose value-net group follows ``vf_lr_schedule`` (SB3's progress remaining,
    1 to 0, to a step size); the other group follows ``learning_rate`` as usual."""

    def __init__(
        self, *args: Any, vf_lr_schedule: Callable[[float], float] | None = None, **kwargs: Any
    ) -> None:
        self.vf_lr_schedule = vf_lr_schedule
        super().__init__(*args, **kwargs)

    def _update_learning_rate(self, optimizers: Any) -> None:
        super()._update_learning_rate(optimizers)
        groups = self.policy.optimizer.param_groups
        if self.vf_lr_schedule is not None and len(groups) == 2:
            lr = float(self.vf_lr_schedule(self._current_progress_remaining))
            groups[1]["lr"] = lr
            self.logger.record("train/vf_learning_rate", lr)
