"""``creep_env/CreepingGaitBody-v0`` (quadruped) and ``CreepingGaitBodyHexapod-v0``: one
gait per episode for a body drawn per episode (issue 26: gaits that follow the body).

A body here is three numbers (``Body``): the hip spacing ``d`` (strides between
neighbouring hip pairs along the body; the hips sit at ``(k - (p - 1)/2) d`` for the
``p`` pairs, centred on the COG), the reach ``r`` (each foot's workspace is ``[hip_x -
r, hip_x + r]``) and the half width ``w`` (feet at ``+-w`` across, Eq. 23).
Neighbouring same-side workspaces overlap by ``2r - d`` where that is positive (then
each gait is checked for interference, Eq. 50-51, and an interfering one is
infeasible) and leave a gap of ``d - 2r`` where it is negative. The default bodies of
``LegGeometry.default`` are ``d = 2, r = 1, w = 0.25``.

The distributions (``QUADRUPED_BODIES``, ``HEXAPOD_BODIES``) draw ``d`` log-uniformly,
``r``, ``w`` and beta uniformly, so that both overlapping and gapped bodies occur and,
for the hexapod, the oracle's winning family changes inside the distribution (the wave
gait 164253 on most bodies; 143625 / 162345, 145236, 163254 and others on the short,
short-reach ones). ``w`` does not change the longitudinal margin (feet are symmetric
across, so every support edge crosses the x axis at the mean of its feet's x): a
nuisance input the policy should learn to ignore.

Held-out split: a rectangle of ``(d, r)`` never drawn with ``split="train"``
(``BodyDistribution.heldout_hip_spacing`` x ``heldout_reach``); ``split="heldout"`` draws
only inside it (same laws, conditioned), ``split="all"`` anywhere. ``evaluation_bodies``
gives fixed, seeded lists of test (i.i.d. from the training law) and held-out bodies.

The optimum of a body (``body_optimum``: every creeping sequence's LP, cached) is never
computed in ``step`` unless ``full_info=True``; evaluation code calls it after training.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, NamedTuple, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from creep_env.envs.creeping_gait import GaitTask, open_episode_beta
from creep_env.geometry import LegGeometry

__all__ = [
    "BODY_SPLITS",
    "HEXAPOD_BODIES",
    "QUADRUPED_BODIES",
    "Body",
    "BodyDistribution",
    "BodyOptimum",
    "CreepingGaitBodyEnv",
    "ParamRange",
    "body_optimum",
    "evaluation_bodies",
]

ObsArray = NDArray[np.float32]
Split = Literal["train", "heldout", "all"]
BODY_SPLITS: tuple[Split, ...] = ("train", "heldout", "all")
TASK_SETTINGS = ("encoding", "key_actions", "phase_actions", "snap_tol", "reward", "margin_floor")
"""Settings of ``CreepingGaitEnv`` the body env passes on to each episode's task."""
_MAX_DRAWS = 10_000


@dataclass(frozen=True)
class Body:
    """A body of the family: hip spacing ``d``, reach ``r``, half width ``w`` (strides)."""

    hip_spacing: float
    reach: float
    half_width: float

    def geometry(self, n_legs: int) -> LegGeometry:
        """The ``LegGeometry`` of this body with ``n_legs`` legs (pairs centred on the COG)."""
        pairs = n_legs // 2
        mid = (pairs - 1) / 2
        hips = [(mid - k) * self.hip_spacing for k in range(pairs) for _ in range(2)]
        return LegGeometry(hips, self.reach, self.half_width)

    @property
    def overlap(self) -> float:
        """``2r - d``: overlap of neighbouring same-side workspaces (negative: a gap)."""
        return 2.0 * self.reach - self.hip_spacing

    def to_dict(self) -> dict[str, float]:
        """Plain dict: ``hip_spacing``, ``reach``, ``half_width``."""
        return {"hip_spacing": self.hip_spacing, "reach": self.reach, "half_width": self.half_width}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Body:
        """Inverse of ``to_dict``; one-line ``ValueError`` for a bad mapping."""
        if not isinstance(data, Mapping):
            raise ValueError(f"a body must be a mapping, got {type(data).__name__}")
        keys = {"hip_spacing", "reach", "half_width"}
        if set(data) != keys:
            raise ValueError(f"a body needs exactly the keys {sorted(keys)}, got {sorted(data)}")
        vals = {}
        for k in sorted(keys):
            v = data[k]
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise ValueError(f"body[{k!r}] = {v!r} must be a finite number")
            if v <= 0:
                raise ValueError(f"body[{k!r}] = {v!r} must be > 0")
            vals[k] = float(v)
        return cls(**vals)


@dataclass(frozen=True)
class ParamRange:
    """``[lo, hi]``, drawn uniformly (``log=True``: uniformly in ``log x``)."""

    lo: float
    hi: float
    log: bool = False

    def _scale(self, x: float) -> float:
        return math.log(x) if self.log else x

    def sample(self, rng: np.random.Generator) -> float:
        """One draw."""
        u = rng.uniform(self._scale(self.lo), self._scale(self.hi))
        return float(min(max(math.exp(u) if self.log else u, self.lo), self.hi))

    def normalise(self, x: float) -> float:
        """``x`` mapped to ``[0, 1]`` (in ``log x`` for a log range), clipped."""
        lo, hi = self._scale(self.lo), self._scale(self.hi)
        return min(max((self._scale(x) - lo) / (hi - lo), 0.0), 1.0)

    def contains(self, x: float) -> bool:
        """``lo <= x <= hi``."""
        return self.lo <= x <= self.hi


@dataclass(frozen=True)
class BodyDistribution:
    """The law of (beta, body) of a body-conditioned id, and its held-out rectangle."""

    n_legs: int
    beta: ParamRange
    hip_spacing: ParamRange
    reach: ParamRange
    half_width: ParamRange
    heldout_hip_spacing: ParamRange
    heldout_reach: ParamRange

    def is_heldout(self, body: Body) -> bool:
        """Whether ``(d, r)`` lies in the held-out rectangle (never drawn in training)."""
        return self.heldout_hip_spacing.contains(body.hip_spacing) and self.heldout_reach.contains(
            body.reach
        )

    def sample_body(self, rng: np.random.Generator, split: Split) -> Body:
        """A body of ``split``: "train" rejects the held-out rectangle, "heldout" draws
        ``(d, r)`` inside it (the same laws there), "all" anywhere."""
        for _ in range(_MAX_DRAWS):
            if split == "heldout":
                d, r = self.heldout_hip_spacing.sample(rng), self.heldout_reach.sample(rng)
            else:
                d, r = self.hip_spacing.sample(rng), self.reach.sample(rng)
            body = Body(d, r, self.half_width.sample(rng))
            if split != "train" or not self.is_heldout(body):
                return body
        raise RuntimeError("the held-out rectangle covers the whole distribution")

    def observation(self, beta: float, body: Body) -> ObsArray:
        """``[beta, d, r, w]``, each normalised to ``[0, 1]`` by its range (``d`` in log)."""
        return np.array(
            [
                self.beta.normalise(beta),
                self.hip_spacing.normalise(body.hip_spacing),
                self.reach.normalise(body.reach),
                self.half_width.normalise(body.half_width),
            ],
            dtype=np.float32,
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain dict of the ranges (for run folders and docs)."""
        out: dict[str, Any] = {"n_legs": self.n_legs}
        for name in ("beta", "hip_spacing", "reach", "half_width"):
            rng: ParamRange = getattr(self, name)
            out[name] = {"lo": rng.lo, "hi": rng.hi, "log": rng.log}
        out["heldout"] = {
            "hip_spacing": [self.heldout_hip_spacing.lo, self.heldout_hip_spacing.hi],
            "reach": [self.heldout_reach.lo, self.heldout_reach.hi],
        }
        return out


QUADRUPED_BODIES = BodyDistribution(
    n_legs=4,
    beta=ParamRange(0.76, 0.98),
    hip_spacing=ParamRange(0.75, 4.0, log=True),
    reach=ParamRange(0.5, 1.25),
    half_width=ParamRange(0.15, 0.35),
    heldout_hip_spacing=ParamRange(1.0, 1.5, log=True),
    heldout_reach=ParamRange(0.55, 0.75),
)
"""``CreepingGaitBody-v0``: the crawl 1423 wins on every body here (the oracle on a grid,
results/bodies), but in the short, overlapping ones Eq. 38's crawl does not fit and the
optimum falls below ``beta - 3/4`` (0.125 at beta = 0.9 for ``d = 0.75, r = 0.5``)."""

HEXAPOD_BODIES = BodyDistribution(
    n_legs=6,
    beta=ParamRange(0.85, 0.98),
    hip_spacing=ParamRange(0.4, 2.5, log=True),
    reach=ParamRange(0.5, 1.25),
    half_width=ParamRange(0.15, 0.35),
    heldout_hip_spacing=ParamRange(0.6, 0.9, log=True),
    heldout_reach=ParamRange(0.55, 0.75),
)
"""``CreepingGaitBodyHexapod-v0``: the wave gait 164253 wins on most bodies, other
families on the short, short-reach corner (d < 0.75 with r < 0.85 at beta = 0.9); the
held-out rectangle contains both 145236 and 164253 winners."""

DISTRIBUTIONS = {4: QUADRUPED_BODIES, 6: HEXAPOD_BODIES}


class BodyOptimum(NamedTuple):
    """The oracle's answer for one (legs, body, beta)."""

    sequences: tuple[str, ...]
    """Every best creeping sequence (ties within 1e-9), in the oracle's ranking order."""
    margin: float | None
    """The best optimum (strides); None when no sequence has one."""


@functools.lru_cache(maxsize=4096)
def body_optimum(n_legs: int, body: Body, beta: float) -> BodyOptimum:
    """All ``(n - 1)!`` creeping sequences' LPs for ``body`` at ``beta`` (cached): the
    best sequences and margin. Costly (120 LPs, ~0.4 s for a hexapod): never in ``step``
    by default."""
    from creep_env.oracle import rank_sequences

    ranked = [
        r for r in rank_sequences(n_legs, beta, body.geometry(n_legs)) if r.margin is not None
    ]
    if not ranked:
        return BodyOptimum((), None)
    best = ranked[0].margin
    assert best is not None
    seqs = tuple(r.sequence for r in ranked if r.margin is not None and best - r.margin <= 1e-9)
    return BodyOptimum(seqs, best)


def evaluation_bodies(n_legs: int, split: Split, n: int, seed: int) -> list[tuple[float, Body]]:
    """``n`` fixed ``(beta, body)`` pairs of ``split`` ("train": i.i.d. test bodies from
    the training law; "heldout": the held-out rectangle), from ``seed``."""
    dist = DISTRIBUTIONS[n_legs]
    rng = np.random.default_rng(seed)
    return [(dist.beta.sample(rng), dist.sample_body(rng, split)) for _ in range(n)]


class CreepingGaitBodyEnv(gym.Env[ObsArray, NDArray[np.float32]]):
    r"""## Description

    Design one creeping gait per episode for a body drawn per episode (issue 26). Each
    ``reset`` draws the duty factor beta and a ``Body`` (hip spacing, reach, half width)
    from the id's documented distribution (``creep_env.envs.body``); the observation is
    beta and the body, normalised; one ``step`` takes a gait in the encoding of
    ``CreepingGaitEnv`` on that body's workspaces and returns its exact minimum
    longitudinal margin (Def. 10) as the reward. The best gait depends on the body: a
    policy has to map body to gait.

    ## Action Space

    As ``CreepingGaitEnv`` with ``n_legs`` legs (ordered encoding: ``Box`` of ``3n - 1``
    components; ``key_actions="free"`` unbounds the sort keys); the placements are
    read in the drawn body's workspaces.

    ## Observation Space

    A ``Box(0, 1, (4,), float32)``: each quantity mapped linearly to ``[0, 1]`` by its
    range in the distribution (the hip spacing in ``log d``).

    | Index | Observation                        | Min | Max |
    |-------|------------------------------------|-----|-----|
    | 0     | duty factor beta                   | 0   | 1   |
    | 1     | hip spacing d (log scale)          | 0   | 1   |
    | 2     | reach r                            | 0   | 1   |
    | 3     | half width w                       | 0   | 1   |

    ## Rewards

    The episode's task's reward (``CreepingGaitEnv``): ``max(m(k), margin_floor)``, the
    gait's minimum longitudinal margin in strides, ``-inf`` (floored) for an interfering
    gait where the body's same-side workspaces overlap. No shaping.

    ## Starting State

    ``reset`` draws beta and the body with ``self.np_random``; ``options={"beta": b,
    "body": {"hip_spacing": d, "reach": r, "half_width": w}}`` sets either.

    ## Episode End

    One step: ``terminated=True``, never truncated.

    ## Info

    The keys of ``CreepingGaitEnv``'s info (``optimum`` None unless ``full_info`` or a
    quadruped body that holds Eq. 38's crawl), plus ``body`` (``Body.to_dict``),
    ``geometry`` (``LegGeometry.to_dict``) and ``heldout`` (the body lies in the held-out
    rectangle). ``reset`` returns ``{"beta", "body", "heldout"}``.

    ## Arguments

    | Parameter | Type | Default | Description |
    | --- | --- | --- | --- |
    | n_legs | int | 4 | 4 (``QUADRUPED_BODIES``) or 6 (``HEXAPOD_BODIES``) |
    | split | str | "train" | "train" (held-out rectangle never drawn), "heldout", "all" |
    | encoding | str | "ordered" | as ``CreepingGaitEnv`` |
    | key_actions | str | "clip" | as ``CreepingGaitEnv`` ("free": no ties at the faces) |
    | phase_actions | str | "clip" | as ``CreepingGaitEnv`` (raw encoding) |
    | snap_tol | float | 1e-06 | as ``CreepingGaitEnv`` (raw encoding) |
    | reward | str | "longitudinal" | as ``CreepingGaitEnv`` |
    | margin_floor | float | -1.0 | as ``CreepingGaitEnv`` |
    | full_info | bool | False | the oracle's optima in ``info`` (120 LPs per hexapod body) |

    ## Version History

    * v0: initial version.
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012

    def __init__(
        self,
        *,
        n_legs: int = 4,
        split: str = "train",
        full_info: bool = False,
        render_mode: str | None = None,
        **settings: Any,
    ) -> None:
        if n_legs not in DISTRIBUTIONS:
            raise ValueError(f"n_legs = {n_legs!r}; the body-conditioned ids have 4 or 6 legs")
        if split not in BODY_SPLITS:
            raise ValueError(f"split = {split!r}; choose one of {', '.join(BODY_SPLITS)}")
        unknown = sorted(set(settings) - set(TASK_SETTINGS))
        if unknown:
            raise ValueError(
                f"CreepingGaitBody-v0 has no setting {', '.join(map(repr, unknown))}; known: "
                f"n_legs, split, full_info, {', '.join(TASK_SETTINGS)}"
            )
        if render_mode is not None:
            raise ValueError("the body-conditioned env does not render")
        self.render_mode = None
        self.n_legs = n_legs
        self.split: Split = split
        self.full_info = full_info
        self.distribution = DISTRIBUTIONS[n_legs]
        self.settings: dict[str, Any] = dict(settings)
        # one task on the default body checks the settings and gives the action space
        default = Body(2.0, 1.0, 0.25)
        self.task = self._task(self.distribution.beta.hi, default)
        self.action_space = self.task.encoding.action_space
        self.observation_space = spaces.Box(0.0, 1.0, (4,), dtype=np.float32)
        self._beta: float | None = None
        self._body = default
        self._obs = self.distribution.observation(self.distribution.beta.hi, default)
        self._ended = False

    def _task(self, beta: float, body: Body) -> GaitTask:
        """The one-body task of an episode (validated; ~0.3 ms)."""
        return GaitTask(
            n_legs=self.n_legs,
            beta=beta,
            geometry=body.geometry(self.n_legs),
            full_info=self.full_info,
            **self.settings,
        )

    def _episode(self, options: dict[str, Any] | None) -> tuple[float, Body]:
        opts = options or {}
        dist = self.distribution
        body = (
            Body.from_dict(opts["body"])
            if "body" in opts
            else dist.sample_body(self.np_random, self.split)
        )
        if "beta" in opts:
            beta = opts["beta"]
            if isinstance(beta, bool) or not isinstance(beta, int | float):
                raise ValueError(f"options['beta'] = {beta!r} must be a number")
            beta = float(beta)
        else:
            beta = dist.beta.sample(self.np_random)
        return beta, body

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        """Draw (or set) beta and the body; observation ``[beta, d, r, w]`` normalised."""
        if seed is not None:
            super().reset(seed=seed)
        beta, body = self._episode(options)
        self.task = self._task(beta, body)  # validates the body against beta
        self._beta, self._body = beta, body
        self._obs = self.distribution.observation(beta, body)
        self._ended = False
        return self._obs.copy(), self._reset_info()

    def _reset_info(self) -> dict[str, Any]:
        return {
            "beta": self._beta,
            "body": self._body.to_dict(),
            "heldout": self.distribution.is_heldout(self._body),
        }

    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[ObsArray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Evaluate one gait on the episode's body; the episode ends."""
        beta = open_episode_beta(self._beta, self._ended)
        reward, info = self.task.evaluate_action(action, beta)
        self._ended = True
        info["body"] = self._body.to_dict()
        info["geometry"] = self.task.geometry.to_dict()
        info["heldout"] = self.distribution.is_heldout(self._body)
        return self._obs.copy(), reward, True, False, info

    def __getstate__(self) -> dict[str, Any]:
        """Pickle without the task (its caches are not picklable); rebuilt on load."""
        state = self.__dict__.copy()
        state.pop("task")
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        beta = self.distribution.beta.hi if self._beta is None else self._beta
        self.task = self._task(beta, self._body)
