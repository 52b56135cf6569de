"""Agents for ``creep_env``: PPO (stable-baselines3), search baselines, evaluation,
comparison and sweeps. Needs the ``[train]`` extra; ``creep_env`` never imports it.

Modules: ``config`` (typed, validated YAML configs), ``runs`` (run folders),
``train`` (PPO), ``baselines`` (random search, CMA-ES, oracle), ``evaluate``
(policy -> gait -> margins), ``compare`` (tables and figures over runs and seeds),
``sweep`` (grid expansion and executors).
"""

__all__: list[str] = []
