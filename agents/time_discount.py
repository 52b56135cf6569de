"""A discount per unit of time for PPO and A2C (``ppo.discount_per_time``): the
semi-Markov discount ``gamma ** dt``.

SB3 discounts once per step: a reward ``k`` decisions ahead counts ``gamma ** k``. When
decisions are events that come at irregular times (the touchdowns of
``creep_env/CreepingGaitWalk-v0``), that is a discount per decision, and a policy that
makes more decisions per unit of time discounts whatever comes later more: with the
walking env's ``gamma: 0.99``, short steps that postpone a fall by many decisions were a
local optimum of PPO's objective (results/walk, the "shuffle"). The semi-Markov
discount counts time instead: with ``dt_t`` the time from decision ``t`` to the next one
(or to the end of the episode), GAE becomes

    delta_t = r_t + gamma ** dt_t * V(s_{t+1}) * (1 - done_t) - V(s_t)
    A_t     = delta_t + gamma ** dt_t * lambda * (1 - done_t) * A_{t+1}

so ``gamma`` is the discount per time unit and decisions at the same instant
(``dt = 0``) are not discounted against each other. ``lambda`` stays per decision (it
weighs estimators of the same return, it does not change the objective).

The environment reports ``dt`` in each step's info dict (``infos[i]["dt"]``; the
walking env's SB3 adapter does). ``TimeDiscountCallback`` copies it into the
``TimeDiscountRolloutBuffer`` at every step, before SB3 adds the step (``on_step`` runs
between ``env.step`` and ``rollout_buffer.add``, at the buffer position the step will
take). A rollout missing a ``dt`` is refused, not silently discounted per step. The
buffer holds no state across rollouts, so checkpoints and exact resume are unchanged.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback

__all__ = ["TimeDiscountCallback", "TimeDiscountRolloutBuffer", "time_discounted_gae"]


def time_discounted_gae(
    rewards: np.ndarray,
    values: np.ndarray,
    episode_starts: np.ndarray,
    dt: np.ndarray,
    last_values: np.ndarray,
    dones: np.ndarray,
    gamma: float,
    gae_lambda: float,
) -> np.ndarray:
    """GAE advantages ``(steps, envs)`` with the discount ``gamma ** dt`` of each step
    (the module's formula; with ``dt == 1`` everywhere, SB3's own GAE)."""
    n = rewards.shape[0]
    adv = np.zeros(rewards.shape, dtype=np.float64)
    last = np.zeros(rewards.shape[1], dtype=np.float64)
    for step in reversed(range(n)):
        if step == n - 1:
            non_terminal = 1.0 - dones.astype(np.float64)
            next_values = last_values.astype(np.float64)
        else:
            non_terminal = 1.0 - episode_starts[step + 1].astype(np.float64)
            next_values = values[step + 1].astype(np.float64)
        discount = np.power(gamma, dt[step])
        delta = rewards[step] + discount * next_values * non_terminal - values[step]
        last = delta + discount * gae_lambda * non_terminal * last
        adv[step] = last
    return adv


class TimeDiscountRolloutBuffer(RolloutBuffer):
    """SB3's ``RolloutBuffer`` with a time per step (``record_dt``) and the semi-Markov
    GAE of ``time_discounted_gae``."""

    dt: np.ndarray
    _recorded: np.ndarray

    def reset(self) -> None:
        super().reset()
        self.dt = np.zeros((self.buffer_size, self.n_envs), dtype=np.float64)
        self._recorded = np.zeros(self.buffer_size, dtype=np.bool_)

    def record_dt(self, dt: np.ndarray) -> None:
        """The times from this step's decisions to the next ones (one per env), for the
        step that ``add`` stores next."""
        dt = np.asarray(dt, dtype=np.float64).reshape(self.n_envs)
        if not np.all(np.isfinite(dt)) or np.any(dt < 0.0):
            raise ValueError(f"dt must be finite and >= 0, got {dt}")
        self.dt[self.pos] = dt
        self._recorded[self.pos] = True

    def compute_returns_and_advantage(self, last_values: th.Tensor, dones: np.ndarray) -> None:
        if not self._recorded.all():
            raise RuntimeError(
                "ppo.discount_per_time: a step of the rollout has no dt (is "
                "TimeDiscountCallback among the callbacks?)"
            )
        adv = time_discounted_gae(
            self.rewards,
            self.values,
            self.episode_starts,
            self.dt,
            last_values.clone().cpu().numpy().flatten(),
            dones,
            self.gamma,
            self.gae_lambda,
        )
        self.advantages = adv.astype(np.float32)
        self.returns = self.advantages + self.values


class TimeDiscountCallback(BaseCallback):
    """Copies ``infos[i]["dt"]`` of every step into the model's
    ``TimeDiscountRolloutBuffer`` (see the module)."""

    def _on_step(self) -> bool:
        infos: list[dict[str, Any]] = self.locals["infos"]
        try:
            dt = np.array([info["dt"] for info in infos], dtype=np.float64)
        except KeyError:
            raise RuntimeError(
                "ppo.discount_per_time: the environment reports no info['dt'] (the time "
                "between decisions)"
            ) from None
        buffer: Any = getattr(self.model, "rollout_buffer")  # noqa: B009  (PPO, A2C)
        buffer.record_dt(dt)
        return True
