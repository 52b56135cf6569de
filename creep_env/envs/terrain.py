"""``creep_env/CreepingGaitTerrain-v0``: the walking machine over ground with holes.

The machine, decisions, margins and reward of ``creep_env/CreepingGaitWalk-v0``
(``docs/walk.md``; this env holds one ``CreepingGaitWalkEnv`` and steps it), over a
``creep_env.terrain.Terrain``: a foot that lands in a hole is a fall (the floor, the
episode ends); nothing moves it. The observation adds each foot's forbidden map ahead.
``docs/terrain.md`` has the construction rule of the terrains and the exact oracle
(``creep_env.terrain_oracle``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from creep_env.envs.walk import ARGUMENTS_TABLE as _WALK_TABLE
from creep_env.envs.walk import CreepingGaitWalkEnv
from creep_env.spec import with_arguments_table
from creep_env.terrain import (
    Terrain,
    TerrainError,
    check_terrain_settings,
    forbidden_fractions,
    generate_terrain,
    track_of,
)

__all__ = ["TERRAIN_DEFAULTS", "CreepingGaitTerrainEnv", "TerrainSettings"]

ObsArray = NDArray[np.float32]
MAX_CELLS = 256
"""Most cells of a foot's forbidden map."""


@dataclass(frozen=True)
class TerrainSettings:
    """The terrain's own settings (the walking ones are ``creep_env.spec.WalkSpec``'s)."""

    density: float = 0.2
    hole_min: float = 0.1
    hole_max: float = 0.5
    cells: int = 16


TERRAIN_DEFAULTS = TerrainSettings()
_TERRAIN_ROWS = [
    ("density", "float", "0.2", "fraction of each track's holed stretch forbidden, [0, 0.5]"),
    ("hole_min", "float", "0.1", "shortest hole (length units)"),
    ("hole_max", "float", "0.5", "longest hole; lengths uniform in [hole_min, hole_max]"),
    ("cells", "int", "16", f"cells of each foot's forbidden map, 1 to {MAX_CELLS}"),
]


class CreepingGaitTerrainEnv(gym.Env[ObsArray, NDArray[np.float32]]):
    r"""## Description

    The walking machine of ``creep_env/CreepingGaitWalk-v0`` (``docs/walk.md``: unit
    speed, swing ``1 - beta``, one decision per touchdown) over rough ground: each foot
    track (left: odd legs, right: even legs) has holes, open intervals of the ground
    that cannot bear weight (McGhee & Iswandhi 1979's free-gait problem). A foot that
    lands inside a hole (by more than 1e-9) is a fall: the episode ends with the floor.
    Nothing moves a foot off a hole; choosing where and when to step is the agent's.
    A terrain is drawn from the episode's seed (``density``, hole lengths uniform in
    ``[hole_min, hole_max]``, the construction rule of ``docs/terrain.md`` that keeps a
    crossing with a positive margin) or given by ``reset(options={"terrain": ...})``.
    With ``density = 0`` (and no terrain option) the env is CreepingGaitWalk-v0 with
    zeros appended to the observation.

    ## Action Space

    As CreepingGaitWalk-v0: ``Box(-1, 1, (2,), float32)``, stance fraction and landing
    spot of the deciding leg (``info["leg"]``), in its workspace:

    | Index | Action          | Min | Max |
    |-------|-----------------|-----|-----|
    | 0     | stance fraction | -1  | 1   |
    | 1     | landing spot    | -1  | 1   |

    ## Observation Space

    ``Box`` of ``6 n + 4 + n C`` float32 (n legs, C = ``cells``): CreepingGaitWalk-v0's
    observation (indices ``0 .. 6 n + 3``, its table), then for each leg its forbidden
    map: C equal cells covering the world stretch ``[t + lo, t + hi + (hi - lo)]`` on
    the leg's track (``t`` the time, so the COG's world position; ``[lo, hi]`` the leg's
    workspace: where the foot can land now and up to one workspace length later), each
    the fraction of the cell that is a hole:

    | Index               | Observation                                   | Min | Max |
    |---------------------|-----------------------------------------------|-----|-----|
    | 0 .. 6n+3           | the walking env's observation                 | (see walk) | |
    | 6n+4 + C(i-1) + c   | hole fraction of cell c of leg i's map        | 0   | 1   |

    ## Rewards

    As CreepingGaitWalk-v0: with ``S(t)`` the floored running minimum of the margin over
    the scored window, each step pays ``S(t') - S(t)``; the return is ``S`` at the end,
    exact from the event times. A fall (a foot in a hole, or no straddle) pays the floor.

    ## Starting State

    As CreepingGaitWalk-v0 (``start``, ``positions`` / ``swing_left`` options). The
    terrain is drawn at every ``reset`` from the env's generator unless
    ``options["terrain"]`` gives one (``{"left": [[a, b], ...], "right": [...]}``, world
    x, checked; a start foot inside a hole is refused).

    ## Episode End

    ``terminated`` at ``warmup + window``, or at a fall: a foot lands in a hole, or the
    support does not straddle the x axis. Never truncated.

    ## Info

    The walking env's keys, and ``hole``: the leg (1..n) that landed in a hole, 0 if
    none. ``margin`` is ``-inf`` and ``fell`` True after a fall into a hole.

    ## Arguments

    {ARGUMENTS_TABLE}

    ## Version History

    * v0: initial version.
    """

    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 10}  # noqa: RUF012

    def __init__(
        self,
        *,
        density: float = TERRAIN_DEFAULTS.density,
        hole_min: float = TERRAIN_DEFAULTS.hole_min,
        hole_max: float = TERRAIN_DEFAULTS.hole_max,
        cells: int = TERRAIN_DEFAULTS.cells,
        **settings: Any,
    ) -> None:
        """Keywords: the terrain settings and those of ``creep_env.spec.WalkSpec``."""
        self.walk = CreepingGaitWalkEnv(**settings)
        """The walking machine this env steps."""
        task = self.walk.task
        self.task = task
        d, h0, h1 = check_terrain_settings(density, hole_min, hole_max, task.beta, task.geometry)
        if isinstance(cells, bool) or not isinstance(cells, int | np.integer):
            raise TerrainError(f"cells must be an int, got {cells!r}")
        if not 1 <= cells <= MAX_CELLS:
            raise TerrainError(f"cells = {cells} must be in [1, {MAX_CELLS}]")
        self.settings = TerrainSettings(d, h0, h1, int(cells))
        n = task.n_legs
        self._n = n
        base = self.walk.observation_space
        assert isinstance(base, spaces.Box)
        extra = n * self.settings.cells
        self.observation_space = spaces.Box(
            np.concatenate([base.low, np.zeros(extra, np.float32)]),
            np.concatenate([base.high, np.ones(extra, np.float32)]),
            dtype=np.float32,
        )
        self.action_space = self.walk.action_space
        c = self.settings.cells
        frac = np.linspace(0.0, 1.0, c + 1)
        lo, hi = np.array(task.lo), np.array(task.hi)
        self._edges0 = lo[:, None] + (2.0 * (hi - lo))[:, None] * frac[None, :]
        """Map cell edges of every leg at t = 0 (``(n, C + 1)``, body frame)."""
        self._tracks = np.array([track_of(leg) for leg in range(1, n + 1)])
        self.terrain = Terrain.flat()
        """The terrain of the current episode."""
        self._starts, self._ends = self.terrain.arrays()
        self._rng: np.random.Generator | None = None
        self._done = True
        self._hole = 0

    # ------------------------------------------------------------------ reset
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        """A new terrain (drawn, or ``options["terrain"]``) and the walk's start."""
        super().reset(seed=seed)
        if seed is not None or self._rng is None:
            entropy = seed if seed is not None else int(self.np_random.integers(2**63))
            self._rng = np.random.default_rng(np.random.SeedSequence(entropy, spawn_key=(25,)))
        walk_options = None
        if options:
            walk_options = {k: v for k, v in options.items() if k != "terrain"} or None
        if options and "terrain" in options:
            self.terrain = Terrain.from_dict(options["terrain"])
        else:
            s, t = self.settings, self.task
            self.terrain = generate_terrain(
                self._rng,
                density=s.density,
                hole_min=s.hole_min,
                hole_max=s.hole_max,
                beta=t.beta,
                geometry=t.geometry,
                warmup=t.warmup,
                window=t.window,
            )
        self._starts, self._ends = self.terrain.arrays()
        obs, info = self.walk.reset(seed=seed, options=walk_options)
        st = self.walk.state
        for i in range(self._n):
            if st.down[0, i] and self.terrain.in_hole(int(self._tracks[i]), float(st.p[0, i])):
                raise TerrainError(
                    f"leg {i + 1} starts at x = {float(st.p[0, i]):.6g}, inside a hole of the "
                    "terrain"
                )
        self._done, self._hole = False, 0
        return self._observe(obs), self._info(info)

    # ------------------------------------------------------------------- step
    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[ObsArray, SupportsFloat, bool, bool, dict[str, Any]]:
        """The deciding leg's lift-off point and landing spot; walk to the next touchdown
        (a foot landing in a hole ends the episode)."""
        if self._done:
            raise gym.error.ResetNeeded("the episode is over: call reset()")
        before = self._mark()
        return self._after(before, *self.walk.step(action))

    def step_exact(
        self, lift: float, land: float
    ) -> tuple[ObsArray, float, bool, bool, dict[str, Any]]:
        """The step of a decoded action (``CreepingGaitWalkEnv.step_exact``): the deciding
        leg lifts off at body x ``lift`` and lands at body x ``land``."""
        if self._done:
            raise gym.error.ResetNeeded("the episode is over: call reset()")
        before = self._mark()
        obs, r, term, trunc, info = self._after(before, *self.walk.step_exact(lift, land))
        return obs, float(r), term, trunc, info

    def _mark(self) -> tuple[int, float]:
        """The event count and the score before a step (0 before the window)."""
        score = self.walk.score_so_far()
        return int(self.walk.state.ecount[0]), 0.0 if score is None else score

    def _after(
        self,
        before: tuple[int, float],
        obs: ObsArray,
        reward: SupportsFloat,
        terminated: bool,
        truncated: bool,
        info: dict[str, Any],
    ) -> tuple[ObsArray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Check the touchdowns of the step against the holes."""
        k0, old = before
        st = self.walk.state
        for t, leg, kind, x in st.ev[0, k0 : int(st.ecount[0])].tolist():
            if kind == 1 and self.terrain.in_hole(track_of(int(leg)), x + t):
                self._hole = int(leg)
                break
        if self._hole:
            floor = self.task.margin_floor
            reward, terminated = floor - old, True
            info = dict(info, margin=-math.inf, fell=True, leg=0)
            if "sequence" in info and not self.walk.full_info:
                info.pop("gait", None)
        self._done = bool(terminated)
        return self._observe(obs), reward, terminated, truncated, self._info(info)

    # ------------------------------------------------------------ observation
    def forbidden_map(self) -> NDArray[np.float64]:
        """Each leg's forbidden map now, ``(n, cells)`` (the Observation table)."""
        t = float(self.walk.state.t[0])
        edges = self._edges0 + t
        return forbidden_fractions(self._starts[self._tracks], self._ends[self._tracks], edges)

    def _observe(self, obs: ObsArray) -> ObsArray:
        return np.concatenate([obs, self.forbidden_map().astype(np.float32).ravel()])

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        info["hole"] = self._hole
        return info

    def score_so_far(self) -> float | None:
        """The floored minimum margin of the scored window so far (None before it); the
        floor after a fall into a hole."""
        return self.task.margin_floor if self._hole else self.walk.score_so_far()


_RENDER_FREE = [row for row in _WALK_TABLE.splitlines()[2:] if not row.startswith("| render_mode")]
ARGUMENTS_TABLE = "\n".join(
    [
        *_WALK_TABLE.splitlines()[:2],
        *_RENDER_FREE,
        *(f"| {' | '.join(r)} |" for r in _TERRAIN_ROWS),
    ]
)
"""The terrain env's Arguments table (the walking settings, then the terrain's)."""
with_arguments_table(CreepingGaitTerrainEnv, ARGUMENTS_TABLE)
