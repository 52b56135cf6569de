"""Stable-Baselines3 adapter: an SB3 ``VecEnv`` over the native vector environment.

This module imports ``stable_baselines3`` (the ``[train]`` extra); nothing else in
``creep_env`` imports it, so the core package works without torch::

    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv
    venv = CreepingGaitSB3VecEnv(num_envs=64, beta_range=(0.76, 0.99))
    model = stable_baselines3.PPO("MlpPolicy", venv, n_steps=16, batch_size=256)

SB3 semantics: ``reset()`` returns only observations; ``step`` returns ``dones`` (all
True: every step ends an episode) and a list of per-env info dicts, each with
``terminal_observation`` (the finished episode's context, float32 ``(1,)``),
``TimeLimit.truncated`` (False), ``episode`` (SB3's ``Monitor`` record: return ``r``, length
``l`` = 1, seconds ``t``), ``beta``, ``margin_longitudinal`` (strides, None for
``-inf``), ``floored``, ``sequence`` (e.g. "1423"), ``optimum`` and ``regret`` (None where
unknown), and with ``full_info=True`` every key of the single environment's info
(``gait``, ``gait_name``, ...). ``seed(s)`` seeds the next ``reset`` of the whole batch
with ``s`` (one generator; SB3's ``seed + i`` per env does not apply).
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.extras import needs_extra
from creep_env.gait import sequence_string

with needs_extra("train", "the stable-baselines3 vector env"):
    from stable_baselines3.common.vec_env.base_vec_env import (
        VecEnv,
        VecEnvIndices,
        VecEnvStepReturn,
    )

__all__ = ["CreepingGaitSB3VecEnv"]


def _opt(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


class BatchVecEnv(VecEnv):
    """What the SB3 adapters of this package share: the wrapped native vector env
    ``self.venv`` (set by the subclass before ``VecEnv.__init__``), the stored actions,
    and the per-index methods. Sub-environments are rows of one batch, so attributes and
    methods are the batch's, once per requested index."""

    venv: Any
    actions: NDArray[np.float32] | None
    _t_start: float | None = None

    def _episode(self, episode_return: float, length: int) -> dict[str, float | int]:
        """The ``info["episode"]`` of a finished episode, as SB3's ``Monitor`` writes it
        (return ``r``, length ``l``, seconds since the first episode ended ``t``), so SB3
        logs ``rollout/ep_rew_mean`` and ``rollout/ep_len_mean``."""
        now = time.perf_counter()
        if self._t_start is None:
            self._t_start = now
        return {"r": episode_return, "l": length, "t": round(now - self._t_start, 6)}

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions for ``step_wait``."""
        self.actions = actions

    def _pop_actions(self) -> NDArray[np.float32]:
        """The actions stored by ``step_async`` (cleared; an error if there are none)."""
        if self.actions is None:
            raise RuntimeError("step_async() must come before step_wait()")
        actions, self.actions = self.actions, None
        return actions

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices) if isinstance(indices, Iterable) else [int(indices)]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The vector environment's attribute, once per requested index."""
        value = getattr(self.venv, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute of the whole batch (all indices at once only)."""
        if len(self._indices(indices)) != self.num_envs:
            raise ValueError("the sub-environments share one batch: set attributes for all")
        setattr(self.venv, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Call a method of the vector environment once; its result for each index."""
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in self._indices(indices)]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper[Any, Any, Any, Any]], indices: VecEnvIndices = None
    ) -> list[bool]:
        """Never wrapped (there are no per-env objects)."""
        return [False for _ in self._indices(indices)]

    def get_images(self) -> Sequence[NDArray[np.uint8] | None]:
        """No rendering in the batch: use the single environment."""
        return [None for _ in range(self.num_envs)]


class CreepingGaitSB3VecEnv(BatchVecEnv):
    """SB3 ``VecEnv`` running ``CreepingGaitVectorEnv`` (see the module docstring).

    Args:
        venv: a native vector environment to wrap; or None to build one from
            ``num_envs`` and ``env_kwargs`` (the single environment's keywords).
        num_envs: number of sub-environments when ``venv`` is None.
        **env_kwargs: keywords of ``CreepingGaitVectorEnv``.
    """

    venv: CreepingGaitVectorEnv

    def __init__(
        self,
        venv: CreepingGaitVectorEnv | None = None,
        *,
        num_envs: int = 8,
        **env_kwargs: Any,
    ) -> None:
        if venv is None:
            venv = CreepingGaitVectorEnv(num_envs, **env_kwargs)
        elif env_kwargs:
            raise ValueError("pass either venv or keywords to build one, not both")
        if not isinstance(venv, CreepingGaitVectorEnv):
            raise ValueError(f"venv must be a CreepingGaitVectorEnv, got {type(venv).__name__}")
        if venv.autoreset_mode != gym.vector.AutoresetMode.SAME_STEP:
            raise ValueError("the SB3 adapter needs a vector env with autoreset_mode SAME_STEP")
        self.venv = venv
        self.actions: NDArray[np.float32] | None = None
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)

    def reset(self) -> NDArray[np.float32]:
        """Reset all sub-environments (with the seed / options set before, once)."""
        seed = self._seeds[0]
        options = self._options[0] or None
        obs, info = self.venv.reset(seed=seed, options=options)
        self.reset_infos = [{"beta": float(b)} for b in info["beta"]]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_wait(self) -> VecEnvStepReturn:
        """One step of every sub-environment (each ends its episode and restarts)."""
        obs, rewards, terminated, truncated, info = self.venv.step(self._pop_actions())
        final = info["final_info"]
        final_obs = info["final_obs"]
        seq_legs = final["sequence_legs"].tolist()
        margin = final["margin_longitudinal"].tolist()
        floored = final["floored"].tolist()
        optimum = final["optimum"].tolist()
        regret = final["regret"].tolist() if "regret" in final else [math.nan] * self.num_envs
        details = final.get("infos")
        infos: list[dict[str, Any]] = []
        for k in range(self.num_envs):
            d: dict[str, Any] = {} if details is None else dict(details[k])
            d.update(
                terminal_observation=final_obs[k].copy(),
                **{"TimeLimit.truncated": bool(truncated[k] and not terminated[k])},
                beta=float(final["beta"][k]),
                margin_longitudinal=_opt(margin[k]),
                floored=floored[k],
                sequence=sequence_string(seq_legs[k]),
                optimum=_opt(optimum[k]),
                regret=_opt(regret[k]),
                episode=self._episode(float(rewards[k]), 1),
            )
            infos.append(d)
        self.reset_infos = [{"beta": float(b)} for b in info["beta"]]
        dones = terminated | truncated
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Close the vector environment."""
        self.venv.close()
