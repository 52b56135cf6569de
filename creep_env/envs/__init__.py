"""Gymnasium environments: the registered tasks ``creep_env/CreepingGait*-v0`` (and the
native vector form of the formula-based ones).

``register_envs()`` runs when this module is imported (``import creep_env`` imports it
once Gymnasium is imported). Gymnasium >= 1.0 loads no
``gymnasium.envs`` entry-point plugins, so in an interpreter that never imported
``creep_env``, ``gym.make("creep_env/CreepingGait-v0")`` raises ``NamespaceNotFound``;
the module-prefix id ``gym.make("creep_env:creep_env/CreepingGait-v0")`` imports the
package first and always works (id-only tools such as CleanRL's scripts and rl_zoo3
need this form). Registration is by string: nothing heavy is imported until an
environment is made.

Every id is a fixed configuration of ``CreepingGaitEnv`` (its keywords below; keywords
passed to ``gym.make`` override them, but then the id's normalised scores,
``creep_env.score``, no longer apply). See ``docs/benchmark.md`` for the table of ids.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

__all__ = [
    "BODY_ENV_ID",
    "BODY_ENV_IDS",
    "BODY_HEXAPOD_ENV_ID",
    "CONTEXT_ENV_ID",
    "ENV_ID",
    "ENV_IDS",
    "HEXAPOD_ENV_ID",
    "MUJOCO_ENV_ID",
    "RAW_ENV_ID",
    "SCORED_IDS",
    "TASK_KWARGS",
    "TERRAIN_ENV_ID",
    "WALK_ENV_ID",
    "register_envs",
]

ENV_ID = "creep_env/CreepingGait-v0"
RAW_ENV_ID = "creep_env/CreepingGaitRaw-v0"
CONTEXT_ENV_ID = "creep_env/CreepingGaitContext-v0"
HEXAPOD_ENV_ID = "creep_env/CreepingGaitHexapod-v0"
MUJOCO_ENV_ID = "creep_env/CreepingGaitMujoco-v0"
WALK_ENV_ID = "creep_env/CreepingGaitWalk-v0"
"""Walking step by step (``docs/walk.md``): not a gait-design task, so not in ENV_IDS."""
TERRAIN_ENV_ID = "creep_env/CreepingGaitTerrain-v0"
"""Walking over ground with holes (``docs/terrain.md``): not in ENV_IDS or SCORED_IDS."""
BODY_ENV_ID = "creep_env/CreepingGaitBody-v0"
BODY_HEXAPOD_ENV_ID = "creep_env/CreepingGaitBodyHexapod-v0"
BODY_ENV_IDS = (BODY_ENV_ID, BODY_HEXAPOD_ENV_ID)
"""Body-conditioned gait design (``creep_env.envs.body``, issue 26): a body drawn per
episode. Not in ENV_IDS yet (no normalised scores)."""
_BODY_KWARGS: dict[str, dict[str, Any]] = {
    BODY_ENV_ID: {"n_legs": 4},
    BODY_HEXAPOD_ENV_ID: {"n_legs": 6},
}

_FORMULA = "creep_env.envs.creeping_gait:CreepingGaitEnv"
_VECTOR = "creep_env.envs.vector:CreepingGaitVectorEnv"

TASK_KWARGS: dict[str, dict[str, Any]] = {
    ENV_ID: {},
    RAW_ENV_ID: {"encoding": "raw", "beta": 0.9, "full_info": False},
    CONTEXT_ENV_ID: {"beta_range": (0.76, 0.98), "full_info": False},
    HEXAPOD_ENV_ID: {"n_legs": 6, "beta": 0.9, "full_info": False},
    MUJOCO_ENV_ID: {},
}
"""The keywords that define each id (``{}``: the entry point's defaults)."""

_ENTRY: dict[str, tuple[str, str | None]] = {
    ENV_ID: (_FORMULA, _VECTOR),
    RAW_ENV_ID: (_FORMULA, _VECTOR),
    CONTEXT_ENV_ID: (_FORMULA, _VECTOR),
    HEXAPOD_ENV_ID: (_FORMULA, _VECTOR),
    MUJOCO_ENV_ID: ("creep_env.envs.mujoco:CreepingGaitMujocoEnv", None),
}

ENV_IDS = tuple(_ENTRY)
"""Every gait-design id this package registers (the walking id is WALK_ENV_ID)."""

SCORED_IDS = (*ENV_IDS, WALK_ENV_ID)
"""The ids with normalised-score constants (``creep_env.score``): every registered id."""


def register_envs() -> None:
    """Register the ids (idempotent). One step per episode: no time limit."""
    registry = gym.envs.registration.registry
    for env_id, (entry, vector) in _ENTRY.items():
        if env_id not in registry:
            gym.register(
                id=env_id,
                entry_point=entry,
                vector_entry_point=vector,
                max_episode_steps=None,
                kwargs=dict(TASK_KWARGS[env_id]),
            )
    if TERRAIN_ENV_ID not in registry:
        gym.register(id=TERRAIN_ENV_ID, entry_point="creep_env.envs.terrain:CreepingGaitTerrainEnv")
    for env_id in BODY_ENV_IDS:
        if env_id not in registry:
            gym.register(
                id=env_id,
                entry_point="creep_env.envs.body:CreepingGaitBodyEnv",
                max_episode_steps=None,
                kwargs=dict(_BODY_KWARGS[env_id]),
            )
    if WALK_ENV_ID not in registry:
        gym.register(
            id=WALK_ENV_ID,
            entry_point="creep_env.envs.walk:CreepingGaitWalkEnv",
            vector_entry_point="creep_env.envs.walk_vector:CreepingGaitWalkVectorEnv",
        )


register_envs()
