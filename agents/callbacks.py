"""The run's SB3 callbacks, one job each, composed with ``CallbackList`` by
``agents.train``: the clock of the schedules, the learning curve, exact checkpoints,
and the progress display. They share no mutable dict: the checkpoint and progress
callbacks read the curve callback's public attributes.

The learning curve stays our own CSV writer rather than SB3's
``logger.configure(folder, ["csv", ...])``: progress.csv's columns and its
resume-truncation are read by ``creep compare`` and the committed results, and SB3's
CSV writer rewrites columns as keys appear; the metrics also go to SB3's logger, so
TensorBoard shows them next to SB3's own.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

from creep_env.extras import needs_extra

with needs_extra("train", "training"):
    from stable_baselines3.common.callbacks import BaseCallback

from agents.checkpoints import save_checkpoint
from agents.extensions import Clock, Extension
from agents.runs import ProgressLog

__all__ = [
    "CURVE_METRICS",
    "CheckpointCallback",
    "ClockCallback",
    "CurveCallback",
    "ProgressCallback",
    "WallClock",
    "next_multiple",
    "record_curve",
    "tensorboard_logger",
    "wandb_session",
]

CurvePoint = Callable[[Any, Any], dict[str, Any]]
"""``(model, training venv) -> row`` without env_steps, wall_time, train_reward_mean."""


CURVE_METRICS = ("margin_mean", "ratio_min", "success")
"""The learning-curve columns also recorded to SB3's logger (as ``curve/<name>``)."""


def record_curve(
    logger: Any,
    row: dict[str, Any],
    reward_mean: float,
    steps: int,
    scorer: Callable[[dict[str, Any]], float] | None = None,
) -> None:
    """Record one learning-curve row to an SB3 ``Logger`` and write it at ``steps``:
    ``curve/*``, the normalised score where one applies (``agents.scoring``) and the
    mean training return since the last row (one-step episodes: the mean reward; the
    walking env's step rewards)."""
    for key in CURVE_METRICS:
        logger.record(f"curve/{key}", float(row[key]))
    if scorer is not None:
        logger.record("curve/score", scorer(row))
    if not math.isnan(reward_mean):
        logger.record("curve/train_reward_mean", reward_mean)
    logger.dump(steps)


class _PurgingTensorBoard:
    """Factory of SB3's TensorBoard output whose writer purges from ``purge_step``."""

    @staticmethod
    def make(folder: Path, purge_step: int | None) -> Any:
        from stable_baselines3.common.logger import TensorBoardOutputFormat
        from torch.utils.tensorboard import SummaryWriter

        class Output(TensorBoardOutputFormat):
            def __init__(self) -> None:  # SB3's own, with torch's purge_step
                self.writer = SummaryWriter(log_dir=str(folder), purge_step=purge_step)
                self._is_closed = False

        return Output()


def tensorboard_logger(folder: Path, purge_step: int | None = None) -> Any:
    """SB3's ``Logger`` writing TensorBoard events into ``folder``. ``purge_step``: the
    step a resumed run continues from; TensorBoard then drops the events that the
    interrupted run wrote from there on, so each (tag, step) point appears once."""
    from stable_baselines3.common.logger import Logger

    return Logger(str(folder), [_PurgingTensorBoard.make(folder, purge_step)])


@contextlib.contextmanager
def wandb_session(
    settings: dict[str, Any] | None, run: Path, config: dict[str, Any]
) -> Iterator[list[Any]]:
    """Weights & Biases for one ``learn`` (``log.wandb``): ``wandb.init`` with
    ``settings`` syncing ``run/tb`` (a resume continues the same W&B run, its id the
    folder's name and config), and wandb's SB3 callback; yields the callbacks to add
    (none without ``settings``, or, with a one-line note, without the wandb package)."""
    if settings is None:
        yield []
        return
    try:
        import wandb
        from wandb.integration.sb3 import WandbCallback
    except ModuleNotFoundError:
        print("creep: note: log.wandb is set but wandb is not installed; skipped", file=sys.stderr)
        yield []
        return
    digest = hashlib.sha256(str(run.resolve()).encode()).hexdigest()[:12]
    init: dict[str, Any] = {"dir": str(run), "config": config, "sync_tensorboard": True}
    init |= {"resume": "allow", "id": f"{config['name']}-{digest}"}
    session = wandb.init(**{**init, **settings})
    try:
        yield [WandbCallback(verbose=0)]
    finally:
        session.finish()


def next_multiple(steps: int, every: int) -> int:
    """The first multiple of ``every`` after ``steps``."""
    return (steps // every + 1) * every


class WallClock:
    """Seconds of training, counting those of the runs this one resumes."""

    def __init__(self, offset: float = 0.0) -> None:
        self.offset, self.t0 = offset, time.perf_counter()

    def seconds(self) -> float:
        """Seconds so far."""
        return float(self.offset + time.perf_counter() - self.t0)


class ClockCallback(BaseCallback):
    """Keeps the schedules' ``Clock`` at the model's step count (SB3 reads the step size
    in ``train()``, after ``on_rollout_end``)."""

    def __init__(self, clock: Clock) -> None:
        super().__init__()
        self.clock = clock

    def _on_training_start(self) -> None:
        self.clock.steps = self.num_timesteps

    def _on_rollout_end(self) -> None:
        self.clock.steps = self.num_timesteps

    def _on_step(self) -> bool:
        return True


class CurveCallback(BaseCallback):
    """The learning curve: a row at step 0, at the first rollout boundary past every
    ``eval_every`` steps and at the end, appended to progress.csv and recorded to SB3's
    logger (``record_curve``), so TensorBoard shows it next to SB3's own metrics."""

    def __init__(
        self,
        log: ProgressLog,
        point: CurvePoint,
        eval_every: int,
        wall: WallClock,
        first_success: tuple[int, float] | None = None,
        scorer: Callable[[dict[str, Any]], float] | None = None,
    ) -> None:
        super().__init__()
        self.log, self.point, self.eval_every, self.wall = log, point, eval_every, wall
        self.first_success, self.scorer = first_success, scorer
        """``(env steps, seconds)`` of the first row that succeeded."""
        self.last_row: dict[str, Any] | None = None
        self.rows_logged = 0
        self._reward_sum, self._reward_count = 0.0, 0

    def _on_training_start(self) -> None:
        self.next_eval = next_multiple(self.num_timesteps, self.eval_every)
        if self.num_timesteps == 0:
            self._log_row()

    def _on_step(self) -> bool:
        rewards = self.locals["rewards"]
        self._reward_sum += float(np.sum(rewards, dtype=np.float64))
        self._reward_count += len(rewards)
        return True

    def _on_rollout_start(self) -> None:
        if self.num_timesteps >= self.next_eval:
            self._log_row()
            self.next_eval = next_multiple(self.num_timesteps, self.eval_every)

    def _on_training_end(self) -> None:
        self._log_row()

    def _take_reward_mean(self) -> float:
        n = self._reward_count
        mean = self._reward_sum / n if n else math.nan
        self._reward_sum, self._reward_count = 0.0, 0
        return mean

    def _log_row(self) -> None:
        mean = self._take_reward_mean()
        row = self.point(self.model, self.training_env)
        row.update(env_steps=self.num_timesteps, wall_time=round(self.wall.seconds(), 3))
        row["train_reward_mean"] = "" if math.isnan(mean) else mean
        self.log.append(row)
        self.last_row, self.rows_logged = row, self.rows_logged + 1
        if row["success"] and self.first_success is None:
            self.first_success = (self.num_timesteps, self.wall.seconds())
        record_curve(self.logger, row, mean, self.num_timesteps, self.scorer)


class CheckpointCallback(BaseCallback):
    """Exact checkpoints at the first rollout boundary past every ``every`` steps (0:
    none) and where the run stops before its ``horizon``: the model, the generators,
    the environment's state, the next observation and the extensions' states."""

    def __init__(
        self,
        ckdir: Path,
        every: int,
        horizon: int,
        curve: CurveCallback,
        extensions: list[Extension],
    ) -> None:
        super().__init__()
        self.ckdir, self.every, self.horizon = ckdir, every, horizon
        self.curve, self.extensions = curve, extensions

    def _on_training_start(self) -> None:
        every = self.every
        self.next_ckpt: float = next_multiple(self.num_timesteps, every) if every else math.inf

    def _on_rollout_start(self) -> None:
        if self.num_timesteps >= self.next_ckpt:
            self.save()
            self.next_ckpt = next_multiple(self.num_timesteps, self.every)

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        if self.num_timesteps < self.horizon:  # stopped early: resumable from here
            self.save()

    def save(self) -> None:
        """Write checkpoint ``step_<num_timesteps>``."""
        import torch

        inner: Any = getattr(self.training_env.unwrapped, "venv")  # noqa: B009  (our adapters)
        aux = {
            "torch_rng": torch.get_rng_state(),
            "numpy_rng": np.random.get_state(),  # noqa: NPY002  (SB3 shuffles with it)
            "env_rng": inner.np_random.bit_generator.state,
            "env_state": inner.get_state(),
            "last_obs": self.model._last_obs,
            "last_episode_starts": self.model._last_episode_starts,
            "extensions": {e.name: e.state_dict() for e in self.extensions},
        }
        log = self.curve.log
        log.sync()
        meta = {
            "wall_time": self.curve.wall.seconds(),
            "first_success": self.curve.first_success,
            "progress_rows": log.rows,
            "last_row": self.curve.last_row,
        }
        save_checkpoint(self.ckdir, self.num_timesteps, self.model, aux, meta)


class ProgressCallback(BaseCallback):
    """A progress bar on a terminal; elsewhere (a log file, a cluster job) one plain
    line per learning-curve row on stderr. Nothing with ``quiet``."""

    def __init__(self, name: str, total: int, curve: CurveCallback, quiet: bool) -> None:
        super().__init__()
        self.name, self.total, self.curve, self.quiet = name, total, curve, quiet
        self.tty = sys.stderr.isatty()

    def _on_training_start(self) -> None:
        from tqdm import tqdm

        self.bar = tqdm(
            total=self.total,
            initial=self.num_timesteps,
            unit="step",
            desc=self.name,
            disable=self.quiet or not self.tty,
            dynamic_ncols=True,
        )
        self.shown = 0
        self._show()

    def _on_step(self) -> bool:
        self.bar.update(self.training_env.num_envs)
        return True

    def _on_rollout_start(self) -> None:
        self._show()

    def _on_training_end(self) -> None:
        self._show()
        self.bar.close()

    def _show(self) -> None:
        row = self.curve.last_row
        if row is None or self.curve.rows_logged == self.shown:
            return
        self.shown = self.curve.rows_logged
        self.bar.set_postfix(ratio=f"{row['ratio_min']:.3f}", seq=row["sequences"])
        if not self.quiet and not self.tty:
            ok = "yes" if row["success"] else "no"
            print(
                f"{self.name}: {row['env_steps']:,} env steps, {row['wall_time']:.1f} s, "
                f"margin / optimum {row['ratio_min']:.4f}, success {ok}",
                file=sys.stderr,
                flush=True,
            )
