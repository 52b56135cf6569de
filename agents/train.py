"""PPO, A2C, TD3 and SAC (stable-baselines3) on ``creep_env/CreepingGait-v0`` through its
native vector env (``algo`` in the config; PPO and A2C read the ``ppo`` section, TD3 and
SAC the ``offpolicy`` one).

One readable path from a config to a finished run folder (see ``agents.runs``):
seed everything, build the SB3 ``VecEnv`` adapter over the batched environment,
build PPO from ``cfg.ppo``, learn with a callback that logs the learning curve (the
deterministic policy evaluated at the evaluation betas), saves checkpoints and draws
the progress bar, then save the model and write the final evaluation.

Each episode is one step (a contextual bandit): the return is the reward, so
``gamma`` and ``gae_lambda`` only decide how much of the value estimate enters the
advantage. The Gaussian policy is unsquashed and SB3 clips its samples to the action
box, so the deterministic action (the mean, clipped) reaches the box edge exactly,
which the singular optimum needs (zero gap weights in the ordered encoding).

Resume: checkpoints are taken at rollout boundaries together with the torch RNG
state, the environment's generator state and the next observation, so a resumed run
continues exactly as the uninterrupted run would have (test_agents checks it).

A checkpoint is three files in ``checkpoints/``: ``step_<N>.zip`` (the model),
``step_<N>.rng.pt`` (the generators and the next observation) and the manifest
``step_<N>.json`` (steps, wall time, learning-curve rows so far, and the size and
SHA-256 of the other two). Each is written atomically, the manifest last, so a kill at
any moment leaves either a complete checkpoint or a torn one without a valid manifest;
resume takes the newest complete checkpoint and says which torn ones it skipped
(``latest_checkpoint``), then checks ``progress.csv`` against the manifest.

Restarts (``restarts.candidates`` > 1, docs/agents.md): each candidate is an ordinary
run in ``candidates/seed_<s>/`` that stops at ``restarts.select_at`` with a checkpoint;
the one with the best deterministic margin there is resumed to the end, so it is
exactly its uninterrupted run, and evaluated in the run folder.

TD3 and SAC (``algo: td3 | sac``) also save their replay buffer beside each checkpoint
(``step_<N>.buffer.pkl``, written before the manifest) and load it on resume. They
squash their actions with tanh: the deterministic action reaches the box edge only
where tanh saturates in float32, not exactly as the clipped Gaussian of PPO does.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import io
import json
import math
import re
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple, cast

import numpy as np

from agents import walk
from agents.config import (
    OFF_POLICY_ALGOS,
    RL_ALGOS,
    ExperimentConfig,
    PPOConfig,
    RestartsConfig,
    check_runnable,
    config_to_dict,
)
from agents.evaluate import PolicySource, curve_point, final_evaluation
from agents.runs import (
    ProgressLog,
    RunError,
    atomic_write_bytes,
    atomic_write_json,
    atomic_write_text,
    check_owner,
    curve_text,
    is_finished,
    lock_run,
    read_curve,
    write_header,
)

__all__ = [
    "candidate_config",
    "candidate_seeds",
    "kept_steps",
    "latest_checkpoint",
    "make_vec_env",
    "read_manifest",
    "save_checkpoint",
    "train",
]


def make_vec_env(cfg: ExperimentConfig, n_envs: int | None = None) -> Any:
    """The SB3 ``VecEnv`` over ``n_envs`` batched copies of the configured environment,
    with rewards multiplied by ``cfg.ppo.reward_scale``."""
    from stable_baselines3.common.vec_env import VecEnvWrapper

    from creep_env.envs.sb3 import CreepingGaitSB3VecEnv

    class ScaledReward(VecEnvWrapper):
        """Multiplies rewards by ``scale``; keeps the unscaled sum for the learning curve."""

        def __init__(self, venv: Any, scale: float) -> None:
            super().__init__(venv)
            self.scale = scale
            self.reward_sum = 0.0
            self.reward_count = 0

        def reset(self) -> Any:
            return self.venv.reset()

        def step_wait(self) -> Any:
            obs, rewards, dones, infos = self.venv.step_wait()
            self.reward_sum += float(np.sum(rewards, dtype=np.float64))
            self.reward_count += len(rewards)
            if self.scale != 1.0:
                rewards = (rewards * self.scale).astype(np.float32)
            return obs, rewards, dones, infos

        def take_reward_mean(self) -> float:
            mean = self.reward_sum / self.reward_count if self.reward_count else math.nan
            self.reward_sum, self.reward_count = 0.0, 0
            return mean

    if n_envs is not None:
        n = n_envs
    else:
        n = cfg.offpolicy.n_envs if cfg.algo in OFF_POLICY_ALGOS else cfg.ppo.n_envs
    if cfg.walking:
        from creep_env.envs.walk_sb3 import CreepingGaitWalkSB3VecEnv

        walking = CreepingGaitWalkSB3VecEnv(num_envs=n, **cfg.env_kwargs())
        return ScaledReward(walking, cfg.ppo.reward_scale)
    if cfg.env.id != "creep_env/CreepingGait-v0":
        raise RunError(
            f"env.id {cfg.env.id!r}: {cfg.algo} here runs on the batched "
            "creep_env/CreepingGait-v0 or creep_env/CreepingGaitWalk-v0 only"
        )
    base = CreepingGaitSB3VecEnv(num_envs=n, **cfg.env_kwargs())
    return ScaledReward(base, cfg.ppo.reward_scale)


def _policy_kwargs(cfg: ExperimentConfig) -> dict[str, Any]:
    import torch

    act = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[cfg.ppo.activation]
    arch = list(cfg.ppo.net_arch)
    scaled: dict[str, Any] = {}
    if cfg.ppo.scale_obs:
        from agents.policies import ScaledObs

        assert cfg.env.beta_range is not None  # checked by the config
        low, high = cfg.env.beta_range
        scaled = {
            "features_extractor_class": ScaledObs,
            "features_extractor_kwargs": {"low": float(low), "high": float(high)},
        }
    return {
        "net_arch": {"pi": arch, "vf": arch},
        "activation_fn": act,
        "log_std_init": cfg.ppo.log_std_init,
        "ortho_init": cfg.ppo.ortho_init,
        **({"squash_output": True} if cfg.ppo.squash_output else {}),
        **scaled,
    }


def _policy(cfg: ExperimentConfig) -> Any:
    """SB3's "MlpPolicy", or ``agents.policies.BoundedMeanPolicy`` (``ppo.bounded_mean``);
    with ``ppo.vf_learning_rate``, their ``agents.value_lr`` versions (two Adam groups)."""
    if cfg.ppo.vf_learning_rate is not None:
        from agents.value_lr import SplitBoundedMeanPolicy, SplitPolicy

        return SplitBoundedMeanPolicy if cfg.ppo.bounded_mean else SplitPolicy
    if not cfg.ppo.bounded_mean:
        return "MlpPolicy"
    from agents.policies import BoundedMeanPolicy

    return BoundedMeanPolicy


def _schedule(value: float, kind: str, log_std_span: float = 0.0) -> Any:
    """SB3's learning rate: ``value``, its linear decay to 0, or (``kind == "std"``) ``value``
    times ``exp(log_std_span * (1 - progress_remaining))``, which is proportional to the
    exploration std of ``ppo.log_std_final`` (``log_std_span = final - init``)."""
    from stable_baselines3.common.utils import LinearSchedule

    if kind == "std":
        return lambda remaining: value * math.exp(log_std_span * (1.0 - remaining))
    return LinearSchedule(value, 0.0, 1.0) if kind == "linear" else value


class LateStdLR:
    """``lr_schedule: std`` under a schedule that starts late (``ppo.log_std_anneal_start``):
    ``value`` while the log std is learned, then ``value`` times the scheduled std over
    the std at the schedule's start (the geometric mean over the action dimensions of
    ``state["anneal_from"]``, read when called, so a resumed run uses its restored
    origin)."""

    def __init__(self, value: float, cfg: ExperimentConfig, state: dict[str, Any]) -> None:
        self.value, self.cfg, self.state = value, cfg, state

    def __call__(self, remaining: float) -> float:
        origin = self.state.get("anneal_from")
        cfg = self.cfg
        steps = (1.0 - remaining) * cfg.total_steps
        s0 = anneal_start_steps(cfg)
        if origin is None or steps < s0 or cfg.ppo.log_std_final is None:
            return self.value
        frac = min(1.0, (steps - s0) / (cfg.total_steps - s0))
        span = cfg.ppo.log_std_final - float(np.mean(origin))
        return self.value * math.exp(span * frac)


def _learning_rate(cfg: ExperimentConfig, state: dict[str, Any]) -> Any:
    """The learning rate (schedule) of PPO and A2C from ``cfg.ppo``."""
    p = cfg.ppo
    if p.lr_schedule == "std" and p.log_std_anneal_start > 0.0:
        return LateStdLR(p.learning_rate, cfg, state)
    return _schedule(p.learning_rate, p.lr_schedule, _log_std_span(p))


def _log_std_span(p: PPOConfig) -> float:
    return 0.0 if p.log_std_final is None else p.log_std_final - p.log_std_init


def _vf_lr_schedule(cfg: ExperimentConfig) -> Any:
    p = cfg.ppo
    assert p.vf_learning_rate is not None
    from stable_baselines3.common.utils import ConstantSchedule

    sched = _schedule(p.vf_learning_rate, p.vf_lr_schedule)
    return sched if callable(sched) else ConstantSchedule(sched)


def _algorithm(cfg: ExperimentConfig) -> Any:
    """``algorithm_class(cfg.algo)``, or ``agents.value_lr.ValueLRPPO`` with
    ``ppo.vf_learning_rate``."""
    if cfg.algo == "ppo" and cfg.ppo.vf_learning_rate is not None:
        from agents.value_lr import ValueLRPPO

        return ValueLRPPO
    return algorithm_class(cfg.algo)


def algorithm_class(algo: str) -> Any:
    """The stable-baselines3 class of ``algo`` ('ppo', 'a2c', 'td3', 'sac')."""
    import stable_baselines3 as sb3

    if algo not in RL_ALGOS:
        raise RunError(f"algo {algo!r} is not trained by `creep train`; use `creep baseline`")
    return getattr(sb3, algo.upper())


def _on_policy_kwargs(cfg: ExperimentConfig, tb_dir: Path | None) -> dict[str, Any]:
    """The keyword arguments PPO and A2C take alike from the ``ppo`` section."""
    p = cfg.ppo
    buffer: dict[str, Any] = {}
    if p.discount_per_time:
        from agents.time_discount import TimeDiscountRolloutBuffer

        buffer["rollout_buffer_class"] = TimeDiscountRolloutBuffer
    return {
        **buffer,
        "gamma": p.gamma,
        "gae_lambda": p.gae_lambda,
        "ent_coef": p.ent_coef,
        "vf_coef": p.vf_coef,
        "max_grad_norm": p.max_grad_norm,
        "normalize_advantage": p.normalize_advantage,
        "use_sde": p.use_sde,
        "sde_sample_freq": p.sde_sample_freq,
        "policy_kwargs": _policy_kwargs(cfg),
        "tensorboard_log": None if tb_dir is None else str(tb_dir),
        "seed": cfg.seed,
        "device": "cpu",
        "verbose": 0,
    }


def _build_a2c(cfg: ExperimentConfig, venv: Any, tb_dir: Path | None, state: dict[str, Any]) -> Any:
    """A2C from the ``ppo`` section (the settings the two share)."""
    from stable_baselines3 import A2C

    p = cfg.ppo
    return A2C(
        _policy(cfg),
        venv,
        learning_rate=_learning_rate(cfg, state),
        n_steps=p.n_steps,
        **_on_policy_kwargs(cfg, tb_dir),
    )


def _build_off_policy(cfg: ExperimentConfig, venv: Any, tb_dir: Path | None) -> Any:
    """TD3 or SAC from the ``offpolicy`` section."""
    import torch
    from stable_baselines3 import SAC, TD3
    from stable_baselines3.common.noise import NormalActionNoise

    o = cfg.offpolicy
    act = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[o.activation]
    policy_kwargs: dict[str, Any] = {"net_arch": list(o.net_arch), "activation_fn": act}
    common: dict[str, Any] = {
        "learning_rate": _schedule(o.learning_rate, o.lr_schedule),
        "buffer_size": o.buffer_size,
        "learning_starts": o.learning_starts,
        "batch_size": o.batch_size,
        "tau": o.tau,
        "gamma": o.gamma,
        "train_freq": o.train_freq,
        "gradient_steps": o.gradient_steps,
        "policy_kwargs": policy_kwargs,
        "tensorboard_log": None if tb_dir is None else str(tb_dir),
        "seed": cfg.seed,
        "device": "cpu",
        "verbose": 0,
    }
    dim = int(np.prod(venv.action_space.shape))
    if cfg.algo == "td3":
        noise = None
        if o.action_noise > 0.0:
            noise = NormalActionNoise(np.zeros(dim), np.full(dim, o.action_noise))
        return TD3(
            "MlpPolicy",
            venv,
            action_noise=noise,
            policy_delay=o.policy_delay,
            target_policy_noise=o.target_policy_noise,
            target_noise_clip=o.target_noise_clip,
            **common,
        )
    return SAC(
        "MlpPolicy",
        venv,
        ent_coef="auto" if o.ent_coef is None else o.ent_coef,
        use_sde=o.use_sde,
        **common,
    )


def build_model(
    cfg: ExperimentConfig,
    venv: Any,
    tb_dir: Path | None,
    state: dict[str, Any] | None = None,
) -> Any:
    """The configured algorithm on ``venv`` (seeded with ``cfg.seed``): PPO or A2C from
    ``cfg.ppo``, TD3 or SAC from ``cfg.offpolicy``. ``state``: the run's state, which a
    late exploration schedule keeps its origin in (``_set_log_std``)."""
    state = {} if state is None else state
    if cfg.algo == "a2c":
        return _build_a2c(cfg, venv, tb_dir, state)
    if cfg.algo in OFF_POLICY_ALGOS:
        return _build_off_policy(cfg, venv, tb_dir)
    p = cfg.ppo
    extra: dict[str, Any] = {}
    if p.vf_learning_rate is not None:
        extra["vf_lr_schedule"] = _vf_lr_schedule(cfg)
    return _algorithm(cfg)(
        _policy(cfg),
        venv,
        **extra,
        learning_rate=_learning_rate(cfg, state),
        n_steps=p.n_steps,
        batch_size=p.batch_size,
        n_epochs=p.n_epochs,
        clip_range=p.clip_range,
        target_kl=p.target_kl,
        **_on_policy_kwargs(cfg, tb_dir),
    )


def anneal_start_steps(cfg: ExperimentConfig) -> float:
    """The step count at which the exploration schedule starts
    (``ppo.log_std_anneal_start * total_steps``)."""
    return cfg.ppo.log_std_anneal_start * cfg.total_steps


def scheduled_log_std(cfg: ExperimentConfig, env_steps: int, origin: Any = None) -> Any:
    """The log std that ``ppo.log_std_final`` prescribes after ``env_steps`` steps, or
    None while it is learned (no schedule, or before ``anneal_start_steps``): linear from
    ``origin`` at ``anneal_start_steps`` to ``ppo.log_std_final`` at ``total_steps``.
    ``origin`` (a float or one value per action dimension) is the learned log std at
    the start of the schedule; None: ``ppo.log_std_init``."""
    p = cfg.ppo
    if p.log_std_final is None or cfg.algo not in ("ppo", "a2c"):
        return None
    s0 = anneal_start_steps(cfg)
    if env_steps < s0:
        return None
    start = p.log_std_init if origin is None else origin
    frac = min(1.0, (env_steps - s0) / (cfg.total_steps - s0))
    return start + (p.log_std_final - start) * frac


def _set_log_std(model: Any, cfg: ExperimentConfig, state: dict[str, Any]) -> None:
    """Under an exploration schedule, from its start on, freeze the policy's log std (no
    gradient, so Adam leaves it alone) at its scheduled value for the current step
    count. A schedule that starts late (``ppo.log_std_anneal_start``) starts from the
    log std learned so far, kept in ``state["anneal_from"]`` (saved with checkpoints)."""
    import torch

    steps = int(model.num_timesteps)
    if scheduled_log_std(cfg, steps) is None:
        return
    log_std = model.policy.log_std
    if cfg.ppo.log_std_anneal_start > 0.0 and state.get("anneal_from") is None:
        state["anneal_from"] = log_std.detach().cpu().numpy().astype(np.float64).copy()
    value = scheduled_log_std(cfg, steps, state.get("anneal_from"))
    log_std.requires_grad_(False)
    if isinstance(value, float):
        log_std.data.fill_(value)
    else:
        log_std.data.copy_(torch.as_tensor(value, dtype=log_std.dtype))


# ------------------------------------------------------------------ checkpoints
_CKPT_RE = re.compile(r"^step_(\d{1,15})\.(zip|rng\.pt|buffer\.pkl|json)$")
_CKPT_PARTS = (".zip", ".rng.pt")
_BUFFER = ".buffer.pkl"
"""The replay buffer of TD3 and SAC, a third part of their checkpoints."""


def _digest(data: bytes) -> dict[str, Any]:
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def save_checkpoint(
    ckdir: Path, steps: int, model: Any, aux: dict[str, Any], meta: dict[str, Any]
) -> Path:
    """Write checkpoint ``step_<steps>`` into ``ckdir``: the model and ``aux`` (saved with
    ``torch.save``) atomically, then the manifest (``meta`` plus ``env_steps`` and the
    parts' sizes and hashes), atomically and last. Returns the manifest's path."""
    import torch

    ckdir.mkdir(parents=True, exist_ok=True)
    stem = f"step_{steps}"
    parts: dict[str, bytes] = {}
    buf = io.BytesIO()
    model.save(buf)
    parts[stem + ".zip"] = buf.getvalue()
    buf = io.BytesIO()
    torch.save(aux, buf)
    parts[stem + ".rng.pt"] = buf.getvalue()
    if hasattr(model, "save_replay_buffer"):  # TD3, SAC
        buf = io.BytesIO()
        model.save_replay_buffer(buf)
        parts[stem + _BUFFER] = buf.getvalue()
    for name, data in parts.items():
        atomic_write_bytes(ckdir / name, data)
    manifest = {**meta, "env_steps": steps, "files": {n: _digest(d) for n, d in parts.items()}}
    path = ckdir / f"{stem}.json"
    atomic_write_json(path, manifest)
    return path


def _manifest_problem(ckdir: Path, steps: int) -> tuple[dict[str, Any] | None, str]:
    """``(manifest, "")`` of a complete checkpoint, or ``(None, why not)``."""
    path = ckdir / f"step_{steps}.json"
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None, "no manifest"
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None, "unreadable manifest"
    if not isinstance(meta, dict) or meta.get("env_steps") != steps:
        return None, "manifest of another step"
    files = meta.get("files")
    extra = (_BUFFER,) if isinstance(files, dict) and f"step_{steps}{_BUFFER}" in files else ()
    for suffix in (*_CKPT_PARTS, *extra):
        name = f"step_{steps}{suffix}"
        try:
            data = (ckdir / name).read_bytes()
        except OSError:
            return None, f"{name} missing"
        if isinstance(files, dict):  # written by save_checkpoint
            if files.get(name) != _digest(data):
                return None, f"{name} does not match its manifest"
        elif not data:  # an older manifest without sizes: the part must at least be there
            return None, f"{name} is empty"
    return meta, ""


def latest_checkpoint(run_dir: Path, *, warn: bool = True) -> Path | None:
    """The newest *complete* checkpoint (its ``.zip``), or None.

    Newer torn checkpoints (a part or the manifest missing, empty or not matching, as a
    kill during a save leaves them) are skipped, each with a one-line warning on stderr.
    """
    ckdir = run_dir / "checkpoints"
    steps = sorted(
        {int(m.group(1)) for p in ckdir.glob("step_*") if (m := _CKPT_RE.match(p.name))},
        reverse=True,
    )
    for s in steps:
        meta, why = _manifest_problem(ckdir, s)
        if meta is not None:
            return ckdir / f"step_{s}.zip"
        if warn:
            print(
                f"creep: warning: {ckdir}: skipping torn checkpoint step_{s} ({why})",
                file=sys.stderr,
            )
    return None


def read_manifest(ckpt: Path) -> dict[str, Any]:
    """The manifest of a checkpoint found by ``latest_checkpoint`` (its ``.zip`` path)."""
    meta: dict[str, Any] = json.loads(ckpt.with_suffix(".json").read_text(encoding="utf-8"))
    return meta


def _make_callback(
    cfg: ExperimentConfig,
    run_dir: Path,
    log: ProgressLog,
    state: dict[str, Any],
    quiet: bool,
    until: int,
) -> Any:
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    betas = cfg.eval_betas()

    class RunCallback(BaseCallback):
        """Learning curve, checkpoints and progress bar."""

        def _on_training_start(self) -> None:
            from tqdm import tqdm

            self.bar = tqdm(
                total=cfg.total_steps,
                initial=self.num_timesteps,
                unit="step",
                desc=cfg.name,
                disable=quiet or not sys.stderr.isatty(),
                dynamic_ncols=True,
            )
            self.next_eval = (self.num_timesteps // cfg.log.eval_every + 1) * cfg.log.eval_every
            every = cfg.log.checkpoint_every
            self.next_ckpt = (self.num_timesteps // every + 1) * every if every else math.inf
            if self.num_timesteps == 0:
                self._log_row()

        def _wall(self) -> float:
            return float(state["wall_offset"] + time.perf_counter() - state["t0"])

        def _log_row(self) -> None:
            venv: Any = self.training_env
            mean = venv.take_reward_mean()
            if cfg.walking:
                row = walk.curve_point(self.model, cfg)
            else:
                row = curve_point(PolicySource(self.model), venv.unwrapped.venv.task, betas, cfg)
            row.update(env_steps=self.num_timesteps, wall_time=round(self._wall(), 3))
            row["train_reward_mean"] = "" if math.isnan(mean) else mean
            log.append(row)
            if row["success"] and state["first_success"] is None:
                state["first_success"] = (self.num_timesteps, self._wall())
            self.bar.set_postfix(ratio=f"{row['ratio_min']:.3f}", seq=row["sequences"])

        def _save_checkpoint(self) -> None:
            venv = cast(Any, self.training_env).unwrapped.venv
            aux = {
                "torch_rng": torch.get_rng_state(),
                "numpy_rng": np.random.get_state(),  # noqa: NPY002  (SB3 shuffles with it)
                "env_rng": venv.np_random.bit_generator.state,
                "env_beta": None if getattr(venv, "_beta", None) is None else venv._beta.copy(),
                "env_state": venv.get_state() if cfg.walking else None,
                "last_obs": self.model._last_obs,
                "last_episode_starts": self.model._last_episode_starts,
                "log_std_anneal_from": state.get("anneal_from"),
            }
            log.sync()
            meta = {
                "wall_time": self._wall(),
                "first_success": state["first_success"],
                "progress_rows": log.rows,
            }
            save_checkpoint(run_dir / "checkpoints", self.num_timesteps, self.model, aux, meta)

        def _on_rollout_start(self) -> None:
            # parameters are those after the last update; the next rollout starts here
            _set_log_std(self.model, cfg, state)
            due = self.num_timesteps >= self.next_eval
            if due:
                self._log_row()
                self.next_eval = (self.num_timesteps // cfg.log.eval_every + 1) * (
                    cfg.log.eval_every
                )
            if self.num_timesteps >= until:  # stop before this rollout steps the envs
                if not due:  # the selection reads the curve at this step
                    self._log_row()
                self._save_checkpoint()
                self.bar.close()
                raise _Stopped
            if self.num_timesteps >= self.next_ckpt:
                self._save_checkpoint()
                every = cfg.log.checkpoint_every
                self.next_ckpt = (self.num_timesteps // every + 1) * every

        def _on_step(self) -> bool:
            self.bar.update(self.training_env.num_envs)
            return True

        def _on_training_end(self) -> None:
            self._log_row()
            self.bar.close()

    return RunCallback()


def _restore(model: Any, venv: Any, ckpt: Path, seed: int, state: dict[str, Any]) -> None:
    """The generators, the next observation and the exploration schedule's origin
    (``state["anneal_from"]``) of checkpoint ``ckpt``."""
    import torch

    aux = torch.load(str(ckpt.with_suffix("")) + ".rng.pt", weights_only=False)
    torch.set_rng_state(aux["torch_rng"])
    np.random.set_state(aux["numpy_rng"])  # noqa: NPY002
    inner = venv.unwrapped.venv
    inner.reset(seed=seed)  # creates the generator, then restore its state
    inner.np_random.bit_generator.state = aux["env_rng"]
    if aux.get("env_state") is not None:
        inner.set_state(aux["env_state"])  # the walking machines, mid-episode
    else:
        inner._beta = aux["env_beta"]
    model._last_obs = aux["last_obs"]
    model._last_episode_starts = aux["last_episode_starts"]
    state["anneal_from"] = aux.get("log_std_anneal_from")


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
        quiet: no progress bar.

    Raises:
        RunError: another algorithm's or config's folder, a finished run (without
            ``resume``), a folder in use (``LockedError``, naming the holder's pid), or a
            learning curve that does not match the checkpoint.
    """
    if cfg.algo not in RL_ALGOS:
        raise RunError(f"config algo is {cfg.algo!r}; use `creep baseline {cfg.algo}`")
    check_runnable(cfg)
    run = Path(run_dir)
    if is_finished(run) and not resume:
        raise RunError(f"{run} already holds a finished run; choose another --out")
    with lock_run(run):
        return _train_locked(cfg, run, argv, resume, quiet)


class _Stopped(Exception):
    """Raised by the run callback at ``_learn``'s ``until``, before the next rollout."""


class _Learned(NamedTuple):
    """What ``_learn`` leaves: the model, seconds of training in all, and the first
    success ``(env steps, seconds)``."""

    model: Any
    wall_time: float
    first_success: tuple[int, float] | None


def _train_locked(
    cfg: ExperimentConfig, run: Path, argv: Sequence[str] | None, resume: bool, quiet: bool
) -> dict[str, Any]:
    if is_finished(run):
        if resume:
            return dict(json.loads((run / "evaluation.json").read_text(encoding="utf-8")))
        raise RunError(f"{run} already holds a finished run; choose another --out")
    if cfg.restarts.candidates > 1:
        return _train_restarts(cfg, run, argv, resume, quiet)
    done = _learn(cfg, run, argv, resume, quiet)
    _save_model(done.model, run / "model.zip")
    return _final_evaluation(cfg, run, done, int(done.model.num_timesteps))


def _final_evaluation(
    cfg: ExperimentConfig, run: Path, done: _Learned, env_steps: int
) -> dict[str, Any]:
    if cfg.walking:
        return walk.final_evaluation(
            cfg,
            run,
            done.model,
            env_steps=env_steps,
            wall_time=done.wall_time,
            first_success=done.first_success,
        )
    return final_evaluation(
        cfg,
        run,
        PolicySource(done.model),
        env_steps=env_steps,
        wall_time=done.wall_time,
        first_success=done.first_success,
        figure=cfg.eval.figure,
    )


def _learn(
    cfg: ExperimentConfig,
    run: Path,
    argv: Sequence[str] | None,
    resume: bool,
    quiet: bool,
    until: int | None = None,
) -> _Learned:
    """Learn into ``run`` (resuming from its newest checkpoint with ``resume``) for
    ``total_steps`` env steps, or, on the same schedules, only until ``until`` (the first
    rollout boundary at or past it), leaving a checkpoint there to resume from."""
    import torch
    from stable_baselines3.common.utils import set_random_seed

    check_owner(run, config_to_dict(cfg), restart=resume)
    torch.set_num_threads(cfg.torch_threads)
    ckpt = latest_checkpoint(run) if resume else None
    state: dict[str, Any] = {"t0": time.perf_counter(), "wall_offset": 0.0, "first_success": None}
    if ckpt is not None:
        meta = read_manifest(ckpt)
        start = int(meta["env_steps"])
        rows = meta.get("progress_rows")
        # rows past the checkpoint are dropped, a gap is refused (before anything is written)
        log = ProgressLog(
            run / "progress.csv",
            resume_from_steps=start,
            expect_rows=int(rows) if rows is not None else None,
        )
        state["wall_offset"] = float(meta["wall_time"])
        fs = meta.get("first_success")
        state["first_success"] = None if fs is None else (int(fs[0]), float(fs[1]))
    else:
        start = 0  # nothing saved yet (or a new run): start over in this folder
        log = ProgressLog(run / "progress.csv")
    write_header(run, config_to_dict(cfg), argv, resumed=resume and ckpt is not None)
    set_random_seed(cfg.seed)
    venv = make_vec_env(cfg)
    venv.seed(cfg.seed)
    tb_dir = run / "tb" if cfg.log.tensorboard else None
    if ckpt is not None:
        model = _algorithm(cfg).load(
            str(ckpt),
            env=venv,
            device="cpu",
            tensorboard_log=None if tb_dir is None else str(tb_dir),
        )
        if cfg.algo == "ppo" and cfg.ppo.vf_learning_rate is not None:
            model.vf_lr_schedule = _vf_lr_schedule(cfg)
        if isinstance(model.learning_rate, LateStdLR):  # read this run's state, not a copy
            model.learning_rate = LateStdLR(cfg.ppo.learning_rate, cfg, state)
            model._setup_lr_schedule()
        _restore(model, venv, ckpt, cfg.seed, state)
        buffer = ckpt.with_suffix(_BUFFER)
        if hasattr(model, "load_replay_buffer") and buffer.exists():
            model.load_replay_buffer(str(buffer))
    else:
        model = build_model(cfg, venv, tb_dir, state)
    end = cfg.total_steps if until is None else until
    callback: Any = _make_callback(cfg, run, log, state, quiet, end)
    if cfg.algo in ("ppo", "a2c") and cfg.ppo.discount_per_time:
        from agents.time_discount import TimeDiscountCallback

        callback = [callback, TimeDiscountCallback()]
    if start < min(end, cfg.total_steps):  # not already at its end
        with contextlib.suppress(_Stopped):  # reached `until`
            model.learn(
                total_timesteps=cfg.total_steps - start,
                callback=callback,
                reset_num_timesteps=ckpt is None,
                tb_log_name=cfg.algo.upper(),
            )
    wall = state["wall_offset"] + time.perf_counter() - state["t0"]
    venv.close()
    return _Learned(model, wall, state["first_success"])


def _save_model(model: Any, path: Path) -> None:
    buf = io.BytesIO()
    model.save(buf)
    atomic_write_bytes(path, buf.getvalue())


SELECTION = "selection.json"
"""A restarts run's choice: each candidate's seed, steps and deterministic mean margin at
the selection step, and the kept one (written once every candidate has stopped)."""


def candidate_seeds(cfg: ExperimentConfig) -> list[int]:
    """The restart candidates' seeds: independent streams of numpy's ``SeedSequence(seed)``."""
    state = np.random.SeedSequence(cfg.seed).generate_state(cfg.restarts.candidates)
    return [int(x) for x in state]


def kept_steps(cfg: ExperimentConfig) -> int:
    """The env steps the kept candidate trains in all: the budget less the others'."""
    r = cfg.restarts
    return cfg.total_steps - (r.candidates - 1) * r.select_at


def candidate_config(cfg: ExperimentConfig, seed: int) -> ExperimentConfig:
    """One restart candidate: an ordinary run of ``seed`` whose schedules span the kept
    candidate's steps (``restarts.schedule: kept``) or the whole budget (``budget``)."""
    steps = kept_steps(cfg) if cfg.restarts.schedule == "kept" else cfg.total_steps
    return dataclasses.replace(cfg, seed=seed, total_steps=steps, restarts=RestartsConfig())


def _stopped_at(sub: Path) -> tuple[int, float] | None:
    """``(env steps, seconds)`` of a candidate's checkpoint, or None if it has none."""
    ckpt = latest_checkpoint(sub, warn=False) if sub.is_dir() else None
    if ckpt is None:
        return None
    meta = read_manifest(ckpt)
    return int(meta["env_steps"]), float(meta["wall_time"])


def _margin_at(sub: Path, steps: int) -> float:
    rows = [r for r in read_curve(sub / "progress.csv") if r["env_steps"] == str(steps)]
    if not rows:
        raise RunError(f"{sub}: progress.csv has no row at the selection step {steps}")
    return float(rows[-1]["margin_mean"])


def _train_restarts(
    cfg: ExperimentConfig, run: Path, argv: Sequence[str] | None, resume: bool, quiet: bool
) -> dict[str, Any]:
    """Train every candidate to ``restarts.select_at`` (in ``candidates/seed_<s>/``),
    keep the one with the highest deterministic mean margin there (ties: the first), train
    it on until the budget is spent (``kept_steps``), and evaluate it in ``run``.
    Resumable at every stage: a stopped candidate is not trained again, the selection is
    written once."""
    check_owner(run, config_to_dict(cfg), restart=resume)
    subs = {s: run / "candidates" / f"seed_{s}" for s in candidate_seeds(cfg)}
    write_header(run, config_to_dict(cfg), argv, resumed=resume and (run / "candidates").exists())
    if (run / SELECTION).exists():
        selection = json.loads((run / SELECTION).read_text(encoding="utf-8"))
    else:
        rows = []
        select_at = cfg.restarts.select_at
        for k, (seed, sub) in enumerate(subs.items()):
            at = _stopped_at(sub)
            if at is None or at[0] < select_at:  # not started, or killed on the way
                if not quiet:
                    print(f"candidate {k + 1} of {len(subs)}: seed {seed}", file=sys.stderr)
                _learn(candidate_config(cfg, seed), sub, argv, sub.exists(), quiet, select_at)
                at = _stopped_at(sub)
            assert at is not None  # _learn left a checkpoint at its stop
            rows.append(
                {
                    "seed": seed,
                    "env_steps": at[0],
                    "wall_time": at[1],
                    "margin_mean": _margin_at(sub, at[0]),
                }
            )
        best = max(range(len(rows)), key=lambda i: (rows[i]["margin_mean"], -i))
        selection = {"kept_seed": rows[best]["seed"], "candidates": rows}
        atomic_write_json(run / SELECTION, selection)
    kept = int(selection["kept_seed"])
    done = _learn(candidate_config(cfg, kept), subs[kept], argv, True, quiet, kept_steps(cfg))
    _save_model(done.model, run / "model.zip")  # the run's model, for creep evaluate
    others = [c for c in selection["candidates"] if c["seed"] != kept]
    steps_before = sum(int(c["env_steps"]) for c in others)
    wall_before = sum(float(c["wall_time"]) for c in others)
    _shift_curve(subs[kept] / "progress.csv", run / "progress.csv", steps_before, wall_before)
    first = done.first_success
    if first is not None:
        first = (first[0] + steps_before, first[1] + wall_before)
    total = _Learned(done.model, done.wall_time + wall_before, first)
    return _final_evaluation(cfg, run, total, int(done.model.num_timesteps) + steps_before)


def _shift_curve(src: Path, dst: Path, steps: int, wall: float) -> None:
    """The kept candidate's learning curve, counted after the other candidates' steps and
    seconds (as if they had run first)."""
    rows = read_curve(src)
    for r in rows:
        r["env_steps"] = str(int(r["env_steps"]) + steps)
        r["wall_time"] = str(round(float(r["wall_time"]) + wall, 3))
    atomic_write_text(dst, curve_text(rows))
