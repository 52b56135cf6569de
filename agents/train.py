"""PPO, A2C, TD3 and SAC (stable-baselines3) on the batched ``creep_env/CreepingGait-v0``
or ``creep_env/CreepingGaitWalk-v0`` (``algo`` in the config; PPO and A2C read the
``ppo`` section, TD3 and SAC the ``offpolicy`` one).

One path from a config to a finished run folder (``agents.runs``), in ``agents.learn``: seed
once, build the SB3 ``VecEnv`` adapter over the native vector env, build the model
from the config's SB3 keywords adjusted by the extensions (``agents.extensions``), or
load it from the newest checkpoint, compose the callbacks (``agents.callbacks``: the
schedules' clock, the extensions', the learning curve, checkpoints, progress) in one
``CallbackList``, and ``learn()``. ``train`` checks, locks the folder, learns, saves
the model and writes the final evaluation; a restarts config goes to the driver
``agents.restarts``, which calls ``learn`` with ``stop_at``.

On the gait-formula env each episode is one step (a contextual bandit): the return is
the reward and ``gamma`` only decides how much of the value estimate enters the
advantage (the configs use 0). The walking env has episodes of many decisions, and
there ``gamma`` and ``gae_lambda`` are the usual discount and GAE weight
(``configs/ppo_walk.yaml``, with the per-time discount). The Gaussian policy is
unsquashed and SB3 clips its samples to the action box, so the deterministic action
(the mean, clipped) reaches the box edge exactly, which the singular optimum needs.
TD3 and SAC squash their actions with tanh: their deterministic action reaches the box
edge only where tanh saturates in float32.

Resume is exact: a checkpoint (``agents.checkpoints``) holds the model, the torch,
numpy and environment generators, the environment's state, the next observation and
the extensions' states, taken at a rollout boundary; a resumed run continues as the
uninterrupted run would have (tests/test_agents.py, tests/test_restarts.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agents.checkpoints import latest_checkpoint, read_manifest, save_checkpoint
from agents.config import RL_ALGOS, ExperimentConfig, check_runnable
from agents.learn import Learned, final_evaluation, learn, make_vec_env, save_model
from agents.models import algorithm_class, model_spec
from agents.preflight import check_budgets
from agents.runs import RunError, is_finished, lock_run, read_evaluation
from creep_env.extras import require

__all__ = [
    "Learned",
    "algorithm_class",
    "latest_checkpoint",
    "learn",
    "make_vec_env",
    "model_spec",
    "read_manifest",
    "save_checkpoint",
    "train",
]


def train(
    cfg: ExperimentConfig,
    run_dir: str | Path,
    *,
    argv: Sequence[str] | None = None,
    resume: bool = False,
    quiet: bool = False,
) -> dict[str, Any]:
    """Train the configured algorithm into ``run_dir``; returns the final evaluation.

    Everything that can be checked is checked before the folder is created or touched
    (the config, the environment it builds, the folder's owner, the checkpoint and the
    learning curve to resume); while it trains the process holds the folder's lock.

    Args:
        cfg: the resolved experiment config (``algo`` one of ``RL_ALGOS``).
        run_dir: run folder (created). With ``resume``, it must hold this run's config.
        argv: the command to record in command.txt (default ``sys.argv``).
        resume: continue from the newest complete checkpoint (or start over if there is
            none).
        quiet: no progress bar or progress lines.

    Raises:
        RunError: another algorithm's or config's folder, a finished run (without
            ``resume``), a folder in use (``LockedError``, naming the holder's pid), or a
            learning curve that does not match the checkpoint.
    """
    if cfg.algo not in RL_ALGOS:
        raise RunError(f"config algo is {cfg.algo!r}; use `creep baseline {cfg.algo}`")
    require("train", "training", "torch", "stable_baselines3")  # one line, not a traceback
    check_runnable(cfg)
    check_budgets(cfg)  # limits of cost and floats no run can use, before the folder
    run = Path(run_dir)
    if is_finished(run) and not resume:
        raise RunError(f"{run} already holds a finished run; choose another --out")
    with lock_run(run):
        if is_finished(run):  # finished while we waited for the lock
            if resume:
                return read_evaluation(run)
            raise RunError(f"{run} already holds a finished run; choose another --out")
        if cfg.restarts.candidates > 1:
            from agents.restarts import train_restarts

            return train_restarts(cfg, run, argv, resume, quiet)
        done = learn(cfg, run, argv=argv, resume=resume, quiet=quiet)
        save_model(done.model, run / "model.zip")
        return final_evaluation(cfg, run, done, int(done.model.num_timesteps))
