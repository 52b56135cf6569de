"""The walking env's step, compiled: ``WalkState`` holds N walking machines as arrays and
steps them in one numba call (``CreepingGaitWalkEnv`` is ``WalkState`` with one row,
``CreepingGaitWalkVectorEnv`` with N, so the two are the same code and agree bit for bit).

A step decides for each row's deciding leg (the first leg, in leg order, that touched
down at this instant and has not decided yet) where it lifts off and where it lands;
a row with no decision left walks on to its next touchdown (``_advance``): between two
touchdowns feet only lift off, so the support is constant on each piece between events
and the margin, concave and piecewise linear in time, is exact from the ends of the
pieces. Margins come from the compiled margin engine, ``creep_env.engine.support_margin``
(Def. 10 of the supporting feet). Events within ``EVENT_TOL`` of a touchdown are part of
its instant, placements first (``docs/walk.md``).

Row state (``WalkState``): ``p`` (supporting foot: its anchor, ``x = p - t``), ``lift_x``
(where it lifts off, at time ``p - lift_x``), ``target`` (where it lands after its next
or current swing), ``land_t`` / ``lift_t`` / ``td_t`` (times of its next touchdown, last
lift-off, last touchdown), ``down`` (supports), ``pend`` (must decide at this instant),
per row ``t``, ``low`` (minimum margin of the scored window, ``inf`` before it),
``score`` (the floored minimum, ``nan`` before the window) and ``fell``. With
``record=True`` every lift-off and touchdown is logged as ``(time, leg, kind, x)``
(kind 0 = lift-off with its landing spot, 1 = touchdown), for the single env's cycle
analysis and renderer.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba
import numpy as np
from numpy.typing import NDArray

from creep_env.engine import support_margin
from creep_env.gait import EVENT_TOL

__all__ = ["WalkState"]

F = NDArray[np.float64]
B = NDArray[np.bool_]
_F = TypeVar("_F", bound=Callable[..., Any])

# rows of the float state ``fs`` and of the per-row state ``rs``
P, LIFT_X, TARGET, LAND_T, LIFT_T, TD_T = range(6)
T, LOW, SCORE = range(3)
# rows of the geometry ``geo`` and entries of the constants ``c``
LO, HI, SPAN, DELTA = range(4)
SWING, TOL, WARM, HORIZON, FLOOR, TOP = range(6)


def _jit(fn: _F) -> _F:
    """Compiled and cached on disk, as ``creep_env.engine``'s kernels, and inlined into
    the callers (a quarter faster than calls)."""
    return cast(_F, numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")(fn))


@_jit
def _clip01(v: float) -> float:
    return 1.0 if v > 1.0 else (v if v > 0.0 else 0.0)


@_jit
def _margin(r: int, t: float, fs: F, down: B, geo: F, x: F) -> float:
    """Margin of row r's supporting feet at time t (``x``: a buffer of n)."""
    n = x.shape[0]
    for i in range(n):
        x[i] = fs[P, r, i] - t
    return support_margin(x, geo[DELTA], down[r])


@_jit
def _log(r: int, t: float, leg: int, kind: int, x: float, ev: F, ecount: NDArray[np.int64]) -> None:
    k = ecount[r]
    if k < ev.shape[1]:
        ev[r, k, 0] = t
        ev[r, k, 1] = leg + 1
        ev[r, k, 2] = kind
        ev[r, k, 3] = x
    ecount[r] = k + 1  # past the buffer: the caller sees the overflow


@_jit
def _lift_due(
    r: int, until: float, fs: F, down: B, pend: B, rs: F, c: F, ev: F, ecount: NDArray[np.int64]
) -> bool:
    """Lift every supporting foot of row r that is not deciding and whose lift-off time
    is at or before ``until``; whether any was."""
    t = rs[T, r]
    lifted = False
    for i in range(down.shape[1]):
        if down[r, i] and not pend[r, i] and fs[P, r, i] - fs[LIFT_X, r, i] <= until:
            down[r, i] = False
            fs[LAND_T, r, i] = t + c[SWING]
            fs[LIFT_T, r, i] = t
            lifted = True
            if ev.shape[1]:
                _log(r, t, i, 0, fs[TARGET, r, i], ev, ecount)
    return lifted


@_jit
def _touch_down(
    r: int, fs: F, down: B, pend: B, rs: F, geo: F, c: F, ev: F, ecount: NDArray[np.int64]
) -> None:
    """Land row r's feet due at its time t (within the instant), placements first: each at
    its target, deciding (``pend``), lifting at its workspace's rear end unless it decides
    otherwise; then lift the feet due by the end of the instant."""
    t = rs[T, r]
    due = t + c[TOL]
    for i in range(down.shape[1]):
        if not down[r, i] and fs[LAND_T, r, i] <= due:
            down[r, i] = True
            if ev.shape[1]:
                _log(r, t, i, 1, fs[TARGET, r, i], ev, ecount)
            fs[P, r, i] = fs[TARGET, r, i] + t
            fs[TD_T, r, i] = t
            fs[LIFT_X, r, i] = geo[LO, i]
            pend[r, i] = True
    _lift_due(r, due, fs, down, pend, rs, c, ev, ecount)


@_jit
def _fall(r: int, rs: F, fell: B, c: F, old: float) -> float:
    """Row r falls (its supporting feet do not straddle the body on a piece of positive
    length): margin ``-inf``, the floored score, the episode ends; the reward (``old``:
    the score before this step, 0 before the window)."""
    rs[LOW, r] = -math.inf
    rs[SCORE, r] = c[FLOOR]
    fell[r] = True
    return float(c[FLOOR] - old)


@_jit
def _arrive(
    r: int, lowest: float, old: float, fs: F, down: B, pend: B, rs: F, geo: F, c: F, ev: F,
    ecount: NDArray[np.int64],
) -> float:  # fmt: skip
    """Row r has walked to its next touchdown (or the horizon) with minimum margin
    ``lowest``: record it and the floored score (past the warm-up), land the feet due
    (before the horizon); the reward (``old``: the score before this step, 0 before the
    window)."""
    t = rs[T, r]
    rs[LOW, r] = lowest
    if t > c[WARM]:
        rs[SCORE, r] = max(lowest, c[FLOOR])
    if t < c[HORIZON]:
        _touch_down(r, fs, down, pend, rs, geo, c, ev, ecount)
    return (0.0 if math.isnan(rs[SCORE, r]) else rs[SCORE, r]) - old


@_jit
def _advance(
    r: int, fs: F, down: B, pend: B, rs: F, fell: B, geo: F, c: F, ev: F,
    ecount: NDArray[np.int64], x: F, m_now: F,
) -> float:  # fmt: skip
    """Walk row r from this instant to its next touchdown (or the end); the reward.
    ``m_now[r]``: the margin at this instant before the lift-offs due now."""
    n = down.shape[1]
    tol, warm, horizon, swing = c[TOL], c[WARM], c[HORIZON], c[SWING]
    old = 0.0 if math.isnan(rs[SCORE, r]) else rs[SCORE, r]
    lowest = rs[LOW, r]
    until = rs[T, r] + tol  # first the lift-offs due now (or within the instant)
    first = True
    while True:
        # one pass over the legs: lift those due by ``until``, then the next lift-off
        # (t_next) and touchdown (t_end), the straddle and the positions at the start
        t = rs[T, r]
        start = max(t, warm)
        t_end = horizon
        t_next = math.inf
        left = right = lifted = False
        for i in range(n):
            if down[r, i]:
                v = fs[P, r, i] - fs[LIFT_X, r, i]
                if v <= until and not pend[r, i]:
                    down[r, i] = False
                    fs[LAND_T, r, i] = t + swing
                    fs[LIFT_T, r, i] = t
                    lifted = True
                    if ev.shape[1]:
                        _log(r, t, i, 0, fs[TARGET, r, i], ev, ecount)
                else:
                    t_next = min(t_next, v)
                    left = left or geo[DELTA, i] > 0.0
                    right = right or geo[DELTA, i] < 0.0
                    x[i] = fs[P, r, i] - start
            if not down[r, i] and fs[LAND_T, r, i] < t_end:
                t_end = fs[LAND_T, r, i]
        if t_next >= t_end - tol:  # within the touchdown's instant: after it
            t_next = t_end
        if t_next > t:  # a piece of positive length with constant support
            if not (left and right):
                return _fall(r, rs, fell, c, old)
            if t_next > warm:
                # the piece's start (with no lift-off at the first piece's start, the
                # support of m_now); its end only for the last piece: a lift-off at the
                # end of the others leaves a subset, whose margin is no larger
                if first and not lifted and t >= warm:
                    m = m_now[r]
                else:
                    m = support_margin(x, geo[DELTA], down[r])
                if t_next == t_end:
                    m = min(m, _margin(r, t_next, fs, down, geo, x))
                if m < lowest:
                    lowest = m
        rs[T, r] = t_next
        if t_next == t_end:
            break
        until = t_next
        first = False
    return _arrive(r, lowest, old, fs, down, pend, rs, geo, c, ev, ecount)


@_jit
def _observe(
    r: int, m: float, fs: F, down: B, pend: B, rs: F, geo: F, c: F, obs: NDArray[np.float32],
    leg: NDArray[np.int64],
) -> None:  # fmt: skip
    """Row r's observation (``m``: its current margin; the env's Observation table) and
    its deciding leg (1..n, 0: none)."""
    n = down.shape[1]
    t = rs[T, r]
    first = True
    leg[r] = 0
    for i in range(n):
        lo, span = geo[LO, i], geo[SPAN, i]
        lift = since = swing = 0.0
        if down[r, i]:
            u = (fs[P, r, i] - t - lo) / span
            since = _clip01((t - fs[TD_T, r, i]) / span)
            if not pend[r, i]:
                lift = _clip01((fs[LIFT_X, r, i] - lo) / span)
        else:
            u = (fs[TARGET, r, i] - lo) / span
            swing = _clip01((t - fs[LIFT_T, r, i]) / c[SWING])
        obs[r, i] = _clip01(u)
        obs[r, n + i] = 1.0 if down[r, i] else 0.0
        obs[r, 2 * n + i] = swing
        obs[r, 3 * n + i] = lift
        obs[r, 4 * n + i] = since
        obs[r, 5 * n + i] = 1.0 if pend[r, i] and first else 0.0
        if pend[r, i] and first:
            leg[r] = i + 1
            first = False
    floor, top = c[FLOOR], c[TOP]
    obs[r, 6 * n] = top if m > top else (m if m > floor else floor)
    low = rs[LOW, r]
    if math.isnan(rs[SCORE, r]):
        obs[r, 6 * n + 1] = top
    else:
        obs[r, 6 * n + 1] = top if low > top else (low if low > floor else floor)
    frac = t / c[HORIZON]
    obs[r, 6 * n + 2] = 1.0 if frac > 1.0 else frac
    obs[r, 6 * n + 3] = 1.0 if t >= c[WARM] else 0.0


@_jit
def _step(
    act: NDArray[np.floating[Any]], exact: bool, active: B, fs: F, down: B, pend: B, rs: F,
    fell: B, geo: F, c: F, ev: F, ecount: NDArray[np.int64], reward: F, done: B, m_now: F,
    obs: NDArray[np.float32], leg: NDArray[np.int64], auto: int, pool: F,
    cursor: NDArray[np.int64], fin: F, fin_obs: NDArray[np.float32],
) -> bool:  # fmt: skip
    """One decision per ``active`` row (see ``WalkState.step``; the others keep their
    state, reward 0, not done); False (and nothing done) if an active row's action is
    not finite. ``auto``: 0 no autoreset; 1 a row that ended starts again at
    ``lo + span * u``, u the next n numbers of ``pool`` from ``cursor[0]`` on; 2 at the
    workspaces' centres (how it ended first in ``fin`` and ``fin_obs``)."""
    rows, n = down.shape
    for r in range(rows):
        if active[r] and not (np.isfinite(act[r, 0]) and np.isfinite(act[r, 1])):
            return False
    x = np.empty(n)
    pos = np.empty(n)
    still = np.zeros(n)
    for r in range(rows):
        if not active[r]:
            reward[r] = 0.0
            done[r] = False
            continue
        k = 0
        while k < n - 1 and not pend[r, k]:
            k += 1
        lo = geo[LO, k]
        if exact:
            fs[LIFT_X, r, k] = act[r, 0]
            fs[TARGET, r, k] = act[r, 1]
        else:
            a0 = min(1.0, max(-1.0, act[r, 0]))
            a1 = min(1.0, max(-1.0, act[r, 1]))
            xk = min(geo[HI, k], max(lo, fs[P, r, k] - rs[T, r]))  # just placed: up to rounding
            lift = xk - (xk - lo) * (0.5 * (a0 + 1.0))
            fs[LIFT_X, r, k] = min(xk, max(lo, lift))
            fs[TARGET, r, k] = lo + geo[SPAN, k] * (0.5 * (a1 + 1.0))
        pend[r, k] = False
        walk = True
        for i in range(n):
            if pend[r, i]:
                walk = False
        reward[r] = 0.0
        if walk:
            reward[r] = _advance(r, fs, down, pend, rs, fell, geo, c, ev, ecount, x, m_now)
        done[r] = walk and (fell[r] or rs[T, r] >= c[HORIZON])
        m_now[r] = -math.inf if fell[r] else _margin(r, rs[T, r], fs, down, geo, x)
        _observe(r, m_now[r], fs, down, pend, rs, geo, c, obs, leg)
        if auto and done[r]:
            fin_obs[r] = obs[r]
            unscored = fell[r] or math.isnan(rs[SCORE, r])
            fin[0, r] = math.nan if unscored else rs[LOW, r]
            fin[1, r] = rs[T, r]
            fin[2, r] = 1.0 if fell[r] else 0.0
            for i in range(n):
                if auto == 1:
                    pos[i] = geo[LO, i] + geo[SPAN, i] * pool[cursor[0]]
                    cursor[0] += 1
                else:
                    pos[i] = 0.5 * (geo[LO, i] + geo[HI, i])
            _start_row(r, pos, still, fs, down, pend, rs, fell, geo, c, ecount, m_now, obs, leg, x)
    return True


@_jit
def _start_row(
    r: int, pos: F, left: F, fs: F, down: B, pend: B, rs: F, fell: B, geo: F, c: F,
    ecount: NDArray[np.int64], m_now: F, obs: NDArray[np.float32], leg: NDArray[np.int64],
    x: F,
) -> None:  # fmt: skip
    """Start row r's episode: postures ``pos``, swing time left ``left`` (n each)."""
    rs[T, r] = 0.0
    rs[LOW, r] = math.inf
    rs[SCORE, r] = math.nan
    fell[r] = False
    ecount[r] = 0
    for i in range(down.shape[1]):
        fs[P, r, i] = pos[i]
        fs[TD_T, r, i] = 0.0
        fs[LIFT_X, r, i] = geo[LO, i]
        fs[TARGET, r, i] = pos[i]
        air = left[i] > 0.0
        down[r, i] = not air
        pend[r, i] = not air
        if air:
            fs[LAND_T, r, i] = left[i]
            fs[LIFT_T, r, i] = left[i] - c[SWING]
    m_now[r] = _margin(r, 0.0, fs, down, geo, x)
    _observe(r, m_now[r], fs, down, pend, rs, geo, c, obs, leg)


@_jit
def _start(
    rows: NDArray[np.intp], pos: F, left: F, fs: F, down: B, pend: B, rs: F, fell: B, geo: F,
    c: F, ecount: NDArray[np.int64], m_now: F, obs: NDArray[np.float32], leg: NDArray[np.int64],
) -> None:  # fmt: skip
    """Start the episodes of ``rows`` (postures ``pos``, swing left ``left``, one row each)."""
    x = np.empty(down.shape[1])
    for q in range(rows.shape[0]):
        _start_row(
            rows[q], pos[q], left[q], fs, down, pend, rs, fell, geo, c, ecount, m_now, obs, leg, x
        )


class WalkState:
    """N walking machines of one task (a ``creep_env.envs.walk.WalkTask``) as arrays.

    Args:
        task: the validated settings.
        num_envs: number of rows N.
        record: log every row's events (``events(r)``); the single env does.
    """

    def __init__(
        self, task: Any, num_envs: int, *, record: bool = False, autoreset: bool = False
    ) -> None:
        n, N = task.n_legs, num_envs
        self.task = task
        self.auto = (1 if task.start == "random" else 2) if autoreset else 0
        """Autoreset in ``step`` (the vector env's same-step autoreset): 0 off, 1 random
        starts, 2 centre starts."""
        self.pool = np.zeros(0)
        """Random numbers in [0.5, 1) for the random starts of autoresets, used in order."""
        self.cursor = np.zeros(1, dtype=np.int64)
        self.fin = np.zeros((3, N))
        """Of the rows that ended in the last step: their margin (nan: a fall, or no
        scored time), time and fall (1.0: fell)."""
        self.fin_obs = np.zeros((N, task.obs_dim), dtype=np.float32)
        """Of the rows that ended in the last step: their last observation."""
        self.fs = np.zeros((6, N, n))
        self.down = np.ones((N, n), dtype=np.bool_)
        self.pend = np.zeros((N, n), dtype=np.bool_)
        self.rs = np.zeros((3, N))
        self.fell = np.zeros(N, dtype=np.bool_)
        self.geo = np.array([task.lo, task.hi, task.span, task.delta], dtype=np.float64)
        self.c = np.array(
            [task.swing, EVENT_TOL, task.warmup, task.horizon, task.margin_floor, task.margin_bound]
        )
        # each leg swings at most horizon / swing + 1 times, two events a swing
        cap = 2 * n * (math.ceil(task.horizon / task.swing) + 2) if record else 0
        self.ev = np.zeros((N, cap, 4))
        self.ecount = np.zeros(N, dtype=np.int64)
        self.reward = np.zeros(N)
        self.done = np.zeros(N, dtype=np.bool_)
        self.m_now = np.zeros(N)
        self.obs = np.zeros((N, task.obs_dim), dtype=np.float32)
        self.leg = np.zeros(N, dtype=np.int64)
        """The deciding leg of every row (1..n; 0: none), after ``start`` and ``step``."""
        self._all_rows = np.ones(N, dtype=np.bool_)
        self._bind_views()

    _VIEWS = ("p", "lift_x", "target", "land_t", "lift_t", "td_t", "t", "low", "score")
    """Named rows of ``fs`` and ``rs`` (views: writing the arrays updates them)."""

    def _bind_views(self) -> None:
        self.p, self.lift_x, self.target = self.fs[P], self.fs[LIFT_X], self.fs[TARGET]
        self.land_t, self.lift_t, self.td_t = self.fs[LAND_T], self.fs[LIFT_T], self.fs[TD_T]
        self.t, self.low, self.score = self.rs[T], self.rs[LOW], self.rs[SCORE]

    def __getstate__(self) -> dict[str, Any]:
        """The state without its views (pickle would copy each view on its own, so they
        would stop following ``fs`` and ``rs``); ``__setstate__`` binds them again."""
        return {k: v for k, v in self.__dict__.items() if k not in self._VIEWS}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._bind_views()

    def start(self, rows: NDArray[np.intp], pos: F, left: F) -> None:
        """Start the episodes of ``rows`` (``(k, n)`` postures and swing times left);
        their margins go to ``m_now``, their observations to ``obs``."""
        _start(
            np.ascontiguousarray(rows, dtype=np.intp),
            np.ascontiguousarray(pos, dtype=np.float64),
            np.ascontiguousarray(left, dtype=np.float64),
            self.fs, self.down, self.pend, self.rs, self.fell, self.geo, self.c, self.ecount,
            self.m_now, self.obs, self.leg,
        )  # fmt: skip

    def step(
        self,
        act: NDArray[np.floating[Any]],
        exact: bool = False,
        rng: np.random.Generator | None = None,
        active: NDArray[np.bool_] | None = None,
    ) -> None:
        """One decision per row: ``act`` ``(N, 2)`` C-contiguous float32 or float64 Box
        actions (clipped), or with ``exact`` the lift-off and landing x themselves
        (inside the workspace). Fills ``reward``, ``done``, ``m_now``, ``obs`` and
        ``leg``; a done row stays as it ended. ``ValueError`` (and no step) if an action
        is not finite. With ``autoreset``, rows that end start again in the same step
        (``fell``, ``fin`` and ``fin_obs`` say how they ended; random starts from ``rng``).
        ``active`` (``(N,)`` bool, default all): the rows that step; the others keep their
        state, reward 0 and not done (the vector env's NEXT_STEP resets)."""
        if self.auto == 1:
            need = self.fell.shape[0] * self.fs.shape[2]
            if self.pool.shape[0] - int(self.cursor[0]) < need:
                if rng is None:
                    raise ValueError("autoreset with random starts needs rng")
                rest = self.pool[int(self.cursor[0]) :]
                self.pool = np.concatenate([rest, rng.uniform(0.5, 1.0, 16 * need)])
                self.cursor[0] = 0
        if active is None:
            active = self._all_rows
        ok = _step(
            act, exact, active, self.fs, self.down, self.pend, self.rs, self.fell, self.geo, self.c,
            self.ev, self.ecount, self.reward, self.done, self.m_now, self.obs, self.leg,
            self.auto, self.pool, self.cursor, self.fin, self.fin_obs,
        )  # fmt: skip
        if not ok:
            raise ValueError("actions must be finite")
        if self.ev.shape[1] and int(self.ecount.max()) > self.ev.shape[1]:
            raise RuntimeError("event log overflow (a bug: the log holds every possible event)")

    _ARRAYS = (
        "fs",
        "down",
        "pend",
        "rs",
        "fell",
        "ecount",
        "m_now",
        "obs",
        "leg",
        "pool",
        "cursor",
    )

    def get_state(self) -> dict[str, Any]:
        """Copies of the arrays that make up the machines' state (with the autoresets'
        random numbers), for checkpoints; ``set_state`` puts them back."""
        return {name: getattr(self, name).copy() for name in self._ARRAYS}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore a ``get_state`` of a state of the same task and size."""
        for name in self._ARRAYS:
            value = np.asarray(state[name])
            if name == "pool":
                self.pool = value.astype(np.float64).copy()
            else:
                getattr(self, name)[...] = value

    def events(self, r: int) -> list[tuple[float, int, int, float]]:
        """Row r's event log: ``(time, leg, kind, x)``."""
        return [
            (float(t), int(leg), int(kind), float(x))
            for t, leg, kind, x in self.ev[r, : self.ecount[r]].tolist()
        ]
