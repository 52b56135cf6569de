"""The SB3 model of a run: the algorithm class, policy and keywords that the config's
algorithm section gives (``model_spec``), after the extensions' adjustments. Every step
size runs on the run's clock (``agents.extensions.Clock``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from agents.config import OFF_POLICY_ALGOS, RL_ALGOS, ExperimentConfig
from agents.extensions import Clock, ClockedSchedule, Extension, ModelSpec
from agents.runs import RunError

__all__ = ["algorithm_class", "model_spec"]


def algorithm_class(algo: str) -> Any:
    """The stable-baselines3 class of ``algo`` ('ppo', 'a2c', 'td3', 'sac')."""
    import stable_baselines3 as sb3

    if algo not in RL_ALGOS:
        raise RunError(f"algo {algo!r} is not trained by `creep train`; use `creep baseline`")
    return getattr(sb3, algo.upper())


def _activation(name: str) -> Any:
    import torch

    return {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[name]


def _learning_rate(value: float, kind: str, clock: Clock) -> ClockedSchedule:
    """A constant step size, or its linear decay to 0 at the horizon, on the run's clock."""
    from stable_baselines3.common.utils import LinearSchedule

    fn: Any = LinearSchedule(value, 0.0, 1.0) if kind == "linear" else (lambda _: value)
    return ClockedSchedule(fn, clock)


def _on_policy_kwargs(cfg: ExperimentConfig, clock: Clock) -> dict[str, Any]:
    """PPO's and A2C's SB3 keywords from the ``ppo`` section (A2C takes no minibatches,
    epochs, clip range or KL limit)."""
    p = cfg.ppo
    arch = list(p.net_arch)
    policy_kwargs: dict[str, Any] = {
        "net_arch": {"pi": arch, "vf": arch},
        "activation_fn": _activation(p.activation),
        "log_std_init": p.log_std_init,
        "ortho_init": p.ortho_init,
        **({"squash_output": True} if p.squash_output else {}),
    }
    kwargs: dict[str, Any] = {
        "learning_rate": _learning_rate(p.learning_rate, p.lr_schedule, clock),
        "n_steps": p.n_steps,
        "gamma": p.gamma,
        "gae_lambda": p.gae_lambda,
        "ent_coef": p.ent_coef,
        "vf_coef": p.vf_coef,
        "max_grad_norm": p.max_grad_norm,
        "normalize_advantage": p.normalize_advantage,
        "use_sde": p.use_sde,
        "sde_sample_freq": p.sde_sample_freq,
        "policy_kwargs": policy_kwargs,
    }
    if cfg.algo == "ppo":
        kwargs.update(
            batch_size=p.batch_size,
            n_epochs=p.n_epochs,
            clip_range=p.clip_range,
            target_kl=p.target_kl,
        )
    return kwargs


def _off_policy_kwargs(cfg: ExperimentConfig, clock: Clock, action_dim: int) -> dict[str, Any]:
    """TD3's and SAC's SB3 keywords from the ``offpolicy`` section."""
    from stable_baselines3.common.noise import NormalActionNoise

    o = cfg.offpolicy
    kwargs: dict[str, Any] = {
        "learning_rate": _learning_rate(o.learning_rate, o.lr_schedule, clock),
        "buffer_size": o.buffer_size,
        "learning_starts": o.learning_starts,
        "batch_size": o.batch_size,
        "tau": o.tau,
        "gamma": o.gamma,
        "train_freq": o.train_freq,
        "gradient_steps": o.gradient_steps,
        "policy_kwargs": {"net_arch": list(o.net_arch), "activation_fn": _activation(o.activation)},
    }
    if cfg.algo == "td3":
        noise = None
        if o.action_noise > 0.0:
            noise = NormalActionNoise(np.zeros(action_dim), np.full(action_dim, o.action_noise))
        kwargs.update(
            action_noise=noise,
            policy_delay=o.policy_delay,
            target_policy_noise=o.target_policy_noise,
            target_noise_clip=o.target_noise_clip,
        )
    else:
        kwargs.update(ent_coef="auto" if o.ent_coef is None else o.ent_coef, use_sde=o.use_sde)
    return kwargs


def model_spec(
    cfg: ExperimentConfig, clock: Clock, extensions: Sequence[Extension], action_dim: int
) -> ModelSpec:
    """The SB3 class, policy and keywords of the configured algorithm, after every
    extension's ``adjust``."""
    if cfg.algo in OFF_POLICY_ALGOS:
        kwargs = _off_policy_kwargs(cfg, clock, action_dim)
    else:
        kwargs = _on_policy_kwargs(cfg, clock)
    spec = ModelSpec(algorithm_class(cfg.algo), "MlpPolicy", kwargs)
    for ext in extensions:
        ext.adjust(spec)
    return spec
