"""The tiny PPO experiment config the training tests share (a few hundred steps on
16 envs), as YAML text with per-test changes."""

from __future__ import annotations

import copy
from typing import Any

import yaml

TINY: dict[str, Any] = {
    "name": "tiny",
    "algo": "ppo",
    "seed": 0,
    "total_steps": 512,
    "env": {"beta": 0.85},
    "ppo": {
        "n_envs": 16,
        "n_steps": 4,
        "batch_size": 32,
        "n_epochs": 2,
        "gamma": 0.0,
        "gae_lambda": 0.0,
        "net_arch": [16, 16],
    },
    "log": {"eval_every": 128, "checkpoint_every": 256, "tensorboard": False},
    "eval": {"figure": False},
}


def tiny_yaml(changes: dict[str, Any] | None = None) -> str:
    """``TINY`` as YAML with ``changes`` applied: dotted keys (``"log.eval_every"``) set
    a value (making sections as needed); the value None removes the key."""
    cfg = copy.deepcopy(TINY)
    for dotted, value in (changes or {}).items():
        *path, key = dotted.split(".")
        section = cfg
        for part in path:
            section = section.setdefault(part, {})
        if value is None:
            del section[key]
        else:
            section[key] = value
    return str(yaml.safe_dump(cfg, sort_keys=False))
