"""The one training path of ``creep train`` (``agents.train``): ``learn`` seeds once,
builds the SB3 ``VecEnv`` adapter over the native vector env, builds the model from the
config's SB3 keywords adjusted by the extensions (``agents.models``,
``agents.extensions``) or loads it from the newest checkpoint, composes the callbacks
(``agents.callbacks``: the schedules' clock, the extensions', the learning curve,
checkpoints, progress) in one ``CallbackList`` and calls SB3's ``learn()``; it stops
by itself at the first rollout boundary past ``stop_at`` (the restarts driver,
``agents.restarts``, uses that). ``final_evaluation`` writes the evaluation.

Resume is exact: a checkpoint (``agents.checkpoints``) holds the model, the torch,
numpy and environment generators, the environment's state, the next observation and
the extensions' states, taken at a rollout boundary; a resumed run continues as the
uninterrupted run would have (tests/test_agents.py, tests/test_extensions.py).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from agents import walk
from agents.callbacks import tensorboard_logger, wandb_session
from agents.checkpoints import BUFFER, latest_checkpoint, read_manifest
from agents.config import (
    OFF_POLICY_ALGOS,
    ExperimentConfig,
    config_to_dict,
)
from agents.evaluate import PolicySource, curve_point
from agents.evaluate import final_evaluation as gait_final_evaluation
from agents.extensions import Clock, Extension, build_extensions
from agents.models import model_spec
from agents.runs import (
    ProgressLog,
    RunError,
    atomic_write_bytes,
    check_owner,
    write_header,
)
from agents.scoring import curve_scorer

__all__ = ["Learned", "final_evaluation", "learn", "make_vec_env", "save_model"]


class Learned(NamedTuple):
    """What ``learn`` leaves: the model, seconds of training in all, the first success
    ``(env steps, seconds)`` and the learning-curve row at its last step."""

    model: Any
    wall_time: float
    first_success: tuple[int, float] | None
    last_row: dict[str, Any] | None


def make_vec_env(cfg: ExperimentConfig, n_envs: int | None = None) -> Any:
    """The SB3 ``VecEnv`` over ``n_envs`` (default: the algorithm section's) batched
    copies of the configured environment."""
    if n_envs is None:
        n_envs = cfg.offpolicy.n_envs if cfg.algo in OFF_POLICY_ALGOS else cfg.ppo.n_envs
    if cfg.walking:
        from creep_env.envs.walk_sb3 import CreepingGaitWalkSB3VecEnv

        return CreepingGaitWalkSB3VecEnv(num_envs=n_envs, **cfg.env_kwargs())
    if cfg.env.id != "creep_env/CreepingGait-v0":
        raise RunError(
            f"env.id {cfg.env.id!r}: {cfg.algo} here runs on the batched "
            "creep_env/CreepingGait-v0 or creep_env/CreepingGaitWalk-v0 only"
        )
    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv

    return CreepingGaitSB3VecEnv(num_envs=n_envs, **cfg.env_kwargs())


def _restore(model: Any, venv: Any, ckpt: Path, seed: int, extensions: Sequence[Extension]) -> None:
    """The generators, the environment's state, the next observation, the extensions'
    states and (TD3, SAC) the replay buffer of checkpoint ``ckpt``. Reads checkpoints
    written before issue 22 too (``env_beta``, ``log_std_anneal_from``)."""
    import torch

    aux = torch.load(str(ckpt.with_suffix("")) + ".rng.pt", weights_only=False)
    torch.set_rng_state(aux["torch_rng"])
    np.random.set_state(aux["numpy_rng"])  # noqa: NPY002
    inner = venv.unwrapped.venv
    inner.reset(seed=seed)  # creates the generator, then restore its state
    inner.np_random.bit_generator.state = aux["env_rng"]
    state = aux.get("env_state")
    inner.set_state(state if state is not None else {"beta": aux.get("env_beta")})
    model._last_obs = aux["last_obs"]
    model._last_episode_starts = aux["last_episode_starts"]
    states = aux.get("extensions", {"exploration": {"anneal_from": aux.get("log_std_anneal_from")}})
    for ext in extensions:
        ext.load_state_dict(states.get(ext.name, {}))
    buffer = ckpt.with_suffix(BUFFER)
    if hasattr(model, "load_replay_buffer") and buffer.exists():
        model.load_replay_buffer(str(buffer))


def _curve_point(cfg: ExperimentConfig) -> Any:
    """The learning-curve row of the deterministic policy at the evaluation betas."""
    if cfg.walking:
        return lambda model, venv: walk.curve_point(model, cfg)
    betas = cfg.eval_betas()
    return lambda model, venv: curve_point(
        PolicySource(model), venv.unwrapped.venv.task, betas, cfg
    )


def _progress_log(run: Path, ckpt: Path | None) -> tuple[ProgressLog, dict[str, Any]]:
    """The learning curve to append to (on resume: up to the checkpoint, gaps refused)
    and the checkpoint's manifest (``{}`` for a new run)."""
    if ckpt is None:
        return ProgressLog(run / "progress.csv"), {}
    meta = read_manifest(ckpt)
    rows = meta.get("progress_rows")
    log = ProgressLog(
        run / "progress.csv",
        resume_from_steps=int(meta["env_steps"]),
        expect_rows=int(rows) if rows is not None else None,
    )
    return log, meta


def _callbacks(
    cfg: ExperimentConfig,
    run: Path,
    log: ProgressLog,
    meta: dict[str, Any],
    clock: Clock,
    extensions: Sequence[Extension],
    quiet: bool,
) -> tuple[list[Any], Any]:
    """The run's callbacks in order (clock, extensions', curve, checkpoints, progress),
    and the curve callback."""
    from agents.callbacks import (
        CheckpointCallback,
        ClockCallback,
        CurveCallback,
        ProgressCallback,
        WallClock,
    )

    fs = meta.get("first_success")
    first = None if fs is None else (int(fs[0]), float(fs[1]))
    wall = WallClock(float(meta.get("wall_time", 0.0)))
    scorer = curve_scorer(cfg)
    curve = CurveCallback(log, _curve_point(cfg), cfg.log.eval_every, wall, first, scorer)
    curve.last_row = meta.get("last_row")
    ckpts = CheckpointCallback(
        run / "checkpoints", cfg.log.checkpoint_every, clock.horizon, curve, list(extensions)
    )
    progress = ProgressCallback(cfg.name, clock.horizon, curve, quiet)
    own = [cb for ext in extensions for cb in ext.callbacks()]
    return [ClockCallback(clock), *own, curve, ckpts, progress], curve


def learn(
    cfg: ExperimentConfig,
    run: Path,
    *,
    argv: Sequence[str] | None = None,
    resume: bool = False,
    quiet: bool = False,
    stop_at: int | None = None,
) -> Learned:
    """Learn into ``run`` (from its newest checkpoint with ``resume``) on schedules that
    span ``total_steps``, until ``total_steps`` or, with ``stop_at``, the first rollout
    boundary at or past it (a checkpoint is left there to resume from). The caller
    holds ``run``'s lock."""
    import torch
    from stable_baselines3.common.callbacks import CallbackList
    from stable_baselines3.common.utils import set_random_seed

    check_owner(run, config_to_dict(cfg), restart=resume)
    torch.set_num_threads(cfg.torch_threads)
    ckpt = latest_checkpoint(run) if resume else None
    log, meta = _progress_log(run, ckpt)
    start = int(meta.get("env_steps", 0))
    write_header(run, config_to_dict(cfg), argv, resumed=ckpt is not None)
    set_random_seed(cfg.seed)  # the one seeding site (SB3 reseeds alike when it builds)
    venv = make_vec_env(cfg)
    venv.seed(cfg.seed)
    clock = Clock(cfg.total_steps, start)
    extensions = build_extensions(cfg, clock)
    spec = model_spec(cfg, clock, extensions, int(np.prod(venv.action_space.shape)))
    if ckpt is not None:
        lr = spec.kwargs["learning_rate"]  # this run's schedule on this run's clock
        custom = {"learning_rate": lr, "lr_schedule": lr}
        model = spec.algorithm.load(str(ckpt), env=venv, device="cpu", custom_objects=custom)
        _restore(model, venv, ckpt, cfg.seed, extensions)
    else:
        model = spec.algorithm(
            spec.policy, venv, **spec.kwargs, seed=cfg.seed, device="cpu", verbose=0
        )
    if cfg.log.tensorboard:  # SB3's folder name; what followed the start step is purged
        model.set_logger(tensorboard_logger(run / "tb" / f"{cfg.algo.upper()}_1", start))
    for ext in extensions:
        ext.configure(model)
    callbacks, curve = _callbacks(cfg, run, log, meta, clock, extensions, quiet)
    end = cfg.total_steps if stop_at is None else min(stop_at, cfg.total_steps)
    if start < end:  # not already there
        with wandb_session(cfg.log.wandb, run, config_to_dict(cfg)) as extra:
            model.learn(
                total_timesteps=end - start,
                callback=CallbackList([*callbacks, *extra]),
                reset_num_timesteps=ckpt is None,
                **({} if cfg.algo in OFF_POLICY_ALGOS else {"log_interval": 1}),  # A2C: 100
            )
    if cfg.log.tensorboard:
        model.logger.close()
    venv.close()
    return Learned(model, curve.wall.seconds(), curve.first_success, curve.last_row)


def save_model(model: Any, path: Path) -> None:
    """Write ``model`` to ``path`` atomically."""
    buf = io.BytesIO()
    model.save(buf)
    atomic_write_bytes(path, buf.getvalue())


def final_evaluation(
    cfg: ExperimentConfig, run: Path, done: Learned, env_steps: int
) -> dict[str, Any]:
    """Write and return the final evaluation of ``done.model`` in ``run``."""
    if cfg.walking:
        return walk.final_evaluation(
            cfg,
            run,
            done.model,
            env_steps=env_steps,
            wall_time=done.wall_time,
            first_success=done.first_success,
        )
    return gait_final_evaluation(
        cfg,
        run,
        PolicySource(done.model),
        env_steps=env_steps,
        wall_time=done.wall_time,
        first_success=done.first_success,
        figure=cfg.eval.figure,
    )
