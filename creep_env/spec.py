"""The settings of the gait-design task, in one place: ``TaskSpec``.

``TaskSpec`` is a frozen dataclass holding the validated keywords of
``creep_env/CreepingGait-v0``. Every consumer derives from it instead of repeating the
settings: the single environment (``CreepingGaitEnv(**settings)``), its vector form,
the MuJoCo environment, the config validation of ``agents/config.py`` and the Arguments
tables of the docs (``arguments_table``; a test compares the tables in the docstrings
and in ``docs/environment.md`` with it). Each range is written once, in ``_checks``.

Adding a setting is a one-place change: a field here (default, type and description in
its ``_setting``) and its check in ``_checks``; the environments pass it on to
``GaitTask``, which reads it from the spec.

Pure Python (no Gymnasium), so ``agents.config`` can check a config without making an
environment.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any, Literal, TypeVar

from creep_env.gait import MAX_LEGS
from creep_env.geometry import LegGeometry

__all__ = [
    "DEFAULT_SNAP_TOL",
    "ENCODING_NAMES",
    "KEY_ACTIONS",
    "PHASE_ACTIONS",
    "REWARD_KINDS",
    "WALK_STARTS",
    "RewardKind",
    "SettingError",
    "TaskSpec",
    "WalkSpec",
    "arguments_table",
    "check_beta",
    "check_geometry",
    "check_n_legs",
    "check_snap_tol",
    "with_arguments_table",
]

_T = TypeVar("_T")

RewardKind = Literal["longitudinal", "longitudinal_continued", "static"]
REWARD_KINDS: tuple[str, ...] = ("longitudinal", "longitudinal_continued", "static")
"""Values of ``reward=``: the margin the reward is made of."""
ENCODING_NAMES: tuple[str, ...] = ("ordered", "raw")
"""Values of ``encoding=`` (``creep_env.envs.encodings.ENCODINGS`` holds the classes)."""
PHASE_ACTIONS: tuple[str, ...] = ("clip", "wrap")
"""Values of ``phase_actions=`` (raw encoding): phase actions outside ``[-1, 1]`` are
clipped, or wrapped (period 2, one cycle)."""
KEY_ACTIONS: tuple[str, ...] = ("clip", "free")
"""Values of ``key_actions=`` (ordered encoding): sort keys clipped to ``[-1, 1]`` (keys
past one face tie there), or free (bounds ``+-999``, no ties from saturation)."""


DEFAULT_SNAP_TOL = 1e-6
"""Raw encoding: touchdowns this close (cycles) to another leg's lift-off are snapped to it."""


class SettingError(ValueError):
    """A setting of the task is not valid; ``setting`` names it."""

    def __init__(self, setting: str, message: str) -> None:
        super().__init__(message)
        self.setting = setting


def _setting(default: Any, type_doc: str, doc: str) -> Any:
    """A field with the type and description the Arguments tables show."""
    return field(default=default, metadata={"type": type_doc, "doc": doc})


@dataclass(frozen=True)
class TaskSpec:
    """The validated settings of one gait-design task (see the module).

    Construction checks every value (``SettingError``, a ``ValueError``, naming the
    setting); ``geometry=None`` becomes ``LegGeometry.default(n_legs)``.
    """

    beta: float = _setting(0.9, "float", "duty factor in (0, 1) (at 1 no foot is ever lifted)")
    beta_range: tuple[float, float] | None = _setting(
        None, "tuple[float, float] \\| None", "draw beta from U(lo, hi) per episode, < 1"
    )
    n_legs: int = _setting(4, "int", f"number of legs, even, 4 to {MAX_LEGS}")
    encoding: str = _setting("ordered", "str", 'action encoding: "ordered" or "raw"')
    geometry: LegGeometry | None = _setting(  # noqa: RUF009  (a field() with docs)
        None, "LegGeometry \\| None", "foot workspaces; None: LegGeometry.default(n_legs)"
    )
    reward: RewardKind = _setting(  # noqa: RUF009  (a field() with docs)
        "longitudinal", "str", 'Def. 10; "longitudinal_continued"; "static" (Def. 4)'
    )
    margin_floor: float = _setting(-1.0, "float", "reward floor, strides (<= 0)")
    stride_length: float | None = _setting(
        None, "float \\| None", "stride lambda (e.g. m): reward = lambda * margin"
    )
    snap_tol: float = _setting(
        DEFAULT_SNAP_TOL, "float", "raw encoding: snap tolerance, cycles (0: off)"
    )
    phase_actions: str = _setting(
        "clip", "str", 'raw encoding: "clip" phases to the box, or "wrap" (mod 1)'
    )
    key_actions: str = _setting(
        "clip", "str", 'ordered encoding: "clip" sort keys to the box, or "free" (+-999)'
    )
    full_info: bool = _setting(
        True, "bool", "also the oracle's optima (sequence_optimum; optimum off Table I)"
    )
    static_info: bool = _setting(False, "bool", "also margin_static with the longitudinal reward")

    def __post_init__(self) -> None:
        for name, value in _checks(self).items():
            object.__setattr__(self, name, value)

    # ---------------------------------------------------------------- derived
    @property
    def beta_low(self) -> float:
        """Smallest duty factor of the task (``beta`` without a range)."""
        return self.beta if self.beta_range is None else self.beta_range[0]

    @property
    def beta_high(self) -> float:
        """Largest duty factor of the task."""
        return self.beta if self.beta_range is None else self.beta_range[1]

    @property
    def creeping_threshold(self) -> float:
        """``1 - 1/n``: below this duty factor no gait is creeping (Eq. 35-37)."""
        return 1.0 - 1.0 / self.n_legs

    @property
    def leg_geometry(self) -> LegGeometry:
        """``geometry`` (never None after construction)."""
        assert self.geometry is not None
        return self.geometry

    def replace(self, **changes: Any) -> TaskSpec:
        """A copy with some settings changed (checked again)."""
        return replace(self, **changes)

    @classmethod
    def from_kwargs(
        cls, kwargs: Mapping[str, Any], *, exclude: Iterable[str] = (), who: str = "the task"
    ) -> TaskSpec:
        """The spec of an environment's keywords; unknown (or ``exclude``d) names raise a
        one-line ``ValueError`` listing the known ones."""
        return _from_kwargs(cls, kwargs, exclude, who)

    def kwargs(self, *, exclude: Iterable[str] = ()) -> dict[str, Any]:
        """The settings as keywords (``TaskSpec(**spec.kwargs()) == spec``)."""
        return _kwargs(self, exclude)


def _from_kwargs(cls: type[_T], kwargs: Mapping[str, Any], exclude: Iterable[str], who: str) -> _T:
    """``cls(**kwargs)`` for a settings dataclass; unknown (or ``exclude``d) names raise a
    one-line ``ValueError`` listing the known ones."""
    known = [f.name for f in fields(cls) if f.name not in set(exclude)]  # type: ignore[arg-type]
    unknown = sorted(set(kwargs) - set(known))
    if unknown:
        raise ValueError(
            f"{who} has no setting {', '.join(map(repr, unknown))}; known: {', '.join(known)}"
        )
    return cls(**kwargs)


def _kwargs(spec: Any, exclude: Iterable[str]) -> dict[str, Any]:
    skip = set(exclude)
    return {f.name: getattr(spec, f.name) for f in fields(spec) if f.name not in skip}


# ------------------------------------------------------------------ checks
def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SettingError(name, f"{name} must be a number, got {value!r}")
    f = float(value)
    if not math.isfinite(f):
        raise SettingError(name, f"{name} = {f} must be finite")
    return f


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise SettingError(name, f"{name} must be a bool, got {value!r}")
    return value


def check_n_legs(n_legs: Any) -> int:
    """``n_legs`` if it is an even int in ``[4, MAX_LEGS]``, else ``ValueError``."""
    if isinstance(n_legs, bool) or not isinstance(n_legs, numbers.Integral):
        raise SettingError("n_legs", f"n_legs must be an int, got {n_legs!r}")
    n = int(n_legs)
    if n < 4 or n % 2:
        raise SettingError(
            "n_legs", f"n_legs = {n_legs} must be an even number >= 4 (legs come in pairs)"
        )
    if n > MAX_LEGS:
        raise SettingError(
            "n_legs", f"n_legs = {n_legs}: at most {MAX_LEGS} legs are supported (MAX_LEGS)"
        )
    return n


def check_geometry(geometry: LegGeometry, beta_max: float) -> None:
    """Raise ``ValueError`` unless every stroke of length ``beta_max`` fits its workspace
    and each same-side hind leg's workspace lies behind the one ahead of it (neither end
    further forward). Same-side workspaces may overlap: the environments then check Eq.
    50-51 for each gait and declare an interfering gait infeasible (margin ``-inf``), as
    the oracle's interference rows do (``LegGeometry.same_side_overlap``)."""
    n = geometry.n_legs
    for leg in range(1, n + 1):
        lo, hi = geometry.workspace(leg)
        if hi - lo < beta_max:
            raise SettingError(
                "geometry",
                f"leg {leg}'s workspace [{lo}, {hi}] is shorter than the stroke "
                f"beta = {beta_max} strides; use a geometry with reach >= beta/2",
            )
    for leg in range(1, n - 1):
        (f_lo, f_hi), (h_lo, h_hi) = geometry.workspace(leg), geometry.workspace(leg + 2)
        if h_lo > f_lo or h_hi > f_hi:
            raise SettingError(
                "geometry",
                f"leg {leg + 2}'s workspace [{h_lo}, {h_hi}] reaches ahead of leg {leg}'s "
                f"[{f_lo}, {f_hi}] (same side); legs are numbered front to rear",
            )


def check_snap_tol(snap_tol: Any) -> float:
    """The raw encoding's snap tolerance: a number of cycles in ``[0, 0.25)``."""
    tol = _number("snap_tol", snap_tol)
    if not 0.0 <= tol < 0.25:
        raise SettingError("snap_tol", f"snap_tol = {tol} must be in [0, 0.25) cycles")
    return tol


_BETA_RANGE = (
    "{name} = {b} must be in (0, 1): a duty factor below 1 (at 1 no foot is ever lifted "
    "and no creeping gait exists)"
)


def check_beta(spec: TaskSpec, value: Any, name: str = "beta") -> float:
    """A duty factor of ``spec``'s task: a number in (0, 1), at least the creeping
    threshold for the ordered encoding. ``beta = 1`` is refused: no foot is ever lifted,
    the machine stands instead of walking, no creeping gait exists (``creep table``) and
    the margin of standing would exceed every creeping gait's."""
    b = _number(name, value)
    if not 0.0 < b < 1.0:
        raise SettingError(name, _BETA_RANGE.format(name=name, b=b))
    if spec.encoding == "ordered" and b < spec.creeping_threshold:
        raise SettingError(
            name,
            f"{name} = {b} is below the creeping threshold 1 - 1/n = "
            f"{spec.creeping_threshold:g} (Eq. 35-37): the ordered encoding builds creeping "
            "gaits; use encoding='raw' for lower duty factors",
        )
    return b


def _beta_range(value: Any) -> tuple[float, float] | None:
    if value is None:
        return None
    try:
        lo_raw, hi_raw = value
    except (TypeError, ValueError):
        raise SettingError(
            "beta_range", f"beta_range must be a pair (lo, hi), got {value!r}"
        ) from None
    lo, hi = _number("beta_range[0]", lo_raw), _number("beta_range[1]", hi_raw)
    if not lo < hi:
        raise SettingError(
            "beta_range",
            f"beta_range = ({lo}, {hi}) is empty or inverted; need lo < hi "
            "(for a fixed duty factor pass beta= instead)",
        )
    if not (lo > 0.0 and hi <= 1.0):
        raise SettingError("beta_range", f"beta_range = ({lo}, {hi}) must lie in (0, 1]")
    return lo, hi


def _checks(spec: TaskSpec) -> dict[str, Any]:
    """Every setting checked and normalised (the only place their ranges are written)."""
    out: dict[str, Any] = {"n_legs": check_n_legs(spec.n_legs)}
    if spec.encoding not in ENCODING_NAMES:
        raise SettingError(
            "encoding",
            f"unknown encoding {spec.encoding!r}; choose one of {', '.join(ENCODING_NAMES)}",
        )
    hi = _beta_checks(spec, out)
    _reward_checks(spec, out)
    _action_checks(spec, out)
    geo = spec.geometry
    if geo is not None and not isinstance(geo, LegGeometry):
        raise SettingError("geometry", f"geometry must be a LegGeometry, got {type(geo).__name__}")
    geo = LegGeometry.default(out["n_legs"]) if geo is None else geo
    if geo.n_legs != out["n_legs"]:
        raise SettingError(
            "geometry", f"geometry has {geo.n_legs} legs but n_legs = {out['n_legs']}"
        )
    check_geometry(geo, hi)
    out["geometry"] = geo
    out["full_info"] = _flag("full_info", spec.full_info)
    out["static_info"] = _flag("static_info", spec.static_info)
    return out


def _beta_checks(spec: TaskSpec, out: dict[str, Any]) -> float:
    """``beta`` and ``beta_range`` into ``out``; returns the largest duty factor."""
    out["beta"] = _number("beta", spec.beta)
    if not 0.0 < out["beta"] < 1.0:
        raise SettingError("beta", _BETA_RANGE.format(name="beta", b=out["beta"]))
    out["beta_range"] = _beta_range(spec.beta_range)
    object.__setattr__(spec, "n_legs", out["n_legs"])
    lo = out["beta"] if out["beta_range"] is None else out["beta_range"][0]
    hi = out["beta"] if out["beta_range"] is None else out["beta_range"][1]
    check_beta(spec, lo, "beta" if out["beta_range"] is None else "beta_range")
    return float(hi)


def _reward_checks(spec: TaskSpec, out: dict[str, Any]) -> None:
    """``reward``, ``margin_floor`` and ``stride_length`` (into ``out``)."""
    check_choice("reward", spec.reward, REWARD_KINDS)
    out["margin_floor"] = _floor(spec.margin_floor, "strides")
    if spec.stride_length is not None:
        out["stride_length"] = _number("stride_length", spec.stride_length)
        if not out["stride_length"] > 0.0:
            raise SettingError(
                "stride_length", f"stride_length = {out['stride_length']} must be > 0"
            )


def _action_checks(spec: TaskSpec, out: dict[str, Any]) -> None:
    """The encodings' options ``snap_tol``, ``phase_actions`` and ``key_actions``."""
    out["snap_tol"] = check_snap_tol(spec.snap_tol)
    check_action_option("phase_actions", spec.phase_actions, spec.encoding)
    check_action_option("key_actions", spec.key_actions, spec.encoding)


_ACTION_OPTIONS = {
    "phase_actions": (PHASE_ACTIONS, "raw", "ordered", "phase actions"),
    "key_actions": (KEY_ACTIONS, "ordered", "raw", "sort keys"),
}


def check_choice(name: str, value: Any, choices: Iterable[str]) -> str:
    """``value`` if it is one of ``choices``, else a ``SettingError`` listing them."""
    if value not in choices:
        raise SettingError(name, f"{name} = {value!r}; choose one of {', '.join(choices)}")
    return str(value)


def _floor(value: Any, unit: str) -> float:
    """A ``margin_floor``: a number <= 0 (in ``unit``)."""
    floor = _number("margin_floor", value)
    if floor > 0.0:
        raise SettingError("margin_floor", f"margin_floor = {floor} must be <= 0 ({unit})")
    return floor


def check_action_option(name: str, value: str, encoding: str) -> str:
    """``phase_actions`` or ``key_actions``: one of its values, and other than "clip"
    only for the encoding it belongs to (the encodings check with it too)."""
    choices, owner, other, what = _ACTION_OPTIONS[name]
    check_choice(name, value, choices)
    if value != "clip" and encoding != owner:
        raise SettingError(
            name,
            f"{name} = {value!r} is for the {owner} encoding; the {other} one has no {what} "
            "(leave it 'clip')",
        )
    return value


# ------------------------------------------------------------------ docs
def arguments_table(
    *,
    exclude: Iterable[str] = (),
    extra: Iterable[tuple[str, str, str, str]] = (),
    spec: type[Any] | None = None,
) -> str:
    """The Markdown Arguments table of the settings (minus ``exclude``), followed by the
    ``extra`` rows ``(name, type, default, description)`` of one environment. ``spec``:
    the settings class (default ``TaskSpec``; ``WalkSpec`` for the walking env)."""
    skip = set(exclude)
    rows = [
        (f.name, f.metadata["type"], _default_doc(f.default), f.metadata["doc"])
        for f in fields(TaskSpec if spec is None else spec)
        if f.name not in skip
    ]
    lines = ["| Parameter | Type | Default | Description |", "| --- | --- | --- | --- |"]
    lines += [f"| {' | '.join(r)} |" for r in [*rows, *extra]]
    return "\n".join(lines)


ARGUMENTS_MARKER = "{ARGUMENTS_TABLE}"
"""Line of an environment's docstring that ``with_arguments_table`` replaces."""


def with_arguments_table(cls: type[_T], table: str) -> type[_T]:
    """``cls`` with the ``ARGUMENTS_MARKER`` line of its docstring replaced by ``table``
    (same indentation), so the table is written once, here, and still shows in
    ``help()`` and the rendered docs."""
    doc = cls.__doc__
    if not doc:  # python -OO strips docstrings
        return cls
    lines = doc.splitlines()
    for k, line in enumerate(lines):
        if line.strip() == ARGUMENTS_MARKER:
            indent = line[: len(line) - len(line.lstrip())]
            lines[k : k + 1] = [indent + row for row in table.splitlines()]
            cls.__doc__ = "\n".join(lines) + ("\n" if doc.endswith("\n") else "")
            return cls
    raise ValueError(f"{cls.__name__}'s docstring has no {ARGUMENTS_MARKER} line")


def _default_doc(value: Any) -> str:
    return f'"{value}"' if isinstance(value, str) else repr(value)


# ------------------------------------------------------------ the walking task
WALK_STARTS: tuple[str, ...] = ("random", "center")
"""Values of the walking env's ``start=``."""


@dataclass(frozen=True)
class WalkSpec:
    """The validated settings of ``creep_env/CreepingGaitWalk-v0`` (walking step by step,
    ``docs/walk.md``): the single env, its vector form and the training configs derive
    from it, as the gait-design task's from ``TaskSpec``. Construction checks every value
    (``SettingError`` naming the setting); ``geometry=None`` becomes
    ``LegGeometry.default(n_legs)``.
    """

    beta: float = _setting(0.9, "float", "swing time is 1 - beta (beta in (0, 1))")
    n_legs: int = _setting(4, "int", f"number of legs, even, 4 to {MAX_LEGS}")
    geometry: LegGeometry | None = _setting(  # noqa: RUF009  (a field() with docs)
        None, "LegGeometry \\| None", "foot workspaces; None: LegGeometry.default(n_legs)"
    )
    warmup: float = _setting(6.0, "float", "unscored time at the start (>= 0)")
    window: float = _setting(6.0, "float", "scored time after the warm-up (> 0)")
    start: str = _setting("random", "str", 'starting posture: "random" or "center"')
    margin_floor: float = _setting(-1.0, "float", "floor of the score (<= 0)")
    full_info: bool = _setting(False, "bool", "cycle keys of the info at every step")
    overlap_ok: bool = _setting(
        False,
        "bool",
        "accept overlapping same-side workspaces (interference, Eq. 50-51, is then not "
        "prevented: for replaying gaits checked for it, ``replay_gait``)",
    )

    def __post_init__(self) -> None:
        for name, value in _walk_checks(self).items():
            object.__setattr__(self, name, value)

    @classmethod
    def from_kwargs(
        cls, kwargs: Mapping[str, Any], *, exclude: Iterable[str] = (), who: str = "the task"
    ) -> WalkSpec:
        """The spec of an environment's keywords (see ``TaskSpec.from_kwargs``)."""
        return _from_kwargs(cls, kwargs, exclude, who)

    def kwargs(self, *, exclude: Iterable[str] = ()) -> dict[str, Any]:
        """The settings as keywords (``WalkSpec(**spec.kwargs()) == spec``)."""
        return _kwargs(self, exclude)


def _walk_checks(spec: WalkSpec) -> dict[str, Any]:
    """Every walking setting checked and normalised (the only place their ranges are)."""
    out: dict[str, Any] = {"beta": _number("beta", spec.beta)}
    if not 0.0 < out["beta"] < 1.0:
        raise SettingError(
            "beta", f"beta = {out['beta']} must be in (0, 1): a swing takes 1 - beta > 0"
        )
    n = out["n_legs"] = check_n_legs(spec.n_legs)
    geo = spec.geometry
    if geo is not None and not isinstance(geo, LegGeometry):
        raise SettingError("geometry", f"geometry must be a LegGeometry, got {type(geo).__name__}")
    geo = LegGeometry.default(n) if geo is None else geo
    if geo.n_legs != n:
        raise SettingError("geometry", f"geometry has {geo.n_legs} legs but n_legs = {n}")
    out["overlap_ok"] = _flag("overlap_ok", spec.overlap_ok)
    overlap = geo.same_side_overlap()
    if overlap is not None and not out["overlap_ok"]:
        raise SettingError(
            "geometry",
            f"workspaces of legs {overlap[0]} and {overlap[1]} overlap along x; the walking env "
            "needs disjoint same-side workspaces (no interference, Eq. 50-51)",
        )
    out["geometry"] = geo
    out["warmup"] = _number("warmup", spec.warmup)
    if out["warmup"] < 0.0:
        raise SettingError("warmup", f"warmup = {out['warmup']} must be >= 0")
    out["window"] = _number("window", spec.window)
    if not out["window"] > 0.0:
        raise SettingError("window", f"window = {out['window']} must be > 0")
    check_choice("start", spec.start, WALK_STARTS)
    out["margin_floor"] = _floor(spec.margin_floor, "length units")
    out["full_info"] = _flag("full_info", spec.full_info)
    return out
