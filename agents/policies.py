"""Policy options of PPO and A2C: the Gaussian's mean bounded to the unit box, and the
observation scaled to [-1, 1].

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

``ScaledObs`` (``ppo.scale_obs: true``) is the features extractor of a contextual run:
the observation ``[beta]`` lies in ``env.beta_range``, e.g. ``[0.76, 0.98]``, a sliver of
the first layer's input range, and every hidden unit sees ``w beta`` with an offset 8
times its variation. The extractor maps the range affinely onto ``[-1, 1]`` (as a
hand-set observation normalisation) before the policy and value nets; it has no
parameters and is saved with the model, so ``PPO.load`` and ``creep evaluate`` feed it
the raw ``[beta]`` as before.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import torch
from stable_baselines3.common.distributions import DiagGaussianDistribution, Distribution
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

__all__ = ["BoundedMeanPolicy", "ScaledObs"]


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


class ScaledObs(BaseFeaturesExtractor):
    """Features ``2 (obs - low) / (high - low) - 1``: ``[low, high]`` onto ``[-1, 1]``."""

    def __init__(self, observation_space: gym.spaces.Box, low: float, high: float) -> None:
        if not high > low:
            raise ValueError(f"ScaledObs needs low < high, got [{low}, {high}]")
        super().__init__(observation_space, int(observation_space.shape[0]))
        self.low = float(low)
        self.high = float(high)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        flat = observations.flatten(start_dim=1).float()
        return 2.0 * (flat - self.low) / (self.high - self.low) - 1.0
