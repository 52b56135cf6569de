"""Former home of ``creep_env/CreepingGaitMujoco-v0``'s class, kept as an import path:
the environment is ``creep_env.envs.mujoco.CreepingGaitMujocoEnv`` (the environments
sit above the physics, which imports no environment). Names are looked up lazily, so
importing ``creep_env.physics`` never imports the environments."""

from __future__ import annotations

from typing import Any

__all__: list[str] = []  # nothing new here: see creep_env.envs.mujoco

_FORWARDED = ("ARGUMENTS_TABLE", "PHYSICAL_REWARDS", "SPEC_EXCLUDED", "CreepingGaitMujocoEnv")


def __getattr__(name: str) -> Any:
    """``creep_env.envs.mujoco``'s public names, imported on first use."""
    if name in _FORWARDED:
        from creep_env.envs import mujoco

        return getattr(mujoco, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
