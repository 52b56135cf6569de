"""Experiment configuration: typed dataclasses, read from YAML and checked on load.

One ``ExperimentConfig`` describes one run (a PPO training or a baseline) from the
environment to the evaluation; the YAML files in ``configs/`` are instances of it.
Every field has a type, a default, a docstring (the ``doc`` metadata) and, where it
matters, a range; ``load_config`` rejects unknown keys, wrong types and values out of
range with one line that names the key and the file. The algorithm sections (``ppo``,
``offpolicy``) are the exception: besides their few fields they pass stable-baselines3's
keywords through, checked against the SB3 class's and its policy's signatures and left
at SB3's defaults where a config does not give them (``PPOConfig``, ``sb3_value``).

YAML 1.1 (PyYAML) reads ``1e6`` and ``3e-4`` as *strings* (a float needs a dot:
``1.0e+6``). Numeric fields therefore accept such strings explicitly, and an integer
field accepts ``1e6``, ``1_000_000`` or ``1000000.0`` when the value is integral, so a
budget written either way means the same number.

The loader is defensive: YAML aliases (``*name``, the "billion laughs" bomb) are
refused, files over ``MAX_CONFIG_BYTES`` and deeper than Python's recursion are a
clear error, error messages show a bounded ``repr`` of a value only after its type
was checked, a file that sets no key (or a config where every key has its default)
is refused, and ``check_runnable`` builds the environment once so that anything
wrong with a run shows before its folder exists.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
import operator
import re
import types
import typing
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from creep_env.extras import needs_extra, require

__all__ = [
    "ACTIVATIONS",
    "WALK_ENV_ID",
    "BaselineConfig",
    "ConfigError",
    "EnvConfig",
    "EvalConfig",
    "ExperimentConfig",
    "LogConfig",
    "OffPolicyConfig",
    "PPOConfig",
    "RestartsConfig",
    "algo_section",
    "applies",
    "apply_overrides",
    "buffer_bytes",
    "check_applicable",
    "check_runnable",
    "config_from_dict",
    "config_to_dict",
    "dump_config",
    "load_config",
    "parse_override",
    "sb3_parameters",
    "sb3_value",
    "translate_legacy",
]


class ConfigError(ValueError):
    """A configuration file or override is not valid (message names key and file)."""


def _f(default: Any, doc: str, **checks: Any) -> Any:
    """A dataclass field with a docstring and optional range checks.

    ``checks`` may hold ``ge``, ``gt``, ``le``, ``lt`` (numeric bounds, applied to
    every element of a list or tuple) and ``nonempty`` (for lists).
    """
    meta = {"doc": doc, **checks}
    if isinstance(default, list | dict):
        value = default
        return field(default_factory=lambda: copy.deepcopy(value), metadata=meta)
    return field(default=default, metadata=meta)


EncodingName = Literal["ordered", "raw"]
ENV_ID = "creep_env/CreepingGait-v0"
"""The environment whose settings ``creep_env.spec.TaskSpec`` checks."""
WALK_ENV_ID = "creep_env/CreepingGaitWalk-v0"
"""The walking env (``docs/walk.md``): settings checked by ``creep_env.spec.WalkSpec``
(``env.beta``, ``env.n_legs`` and ``env.kwargs``; no ``encoding``), trained by
``creep train`` and evaluated by ``agents.walk``."""
_ENV_KEYS = ("beta", "beta_range", "encoding", "n_legs", "geometry")
"""Settings with their own key in the env section (the others go in env.kwargs)."""
Algo = Literal["ppo", "a2c", "td3", "sac", "random", "cma", "oracle"]
RL_ALGOS: tuple[str, ...] = ("ppo", "a2c", "td3", "sac")
"""Algorithms trained by ``creep train`` (stable-baselines3); the others are baselines."""
OFF_POLICY_ALGOS: tuple[str, ...] = ("td3", "sac")
"""Trained from a replay buffer, with the ``offpolicy`` section's settings."""


@dataclass
class EnvConfig:
    """The environment ``creep_env/CreepingGait-v0`` and its keywords."""

    id: str = _f(ENV_ID, "Gymnasium id of the environment.")
    beta: float | None = _f(
        0.9, "Fixed duty factor (checked by the env's TaskSpec); null when beta_range is set."
    )
    beta_range: tuple[float, float] | None = _f(
        None,
        "Contextual task: beta drawn uniformly from [lo, hi] each episode (observed).",
    )
    encoding: EncodingName = _f("ordered", "Action encoding: 'ordered' or 'raw'.")  # noqa: RUF009  (a field() with docs)
    n_legs: int = _f(4, "Number of legs (even, 4 to MAX_LEGS = 8).")
    geometry: dict[str, Any] | None = _f(  # noqa: RUF009  (a field() with docs)
        None,
        "Body (LegGeometry): {hip_x: [one per leg], reach: r or [one per leg], "
        "half_width: h}; null: LegGeometry.default(n_legs).",
    )
    kwargs: dict[str, Any] = _f(  # noqa: RUF009  (a field() with docs)
        {}, "Further keywords passed to gym.make (margin options, key_actions, ...)."
    )


_SB3_DOC = (
    "SB3 keywords given in the section: the algorithm's constructor keywords and its "
    "MlpPolicy's (policy_kwargs), flat, passed as they are (activation_fn by name); "
    "what the section leaves out has SB3's default."
)


@dataclass
class PPOConfig:
    """The ``ppo`` section (``algo: ppo | a2c``): stable-baselines3 keywords passed
    through, and our few run settings and extension options.

    Every key that is not a field of this class is an SB3 keyword of the chosen class
    (``PPO`` or ``A2C``) or of its ``MlpPolicy`` (``net_arch``, ``activation_fn`` by name
    'tanh' / 'relu', ``log_std_init``, ``ortho_init``, ``squash_output`` ...): checked
    against their signatures on load, kept in ``sb3`` and passed as written; SB3's
    defaults apply to what a config leaves out (``n_steps`` 2048, A2C's
    ``learning_rate`` 7e-4 ...). The fields are ours: ``n_envs`` and ``lr_schedule``
    (run settings) and the options of ``agents.extensions``. On the gait-formula env
    episodes last one step (a contextual bandit): ``gamma`` and ``gae_lambda`` then only
    decide how much of the value estimate enters the advantage; on the walking env they
    are the usual discount and GAE weight (``configs/ppo_walk.yaml``).
    """

    n_envs: int = _f(64, "Environments stepped together (one vector env).", ge=1)
    lr_schedule: Literal["constant", "linear", "std"] = _f(
        "constant",
        "learning_rate's schedule: 'constant', 'linear' decay to 0 over total_steps, or "
        "'std': proportional to the scheduled exploration std (needs log_std_final; "
        "constant while the std is learned).",
    )
    vf_learning_rate: float | None = _f(
        None,
        "PPO: the value net's own Adam step size, decayed by vf_lr_schedule (null: the "
        "policy's learning_rate and lr_schedule).",
        gt=0.0,
    )
    vf_lr_schedule: Literal["constant", "linear"] = _f(
        "linear", "With vf_learning_rate: 'constant', or 'linear' decay to 0 over total_steps."
    )
    discount_per_time: bool = _f(
        False,
        "Semi-Markov discount: gamma per unit of env time, gamma ** dt between decisions "
        "dt apart (the env reports info['dt']; agents.time_discount). False: per step.",
    )
    log_std_final: float | None = _f(
        None,
        "Exploration schedule: the log std is not learned but moved linearly from "
        "log_std_init to this value over total_steps (null: learned, SB3's default).",
    )
    log_std_anneal_start: float = _f(
        0.0,
        "With log_std_final: the fraction of total_steps during which the log std is "
        "still learned; from then it moves linearly from its learned value to "
        "log_std_final (0: from log_std_init, over the whole run).",
        ge=0.0,
        lt=1.0,
    )
    bounded_mean: bool = _f(
        False, "The Gaussian's mean is tanh-bounded to [-1, 1] (samples still clipped)."
    )
    sb3: dict[str, Any] = _f({}, _SB3_DOC)  # noqa: RUF009  (a field() with docs)


@dataclass
class OffPolicyConfig:
    """The ``offpolicy`` section (``algo: td3 | sac``): stable-baselines3 keywords of
    ``TD3`` or ``SAC`` and of its ``MlpPolicy`` passed through (as in ``PPOConfig``; SB3's
    defaults apply to what it leaves out: ``gamma`` 0.99, TD3's ``net_arch`` [400, 300]
    ...), and our run settings. One-step episodes: ``gamma`` 0 makes the critic learn
    the reward itself."""

    n_envs: int = _f(4, "Environments stepped together (one vector env).", ge=1)
    lr_schedule: Literal["constant", "linear"] = _f(
        "constant", "learning_rate's schedule: 'constant', or 'linear' decay to 0 over total_steps."
    )
    action_noise: float | None = _f(
        None,
        "SB3's action_noise as the sd of a NormalActionNoise (null or 0: none, SB3's default).",
        ge=0.0,
    )
    sb3: dict[str, Any] = _f({}, _SB3_DOC)  # noqa: RUF009  (a field() with docs)


@dataclass
class BaselineConfig:
    """Search baselines on the same environment and budget (env steps = evaluations)."""

    batch_size: int = _f(256, "Random search: actions evaluated per vector-env step.", ge=1)
    cma_popsize: int | None = _f(None, "CMA-ES population (null: the cma default).", ge=2)
    cma_sigma0: float = _f(0.3, "CMA-ES initial step size, as a fraction of the box width.", gt=0)


@dataclass
class LogConfig:
    """What a run writes while it learns."""

    eval_every: int = _f(4096, "Env steps between learning-curve evaluations.", ge=1)
    checkpoint_every: int = _f(
        32768, "Env steps between checkpoints (0: none; model.zip is saved at the end).", ge=0
    )
    tensorboard: bool = _f(True, "Write TensorBoard logs under tb/.")
    wandb: dict[str, Any] | None = _f(  # noqa: RUF009  (a field() with docs)
        None,
        "Weights & Biases: wandb.init keywords, at least {project: NAME}; it syncs tb/ "
        "(needs tensorboard: true and the wandb package; without it, a one-line note).",
    )


@dataclass
class EvalConfig:
    """The final evaluation of the deterministic policy."""

    betas: list[float] | None = _f(  # noqa: RUF009  (a field() with docs)
        None,
        "Duty factors to evaluate at (null: env.beta, or a 12-point grid over beta_range); "
        "each in [1 - 1/n_legs, 1).",
        nonempty=True,
    )
    n_grid: int = _f(12, "Points of the default grid over beta_range.", ge=2)
    success_fraction: float = _f(
        0.99,
        "Success: the oracle's best sequence, margin >= this fraction of the optimum.",
        gt=0,
        le=1,
    )
    figure: bool = _f(True, "Draw gait.png (the learned gait next to Eq. 78's).")


@dataclass
class RestartsConfig:
    """Independent starts of one run, of which the best-scoring is kept (``agents.train``).

    Each candidate trains from its own seed (derived from ``seed``) for ``select_at``
    env steps; the one whose deterministic policy has the highest mean margin over the
    evaluation betas (the environment's reward, as in ``progress.csv``) is trained on.
    ``total_steps`` counts every candidate's steps, so the kept one trains
    ``total_steps - (candidates - 1) * select_at`` in all; ``schedule`` says whether its
    schedules span those steps or ``total_steps``.
    """

    candidates: int = _f(1, "Starts from seeds derived from `seed` (1: an ordinary run).", ge=1)
    select_at: int = _f(
        0,
        "With candidates > 1: env steps each candidate trains before the best is kept.",
        ge=0,
    )
    schedule: Literal["kept", "budget"] = _f(
        "kept",
        "What the schedules span: 'kept', the kept candidate's steps (its anneal ends with "
        "the budget); 'budget', total_steps (it stops when the budget is spent, before "
        "its anneal ends).",
    )


@dataclass
class ExperimentConfig:
    """One run: algorithm, budget, seed, environment, hyperparameters, logging, evaluation."""

    name: str = _f("default", "Name of the experiment (used for run folders and tables).")
    algo: Algo = _f("ppo", "'ppo', 'a2c', 'td3', 'sac', or a baseline: 'random', 'cma', 'oracle'.")  # noqa: RUF009  (a field() with docs)
    seed: int = _f(0, "Seed of everything random in the run (0 to 2**32 - 1).", ge=0, le=2**32 - 1)
    total_steps: int = _f(100_000, "Budget in environment steps (= episodes = evaluations).", ge=1)
    torch_threads: int = _f(1, "torch.set_num_threads for this run.", ge=1)
    env: EnvConfig = field(default_factory=EnvConfig, metadata={"doc": "Environment."})
    ppo: PPOConfig = field(default_factory=PPOConfig, metadata={"doc": "PPO (and A2C)."})
    offpolicy: OffPolicyConfig = field(
        default_factory=OffPolicyConfig, metadata={"doc": "TD3 and SAC."}
    )
    baseline: BaselineConfig = field(default_factory=BaselineConfig, metadata={"doc": "Baselines."})
    log: LogConfig = field(default_factory=LogConfig, metadata={"doc": "Logging."})
    eval: EvalConfig = field(default_factory=EvalConfig, metadata={"doc": "Evaluation."})
    restarts: RestartsConfig = field(
        default_factory=RestartsConfig, metadata={"doc": "Restarts (best of several starts)."}
    )

    # ----------------------------------------------------------------- derived
    @property
    def contextual(self) -> bool:
        """Whether beta is drawn per episode (``env.beta_range`` set)."""
        return self.env.beta_range is not None

    def eval_betas(self) -> list[float]:
        """The duty factors of the final evaluation."""
        if self.eval.betas is not None:
            return list(self.eval.betas)
        if self.env.beta_range is not None:
            lo, hi = self.env.beta_range
            n = self.eval.n_grid
            return [round(lo + (hi - lo) * k / (n - 1), 10) for k in range(n)]
        assert self.env.beta is not None
        return [self.env.beta]

    @property
    def walking(self) -> bool:
        """Whether the environment is the walking env (``WALK_ENV_ID``)."""
        return self.env.id == WALK_ENV_ID

    def env_kwargs(self) -> dict[str, Any]:
        """Keywords for ``gym.make`` / ``gym.make_vec``."""
        kw: dict[str, Any] = {"n_legs": self.env.n_legs}
        if not self.walking:  # the walking env has no encoding and one duty factor
            kw["encoding"] = self.env.encoding
        if self.env.beta_range is not None:
            kw["beta_range"] = tuple(self.env.beta_range)
        else:
            kw["beta"] = self.env.beta
        if self.env.geometry is not None:
            from creep_env.geometry import LegGeometry

            kw["geometry"] = LegGeometry.from_dict(self.env.geometry)
        kw.update(self.env.kwargs)
        return kw


# ------------------------------------------------------------------ validation
_NUMBER_RE = re.compile(r"^[+-]?(\d[\d_]*\.?[\d_]*|\.\d[\d_]*)([eE][+-]?\d+)?$")


def _where(path: str, source: str) -> str:
    return f"{source}: key '{path}'"


def _short(value: Any) -> str:
    """A bounded ``repr``: cheap for any value, however large or deeply nested."""
    import reprlib

    r = reprlib.Repr()
    r.maxlevel, r.maxlist, r.maxtuple, r.maxdict, r.maxset = 2, 4, 4, 4, 4
    r.maxstring, r.maxother = 40, 40
    return r.repr(value)


def _as_number(value: Any) -> float | None:
    """A float from a number or a numeric string such as '1e6' / '300_000', else None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, str) and _NUMBER_RE.match(value.strip()):
        try:
            return float(value.strip().replace("_", ""))
        except ValueError:  # pragma: no cover - the regex admits only floats
            return None
    return None


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is Literal:
        return " or ".join(repr(a) for a in typing.get_args(tp))
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type_name(a) for a in typing.get_args(tp))
    if origin is not None:
        args = ", ".join(_type_name(a) for a in typing.get_args(tp))
        return f"{origin.__name__}[{args}]"
    if tp is type(None):
        return "null"
    return str(getattr(tp, "__name__", tp))


class _Bad(ConfigError):
    """A wrong type; the message (with a bounded repr of the value) is built on demand."""

    def __init__(self, path: str, source: str, tp: Any, value: Any) -> None:
        super().__init__(path)
        self._args = (path, source, tp, value)

    def __str__(self) -> str:
        path, source, tp, value = self._args
        return (
            f"{_where(path, source)}: expected {_type_name(tp)}, got {_short(value)} "
            f"({type(value).__name__})"
        )


def _convert(value: Any, tp: Any, path: str, source: str) -> Any:
    """``value`` as type ``tp``, or ConfigError naming ``path`` and ``source``."""
    origin = typing.get_origin(tp)
    bad = _Bad(path, source, tp, value)
    if origin in (typing.Union, types.UnionType):
        return _convert_union(value, tp, bad, path, source)
    if origin is Literal:
        if value in typing.get_args(tp) and isinstance(value, str | int):
            return value
        raise bad
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        if not isinstance(value, Mapping):
            raise bad
        return _build(tp, value, path, source)
    if origin in (list, tuple):
        return _convert_sequence(value, tp, bad, path, source)
    if origin is dict:
        if not isinstance(value, Mapping) or not all(isinstance(k, str) for k in value):
            raise bad
        for k, v in value.items():  # env.kwargs: plain YAML scalars and short lists only
            _check_plain(v, f"{path}.{k}", source)
        return dict(value)
    return _convert_scalar(value, tp, bad, path, source)


def _convert_union(value: Any, tp: Any, bad: ConfigError, path: str, source: str) -> Any:
    """``X | None`` and other unions: the first member type that takes ``value``."""
    args = typing.get_args(tp)
    if value is None:
        if type(None) in args:
            return None
        raise bad
    for arg in args:
        if arg is type(None):
            continue
        try:
            return _convert(value, arg, path, source)
        except ConfigError:
            continue
    raise bad


def _convert_sequence(value: Any, tp: Any, bad: ConfigError, path: str, source: str) -> Any:
    """``list[X]`` (any length) and ``tuple[X, Y, ...]`` (that many values)."""
    if isinstance(value, str | bytes) or not isinstance(value, Sequence):
        raise bad
    if typing.get_origin(tp) is list:
        (item,) = typing.get_args(tp)
        return [_convert(v, item, f"{path}[{i}]", source) for i, v in enumerate(value)]
    items = typing.get_args(tp)
    if len(value) != len(items):
        raise ConfigError(f"{_where(path, source)}: expected {len(items)} values, got {len(value)}")
    return tuple(
        _convert(v, t, f"{path}[{i}]", source)
        for i, (v, t) in enumerate(zip(value, items, strict=True))
    )


def _convert_scalar(value: Any, tp: Any, bad: ConfigError, path: str, source: str) -> Any:
    """``bool`` (only true/false), ``int`` (integral numbers), ``float`` and ``str``."""
    if tp is bool or tp is str:
        if isinstance(value, tp):
            return value
        raise bad
    if tp is int:
        num = _as_number(value)
        if num is None or not math.isfinite(num) or num != math.floor(num):
            raise bad
        return int(num)
    if tp is float:
        num = _as_number(value)
        if num is None:
            raise bad
        return num
    raise ConfigError(f"{_where(path, source)}: unsupported type {tp!r}")  # pragma: no cover


def _check_plain(value: Any, path: str, source: str, depth: int = 0) -> None:
    """A keyword value for the environment: a number, string, bool, null, or a list of at
    most 64 of them (two levels deep), nothing bigger."""
    if value is None or isinstance(value, bool | int | float):
        return
    if isinstance(value, str):
        if len(value) > 1000:
            raise ConfigError(f"{_where(path, source)}: a string of {len(value)} characters")
        return
    if isinstance(value, list) and depth < 2 and len(value) <= 64:
        for i, v in enumerate(value):
            _check_plain(v, f"{path}[{i}]", source, depth + 1)
        return
    raise ConfigError(
        f"{_where(path, source)}: an environment keyword must be a number, string, bool or "
        f"a short list of them, got a {type(value).__name__}"
        + (f" of {len(value)} items" if isinstance(value, list | dict) else "")
    )


_RANGE_OPS: dict[str, Callable[[float, float], bool]] = {
    "ge": operator.ge,
    "gt": operator.gt,
    "le": operator.le,
    "lt": operator.lt,
}


def _check_range(value: Any, meta: Mapping[str, Any], path: str, source: str) -> None:
    if value is None:
        return
    values = list(value) if isinstance(value, list | tuple) else [value]
    if meta.get("nonempty") and not values:
        raise ConfigError(f"{_where(path, source)}: must not be empty")
    for v in values:
        if isinstance(v, bool) or not isinstance(v, int | float):
            continue
        if not math.isfinite(v):
            raise ConfigError(f"{_where(path, source)}: {v} is not finite")
        for op, text in (("ge", ">="), ("gt", ">"), ("le", "<="), ("lt", "<")):
            if op in meta and not _RANGE_OPS[op](v, meta[op]):
                raise ConfigError(
                    f"{_where(path, source)}: {v} is out of range (must be {text} {meta[op]})"
                )


def _build(cls: type[Any], data: Mapping[str, Any], prefix: str, source: str) -> Any:
    hints = typing.get_type_hints(cls)
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(names))
    if unknown:
        key = f"{prefix}.{unknown[0]}" if prefix else str(unknown[0])
        raise ConfigError(f"{source}: unknown key '{key}' (known: {', '.join(sorted(names))})")
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        path = f"{prefix}.{name}" if prefix else name
        converted = _convert(value, hints[name], path, source)
        _check_range(converted, names[name].metadata, path, source)
        kwargs[name] = converted
    return cls(**kwargs)


def _check_env(cfg: ExperimentConfig, source: str) -> None:
    """The env section, checked by the environment's own ``TaskSpec`` (its ranges are
    written there only); the error names the key of the setting at fault."""
    from creep_env.gait import GaitError
    from creep_env.spec import SettingError, TaskSpec, WalkSpec

    if "geometry" in cfg.env.kwargs:
        raise ConfigError(
            f"{_where('env.kwargs.geometry', source)}: give the body as env.geometry "
            "({hip_x: [...], reach: ..., half_width: ...})"
        )
    try:
        kwargs = cfg.env_kwargs()
    except GaitError as exc:
        raise ConfigError(f"{_where('env.geometry', source)}: {exc}") from None
    if cfg.env.id not in (ENV_ID, WALK_ENV_ID):
        return  # another environment checks its own keywords when it is made
    if cfg.walking and (cfg.env.beta_range is not None or cfg.eval.betas is not None):
        key = "env.beta_range" if cfg.env.beta_range is not None else "eval.betas"
        raise ConfigError(
            f"{_where(key, source)}: the walking env has one duty factor, env.beta, "
            "and is evaluated there"
        )
    if cfg.walking and cfg.env.encoding != "ordered":
        raise ConfigError(
            f"{_where('env.encoding', source)}: the walking env has no action encoding "
            "(docs/walk.md); leave env.encoding out"
        )
    try:
        spec = WalkSpec if cfg.walking else TaskSpec
        spec.from_kwargs(kwargs, who="env")
    except SettingError as exc:
        key = exc.setting.partition("[")[0]
        if key == "beta" and cfg.env.beta_range is not None:
            key = "beta_range"
        path = f"env.{key}" if key in _ENV_KEYS else "env.kwargs"
        raise ConfigError(f"{_where(path, source)}: {exc}") from None
    except ValueError as exc:  # an unknown key in env.kwargs
        raise ConfigError(f"{_where('env.kwargs', source)}: {exc}") from None


def _check_eval_betas(cfg: ExperimentConfig, source: str) -> None:
    """``eval.betas``: duty factors of ``TaskSpec`` (``check_beta``) at which creeping
    gaits exist (at least ``1 - 1/n_legs``: the evaluation compares with the best one)."""
    from creep_env.spec import SettingError, TaskSpec, check_beta

    if cfg.eval.betas is None:
        return
    try:
        spec = TaskSpec(n_legs=cfg.env.n_legs, encoding="raw", beta=0.5)
    except SettingError as exc:
        raise ConfigError(f"{_where('env.n_legs', source)}: {exc}") from None
    path = _where("eval.betas", source)
    for b in cfg.eval.betas:
        try:
            check_beta(spec, b, "eval.betas")
        except SettingError as exc:
            raise ConfigError(f"{path}: {exc}") from None
        if b < spec.creeping_threshold:
            raise ConfigError(
                f"{path}: {b} is below the creeping threshold 1 - 1/n = "
                f"{spec.creeping_threshold:g} of {spec.n_legs} legs (Eq. 35-37): the evaluation "
                "compares with the best creeping gait"
            )


_NAME_RE = re.compile(r"^[A-Za-z0-9_+-][A-Za-z0-9_.+-]{0,99}$")
"""A config name: one path component that stays inside its parent (no '.', '..' or
hidden names), at most 100 characters."""


def _check_consistency(cfg: ExperimentConfig, source: str) -> None:
    """The rules between keys that the type and range checks cannot see."""
    env = cfg.env
    if (env.beta is None) == (env.beta_range is None):
        raise ConfigError(
            f"{_where('env.beta', source)}: set exactly one of env.beta and env.beta_range "
            "(use env.beta: null with a range)"
        )
    _check_env(cfg, source)
    _check_eval_betas(cfg, source)
    _check_on_policy(cfg, source)
    _check_extensions(cfg, source)
    _check_log(cfg, source)
    if not _NAME_RE.match(cfg.name):
        raise ConfigError(
            f"{_where('name', source)}: {_short(cfg.name)} must be letters, digits and _ . + - "
            "(not starting with a dot; it names the run folder runs/NAME)"
        )
    _check_restarts(cfg, source)
    if cfg.contextual and cfg.algo in ("random", "cma"):
        raise ConfigError(
            f"{_where('algo', source)}: the {cfg.algo} baseline searches one gait, it needs a "
            "fixed env.beta, not env.beta_range"
        )


def _check_log(cfg: ExperimentConfig, source: str) -> None:
    """``log.wandb`` names a project and syncs the TensorBoard logs."""
    w = cfg.log.wandb
    if w is None:
        return
    if not isinstance(w.get("project"), str) or not w["project"]:
        raise ConfigError(f"{_where('log.wandb', source)}: needs project: NAME")
    if not cfg.log.tensorboard:
        raise ConfigError(
            f"{_where('log.wandb', source)}: syncs the TensorBoard logs; set log.tensorboard: true"
        )


def _check_on_policy(cfg: ExperimentConfig, source: str) -> None:
    """PPO's rollout and minibatches, and gSDE's squashing (SB3 itself only warns, or
    fails once the model is built)."""
    if cfg.algo not in ("ppo", "a2c") or sb3_parameters(cfg.algo) is None:
        return
    rollout = cfg.ppo.n_envs * int(sb3_value(cfg, "n_steps"))
    batch = int(sb3_value(cfg, "batch_size")) if cfg.algo == "ppo" else 1
    if rollout % batch:
        raise ConfigError(
            f"{_where('ppo.batch_size', source)}: {batch} does not divide the "
            f"rollout n_envs * n_steps = {rollout}"
        )
    if cfg.algo == "ppo" and rollout < 2:
        raise ConfigError(f"{_where('ppo.n_envs', source)}: n_envs * n_steps must be >= 2")
    if sb3_value(cfg, "squash_output") and not sb3_value(cfg, "use_sde"):
        raise ConfigError(
            f"{_where('ppo.squash_output', source)}: needs ppo.use_sde: true (SB3 squashes "
            "only gSDE policies)"
        )


def _check_extensions(cfg: ExperimentConfig, source: str) -> None:
    """The options of ``agents.extensions``: what each needs."""
    p = cfg.ppo
    use_sde = bool(p.sb3.get("use_sde", False))  # SB3's default: False
    if p.bounded_mean and use_sde:
        raise ConfigError(
            f"{_where('ppo.bounded_mean', source)}: is for the plain Gaussian policy, not "
            "with ppo.use_sde: true"
        )
    if p.lr_schedule == "std" and p.log_std_final is None:
        raise ConfigError(
            f"{_where('ppo.lr_schedule', source)}: 'std' follows the exploration schedule; "
            "set ppo.log_std_final"
        )
    if p.log_std_anneal_start > 0.0 and p.log_std_final is None:
        raise ConfigError(
            f"{_where('ppo.log_std_anneal_start', source)}: starts the exploration "
            "schedule; set ppo.log_std_final"
        )
    if p.discount_per_time and not cfg.walking:
        raise ConfigError(
            f"{_where('ppo.discount_per_time', source)}: needs an env that reports the "
            f"time between decisions ({WALK_ENV_ID}), not {cfg.env.id}"
        )
    if p.vf_learning_rate is not None and cfg.algo != "ppo":
        raise ConfigError(
            f"{_where('ppo.vf_learning_rate', source)}: a separate value-net step size is "
            f"for algo: ppo, not {cfg.algo}"
        )
    if p.log_std_final is not None and use_sde:
        raise ConfigError(
            f"{_where('ppo.log_std_final', source)}: the schedule is for the plain Gaussian "
            "policy; set ppo.use_sde: false or ppo.log_std_final: null"
        )


SECTION_ALGOS: dict[str, tuple[str, ...]] = {
    "ppo": ("ppo", "a2c"),
    "offpolicy": OFF_POLICY_ALGOS,
    "baseline": ("random", "cma"),
}
"""The algorithms that read each algorithm section."""
OWN_KEYS: dict[str, tuple[str, ...]] = {
    **dict.fromkeys(("ppo.n_envs", "ppo.lr_schedule", "ppo.bounded_mean"), ("ppo", "a2c")),
    **dict.fromkeys(
        ("ppo.log_std_final", "ppo.log_std_anneal_start", "ppo.discount_per_time"), ("ppo", "a2c")
    ),
    **dict.fromkeys(("ppo.vf_learning_rate", "ppo.vf_lr_schedule"), ("ppo",)),
    **dict.fromkeys(
        ("offpolicy.n_envs", "offpolicy.lr_schedule", "offpolicy.action_noise"), OFF_POLICY_ALGOS
    ),
    "baseline.batch_size": ("random",),
    "baseline.cma_popsize": ("cma",),
    "baseline.cma_sigma0": ("cma",),
}
"""Keys of the algorithm sections that are not SB3 keywords (run settings, extensions,
``action_noise`` as a number), with the algorithms they apply to; every other key of
``ppo`` and ``offpolicy`` is an SB3 keyword, checked against the signatures of the
algorithm and its ``MlpPolicy`` (``sb3_parameters``)."""

SET_BY_THE_RUN: dict[str, str] = {
    "policy": "the run builds MlpPolicy",
    "env": "the env section",
    "policy_kwargs": "write the policy keywords flat in the section",
    "seed": "the top-level seed",
    "device": "runs train on the CPU",
    "verbose": "--quiet",
    "tensorboard_log": "log.tensorboard",
    "_init_setup_model": "internal to SB3",
    "observation_space": "the env",
    "action_space": "the env",
    "lr_schedule": "the section's lr_schedule",
    "rollout_buffer_class": "a class, not a config value",
    "replay_buffer_class": "a class, not a config value",
    "features_extractor_class": "a class, not a config value",
    "optimizer_class": "a class, not a config value",
}
"""SB3 keywords a config cannot pass, with why (the run sets them, or they take a class)."""
ACTIVATIONS: dict[str, str] = {
    "tanh": "Tanh",
    "relu": "ReLU",
    "elu": "ELU",
    "leaky_relu": "LeakyReLU",
    "gelu": "GELU",
    "silu": "SiLU",
}
"""``activation_fn`` by name: the ``torch.nn`` class of each."""


_POSITIVE, _UNIT, _NON_NEGATIVE = {"gt": 0.0}, {"ge": 0.0, "le": 1.0}, {"ge": 0.0}
SB3_RANGES: dict[str, dict[str, float]] = {
    "learning_rate": _POSITIVE,
    "clip_range": _POSITIVE,
    "max_grad_norm": _POSITIVE,
    "target_kl": _POSITIVE,
    "gamma": _UNIT,
    "gae_lambda": _UNIT,
    "ent_coef": _NON_NEGATIVE,
    "vf_coef": _NON_NEGATIVE,
    "learning_starts": _NON_NEGATIVE,
    **{key: {"ge": 1} for key in ("n_steps", "batch_size", "n_epochs", "buffer_size")},
    **{key: {"ge": 1} for key in ("train_freq", "policy_delay")},
    **{key: {"ge": -1} for key in ("gradient_steps", "sde_sample_freq")},
    "tau": {"gt": 0.0, "le": 1.0},
}
"""Ranges of the SB3 keywords whose bad values SB3 does not catch itself with a clear
message (checked on load; SB3's own value, its default, is never re-declared)."""


@functools.cache
def sb3_parameters(algo: str) -> dict[str, tuple[str, Any]] | None:
    """``{keyword: (owner, SB3's default)}`` of the SB3 class of ``algo`` (owner
    ``'algo'``) and of its ``MlpPolicy`` (owner ``'policy'``; the algorithm's own
    ``use_sde`` wins), without ``SET_BY_THE_RUN`` (None: SB3 is not installed)."""
    import inspect

    try:
        import stable_baselines3 as sb3
    except ModuleNotFoundError:  # pragma: no cover - baselines-only installs
        return None
    cls = getattr(sb3, algo.upper())
    out: dict[str, tuple[str, Any]] = {}
    for owner, target in (("policy", cls.policy_aliases["MlpPolicy"]), ("algo", cls)):
        for name, par in inspect.signature(target).parameters.items():
            if name in SET_BY_THE_RUN or par.kind in (par.VAR_POSITIONAL, par.VAR_KEYWORD):
                continue
            out[name] = (owner, None if par.default is par.empty else par.default)
    return out


def algo_section(cfg: ExperimentConfig) -> PPOConfig | OffPolicyConfig:
    """The algorithm section that ``cfg.algo`` reads (``ppo`` or ``offpolicy``)."""
    return cfg.offpolicy if cfg.algo in OFF_POLICY_ALGOS else cfg.ppo


def sb3_value(cfg: ExperimentConfig, key: str) -> Any:
    """The SB3 keyword ``key`` of the run: as its algorithm section gives it, else SB3's
    default for ``cfg.algo`` (KeyError: not a keyword of that algorithm)."""
    given = algo_section(cfg).sb3
    if key in given:
        return given[key]
    params = sb3_parameters(cfg.algo)
    if params is None or key not in params:
        raise KeyError(f"{key} is not a keyword of stable_baselines3.{cfg.algo.upper()}")
    return params[key][1]


def _sb3_plain(value: Any, path: str, source: str, depth: int = 0) -> None:
    """An SB3 keyword's value from YAML: scalars, lists and string-keyed mappings
    (``net_arch: {pi: [64], vf: [64]}``), three levels at most."""
    if value is None or isinstance(value, bool | int | float | str):
        return
    if depth < 3 and isinstance(value, list) and len(value) <= 64:
        for i, v in enumerate(value):
            _sb3_plain(v, f"{path}[{i}]", source, depth + 1)
        return
    if depth < 3 and isinstance(value, Mapping) and all(isinstance(k, str) for k in value):
        for k, v in value.items():
            _sb3_plain(v, f"{path}.{k}", source, depth + 1)
        return
    raise ConfigError(f"{_where(path, source)}: not a plain YAML value ({type(value).__name__})")


def _convert_sb3(key: str, value: Any, default: Any, path: str, source: str) -> Any:
    """An SB3 keyword's value, typed by SB3's default where it has one (a bool, an
    integer or a float; '3e-4' read as a number), else as written."""
    bad = _Bad(path, source, type(default), value)
    if key == "activation_fn":
        if value not in ACTIVATIONS:
            raise ConfigError(
                f"{_where(path, source)}: {_short(value)} is not one of {', '.join(ACTIVATIONS)}"
            )
        return value
    if key == "net_arch" and value is not None:
        return _convert_net_arch(value, path, source)
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise bad
        return value
    if isinstance(default, int | float) and not isinstance(value, bool):
        converted = _convert_scalar(value, type(default), bad, path, source)
    else:
        num = _as_number(value) if isinstance(value, str) else None
        converted = value if num is None else num
        _sb3_plain(converted, path, source)
    _check_range(converted, SB3_RANGES.get(key, {}), path, source)
    return converted


def _convert_net_arch(value: Any, path: str, source: str) -> Any:
    """``net_arch``: hidden layer sizes, a list (shared by the nets) or a mapping of
    lists by net (``{pi: [...], vf: [...]}``, ``{pi: [...], qf: [...]}``)."""
    if isinstance(value, Mapping):
        return {str(k): _convert_net_arch(v, f"{path}.{k}", source) for k, v in value.items()}
    sizes: list[int] = _convert(value, list[int], path, source)
    _check_range(sizes, {"ge": 1}, path, source)
    return sizes


def _sb3_unknown(key: str, algos: Sequence[str], path: str, source: str) -> ConfigError:
    """The one-line error of a key that no SB3 class of ``algos`` takes."""
    import difflib

    names = " or ".join(f"stable_baselines3.{a.upper()}" for a in algos)
    if key in SET_BY_THE_RUN:
        return ConfigError(f"{_where(path, source)}: set by the run ({SET_BY_THE_RUN[key]})")
    known = set().union(*((sb3_parameters(a) or {}) for a in algos))
    close = difflib.get_close_matches(key, sorted(known), n=1)
    hint = f"; did you mean '{close[0]}'?" if close else ""
    return ConfigError(
        f"{source}: unknown key '{path}': not a keyword of {names} or its MlpPolicy "
        f"(algo: {algos[0] if len(algos) == 1 else ', '.join(algos)}){hint}"
    )


_SECTIONS: dict[str, type[Any]] = {"ppo": PPOConfig, "offpolicy": OffPolicyConfig}
"""The algorithm sections that pass SB3 keywords through, and their own fields."""


def _split_sb3(data: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """``data`` with only the own keys in its algorithm sections, and the other keys
    (SB3 keywords, checked once the algorithm is known) of each section."""
    out, passed = dict(data), {}
    for section, cls in _SECTIONS.items():
        block = out.get(section)
        if not isinstance(block, Mapping):
            continue
        own = {f.name for f in dataclasses.fields(cls)} - {"sb3"}
        out[section] = {k: v for k, v in block.items() if k in own}
        passed[section] = {k: v for k, v in block.items() if k not in own}
    return out, passed


def _check_sb3(cfg: ExperimentConfig, passed: Mapping[str, Mapping[str, Any]], source: str) -> None:
    """Check each passed SB3 keyword against the signatures of the section's algorithm
    (all of the section's algorithms when ``cfg.algo`` does not read it) and keep it,
    typed, in the section's ``sb3``."""
    for section, block in passed.items():
        algos = (cfg.algo,) if cfg.algo in SECTION_ALGOS[section] else SECTION_ALGOS[section]
        tables = [sb3_parameters(a) for a in algos]
        kept: dict[str, Any] = {}
        for key, value in block.items():
            path = f"{section}.{key}"
            if not isinstance(key, str):
                raise ConfigError(f"{_where(path, source)}: a key must be a string")
            if any(t is None for t in tables):  # pragma: no cover - no SB3: kept as written
                kept[key] = value
                continue
            found = [t[key] for t in tables if t is not None and key in t]
            if not found:
                raise _sb3_unknown(key, algos, path, source)
            kept[key] = _convert_sb3(key, value, found[0][1], path, source)
        getattr(cfg, section).sb3 = kept


def applies(algo: str, dotted: str) -> bool:
    """Whether the algorithm-section key ``section.key`` is read by ``algo``."""
    section, _, key = dotted.partition(".")
    if algo not in SECTION_ALGOS.get(section, (algo,)):
        return False
    if not key or dotted in OWN_KEYS or section not in ("ppo", "offpolicy"):
        return algo in OWN_KEYS.get(dotted, (algo,))
    names = sb3_parameters(algo)
    return names is None or key in names


def check_applicable(
    data: Mapping[str, Any], algo: str, source: str, *, reused: bool = False
) -> None:
    """Refuse a key of an algorithm section in ``data`` (a config file with its
    overrides) that ``algo`` does not read: never ignored silently. ``reused``: the
    algorithm was overridden (``creep baseline random --config ppo.yaml`` runs a
    baseline on a PPO config's env and budget), so the sections of the file's own
    algorithm that ``algo`` does not read are passed over; keys of a section it reads
    are still checked."""
    for section in SECTION_ALGOS:
        block = data.get(section)
        if block is None:
            continue
        if not applies(algo, section):
            if reused:
                continue
            raise ConfigError(
                f"{_where(section, source)}: algo: {algo} does not read the {section} section "
                f"(it is for {', '.join(SECTION_ALGOS[section])})"
            )
        if not isinstance(block, Mapping):
            continue  # the type check names it
        for key in block:
            if not applies(algo, f"{section}.{key}"):
                raise ConfigError(
                    f"{_where(f'{section}.{key}', source)}: does not apply to algo: {algo} "
                    f"({_why_not(algo, section, str(key))})"
                )


def _why_not(algo: str, section: str, key: str) -> str:
    dotted = f"{section}.{key}"
    if dotted in OWN_KEYS:
        return f"it is for {', '.join(OWN_KEYS[dotted])}"
    return f"not a keyword of stable_baselines3.{algo.upper()}"


def _check_restarts(cfg: ExperimentConfig, source: str) -> None:
    k, at = cfg.restarts.candidates, cfg.restarts.select_at
    if k == 1:
        return
    if cfg.algo not in RL_ALGOS:
        raise ConfigError(
            f"{_where('restarts.candidates', source)}: restarts are for trained algorithms "
            f"({', '.join(RL_ALGOS)}), not {cfg.algo}"
        )
    if at <= 0 or k * at >= cfg.total_steps:
        raise ConfigError(
            f"{_where('restarts.select_at', source)}: {at} must be > 0 and leave the kept "
            f"candidate steps past it: candidates * select_at = {k * at} must be < "
            f"total_steps = {cfg.total_steps}"
        )
    if cfg.algo not in ("ppo", "a2c"):
        return
    rollout = cfg.ppo.n_envs * int(sb3_value(cfg, "n_steps"))
    if at % rollout:
        raise ConfigError(
            f"{_where('restarts.select_at', source)}: {at} is not a whole number of "
            f"rollouts of n_envs * n_steps = {rollout} env steps"
        )


REMOVED_KEYS: dict[str, Any] = {"ppo.scale_obs": False, "ppo.reward_scale": 1.0}
"""Keys of configs written before issue 22 that no longer exist, with the value under
which the old config means what the current one does (the run folders of that time
recorded every key, at its default where unused)."""


LEGACY_NAMES: dict[str, str] = {"activation": "activation_fn"}
"""Keys of the algorithm sections renamed to SB3's name when SB3's keywords became
passed through (issue 22), read under their old name in old run folders."""


def _legacy_sb3_names(data: Mapping[str, Any], algo: str) -> dict[str, Any]:
    """The ``ppo`` and ``offpolicy`` sections of an old run folder's config in SB3's
    names (``LEGACY_NAMES``), without the values that only meant SB3's default
    (``offpolicy.ent_coef: null`` was SAC's 'auto') or that ``algo`` ignored then
    (``offpolicy.action_noise`` was TD3's only)."""
    out: dict[str, Any] = {}
    for section in ("ppo", "offpolicy"):
        block = data.get(section)
        if not isinstance(block, Mapping):
            continue
        renamed = {LEGACY_NAMES.get(str(k), k): v for k, v in block.items()}
        if section == "offpolicy" and renamed.get("ent_coef", "auto") is None:
            del renamed["ent_coef"]
        if section == "offpolicy" and algo != "td3":
            renamed.pop("action_noise", None)
        out[section] = renamed
    return out


def translate_legacy(data: Mapping[str, Any], source: str = "<config>") -> dict[str, Any]:
    """A config of an old run folder (its ``config.yaml``) in today's schema: the
    sections and keys its algorithm does not read dropped (the old code recorded them
    all), and the keys of ``REMOVED_KEYS`` dropped where they hold their neutral value
    (a removed option that was used is a ``ConfigError``)."""
    out = dict(data)
    if all(isinstance(out.get(s), Mapping) for s in (*SECTION_ALGOS, "restarts")):
        # every section: the config.yaml of a run folder written before issue 22, which
        # recorded the sections its algorithm does not read (at their defaults)
        algo = str(out.get("algo", ExperimentConfig.algo))
        out.update(_legacy_sb3_names(out, algo))
        for section in SECTION_ALGOS:
            if not applies(algo, section):
                del out[section]
            else:
                block = out[section]
                out[section] = {k: v for k, v in block.items() if applies(algo, f"{section}.{k}")}
    for dotted, neutral in REMOVED_KEYS.items():
        section, key = dotted.split(".")
        block = out.get(section)
        if not isinstance(block, Mapping) or key not in block:
            continue
        if block[key] != neutral:
            raise ConfigError(
                f"{_where(dotted, source)}: this option was removed (issue 22: no maintained "
                f"config used it); only its neutral value {neutral!r} is read"
            )
        out[section] = {k: v for k, v in block.items() if k != key}
    return out


def config_from_dict(data: Mapping[str, Any], source: str = "<config>") -> ExperimentConfig:
    """Build and check an ``ExperimentConfig`` from a (YAML-loaded) mapping (a config of
    an old run folder is translated first, ``translate_legacy``)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: the top level must be a mapping of keys, got {data!r}")
    data = translate_legacy(data, source)
    env = data.get("env")
    if isinstance(env, Mapping) and env.get("beta_range") is not None and "beta" not in env:
        # a contextual config need not write ``beta: null``
        data = {**data, "env": {**env, "beta": None}}
    data, passed = _split_sb3(data)
    cfg: ExperimentConfig = _build(ExperimentConfig, data, "", source)
    _check_sb3(cfg, passed, source)
    _check_consistency(cfg, source)
    return cfg


def config_to_dict(cfg: ExperimentConfig) -> dict[str, Any]:
    """Plain nested dict of a config (tuples as lists), ready for YAML or JSON: the
    sections and keys its algorithm reads (``applies``; a run folder's config.yaml
    records what was used). A walking config has no ``env.encoding``."""

    def plain(v: Any) -> Any:
        if isinstance(v, tuple | list):
            return [plain(x) for x in v]
        if isinstance(v, dict):
            return {k: plain(x) for k, x in v.items()}
        return v

    out = {k: plain(v) for k, v in dataclasses.asdict(cfg).items()}
    if cfg.walking:
        del out["env"]["encoding"]
    for section in SECTION_ALGOS:  # record the sections (and keys) the run used
        if not applies(cfg.algo, section):
            del out[section]
            continue
        block = out[section]
        passed = block.pop("sb3", {})
        out[section] = {k: v for k, v in block.items() if applies(cfg.algo, f"{section}.{k}")}
        out[section].update(passed)  # the SB3 keywords the config gave, as given
    return out


def _yaml() -> Any:
    with needs_extra("train", "reading configs"):
        import yaml
    return yaml


MAX_CONFIG_BYTES = 1_000_000
"""Largest config or sweep file read (bytes)."""


@functools.cache
def _no_alias_loader() -> Any:
    """A ``yaml.SafeLoader`` that refuses aliases (``*name``): a config never needs them,
    and nested aliases expand exponentially (the "billion laughs" bomb)."""
    yaml = _yaml()

    class NoAliasLoader(yaml.SafeLoader):  # type: ignore[misc, name-defined]
        def compose_node(self, parent: Any, index: Any) -> Any:
            if self.check_event(yaml.AliasEvent):
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None, None, "aliases (*name) are not allowed in a config", event.start_mark
                )
            return super().compose_node(parent, index)

    return NoAliasLoader


def parse_yaml(text: str, where: str) -> Any:
    """Parse YAML text without aliases; errors name ``where`` (a file or ``--set``)."""
    yaml = _yaml()
    try:
        return yaml.load(text, Loader=_no_alias_loader())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None)
        why = f": {problem}" if problem and "alias" in str(problem) else ""
        raise ConfigError(f"{where}: not valid YAML{at}{why}") from None
    except RecursionError:
        raise ConfigError(f"{where}: not a config: the YAML is nested too deeply") from None


def read_yaml(path: str | Path) -> Any:
    """Parse one YAML file (no aliases, at most ``MAX_CONFIG_BYTES``); errors name the
    file. An empty file (or one of comments only) reads as ``{}``."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            raw = fh.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise ConfigError(f"cannot read {p}: {exc.strerror}") from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise ConfigError(f"{p}: larger than {MAX_CONFIG_BYTES:,} bytes; not a config")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{p}: not UTF-8 text (byte {exc.start})") from None
    data = parse_yaml(text, str(p))
    return {} if data is None else data


def parse_override(text: str) -> tuple[str, Any]:
    """``'ppo.learning_rate=1e-3'`` -> ``('ppo.learning_rate', '1e-3')`` (value read as YAML)."""
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(f"--set {text!r}: expected KEY=VALUE, e.g. ppo.learning_rate=1e-3")
    value = parse_yaml(raw, f"--set {_short(text)}") if raw.strip() else None
    return key, value


def apply_overrides(data: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of ``data`` with dotted keys set (``{'env.beta': 0.8}``); checked later."""
    out: dict[str, Any] = copy.deepcopy(dict(data))
    for key, value in overrides.items():
        parts = key.split(".")
        node = out
        for part in parts[:-1]:
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise ConfigError(f"--set {key}: '{part}' is not a section")
            node = child
        node[parts[-1]] = value
    return out


def load_config(
    path: str | Path, overrides: Mapping[str, Any] | Sequence[str] | None = None
) -> ExperimentConfig:
    """Read, override and check one experiment config.

    Args:
        path: YAML file.
        overrides: ``{'dotted.key': value}`` or ``['dotted.key=value', ...]`` (``--set``).

    Raises:
        ConfigError: unknown key, wrong type or value out of range (names key and file).
    """
    data = read_yaml(path)
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path}: the top level must be a mapping of keys")
    if not data:
        raise ConfigError(
            f"{path}: empty config (it sets no key); write the keys of the experiment, "
            "see configs/ and docs/agents.md"
        )
    file_algo = data.get("algo", ExperimentConfig.algo)
    if overrides:
        if isinstance(overrides, Mapping):
            ov = dict(overrides)
        else:
            ov = dict(parse_override(o) for o in overrides)
        data = apply_overrides(data, ov)
        source = f"{path} (with --set {', '.join(ov)})"
    else:
        source = str(path)
    data = translate_legacy(data, source)
    cfg = config_from_dict(data, source)
    check_applicable(data, cfg.algo, source, reused=file_algo != cfg.algo)
    if config_to_dict(cfg) == config_to_dict(ExperimentConfig()):
        raise ConfigError(
            f"{source}: every key has its default value; write the keys of the experiment "
            "(name, budget, environment), see configs/ and docs/agents.md"
        )
    return cfg


def _env_keywords(env_id: str) -> set[str] | None:
    """The keyword arguments the environment class of ``env_id`` takes (None: unknown)."""
    import inspect

    import gymnasium as gym

    try:
        entry = gym.spec(env_id).entry_point
        cls = gym.envs.registration.load_env_creator(entry) if isinstance(entry, str) else entry
        if cls is None:
            return None
        params = inspect.signature(cls).parameters.values()
    except (gym.error.Error, TypeError, ValueError, ImportError, AttributeError):
        return None
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return None
    return {p.name for p in params if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)}


def check_runnable(cfg: ExperimentConfig, source: str | None = None) -> None:
    """Check what the type and range checks cannot: build the configured environment once
    (unknown or bad ``env.kwargs``, an unregistered ``env.id``) and check that every
    evaluation beta has a positive optimum, so that a run fails before its folder exists.

    Raises:
        ConfigError: naming ``source``.
    """
    import gymnasium as gym

    import creep_env.envs  # noqa: F401  (registers the ids)

    source = source or f"config '{cfg.name}'"
    if cfg.env.id not in gym.registry:
        raise ConfigError(f"{_where('env.id', source)}: {_short(cfg.env.id)} is not registered")
    if cfg.algo in RL_ALGOS and cfg.env.id not in (ENV_ID, WALK_ENV_ID):
        raise ConfigError(
            f"{_where('env.id', source)}: {_short(cfg.env.id)}: creep train runs {cfg.algo} "
            f"on the batched {ENV_ID} or {WALK_ENV_ID} only"
        )
    known = _env_keywords(cfg.env.id)
    if known is not None:
        for key in cfg.env.kwargs:
            if key not in known:
                raise ConfigError(
                    f"{_where('env.kwargs.' + key, source)}: not a keyword of {cfg.env.id} "
                    f"(known: {', '.join(sorted(known))})"
                )
    try:
        env = gym.make(cfg.env.id, **cfg.env_kwargs())
    except (gym.error.Error, TypeError, ValueError) as exc:
        text = " ".join(str(exc).split()).split(" was raised from the environment creator")[0]
        raise ConfigError(f"{_where('env', source)}: {text}") from None
    try:
        task = getattr(env.unwrapped, "task", None)
        if task is not None:
            for b in cfg.eval_betas():
                if not task.creeping_gait_exists(b):
                    raise ConfigError(
                        f"{_where('eval.betas', source)}: no creeping gait with a positive "
                        f"margin exists at beta = {b} for this environment"
                    )
        _check_memory(cfg, env, source)
    finally:
        env.close()
    if cfg.algo == "cma":
        require("train", f"{_where('algo', source)}: cma", "cma")
    if cfg.log.tensorboard and cfg.algo in RL_ALGOS:
        require("train", f"{_where('log.tensorboard', source)}: TensorBoard logs", "tensorboard")


MEMORY_SHARE = 0.5
"""The largest share of this machine's memory a run's buffers may take (checked before
its folder exists; SB3 itself only warns, once it has allocated)."""


def buffer_bytes(cfg: ExperimentConfig, obs_dim: int, act_dim: int) -> tuple[str, int]:
    """``(key, bytes)``: the largest buffer of the run, SB3's float32 arrays: PPO's and
    A2C's rollout (``n_steps * n_envs`` rows of the observation, the action and six
    scalars), TD3's and SAC's replay buffer (``buffer_size`` rows of two observations,
    the action and three scalars)."""
    if cfg.algo in OFF_POLICY_ALGOS:
        rows = int(sb3_value(cfg, "buffer_size"))
        return "offpolicy.buffer_size", 4 * rows * (2 * obs_dim + act_dim + 3)
    rows = int(sb3_value(cfg, "n_steps")) * cfg.ppo.n_envs
    return "ppo.n_steps", 4 * rows * (obs_dim + act_dim + 6)


def _check_memory(cfg: ExperimentConfig, env: Any, source: str) -> None:
    """Refuse a run whose buffers would take more than ``MEMORY_SHARE`` of the memory."""
    import os

    if cfg.algo not in RL_ALGOS or sb3_parameters(cfg.algo) is None:
        return
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return
    obs = int(math.prod(env.observation_space.shape or (1,)))
    act = int(math.prod(env.action_space.shape or (1,)))
    key, need = buffer_bytes(cfg, obs, act)
    if need > MEMORY_SHARE * total:
        raise ConfigError(
            f"{_where(key, source)}: the buffer of algo: {cfg.algo} would take "
            f"{need / 2**30:.1f} GiB, more than {MEMORY_SHARE:.0%} of this machine's "
            f"{total / 2**30:.1f} GiB"
        )


def dump_config(cfg: ExperimentConfig, path: str | Path) -> None:
    """Write the resolved config as YAML (re-loadable with ``load_config``)."""
    yaml = _yaml()
    text = yaml.safe_dump(config_to_dict(cfg), sort_keys=False, default_flow_style=None)
    Path(path).write_text(text, encoding="utf-8")
