"""Stable-Baselines3 adapter for the walking env: an SB3 ``VecEnv`` over
``CreepingGaitWalkVectorEnv`` (imports ``stable_baselines3``, the ``[train]`` extra).

SB3 semantics: ``reset()`` returns only observations; ``step`` returns ``dones`` and
per-env info dicts. A finished row's dict has ``terminal_observation`` (float32
``(6n + 4,)``), ``TimeLimit.truncated`` (False: episodes end by time or a fall, which
are true ends), ``episode_return`` (the window's floored minimum margin), ``episode``
(SB3's ``Monitor`` record of the episode: return ``r``, decisions ``l``, seconds ``t``), ``margin``
(None for a fall or ``-inf``), ``fell`` and ``optimum``. Every row's dict has ``dt``: the
time from the decision just taken to the row's next one (to the end of the episode for a
finished row; 0 between decisions at the same instant), which the semi-Markov discount of
``ppo.discount_per_time`` (``agents.time_discount``) reads. ``seed(s)`` seeds the next
``reset`` of the whole batch (one generator).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.envs.sb3 import BatchVecEnv
from creep_env.envs.walk_vector import CreepingGaitWalkVectorEnv
from creep_env.extras import needs_extra

with needs_extra("train", "the stable-baselines3 vector env"):
    from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

__all__ = ["CreepingGaitWalkSB3VecEnv"]


class CreepingGaitWalkSB3VecEnv(BatchVecEnv):
    """SB3 ``VecEnv`` running ``CreepingGaitWalkVectorEnv`` (see the module docstring).

    Args:
        num_envs: number of sub-environments.
        **env_kwargs: keywords of ``CreepingGaitWalkVectorEnv``.
    """

    venv: CreepingGaitWalkVectorEnv

    def __init__(self, *, num_envs: int = 8, **env_kwargs: Any) -> None:
        self.venv = CreepingGaitWalkVectorEnv(num_envs, **env_kwargs)
        self.actions: NDArray[np.float32] | None = None
        self._returns = np.zeros(num_envs)
        self._lengths = np.zeros(num_envs, dtype=np.int64)
        super().__init__(
            num_envs, self.venv.single_observation_space, self.venv.single_action_space
        )

    def reset(self) -> NDArray[np.float32]:
        """Reset all sub-environments (with the seed set before, once)."""
        obs, _ = self.venv.reset(seed=self._seeds[0], options=self._options[0] or None)
        self._reset_seeds()
        self._reset_options()
        self._returns[:] = 0.0
        self._lengths[:] = 0
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_wait(self) -> VecEnvStepReturn:
        """One decision of every sub-environment (finished rows restart)."""
        t0 = self.venv.state.t.copy()
        obs, rewards, terminated, truncated, info = self.venv.step(self._pop_actions())
        self._returns += rewards
        self._lengths += 1
        dones = terminated | truncated
        t1 = info["time"].copy()
        if dones.any():
            t1[dones] = info["final_info"]["time"][dones]
        dt = (t1 - t0).tolist()
        infos: list[dict[str, Any]] = [{"dt": d} for d in dt]
        if dones.any():
            final = info["final_info"]
            for k in np.flatnonzero(dones):
                m = float(final["margin"][k])
                opt = float(final["optimum"][k])
                infos[k] |= {
                    "terminal_observation": info["final_obs"][k].copy(),
                    "TimeLimit.truncated": False,
                    "episode_return": float(self._returns[k]),
                    "episode": self._episode(float(self._returns[k]), int(self._lengths[k])),
                    "margin": m if math.isfinite(m) else None,
                    "fell": bool(final["fell"][k]),
                    "optimum": opt if math.isfinite(opt) else None,
                }
                self._returns[k] = 0.0
                self._lengths[k] = 0
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release."""
