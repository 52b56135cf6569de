"""Native vector form of ``creep_env/CreepingGaitWalk-v0``: N walking machines as arrays.

The single environment's compiled step (``creep_env.envs.walk_kernel.WalkState``) over N
rows, so rewards, observations and ends are the single environment's bit for bit
(``tests/test_walk_vector.py`` drives both with the same random actions); this module
adds Gymnasium's vector contract (spaces, same-step autoreset, batched infos).

``gym.make_vec("creep_env/CreepingGaitWalk-v0", num_envs=N,
vectorization_mode="vector_entry_point", **env_kwargs)`` builds it; it takes the single
environment's keywords (no ``render_mode``; ``full_info`` is not needed: the vector env
gives no cycle keys, use the single env to analyse gaits).

Autoreset, ``autoreset_mode=`` (``metadata["autoreset_mode"]``), as Gymnasium's own
vector envs:

* ``AutoresetMode.SAME_STEP`` (default): a row whose episode ends starts the next one in
  the same step, so the observation returned is the new episode's first; the finished
  one's is ``info["final_obs"]`` and its results are in ``info["final_info"]``:
  ``margin`` (the window's minimum, unfloored; ``nan`` for a fall), ``fell`` (bool),
  ``time`` and ``optimum``, each with its ``_key`` mask (the rows that ended), as
  Gymnasium's vector infos do.
* ``AutoresetMode.NEXT_STEP``: a row whose episode ends returns its last observation,
  ``terminated`` True and those results in the info itself (``margin``, ``fell``,
  ``optimum`` with their masks; ``time`` is the end's, ``leg`` 0: nobody decides); the
  next step ignores that row's action and returns its new episode's first observation
  (reward 0, not terminated). The mode Gymnasium's vector wrappers that keep statistics
  of observations (``NormalizeObservation``, ...) require. The new postures are drawn
  as in SAME_STEP, from the same stream.

Every step's ``info`` also has ``leg`` (the next deciding leg, 1..n) and ``time``.
Actions must be numbers of shape ``(N, 2)`` (else ``ValueError``).

Randomness: one generator (``self.np_random``, seeded by ``reset(seed=...)``) draws the
starting postures of all rows, so they are not those of N single envs seeded
``seed + i``; ``reset(options={"positions": P, "swing_left": S})`` with ``(N, n)``
arrays sets them exactly.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from creep_env.envs.checks import autoreset_arg, numeric_actions
from creep_env.envs.walk import WalkTask, count_arg
from creep_env.envs.walk_kernel import WalkState
from creep_env.spec import WalkSpec

__all__ = ["CreepingGaitWalkVectorEnv"]

F = NDArray[np.float64]
B = NDArray[np.bool_]
Step = tuple[NDArray[np.float32], F, B, B, dict[str, Any]]
"""Observations, rewards, terminated, truncated, infos."""


class CreepingGaitWalkVectorEnv(VectorEnv[NDArray[np.float32], NDArray[np.float32], NDArray[Any]]):
    """``num_envs`` copies of ``CreepingGaitWalkEnv`` stepped as arrays (see the module).

    Args:
        num_envs: number of sub-environments N >= 1.
        **settings: the settings of ``CreepingGaitWalkEnv`` (``creep_env.spec.WalkSpec``;
            ``full_info`` is accepted and has no effect here, no ``render_mode``).
    """

    metadata: dict[str, Any] = {  # noqa: RUF012
        "autoreset_mode": AutoresetMode.SAME_STEP,
        "render_modes": [],
    }

    def __init__(
        self,
        num_envs: int = 1,
        *,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
        render_mode: str | None = None,
        **settings: Any,
    ):
        self.autoreset_mode = autoreset_arg(
            autoreset_mode, "an episode that is never reset has no use in training"
        )
        self.metadata = {**type(self).metadata, "autoreset_mode": self.autoreset_mode}
        spec = WalkSpec.from_kwargs(settings, who="the vector CreepingGaitWalk-v0")
        self.task = task = WalkTask(spec)
        if render_mode is not None:
            raise ValueError("the vector environment does not render; use the single env")
        self.num_envs = count_arg("num_envs", num_envs, 1)
        self.render_mode = None
        self.single_action_space = task.action_space()
        self.single_observation_space = task.observation_space()
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._n = task.n_legs
        self.state = WalkState(task, num_envs, autoreset=True)
        """The machines: the compiled step of ``walk_kernel`` (the single env's, N rows)."""
        self._bind_views()
        self.lo, self.hi, self.span = np.array(task.lo), np.array(task.hi), np.array(task.span)
        self._rows = np.arange(num_envs)
        self._started = False
        self._pending = np.zeros(num_envs, dtype=np.bool_)
        """NEXT_STEP: the rows whose episode ended in the last step (started again in the
        state already; this step returns their new first observation)."""

    _VIEWS = ("p", "down", "lift_x", "target", "land_t", "lift_t", "td_t")

    def _bind_views(self) -> None:
        """The machines' named arrays (views of ``state``'s)."""
        st = self.state
        self.p, self.down, self.lift_x, self.target = st.p, st.down, st.lift_x, st.target
        self.land_t, self.lift_t, self.td_t = st.land_t, st.lift_t, st.td_t

    def __getstate__(self) -> dict[str, Any]:
        """The env without its views of the state (pickle would copy them apart from
        it); ``__setstate__`` binds them again."""
        return {k: v for k, v in self.__dict__.items() if k not in self._VIEWS}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._bind_views()

    # ----------------------------------------------------------------- reset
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
        self.state.pool = np.zeros(0)  # the autoresets' numbers come from the new stream
        self.state.cursor[0] = 0
        self.state.start(self._rows, pos, left)
        self._started = True
        self._pending[:] = False
        return self.state.obs.copy(), {"leg": self.state.leg.copy(), "time": self.state.t.copy()}

    # ------------------------------------------------------------------- step
    def step(self, actions: NDArray[np.float32]) -> Step:
        """One decision per row; rows with no decision left at the instant walk on
        (NEXT_STEP: rows that ended in the last step only show their new episode)."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        N, st = self.num_envs, self.state
        a = numeric_actions(actions, (N, 2))
        if a.dtype != np.float32:
            a = a.astype(np.float64)
        next_step = self.autoreset_mode == AutoresetMode.NEXT_STEP
        active = ~self._pending if next_step else None
        st.step(np.ascontiguousarray(a), rng=self.np_random, active=active)
        done = st.done.copy()
        final = self._final(done) if done.any() else None
        obs = st.obs.copy()
        info: dict[str, Any] = {"leg": st.leg.copy(), "time": st.t.copy()}
        if next_step:
            self._pending = done.copy()  # the caller may write to the returned flags
            if final is not None:  # the ended rows show their end, not the new start
                obs[done] = st.fin_obs[done]
                info["leg"][done] = 0
                info["time"][done] = final.pop("time")[done]
                del final["_time"]
                info.update(final)
        elif final is not None:
            info["final_obs"] = st.fin_obs.copy()
            info["_final_obs"] = done
            info["final_info"] = final
            info["_final_info"] = done
        return obs, st.reward.copy(), done, np.zeros(N, dtype=np.bool_), info

    def _final(self, done: B) -> dict[str, Any]:
        """The results of the rows that ended in the last step (``done``), with masks."""
        st, optimum = self.state, self.task.optimum
        final: dict[str, Any] = {
            "margin": st.fin[0].copy(),
            "fell": st.fin[2] > 0.5,
            "time": st.fin[1].copy(),
            "optimum": np.full(self.num_envs, math.nan if optimum is None else optimum),
        }
        for key in list(final):
            final[f"_{key}"] = done
        return final

    def get_state(self) -> dict[str, Any]:
        """The machines' state (``WalkState.get_state``) and the generator's (``rng``,
        ``np_random.bit_generator.state``), for exact training checkpoints. Copies."""
        return {
            "started": self._started,
            "pending": self._pending.copy(),
            **self.state.get_state(),
            "rng": copy.deepcopy(self.np_random.bit_generator.state),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore a ``get_state`` (same settings and ``num_envs``); a state without
        ``rng`` (older checkpoints) keeps the current generator."""
        self.state.set_state(state)
        self._started = bool(state["started"])
        self._pending[:] = state.get("pending", False)
        if state.get("rng") is not None:
            self.np_random.bit_generator.state = copy.deepcopy(state["rng"])
