"""A policy option of PPO and A2C: the Gaussian's mean bounded to the unit box
(``agents.extensions.bounded_mean``).

SB3's Gaussian policy is unsquashed and its samples are clipped to the action box. A
mean that has moved several standard deviations past a face of the box gives clipped
samples that all decode to the same action, so the reward says nothing about that
coordinate any more and the mean stays there, even after the best value of that
coordinate has moved inside the box (results/insects/README.md: the hexapod policies'
placements and gap weights sit at +-5 while the optimum needs interior values).

``BoundedMeanPolicy`` (``ppo.bounded_mean: true``) passes the mean through ``tanh``:
the mean stays in ``[-1, 1]``, at most half of the samples of a coordinate are clipped
to one face, and the deterministic action (the mean) is a point of the box. The
samples are the same Gaussian around that mean, clipped as before; nothing else
changes (same initialisation: a mean of ``tanh(0) = 0``).
"""

from __future__ import annotations

from typing import Any

import torch
from stable_baselines3.common.distributions import DiagGaussianDistribution, Distribution
from stable_baselines3.common.policies import ActorCriticPolicy

__all__ = ["BoundedMeanPolicy"]


class BoundedMeanPolicy(ActorCriticPolicy):
    """``ActorCriticPolicy`` whose diagonal Gaussian has mean ``tanh(action_net(x))``."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ValueError("BoundedMeanPolicy needs a Box action space without gSDE")

    def _get_action_dist_from_latent(self, latent_pi: torch.Tensor) -> Distribution:
        mean_actions = torch.tanh(self.action_net(latent_pi))
        assert isinstance(self.action_dist, DiagGaussianDistribution)
        return self.action_dist.proba_distribution(mean_actions, self.log_std)
