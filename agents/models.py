"""The SB3 model of a run: the algorithm class, policy and keywords that the config's
algorithm section gives, passed through as written (``sb3_kwargs``; SB3's defaults for
the rest), after the extensions' adjustments (``model_spec``). Every step
size runs on the run's clock (``agents.extensions.Clock``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from agents.config import (
    ACTIVATIONS,
    RL_ALGOS,
    ExperimentConfig,
    OffPolicyConfig,
    algo_section,
    sb3_parameters,
    sb3_value,
)
from agents.extensions import Clock, ClockedSchedule, Extension, ModelSpec
from agents.runs import RunError

__all__ = ["algorithm_class", "model_spec", "sb3_kwargs"]


def algorithm_class(algo: str) -> Any:
    """The stable-baselines3 class of ``algo`` ('ppo', 'a2c', 'td3', 'sac')."""
    import stable_baselines3 as sb3

    if algo not in RL_ALGOS:
        raise RunError(f"algo {algo!r} is not trained by `creep train`; use `creep baseline`")
    return getattr(sb3, algo.upper())


def _activation(name: str) -> Any:
    """The ``torch.nn`` class of an ``activation_fn`` name (``ACTIVATIONS``)."""
    import torch

    return getattr(torch.nn, ACTIVATIONS[name])


def _learning_rate(value: float, kind: str, clock: Clock) -> ClockedSchedule:
    """A constant step size, or its linear decay to 0 at the horizon, on the run's clock."""
    from stable_baselines3.common.utils import LinearSchedule

    fn: Any = LinearSchedule(value, 0.0, 1.0) if kind == "linear" else (lambda _: value)
    return ClockedSchedule(fn, clock)


def sb3_kwargs(cfg: ExperimentConfig, clock: Clock, action_dim: int) -> dict[str, Any]:
    """The SB3 keywords of the run: the algorithm section's, as given, split into the
    algorithm's keywords and ``policy_kwargs`` (by their signatures); ``learning_rate``
    (given or SB3's default) on the run's clock by ``lr_schedule``; ``activation_fn``
    from its name; ``action_noise`` a ``NormalActionNoise`` of that sd."""
    section = algo_section(cfg)
    params = sb3_parameters(cfg.algo)
    assert params is not None  # a trained algorithm has SB3
    kwargs: dict[str, Any] = {}
    policy_kwargs: dict[str, Any] = {}
    for key, value in section.sb3.items():
        owner = params[key][0]
        if key == "activation_fn":
            value = _activation(value)
        (policy_kwargs if owner == "policy" else kwargs)[key] = value
    rate = float(sb3_value(cfg, "learning_rate"))
    kwargs["learning_rate"] = _learning_rate(rate, section.lr_schedule, clock)
    if isinstance(section, OffPolicyConfig) and section.action_noise:
        from stable_baselines3.common.noise import NormalActionNoise

        sd = section.action_noise
        kwargs["action_noise"] = NormalActionNoise(np.zeros(action_dim), np.full(action_dim, sd))
    if policy_kwargs:
        kwargs["policy_kwargs"] = policy_kwargs
    return kwargs


def model_spec(
    cfg: ExperimentConfig, clock: Clock, extensions: Sequence[Extension], action_dim: int
) -> ModelSpec:
    """The SB3 class, policy and keywords of the configured algorithm, after every
    extension's ``adjust``."""
    algorithm = algorithm_class(cfg.algo)
    spec = ModelSpec(algorithm, "MlpPolicy", sb3_kwargs(cfg, clock, action_dim))
    for ext in extensions:
        ext.adjust(spec)
    return spec
