"""Stable-Baselines3 adapter of the body vector env (``creep_env.envs.body_vector``).

Imports ``stable_baselines3`` (the ``[train]`` extra), like ``creep_env.envs.sb3``; each
step's info dicts carry ``terminal_observation``, ``TimeLimit.truncated`` (False),
``beta``, the body (``hip_spacing``, ``reach``, ``half_width``), ``heldout``,
``margin_longitudinal`` (None for ``-inf``), ``interference`` and ``sequence``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.envs.body_vector import CreepingGaitBodyVectorEnv
from creep_env.envs.sb3 import BatchVecEnv
from creep_env.extras import needs_extra
from creep_env.gait import sequence_string

with needs_extra("train", "the stable-baselines3 body vector env"):
    from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

__all__ = ["CreepingGaitBodySB3VecEnv"]


class CreepingGaitBodySB3VecEnv(BatchVecEnv):
    """SB3 ``VecEnv`` running ``CreepingGaitBodyVectorEnv(num_envs, **env_kwargs)``."""

    venv: CreepingGaitBodyVectorEnv

    def __init__(self, *, num_envs: int = 8, **env_kwargs: Any) -> None:
        self.venv = CreepingGaitBodyVectorEnv(num_envs, **env_kwargs)
        self.actions: NDArray[np.float32] | None = None
        super().__init__(
            num_envs, self.venv.single_observation_space, self.venv.single_action_space
        )

    def reset(self) -> NDArray[np.float32]:
        """Reset all sub-environments (with the seed set before, once)."""
        obs, info = self.venv.reset(seed=self._seeds[0], options=self._options[0] or None)
        self.reset_infos = [{"beta": float(b)} for b in info["beta"]]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_wait(self) -> VecEnvStepReturn:
        """One step of every sub-environment (each ends its episode and restarts)."""
        obs, rewards, terminated, _, info = self.venv.step(self._pop_actions())
        final, final_obs = info["final_info"], info["final_obs"]
        margin = final["margin_longitudinal"].tolist()
        infos = [
            {
                "terminal_observation": final_obs[k].copy(),
                "TimeLimit.truncated": False,
                "beta": float(final["beta"][k]),
                "hip_spacing": float(final["hip_spacing"][k]),
                "reach": float(final["reach"][k]),
                "half_width": float(final["half_width"][k]),
                "heldout": bool(final["heldout"][k]),
                "margin_longitudinal": margin[k] if math.isfinite(margin[k]) else None,
                "interference": bool(final["interference"][k]),
                "sequence": sequence_string(final["sequence_legs"][k].tolist()),
            }
            for k in range(self.num_envs)
        ]
        self.reset_infos = [{"beta": float(b)} for b in info["beta"]]
        return obs, rewards.astype(np.float32), terminated.copy(), infos

    def close(self) -> None:
        """Nothing to release."""
        self.venv.close()
