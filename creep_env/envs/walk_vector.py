"""Native vector form of ``creep_env/CreepingGaitWalk-v0``: N walking machines as arrays.

The single environment's step (``CreepingGaitWalkEnv.step``) written once over rows: the
same floating-point operations in the same order, so rewards, observations and ends are
the single environment's bit for bit (``tests/test_walk_vector.py`` drives both with the
same random actions). Margins come from ``creep_env.margins.longitudinal_margins``, the
batched form of the ``longitudinal_margin`` the single env uses.

``gym.make_vec("creep_env/CreepingGaitWalk-v0", num_envs=N,
vectorization_mode="vector_entry_point", **env_kwargs)`` builds it; it takes the single
environment's keywords (no ``render_mode``; ``full_info`` is not needed: the vector env
gives no cycle keys, use the single env to analyse gaits).

Autoreset (``metadata["autoreset_mode"] == AutoresetMode.SAME_STEP``): a row whose
episode ends starts the next one in the same step, so the observation returned is the
new episode's first; the finished one's is ``info["final_obs"]`` and its results are in
``info["final_info"]``: ``margin`` (the window's minimum, unfloored; ``nan`` for a fall),
``fell`` (bool), ``time`` and ``optimum``, each with its ``_key`` mask (the rows that
ended), as Gymnasium's vector infos do. Every step's ``info`` also has ``leg`` (the next
deciding leg, 1..n) and ``time``.

Randomness: one generator (``self.np_random``, seeded by ``reset(seed=...)``) draws the
starting postures of all rows, so they are not those of N single envs seeded
``seed + i``; ``reset(options={"positions": P, "swing_left": S})`` with ``(N, n)``
arrays sets them exactly.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from creep_env.envs.walk import DEFAULT_BETA, DEFAULT_MARGIN_FLOOR, WalkTask
from creep_env.gait import EVENT_TOL
from creep_env.geometry import LegGeometry
from creep_env.margins import longitudinal_margins

__all__ = ["CreepingGaitWalkVectorEnv"]

F = NDArray[np.float64]
B = NDArray[np.bool_]


def _any(a: B) -> B:
    """Row-wise any over a few columns (faster than ``a.any(axis=1)`` for small n)."""
    out = a[:, 0].copy()
    for j in range(1, a.shape[1]):
        out |= a[:, j]
    return out


def _min(a: F) -> F:
    """Row-wise min over a few columns (faster than ``a.min(axis=1)`` for small n)."""
    out = a[:, 0].copy()
    for j in range(1, a.shape[1]):
        np.minimum(out, a[:, j], out=out)
    return out


class CreepingGaitWalkVectorEnv(VectorEnv[NDArray[np.float32], NDArray[np.float32], NDArray[Any]]):
    """``num_envs`` copies of ``CreepingGaitWalkEnv`` stepped as arrays (see the module).

    Args:
        num_envs: number of sub-environments N >= 1.
        **others: the keywords of ``CreepingGaitWalkEnv`` (no ``render_mode``).
    """

    metadata: dict[str, Any] = {  # noqa: RUF012
        "autoreset_mode": AutoresetMode.SAME_STEP,
        "render_modes": [],
    }

    def __init__(
        self,
        num_envs: int = 1,
        *,
        beta: float = DEFAULT_BETA,
        n_legs: int = 4,
        geometry: LegGeometry | None = None,
        warmup: float = 6.0,
        window: float = 6.0,
        start: str = "random",
        margin_floor: float = DEFAULT_MARGIN_FLOOR,
        full_info: bool = False,
        render_mode: str | None = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError("the vector environment does not render; use the single env")
        if not isinstance(full_info, bool):
            raise ValueError(f"full_info must be a bool, got {full_info!r}")
        self.task = task = WalkTask(
            beta=beta,
            n_legs=n_legs,
            geometry=geometry,
            warmup=warmup,
            window=window,
            start=start,
            margin_floor=margin_floor,
        )
        self.num_envs = num_envs
        self.render_mode = None
        self.single_action_space = task.action_space()
        self.single_observation_space = task.observation_space()
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        N, n = num_envs, task.n_legs
        self._n = n
        self.lo = np.array(task.lo)
        self.hi = np.array(task.hi)
        self.span = np.array(task.span)
        self.delta = task.delta
        self._left_cols = list(task.left)
        self._right_cols = list(task.right)
        self._rows = np.arange(N)
        self.t = np.zeros(N)
        self.p = np.zeros((N, n))
        self.down = np.ones((N, n), dtype=np.bool_)
        self.lift_x = np.zeros((N, n))
        self.target = np.zeros((N, n))
        self.land_t = np.zeros((N, n))
        self.lift_t = np.zeros((N, n))
        self.td_t = np.zeros((N, n))
        self.pend = np.zeros((N, n), dtype=np.bool_)
        """Legs that touched down at this instant and still have to decide."""
        self.low = np.zeros(N)
        """Minimum margin of the scored window so far (inf before it)."""
        self.score = np.full(N, math.nan)
        """Floored minimum so far; nan before the window (the single env's None)."""
        self.fell = np.zeros(N, dtype=np.bool_)
        self._started = False

    # ----------------------------------------------------------------- reset
    def _start_rows(self, rows: NDArray[np.intp], pos: F, left: F) -> None:
        task = self.task
        self.t[rows] = 0.0
        self.p[rows] = pos
        self.td_t[rows] = 0.0
        self.lift_x[rows] = self.lo
        air = left > 0.0
        self.down[rows] = ~air
        self.target[rows] = pos
        self.land_t[rows] = np.where(air, left, self.land_t[rows])
        self.lift_t[rows] = np.where(air, left - task.swing, self.lift_t[rows])
        self.pend[rows] = ~air
        self.low[rows] = math.inf
        self.score[rows] = math.nan
        self.fell[rows] = False

    def _random_rows(self, k: int) -> F:
        task = self.task
        if task.start == "center":
            return np.broadcast_to(0.5 * (self.lo + self.hi), (k, self._n)).copy()
        u = self.np_random.uniform(0.5, 1.0, (k, self._n))
        out: F = self.lo + self.span * u
        return out

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start N episodes; ``options={"positions": (N, n), "swing_left": (N, n)}`` sets
        the postures (see the single env's Starting State)."""
        if isinstance(seed, list):
            seed = seed[0] if seed else None
        super().reset(seed=seed)
        N, n, task = self.num_envs, self._n, self.task
        if options and ("positions" in options or "swing_left" in options):
            pos = np.broadcast_to(np.asarray(options["positions"], dtype=np.float64), (N, n))
            left = np.broadcast_to(
                np.asarray(options.get("swing_left", 0.0), dtype=np.float64), (N, n)
            )
            if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(left))):
                raise ValueError("positions and swing_left must be finite")
            if np.any(pos < self.lo) or np.any(pos > self.hi):
                raise ValueError("positions outside the workspaces")
            if np.any(left < 0.0) or np.any(left > task.swing):
                raise ValueError("swing_left must be in [0, 1 - beta]")
            if np.any(np.all(left > 0.0, axis=1)):
                raise ValueError("at least one foot must be on the ground at the start")
        else:
            pos = self._random_rows(N)
            left = np.zeros((N, n))
        self._start_rows(self._rows, pos, left)
        self._started = True
        obs = self._observation(self._margins(self.t))
        return obs, {"leg": self._leg(), "time": self.t.copy()}

    # ----------------------------------------------------------------- pieces
    def _margins(self, t: F) -> F:
        return longitudinal_margins(self.p - t[:, None], self.delta, self.down)

    def _leg(self) -> NDArray[np.int64]:
        out: NDArray[np.int64] = np.where(_any(self.pend), self.pend.argmax(axis=1) + 1, 0)
        return out

    def _lift_due(self, rows: B, until: F) -> None:
        due = self.down & ((self.p - self.lift_x) <= until[:, None]) & ~self.pend & rows[:, None]
        if due.any():
            t = self.t[:, None]
            self.down &= ~due
            self.land_t = np.where(due, t + self.task.swing, self.land_t)
            self.lift_t = np.where(due, t, self.lift_t)

    def _observation(self, m: F, rows: NDArray[np.intp] | None = None) -> NDArray[np.float32]:
        """Observations of all rows, or of ``rows`` (``m``: their current margins)."""
        task, n = self.task, self._n
        sel: Any = slice(None) if rows is None else rows
        tt = self.t[sel]
        t = tt[:, None]
        down, pend = self.down[sel], self.pend[sel]
        obs = np.zeros((tt.shape[0], task.obs_dim), dtype=np.float32)
        x = np.where(down, self.p[sel] - t, self.target[sel])
        obs[:, 0:n] = np.minimum(1.0, np.maximum(0.0, (x - self.lo) / self.span))
        obs[:, n : 2 * n] = down
        swing = np.minimum(1.0, np.maximum(0.0, (t - self.lift_t[sel]) / task.swing))
        obs[:, 2 * n : 3 * n] = np.where(down, 0.0, swing)
        lift = np.minimum(1.0, np.maximum(0.0, (self.lift_x[sel] - self.lo) / self.span))
        obs[:, 3 * n : 4 * n] = np.where(down & ~pend, lift, 0.0)
        since = np.minimum(1.0, np.maximum(0.0, (t - self.td_t[sel]) / self.span))
        obs[:, 4 * n : 5 * n] = np.where(down, since, 0.0)
        has = _any(pend)
        leg = pend.argmax(axis=1)
        obs[np.flatnonzero(has), 5 * n + leg[has]] = 1.0
        floor, top = task.margin_floor, task.margin_bound
        obs[:, 6 * n] = np.minimum(top, np.maximum(floor, m))
        obs[:, 6 * n + 1] = np.where(
            np.isnan(self.score[sel]), top, np.minimum(top, np.maximum(floor, self.low[sel]))
        )
        obs[:, 6 * n + 2] = np.minimum(1.0, tt / task.horizon)
        obs[:, 6 * n + 3] = tt >= task.warmup
        return obs

    # ------------------------------------------------------------------- step
    def step(
        self, actions: NDArray[np.float32]
    ) -> tuple[
        NDArray[np.float32],
        NDArray[np.float64],
        NDArray[np.bool_],
        NDArray[np.bool_],
        dict[str, Any],
    ]:
        """One decision per row; rows with no decision left at the instant walk on."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        task, N = self.task, self.num_envs
        rows = self._rows
        a = np.asarray(actions, dtype=np.float64).reshape(N, 2)
        if not np.all(np.isfinite(a)):
            raise ValueError("actions must be finite")
        a = np.minimum(1.0, np.maximum(-1.0, a))
        k = self.pend.argmax(axis=1)
        lo, hi = self.lo[k], self.hi[k]
        x = np.minimum(hi, np.maximum(lo, self.p[rows, k] - self.t))
        lift = x - (x - lo) * (0.5 * (a[:, 0] + 1.0))
        self.lift_x[rows, k] = np.minimum(x, np.maximum(lo, lift))
        self.target[rows, k] = lo + self.span[k] * (0.5 * (a[:, 1] + 1.0))
        self.pend[rows, k] = False
        walk: B = np.logical_not(_any(self.pend))
        reward = np.zeros(N)
        if walk.any():
            reward = self._advance(walk)
        done = walk & (self.fell | (self.t >= task.horizon))
        m_now = self._margins(self.t)
        m_now[self.fell] = -math.inf
        info: dict[str, Any] = {}
        obs = self._observation(m_now)
        if done.any():
            ended = done.copy()
            margin = np.where(self.fell | np.isnan(self.score), math.nan, self.low)
            final = {
                "margin": margin,
                "fell": self.fell.copy(),
                "time": self.t.copy(),
                "optimum": np.full(N, math.nan if task.optimum is None else task.optimum),
            }
            for key in list(final):
                final[f"_{key}"] = ended
            info["final_obs"] = obs.copy()
            info["_final_obs"] = ended
            info["final_info"] = final
            info["_final_info"] = ended
            idx = np.flatnonzero(done)
            self._start_rows(idx, self._random_rows(idx.size), np.zeros((idx.size, self._n)))
            m_new = longitudinal_margins(
                self.p[idx] - self.t[idx, None], self.delta, self.down[idx]
            )
            obs[idx] = self._observation(m_new, idx)
        info["leg"] = self._leg()
        info["time"] = self.t.copy()
        return obs, reward, done, np.zeros(N, dtype=np.bool_), info

    def _advance(self, walk: B) -> F:
        task = self.task
        tol, warm, floor, horizon = EVENT_TOL, task.warmup, task.margin_floor, task.horizon
        self._lift_due(walk, self.t + tol)
        old = np.where(np.isnan(self.score), 0.0, self.score)
        lowest = self.low.copy()
        fell = np.zeros(self.num_envs, dtype=np.bool_)
        active = walk.copy()
        while active.any():
            t = self.t
            t_end = np.minimum(horizon, _min(np.where(self.down, math.inf, self.land_t)))
            r = _min(np.where(self.down, self.p - self.lift_x, math.inf))
            t_next = np.minimum(t_end, r)
            t_next = np.where(t_next >= t_end - tol, t_end, t_next)
            piece = active & (t_next > t)
            straddle = _any(self.down[:, self._left_cols]) & _any(self.down[:, self._right_cols])
            newly = piece & ~straddle
            fell |= newly
            scored = piece & straddle & (t_next > warm)
            if scored.any():
                # each piece's start; the end of the last one after the loop (a lift-off
                # at the end of the others leaves a subset, whose margin is no larger)
                m = self._margins(np.maximum(t, warm))
                lowest = np.where(scored & (m < lowest), m, lowest)
            go = active & ~newly
            self.t = np.where(go, t_next, t)
            active = go & (t_next != t_end)
            if active.any():
                self._lift_due(active, self.t)
        ok = walk & ~fell
        last = ok & (self.t > warm)
        if last.any():
            m = self._margins(self.t)
            lowest = np.where(last & (m < lowest), m, lowest)
        self.low = np.where(fell, -math.inf, np.where(ok, lowest, self.low))
        scored_now = ok & (self.t > warm)
        self.score = np.where(
            fell, floor, np.where(scored_now, np.maximum(lowest, floor), self.score)
        )
        self.fell |= fell
        land = ok & (self.t < horizon)
        due = land[:, None] & ~self.down & (self.land_t <= (self.t + tol)[:, None])
        if due.any():
            t2 = self.t[:, None]
            self.down |= due
            self.p = np.where(due, self.target + t2, self.p)
            self.td_t = np.where(due, t2, self.td_t)
            self.lift_x = np.where(due, self.lo, self.lift_x)
            self.pend |= due
        self._lift_due(land, self.t + tol)
        new = np.where(np.isnan(self.score), 0.0, self.score)
        out: F = np.where(walk, new - old, 0.0)
        return out
