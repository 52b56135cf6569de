"""Gymnasium environments: ``creep_env/CreepingGait-v0`` (and its native vector form).

``register_envs()`` runs when this module is imported (``import creep_env`` imports it
once Gymnasium is imported), and through the ``gymnasium.envs`` entry point, so
``gym.make("creep_env/CreepingGait-v0")`` and
``gym.make("creep_env:creep_env/CreepingGait-v0")`` both work. Registration is by
string: nothing heavy is imported until an environment is made.
"""

from __future__ import annotations

import gymnasium as gym

__all__ = ["ENV_ID", "ENV_IDS", "MUJOCO_ENV_ID", "register_envs"]

ENV_ID = "creep_env/CreepingGait-v0"
MUJOCO_ENV_ID = "creep_env/CreepingGaitMujoco-v0"
ENV_IDS = (ENV_ID, MUJOCO_ENV_ID)
"""Every id this package registers."""


def register_envs() -> None:
    """Register the ids (idempotent). One step per episode: no time limit."""
    registry = gym.envs.registration.registry
    if ENV_ID not in registry:
        gym.register(
            id=ENV_ID,
            entry_point="creep_env.envs.creeping_gait:CreepingGaitEnv",
            vector_entry_point="creep_env.envs.vector:CreepingGaitVectorEnv",
            max_episode_steps=None,
        )
    if MUJOCO_ENV_ID not in registry:
        gym.register(
            id=MUJOCO_ENV_ID,
            entry_point="creep_env.physics.env:CreepingGaitMujocoEnv",
            max_episode_steps=None,
        )


register_envs()
