"""``creep_env/CreepingGait-v0``: design one gait per episode, rewarded by its stability margin."""

from __future__ import annotations

import functools
import math
from typing import Any, SupportsFloat, TypeVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from creep_env.engine import gait_summary, ordered_gait
from creep_env.envs.encodings import Encoding, make_encoding
from creep_env.gait import EVENT_TOL, GaitFormula, gait_name, sequence_string
from creep_env.geometry import LegGeometry, eq38_crawl_fits, regular_min_clearance
from creep_env.margins import min_static_margin
from creep_env.spec import (
    RewardKind,
    TaskSpec,
    arguments_table,
    check_beta,
    check_geometry,
    with_arguments_table,
)

__all__ = ["ARGUMENTS_TABLE", "CreepingGaitEnv", "GaitTask", "RewardKind", "open_episode_beta"]

ObsArray = NDArray[np.float32]


def open_episode_beta(beta: float | None, ended: bool) -> float:
    """The beta of the episode a one-step env may step in; ``ResetNeeded`` before the
    first ``reset()`` and after the episode's one step (both gait-design envs)."""
    if beta is None:
        raise gym.error.ResetNeeded("call reset() before step()")
    if ended:
        raise gym.error.ResetNeeded(
            "the episode has ended (terminated=True after its one step): call reset() before step()"
        )
    return beta


_RENDER_ROW = ("render_mode", "str \\| None", "None", '"rgb_array" or "ansi"')
ARGUMENTS_TABLE = arguments_table(extra=[_RENDER_ROW])
"""The Arguments table of ``CreepingGaitEnv`` (its docstring and docs/environment.md
show it; a test keeps them equal)."""


_isfinite = math.isfinite
_B = TypeVar("_B", float, NDArray[np.float64])
_SeqInfo = tuple[str, float | None, float | None]
"""Per footfall sequence at one beta: ``(gait_name, table_i, sequence_optimum)``."""


@functools.cache
def _table_i_forms() -> dict[str, tuple[float, float]]:
    """Table I as float ``(slope, intercept)`` pairs: ``slope * beta + intercept`` is
    ``creep_env.paper.table_i_margin`` bit for bit, without its Fractions."""
    from creep_env.paper import TABLE_I

    return {seq: (float(f.slope), float(f.intercept)) for seq, f in TABLE_I.items()}


def crawl_optimum(beta: _B) -> _B:
    """The closed-form optimum: Table I's ``beta - 3/4`` of the crawl 1423 (Eq. 41), in
    floats (``creep_env.paper.table_i_margin("1423", beta)`` bit for bit), of a duty
    factor or an array of them. The one place the task computes it."""
    slope, intercept = _table_i_forms()["1423"]
    out: _B = slope * beta + intercept
    return out


_GaitLists = tuple[float, list[float], list[float] | None, list[float]]
"""A decoded regular gait as the info reports it: ``(beta, gamma, delta, phi)``, delta
None for the encoding's lateral positions (copied into the info). A plain tuple: the
step builds one per call."""
_Flags = tuple[str, bool, bool]
"""``(sequence, creeping, singular)`` of a decoded gait."""


_CACHE_SIZE = 65536
"""Entries per cache of optima (drawn betas rarely repeat; the LP ones are the costly)."""


@functools.cache
def _order_sequence(order: tuple[int, ...]) -> str:
    """Footfall sequence of leg indices ``order`` (legs 2..n, 0-based) after leg 1 (at
    most 7! orders for 8 legs, so the cache is bounded)."""
    return sequence_string([1, *(i + 1 for i in order)])


def _json_float(x: float) -> float | None:
    """A plain float, or None for an infinite margin (JSON has no infinities)."""
    return float(x) if math.isfinite(x) else None


class GaitTask:
    """Everything the single and the vector environment share: validated settings, the
    encoding, the context distribution, optima (cached) and the reward of one gait.

    Built from a ``TaskSpec``, or from its keywords (those of ``CreepingGaitEnv``, see
    its Arguments table), where an omitted ``static_info`` follows ``full_info``.
    """

    def __init__(self, spec: TaskSpec | None = None, **settings: Any) -> None:
        if spec is None:
            settings.setdefault("static_info", settings.get("full_info", True))
            spec = TaskSpec.from_kwargs(settings)
        elif settings:
            raise ValueError("GaitTask takes a TaskSpec or keywords, not both")
        self.spec = spec
        """The validated settings (``creep_env.spec.TaskSpec``): the task reads them here."""
        self.scale = 1.0 if spec.stride_length is None else spec.stride_length
        """Strides to reward units: ``stride_length``, 1 if None."""
        self.check_interference = spec.leg_geometry.same_side_overlap() is not None
        """Same-side workspaces overlap: each gait is checked for Eq. 50-51 and an
        interfering one is infeasible (margin ``-inf``, ``info["interference"]``)."""
        self.want_static = spec.static_info or spec.reward == "static"
        """Whether each step computes the static margin (a convex hull per phase end)."""
        self.encoding: Encoding = make_encoding(
            spec.encoding,
            spec.n_legs,
            spec.leg_geometry,
            snap_tol=spec.snap_tol,
            phase_actions=spec.phase_actions,
            key_actions=spec.key_actions,
        )
        self.closed_form = self.eq38_fits(spec.beta_high)
        """Quadruped whose workspaces hold an Eq. 38 crawl at every beta of the task: the
        optimum is Table I's ``beta - 3/4`` (no LP)."""
        enc = self.encoding
        self.decoder_rows = np.array([enc.placement_lo, enc.placement_span, enc.delta])
        """Workspace rear ends, lengths and lateral positions (the compiled decoder's)."""
        self.clipped_keys = spec.encoding == "ordered" and spec.key_actions == "clip"
        """The compiled decoder reads the actions themselves (free keys: ``clean_batch``'s)."""
        self._gait_buf = np.zeros((4, spec.n_legs))
        self._order_buf = np.zeros(spec.n_legs - 1, dtype=np.int64)
        self._compiled_ordered = self.clipped_keys and not self.want_static
        """The step runs ``creep_env.engine.ordered_gait`` (decoder and kernel compiled)."""
        self._episode: tuple[float, float | None, float | None, dict[str, _SeqInfo]] | None = None
        self._make_caches()

    _CACHES = ("_optimum_cached", "_seq_optimum_cached", "_table_i_cached")
    """Attributes holding per-task ``lru_cache`` wrappers (not picklable: rebuilt)."""

    def _make_caches(self) -> None:
        """Per-task caches of the pure functions of ``(sequence, beta)`` below."""
        self._optimum_cached = functools.lru_cache(_CACHE_SIZE)(self._optimum)
        self._seq_optimum_cached = functools.lru_cache(_CACHE_SIZE)(self._seq_optimum)
        self._table_i_cached = functools.lru_cache(_CACHE_SIZE)(self._table_i)

    def __getstate__(self) -> dict[str, Any]:
        """The task without its caches (an ``lru_cache`` of a bound method cannot be
        pickled; the cached values are pure functions of their arguments)."""
        return {k: v for k, v in self.__dict__.items() if k not in self._CACHES}

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a ``__getstate__`` and start with empty caches."""
        self.__dict__.update(state)
        self._make_caches()

    # ------------------------------------------- settings (read from the spec)
    @property
    def n_legs(self) -> int:
        """``spec.n_legs``."""
        return self.spec.n_legs

    @property
    def beta(self) -> float:
        """``spec.beta``: the duty factor without ``beta_range``."""
        return self.spec.beta

    @property
    def beta_range(self) -> tuple[float, float] | None:
        """``spec.beta_range``."""
        return self.spec.beta_range

    @property
    def beta_low(self) -> float:
        """``spec.beta_low``: the smallest duty factor of the task."""
        return self.spec.beta_low

    @property
    def beta_high(self) -> float:
        """``spec.beta_high``: the largest duty factor of the task."""
        return self.spec.beta_high

    @property
    def creeping_threshold(self) -> float:
        """``spec.creeping_threshold``: ``1 - 1/n``, below it no gait creeps."""
        return self.spec.creeping_threshold

    @property
    def reward_kind(self) -> RewardKind:
        """``spec.reward``."""
        return self.spec.reward

    @property
    def margin_floor(self) -> float:
        """``spec.margin_floor``."""
        return self.spec.margin_floor

    @property
    def geometry(self) -> LegGeometry:
        """``spec.leg_geometry``: the body."""
        return self.spec.leg_geometry

    @property
    def full_info(self) -> bool:
        """``spec.full_info``."""
        return self.spec.full_info

    # ------------------------------------------------------------ contexts
    def sample_beta(self, rng: np.random.Generator) -> float:
        """This episode's duty factor: ``beta``, or a draw from ``beta_range`` rounded to
        float32 (inward) so that the float32 observation is the exact context; never 1
        (no foot lifted: not a gait, see ``creep_env.spec.check_beta``)."""
        if self.spec.beta_range is None:
            return self.spec.beta
        # round_inward on one number, without arrays (same float32 rounding and steps)
        b32 = np.float32(rng.uniform(self.spec.beta_low, self.spec.beta_high))
        if float(b32) < self.spec.beta_low:
            b32 = np.nextafter(b32, np.float32(np.inf))
        if float(b32) > self.spec.beta_high or b32 >= 1.0:
            b32 = np.nextafter(b32, np.float32(-np.inf))
        return float(b32)

    def sample_betas(self, rng: np.random.Generator, size: int) -> NDArray[np.float64]:
        """``size`` duty factors at once (vector environment)."""
        if self.spec.beta_range is None:
            return np.full(size, self.spec.beta)
        return self.round_inward(rng.uniform(self.spec.beta_low, self.spec.beta_high, size))

    def round_inward(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """Round to float32, stepping back inside ``[beta_low, beta_high]`` if needed."""
        b32 = u.astype(np.float32)
        lo32 = b32.astype(np.float64) < self.spec.beta_low
        b32[lo32] = np.nextafter(b32[lo32], np.float32(np.inf))
        hi32 = (b32.astype(np.float64) > self.spec.beta_high) | (b32 >= 1.0)
        b32[hi32] = np.nextafter(b32[hi32], np.float32(-np.inf))
        out: NDArray[np.float64] = b32.astype(np.float64)
        return out

    def check_beta(self, value: Any) -> float:
        """A duty factor passed in ``reset(options={"beta": ...})``."""
        b = check_beta(self.spec, value, "options['beta']")
        if b > self.spec.beta_high:
            check_geometry(self.spec.leg_geometry, b)
        return b

    # --------------------------------------------------------------- optima
    def eq38_fits(self, beta: float) -> bool:
        """Whether some Eq. 38 crawl (strokes of length ``beta``) fits the quadruped's
        workspaces at ``beta`` (``creep_env.geometry.eq38_crawl_fits``; then Table I's
        ``beta - 3/4`` is this geometry's optimum: no gait beats it, Thm. 7)."""
        return eq38_crawl_fits(self.spec.leg_geometry, beta)

    def _crawl_optimum_holds(self, beta: float) -> bool:
        """Whether the optimum at ``beta`` (a creeping one) is the crawl's closed form:
        ``closed_form`` covers every beta up to ``beta_high``, else ask ``eq38_fits``."""
        return (self.closed_form and beta <= self.spec.beta_high) or self.eq38_fits(beta)

    def optimum(self, beta: float) -> float | None:
        """Best minimum longitudinal margin of any regular creeping gait at ``beta``
        (strides): ``beta - 3/4`` (Table I) for the paper's quadruped, else the oracle;
        None where none exists (beta below ``1 - 1/n`` or ``beta = 1``). Cached."""
        return self._optimum_cached(beta)

    def _optimum(self, beta: float) -> float | None:
        if not self.spec.creeping_threshold <= beta < 1.0:
            return None
        if self._crawl_optimum_holds(beta):
            return crawl_optimum(beta)
        from creep_env.oracle import best_creeping_gait

        res = best_creeping_gait(self.spec.n_legs, beta, self.spec.leg_geometry)
        return res.margin if res.status == "optimal" else None

    def creeping_gait_exists(self, beta: float) -> bool:
        """Whether some regular creeping gait has a positive minimum longitudinal margin
        at ``beta``: ``optimum(beta) > 0``, decided without ranking every sequence
        (the oracle stops at the first sequence with a positive optimum; only where none
        exists are all ``(n - 1)!`` solved)."""
        if not self.spec.creeping_threshold <= beta < 1.0:
            return False
        if self._crawl_optimum_holds(beta):
            value = self.optimum(beta)
            return value is not None and value > 0.0
        from creep_env.enumeration import creeping_sequences

        return any(
            (m := self.sequence_optimum(s, beta)) is not None and m > 0.0
            for s in creeping_sequences(self.spec.n_legs)
        )

    def sequence_optimum(self, sequence: str, beta: float) -> float | None:
        """Best margin of the footfall ``sequence`` at ``beta`` within this geometry
        (strides; the oracle's LP, cached). None where the sequence cannot creep."""
        return self._seq_optimum_cached(sequence, beta)

    def _seq_optimum(self, sequence: str, beta: float) -> float | None:
        value: float | None = None
        if self.spec.creeping_threshold <= beta < 1.0:
            from creep_env.oracle import optimise_sequence

            res = optimise_sequence(sequence, beta, self.spec.leg_geometry)
            value = res.margin if res.status == "optimal" else None
        return value

    def table_i(self, sequence: str, beta: float) -> float | None:
        """Table I's value of ``sequence`` (quadrupeds, 3/4 <= beta < 1), else None. It
        assumes only Eq. 50-51, no workspaces: in the default geometry (strokes of one
        stride) 1342 and 1243 cannot reach it, see ``sequence_optimum``. Cached."""
        return self._table_i_cached(sequence, beta)

    def _table_i(self, sequence: str, beta: float) -> float | None:
        value: float | None = None
        if self.spec.n_legs == 4 and 0.75 <= beta < 1.0:
            form = _table_i_forms().get(sequence)
            if form is None:
                from creep_env.paper import table_i_margin

                value = table_i_margin(sequence, beta)  # raises: not a Table I sequence
            else:
                value = form[0] * beta + form[1]  # what table_i_margin computes
        return value

    def closed_form_optima(self, beta: NDArray[np.float64]) -> NDArray[np.float64]:
        """``optimum`` of each duty factor (``nan`` where it is None) where the closed form
        holds (``closed_form`` and every ``beta <= beta_high``); the caller checks that."""
        ok = (beta >= self.spec.creeping_threshold) & (beta < 1.0)
        out: NDArray[np.float64] = np.where(ok, crawl_optimum(beta), np.nan)
        return out

    # --------------------------------------------------------------- reward
    def evaluate_action(self, action: Any, beta: float) -> tuple[float, dict[str, Any]]:
        """Reward and info of ``action`` at duty factor ``beta`` (the step path): clipped,
        decoded and evaluated exactly as ``evaluate(beta, *encoding.decode(...))``.

        The ordered encoding without the static margin runs the compiled decoder in
        front of the engine's kernel (``creep_env.engine.ordered_gait``, the same
        operations) for a 1-D float array; anything else goes through
        ``Encoding.clean`` (which raises for bad actions) and ``evaluate``.
        """
        if (
            self._compiled_ordered
            and type(action) is np.ndarray
            and action.ndim == 1
            and action.dtype.char in "fd"
            and action.shape[0] == self.encoding.dim
            and action.flags.c_contiguous
        ):
            gait, order = self._gait_buf, self._order_buf
            m_long, up, singular = ordered_gait(action, beta, self.decoder_rows, gait, order)
            if m_long == m_long:  # nan: a non-finite entry, for clean to report
                seq = _order_sequence(tuple(order.tolist()))
                lists = (beta, gait[1].tolist(), None, gait[3].tolist())
                return self._outcome(lists, (seq, up <= 1, singular), m_long, None)
        enc = self.encoding
        gamma, phi = enc.decode_floats(enc.clean(action), beta)
        return self.evaluate(beta, gamma, enc.delta, phi)

    def evaluate(
        self, beta: float, gamma: list[float], delta: list[float], phi: list[float]
    ) -> tuple[float, dict[str, Any]]:
        """Reward and info of the regular gait ``(beta, gamma, delta, phi)`` (lists): the
        engine's kernel (``creep_env.engine.gait_summary``) for the longitudinal margin
        and the flags, ``margins.min_static_margin`` when the static margin is wanted."""
        n = len(phi)
        m_long, up, singular = gait_summary(np.array(([beta] * n, gamma, delta, phi)))
        m_static = None
        if self.want_static:
            m_static = min_static_margin(GaitFormula(beta, gamma, delta, phi))
        order = tuple(sorted(range(1, n), key=lambda i: (phi[i], i)))
        flags = (_order_sequence(order), up <= 1, singular)
        return self._outcome((beta, gamma, list(delta), phi), flags, m_long, m_static)

    def _episode_constants(
        self, beta: float
    ) -> tuple[float, float | None, float | None, dict[str, _SeqInfo]]:
        """``(beta, optimum, L * optimum for the regret or None, per-sequence infos)`` of the
        last duty factor seen (all episodes share one unless beta is drawn)."""
        c = self._episode
        if c is None or c[0] != beta:
            spec = self.spec
            optimum: float | None
            covered = self.closed_form and spec.creeping_threshold <= beta <= spec.beta_high
            if covered and beta < 1.0:
                optimum = crawl_optimum(beta)  # = optimum(beta), without its cache
            elif spec.full_info or self.closed_form:
                optimum = self.optimum(beta)
            else:
                optimum = None
            base = optimum * self.scale if optimum is not None and spec.reward != "static" else None
            c = (beta, optimum, base, {})
            self._episode = c
        return c

    def _reward(
        self, gait: _GaitLists, m_long: float, m_static: float | None
    ) -> tuple[float, dict[str, Any]]:
        """``(reward, reward_info)`` of a decoded gait with margins ``m_long`` and
        ``m_static`` (None: not computed), as Gymnasium's Ant names its reward terms:
        ``interference`` (Eq. 50-51 violated: infeasible, margins ``-inf``), the
        margins after it, the ``margin`` rewarded (static, longitudinal or continued)
        and whether it was ``floored``. ``reward = L * max(margin, margin_floor)``."""
        spec = self.spec
        beta, gamma, delta, phi = gait
        interferes = self.check_interference and self.interferes(beta, gamma, phi)
        if interferes:  # infeasible (Eq. 50-51), as in the oracle
            m_long = -math.inf
            m_static = None if m_static is None else -math.inf
        kind = spec.reward
        margin = m_static if kind == "static" and m_static is not None else m_long
        if kind == "longitudinal_continued" and margin == -math.inf and not interferes:
            from creep_env.continuation import min_longitudinal_margin_continued

            d = self.encoding.delta if delta is None else delta
            margin = min_longitudinal_margin_continued(GaitFormula(beta, gamma, d, phi))
        floor = spec.margin_floor
        floored = not margin >= floor
        reward = (floor if floored else margin) * self.scale
        return reward, {
            "interference": interferes,
            "margin_longitudinal": m_long,
            "margin_static": m_static,
            "margin": margin,
            "floored": floored,
        }

    def _outcome(
        self, gait: _GaitLists, flags: _Flags, m_long: float, m_static: float | None
    ) -> tuple[float, dict[str, Any]]:
        """Reward and the step's info (see ``CreepingGaitEnv``'s Info) of a decoded gait."""
        beta, gamma, delta, phi = gait
        seq, creeping, singular = flags
        reward, terms = self._reward(gait, m_long, m_static)
        c = self._episode
        if c is None or c[0] != beta:
            c = self._episode_constants(beta)
        _, optimum, regret_base, per_seq = c
        s = per_seq.get(seq)
        if s is None:
            s = per_seq[seq] = self._sequence_info(seq, beta)
        m_long, m_static = terms["margin_longitudinal"], terms["margin_static"]
        info: dict[str, Any] = {
            "beta": beta,
            "gait": {
                "beta": [beta] * self.spec.n_legs,
                "gamma": gamma,
                "delta": self.encoding.delta.copy() if delta is None else delta,
                "phi": phi,
            },
            "sequence": seq,
            "gait_name": s[0],
            "creeping": creeping,
            "singular": singular,
            "interference": terms["interference"],
            "margin_longitudinal": m_long if _isfinite(m_long) else None,
            "margin_static": None if m_static is None or not _isfinite(m_static) else m_static,
            "floored": terms["floored"],
            "optimum": optimum,
            "sequence_optimum": s[2],
            "table_i": s[1],
            "regret": None if regret_base is None else regret_base - reward,
        }
        return reward, info

    @staticmethod
    def interferes(beta: float, gamma: list[float], phi: list[float]) -> bool:
        """Whether a hind foot of the regular gait is ever ahead of the foot in front of
        it on its side (Eq. 50-51, ``creep_env.geometry.regular_min_clearance``)."""
        c = regular_min_clearance(np.array([beta]), np.array([gamma]), np.array([phi]))
        return bool(c[0] < -EVENT_TOL)

    def _sequence_info(self, seq: str, beta: float) -> _SeqInfo:
        """``(gait_name, table_i, sequence_optimum)`` of a footfall sequence at ``beta``."""
        quadruped = self.spec.n_legs == 4
        form = _table_i_forms().get(seq) if quadruped else None
        return (
            gait_name(seq) if quadruped else seq,
            # = table_i(seq, beta), without its cache (drawn betas rarely repeat)
            form[0] * beta + form[1] if form is not None and 0.75 <= beta < 1.0
            else self.table_i(seq, beta),
            self.sequence_optimum(seq, beta) if self.spec.full_info else None,
        )  # fmt: skip

    def evaluate_gait(self, gait: GaitFormula) -> tuple[float, dict[str, Any]]:
        """Reward and info of a regular ``GaitFormula`` (as the encoding decodes it)."""
        return self.evaluate(gait.beta[0], list(gait.gamma), list(gait.delta), list(gait.phi))

    def observation_space(self) -> spaces.Box:
        """``Box(0, 1, (1,), float32)``: the duty factor."""
        return spaces.Box(0.0, 1.0, (1,), dtype=np.float32)


class CreepingGaitEnv(gym.Env[ObsArray, NDArray[np.float32]]):
    r"""## Description

    Design a creeping gait for an n-legged walking machine (McGhee & Frank 1968). One
    episode is one gait design: ``reset`` gives the context (the duty factor beta, the
    fraction of the cycle each foot is on the ground), one ``step`` takes a whole gait
    -- footfall order, timing and foot placements -- and returns its exact minimum
    longitudinal stability margin over the cycle (Def. 10, Eq. 6) as the reward. The
    best any gait can reach is ``beta - 3/4`` strides for the quadruped (the crawl 1423
    of Eq. 38, Theorem 6); ``info["regret"]`` says how far the action fell short.

    Legs: odd on the left, even on the right, front to back in pairs (quadruped: 1 left
    front, 2 right front, 3 left hind, 4 right hind). Lengths in strides, time in cycles.

    ## Action Space

    A ``Box(-1, 1, (d,), float32)``; see ``creep_env.envs.encodings`` for the formulas.
    Actions outside the box are clipped; a non-finite entry raises ``ValueError``.
    Every leg's stroke stays in its own workspace of the ``LegGeometry``; where same-side
    workspaces are disjoint along x (the default bodies) feet never interfere (Eq.
    50-51), where they overlap a gait that interferes is infeasible (margin ``-inf``).

    ``encoding="ordered"``, d = 3n - 1 (n = 4 shown; creeping by construction):

    | Index | Action                      | Min | Max |
    |-------|-----------------------------|-----|-----|
    | 0     | sort key of leg 2           | -1  | 1   |
    | 1     | sort key of leg 3           | -1  | 1   |
    | 2     | sort key of leg 4           | -1  | 1   |
    | 3     | weight of touchdown gap 1   | -1  | 1   |
    | 4     | weight of touchdown gap 2   | -1  | 1   |
    | 5     | weight of touchdown gap 3   | -1  | 1   |
    | 6     | weight of touchdown gap 4   | -1  | 1   |
    | 7     | placement of leg 1          | -1  | 1   |
    | 8     | placement of leg 2          | -1  | 1   |
    | 9     | placement of leg 3          | -1  | 1   |
    | 10    | placement of leg 4          | -1  | 1   |

    Legs 2..n touch down after leg 1 in ascending key order; gap k is
    ``(1 - beta) + w_k (1 - n (1 - beta))`` with ``w = (a + 1)/2`` normalised;
    placement ``a`` puts the touchdown at ``gamma = lo + beta + (hi - lo - beta)(a + 1)/2``.

    ``encoding="raw"``, d = 2n - 1 (the gait formula itself, n = 4 shown):

    | Index | Action                      | Min | Max |
    |-------|-----------------------------|-----|-----|
    | 0     | phase of leg 2              | -1  | 1   |
    | 1     | phase of leg 3              | -1  | 1   |
    | 2     | phase of leg 4              | -1  | 1   |
    | 3     | placement of leg 1          | -1  | 1   |
    | 4     | placement of leg 2          | -1  | 1   |
    | 5     | placement of leg 3          | -1  | 1   |
    | 6     | placement of leg 4          | -1  | 1   |

    ``phi = (a + 1)/2``; a touchdown within ``snap_tol`` cycles of another leg's lift-off
    is placed exactly at it (the optimum is singular, and float32 cannot hit it).

    ## Observation Space

    A ``Box(0, 1, (1,), float32)``: the episode's context.

    | Index | Observation          | Min | Max |
    |-------|----------------------|-----|-----|
    | 0     | duty factor beta     | 0   | 1   |

    With ``beta_range`` the drawn beta is rounded to float32, so the observation is the
    exact context.

    ## Rewards

    ``reward = L * max(m(k), margin_floor)`` where ``m(k)`` is the gait's exact minimum
    longitudinal margin over the cycle in strides (``reward="static"``: the static margin,
    Def. 4), ``L = stride_length`` (1 if None). A pattern that does not straddle the x
    axis (e.g. two feet of one side lifted) has margin ``-inf`` and is floored;
    ``info["floored"]`` says so. ``reward="longitudinal_continued"`` gives such a gait
    the finite continuation of ``creep_env.continuation`` instead (Def. 10 wherever
    that is finite; ``-g/2 < 0`` for an unsupported interval of length g); the info's
    ``margin_longitudinal`` stays Def. 10's. No shaping.

    ## Starting State

    beta is ``beta``, or drawn uniformly from ``beta_range`` with ``self.np_random``
    (seeded by ``reset(seed=...)``); ``reset(options={"beta": b})`` sets it for one
    episode.

    ## Episode End

    Every episode is one step: ``terminated=True`` after the step, never truncated (no
    time limit). The observation returned by ``step`` is the finished episode's context.

    ## Info

    ``step`` returns plain JSON-ready values (no numpy types, no inf/nan); margins in
    strides, unfloored and unscaled:

    * ``beta``: the episode's duty factor.
    * ``gait``: the decoded formula, dict of lists ``beta``, ``gamma``, ``delta``,
      ``phi`` (``GaitFormula.from_dict`` rebuilds it).
    * ``sequence``: footfall sequence in the Table I convention, e.g. "1423".
    * ``gait_name``: "crawl" for 1423, else the sequence.
    * ``creeping``, ``singular``: Def. 5 flags of the gait.
    * ``interference``: Eq. 50-51 violated: False by construction where same-side
      workspaces are disjoint; where they overlap each gait is checked and an
      interfering one gets margin ``-inf`` (the reward floor), as in the oracle.
    * ``margin_longitudinal``: minimum longitudinal margin; None for ``-inf``.
    * ``margin_static``: minimum static margin (Def. 4); None for ``-inf`` or when not
      computed: it is computed for ``reward="static"`` or with ``static_info=True``
      (a convex hull per phase end costs ~30x the rest of the step).
    * ``floored``: the reward was floored (margin below ``margin_floor``, or ``-inf``).
    * ``optimum``: best longitudinal margin any creeping gait reaches at this beta in
      this geometry: ``beta - 3/4`` (Table I, Eq. 41) where an Eq. 38 crawl fits the
      workspaces (the default quadruped's do), else the oracle; None below ``1 - 1/n``,
      at beta = 1, or without ``full_info`` when it needs the oracle.
    * ``sequence_optimum``: best margin of this sequence in this geometry (the oracle's
      LP, cached); None without ``full_info``.
    * ``table_i``: quadruped: Table I's value of the sequence (which assumes no
      workspaces, only Eq. 50-51); else None.
    * ``regret``: ``L * optimum - reward`` in reward units; None for the static reward
      or without an optimum.

    ``reset`` returns ``{"beta": beta}``.

    ## Arguments

    {ARGUMENTS_TABLE}

    ``beta_range`` overrides ``beta``. The ordered encoding needs ``beta >= 1 - 1/n`` (3/4
    for a quadruped); the raw encoding accepts any beta in (0, 1) (below the threshold no
    gait is creeping, and the margin is negative). Bad values raise ``ValueError`` at
    construction.

    ## Version History

    * v0: initial version; ``info["margin_static"]`` is None by default since
      ``static_info`` was added (pass ``static_info=True`` for it).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array", "ansi"], "render_fps": 1}  # noqa: RUF012

    def __init__(self, *, render_mode: str | None = None, **settings: Any) -> None:
        """Keywords: the settings of ``creep_env.spec.TaskSpec`` (see Arguments)."""
        self.task = GaitTask(TaskSpec.from_kwargs(settings, who="CreepingGait-v0"))
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode = {render_mode!r}; choose one of "
                f"{', '.join(self.metadata['render_modes'])} or None"
            )
        self.render_mode = render_mode
        self.encoding = self.task.encoding
        self.action_space = self.encoding.action_space
        self.observation_space: spaces.Box = self.task.observation_space()  # type: ignore[assignment]
        self._beta: float | None = None
        self._obs = np.array([self.task.beta], dtype=np.float32)
        """``[beta]`` of the current episode; ``reset`` and ``step`` return copies."""
        self._last: tuple[GaitFormula, dict[str, Any], float] | None = None
        """The last gait played, its info and reward (kept until the next step)."""
        self._frame: NDArray[np.uint8] | str | None = None
        """``render()`` of ``_last`` (drawn at the first call after the step)."""
        self._ended = False
        """The episode's one step was taken: ``step`` needs a ``reset`` first."""

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        """Start an episode: draw (or set) the duty factor; observation ``[beta]``."""
        if seed is not None:  # gym.Env.reset does nothing else
            super().reset(seed=seed)
        task = self.task
        if options and "beta" in options:
            beta = task.check_beta(options["beta"])
        elif task.spec.beta_range is None:
            beta = task.spec.beta
        else:
            beta = task.sample_beta(self.np_random)
        if beta != self._beta:
            self._obs = np.array([beta], dtype=np.float32)
        self._beta = beta
        self._ended = False  # _last stays: render() shows the last gait until the next step
        return self._obs.copy(), {"beta": beta}

    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[ObsArray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Evaluate one gait; the episode ends (``terminated=True``)."""
        beta = open_episode_beta(self._beta, self._ended)
        reward, info = self.task.evaluate_action(action, beta)
        self._ended = True
        if self.render_mode is not None:
            g = info["gait"]
            self._last = (GaitFormula(beta, g["gamma"], g["delta"], g["phi"]), info, reward)
            self._frame = None
        return self._obs.copy(), reward, True, False, info

    def render(self) -> NDArray[np.uint8] | str | None:
        """``rgb_array``: support patterns, gait diagram and margin over the cycle of the
        last gait played (uint8 ``(H, W, 3)``); ``ansi``: a text summary. The last gait
        stays on show after ``reset`` until the next step, so a video recorder that
        renders after the automatic reset of a one-step episode (rl_zoo3's
        ``record_video``, SB3's ``VecVideoRecorder``) or at the next episode's start
        (Gymnasium's ``RecordVideo``) shows the gait; a placeholder before the first step."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; returning None")
            return None
        if self._last is None:
            beta = self._beta if self._beta is not None else self.task.beta
            if self.render_mode == "ansi":
                return f"creeping gait design, beta = {beta:.4f}: no gait yet\n"
            from creep_env.envs.render import render_blank

            return render_blank(beta)
        if self._frame is None:  # drawn once per gait: a recorder asks again after reset
            gait, info, reward = self._last
            if self.render_mode == "ansi":
                from creep_env.envs.render import ansi_summary

                self._frame = ansi_summary(gait, info, reward)
            else:
                from creep_env.envs.render import render_gait

                self._frame = render_gait(gait, info, reward)
        return self._frame if isinstance(self._frame, str) else self._frame.copy()


with_arguments_table(CreepingGaitEnv, ARGUMENTS_TABLE)
