"""``creep_env/CreepingGaitWalk-v0``: walk step by step, lifting and placing each foot.

The ideal machine of Def. 1, kinematic and exact (no physics): the body moves forward
at one length unit per time unit (a stride of the gait formula per cycle, when the
gait has period 1), so in the body frame every supporting foot moves backwards at unit
speed. A swing lasts exactly ``1 - beta``; while it swings a foot carries no load. At
each touchdown the agent decides for that foot where in its workspace
(``LegGeometry``) it will lift off and where it will land next. Nothing about
creeping, footfall order or periodicity is built in: any number of feet may be in the
air, in any order.

Between two decision points the set of supporting feet changes only at lift-offs and
every foot moves at unit speed, so the margin (Def. 10) is concave and piecewise linear
in time on each piece of constant support and its minimum over the piece is at one of
its two ends. The reward is therefore exact and event-based (no sampling); see
``docs/walk.md``. The step itself is compiled (``creep_env.envs.walk_kernel``, one row
here, N in the vector env), its margins from the compiled margin engine
(``creep_env.engine.support_margin``).

The optimum (``walk_optimum``) and the scripted controller that executes a gait formula
(``GaitController``, ``replay_gait``; the command ``creep replay``) live here too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from creep_env.envs.walk_kernel import WalkState
from creep_env.gait import EVENT_TOL, GaitError, GaitFormula
from creep_env.geometry import LegGeometry, regular_min_clearance
from creep_env.spec import WalkSpec, arguments_table, with_arguments_table

__all__ = [
    "CreepingGaitWalkEnv",
    "GaitController",
    "ReplayResult",
    "WalkTask",
    "cycle_summary",
    "fit_geometry",
    "replay_gait",
    "walk_optimum",
]

ObsArray = NDArray[np.float32]
PERIODIC_TOL = 1e-6
"""Two cycles are the same when their event times and landing spots agree to this."""


def _finite(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ValueError(f"{name} must be a number, got {value!r}")
    f = float(value)
    if not math.isfinite(f):
        raise ValueError(f"{name} = {f} must be finite")
    return f


def count_arg(name: str, value: Any, low: int) -> int:
    """``value`` if it is an int >= ``low``, else a one-line ``ValueError``."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise ValueError(f"{name} must be an int >= {low}, got {value!r}")
    return int(value)


# ------------------------------------------------------------------- optimum
def walk_optimum(beta: float, geometry: LegGeometry) -> tuple[float, float] | None:
    """``(margin, period)``: the best steady-state minimum longitudinal margin of a periodic
    gait in the walking env (length units of the env), and the period reaching it.

    A periodic gait of period ``T`` in which every leg steps once is a regular gait
    formula with stride ``T`` and duty factor ``b(T) = 1 - (1 - beta)/T`` (the swing time is
    fixed), each stroke ``T - (1 - beta)`` long. Table I / Theorem 7 bound its
    dimensionless margin by ``b(T) - 3/4``, so its absolute margin is at most ``T/4 - (1 -
    beta)``, increasing in ``T``; every stroke must fit its workspace, so ``T <= (1 - beta) +
    min_i len_i``. When the Eq. 38 crawl with that longest stroke fits the workspaces (the
    default geometry: Eq. 78 with front feet placed at 2 and lifted at 0, hind at 0 and
    -2) the bound is reached. Quadrupeds only; None when the bound is not reached by an
    Eq. 38 crawl (then this function does not know the optimum) or when no creeping
    period exists. ``docs/walk.md`` has the proof and the oracle's check.
    """
    if geometry.n_legs != 4 or not 0.0 < beta < 1.0:
        return None
    swing = 1.0 - beta
    ws = [geometry.workspace(leg) for leg in (1, 2, 3, 4)]
    stroke_ub = min(hi - lo for lo, hi in ws)
    lo_f, hi_f = max(ws[0][0], ws[1][0]), min(ws[0][1], ws[1][1])
    lo_h, hi_h = max(ws[2][0], ws[3][0]), min(ws[2][1], ws[3][1])
    s = stroke_ub
    # Eq. 38 in length units: front strokes [A - s/2, A + s/2], hind [-A - s/2, -A + s/2],
    # A >= s/2 (Eq. 53, no interference); which A fit the workspaces?
    a_lo = max(s / 2, lo_f + s / 2, s / 2 - hi_h)
    a_hi = min(hi_f - s / 2, -lo_h - s / 2)
    if a_lo > a_hi + 1e-12:
        return None
    period = swing + s
    if 1.0 - swing / period < 0.75:  # no creeping gait at this period
        return None
    return period / 4.0 - swing, period


# ------------------------------------------------------------------- the task
class WalkTask:
    """What the single and the vector walking environment derive from the settings
    (``creep_env.spec.WalkSpec``): workspaces, swing time, horizon, the optimum, sizes.
    """

    def __init__(self, spec: WalkSpec) -> None:
        self.spec = spec
        """The validated settings."""
        assert spec.geometry is not None  # WalkSpec fills in the default
        self.beta, self.n_legs, self.geometry = spec.beta, spec.n_legs, spec.geometry
        self.warmup, self.window, self.start = spec.warmup, spec.window, spec.start
        self.margin_floor = spec.margin_floor
        n = self.n_legs
        self.lo = tuple(self.geometry.workspace(leg)[0] for leg in range(1, n + 1))
        self.hi = tuple(self.geometry.workspace(leg)[1] for leg in range(1, n + 1))
        self.delta = self.geometry.delta()
        self.horizon = self.warmup + self.window
        self.swing = 1.0 - self.beta
        self.span = tuple(h - lo for lo, h in zip(self.lo, self.hi, strict=True))
        self.margin_bound = max(max(abs(v) for v in self.lo), max(abs(v) for v in self.hi))
        """No margin of feet inside the workspaces exceeds this."""
        best = walk_optimum(self.beta, self.geometry)
        self.optimum: float | None = None if best is None else best[0]
        self.optimum_period: float | None = None if best is None else best[1]
        self.obs_dim = 6 * n + 4

    def creeping_gait_exists(self, beta: float) -> bool:
        """Whether a walk with a positive margin exists at duty factor ``beta`` (the
        optimum of ``walk_optimum``; the training configs' check)."""
        best = walk_optimum(beta, self.geometry)
        return best is not None and best[0] > 0.0

    def action_space(self) -> spaces.Box:
        """``Box(-1, 1, (2,), float32)``: stance fraction and next landing spot."""
        return spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    def observation_space(self) -> spaces.Box:
        """``Box`` of ``6 n + 4`` float32 (see the env's Observation table)."""
        n = self.n_legs
        low = np.zeros(self.obs_dim, dtype=np.float32)
        high = np.ones(self.obs_dim, dtype=np.float32)
        low[6 * n] = low[6 * n + 1] = self.margin_floor
        high[6 * n] = high[6 * n + 1] = self.margin_bound
        return spaces.Box(low, high, dtype=np.float32)

    def start_positions(self, rng: np.random.Generator) -> list[float]:
        """The starting foot positions (all feet down; see Starting State)."""
        n = self.n_legs
        if self.start == "center":
            return [0.5 * (self.lo[i] + self.hi[i]) for i in range(n)]
        u = rng.uniform(0.5, 1.0, n)
        return [self.lo[i] + self.span[i] * float(u[i]) for i in range(n)]


# --------------------------------------------------------------- cycle analysis
Event = tuple[float, int, int, float]
"""``(time, leg, kind, x)``: kind 0 = lift-off, 1 = touchdown (x: where it landed)."""


def cycle_summary(
    events: Sequence[Event], n_legs: int, swing: float, delta: Sequence[float]
) -> dict[str, Any]:
    """The last complete cycle (between the last two touchdowns of leg 1) of an event log.

    Keys: ``sequence`` (touchdown order starting with leg 1, Table I convention; None
    before two touchdowns of leg 1), ``periodic`` (the cycle before it has the same events
    at the same offsets and places, to ``PERIODIC_TOL``), ``period``, ``duty_factor``
    (``1 - swings * (1 - beta) / (n T)``) and ``gait`` (the cycle as a gait formula dict in
    strides of length ``T``, when every leg stepped exactly once; else None).
    """
    td1 = [k for k, e in enumerate(events) if e[1] == 1 and e[2] == 1]
    out: dict[str, Any] = {
        "sequence": None,
        "periodic": False,
        "period": 0.0,
        "duty_factor": 0.0,
        "gait": None,
    }
    if len(td1) < 2:
        return out
    kb, kc = td1[-2], td1[-1]
    t_b, t_c = events[kb][0], events[kc][0]
    period = t_c - t_b
    cycle = events[kb + 1 : kc + 1]
    tds = [e[1] for e in cycle if e[2] == 1]
    lifts = [e[1] for e in cycle if e[2] == 0]
    out["sequence"] = "1" + "".join(str(leg) for leg in tds[:-1])
    out["period"] = period
    out["duty_factor"] = 1.0 - len(lifts) * swing / (n_legs * period) if period > 0 else 0.0
    if len(td1) >= 3 and period > 0:
        ka = td1[-3]
        t_a = events[ka][0]
        prev = events[ka + 1 : kb + 1]
        out["periodic"] = (
            len(prev) == len(cycle)
            and abs((t_b - t_a) - period) <= PERIODIC_TOL
            and all(
                p[1] == c[1]
                and p[2] == c[2]
                and abs((p[0] - t_a) - (c[0] - t_b)) <= PERIODIC_TOL
                and abs(p[3] - c[3]) <= PERIODIC_TOL
                for p, c in zip(prev, cycle, strict=True)
            )
        )
    if period > 0 and sorted(tds) == list(range(1, n_legs + 1)) and sorted(lifts) == sorted(tds):
        gamma = [0.0] * n_legs
        phi = [0.0] * n_legs
        for t, leg, kind, x in cycle:
            if kind == 1:
                gamma[leg - 1] = x / period
                phi[leg - 1] = ((t - t_c) / period) % 1.0 if leg != 1 else 0.0
        b = 1.0 - swing / period
        out["gait"] = {
            "beta": [b] * n_legs,
            "gamma": gamma,
            "delta": [d / period for d in delta],
            "phi": phi,
        }
    return out


# ------------------------------------------------------------------- the env
class CreepingGaitWalkEnv(gym.Env[ObsArray, NDArray[np.float32]]):
    r"""## Description

    Walk the ideal quadruped of McGhee & Frank (1968, Def. 1) step by step. The body
    moves straight ahead at one length unit per time unit (the stride of a gait formula
    of period 1); a supporting foot stays where it was placed, so in the body frame it
    moves backwards at unit speed. A swing lasts exactly ``1 - beta``. Every time a foot
    touches down (and for every foot at the start) the agent decides for that foot where
    in its workspace it will lift off (so when: the foot lifts when it gets there) and
    where it will land after the swing. The reward is the exact minimum longitudinal
    stability margin (Def. 10) over the scored window, paid as increments of its
    running minimum.

    Nothing about creeping, order or periodicity is built in: the lift-offs of
    different feet are independent, so any number of feet may be in the air, in any
    order. The best steady-state margin (``info["optimum"]``, default geometry
    ``(3 beta - 1)/4``: Eq. 78's crawl with the longest stroke the workspaces allow) is
    derived in ``docs/walk.md``. Legs: 1 left front, 2 right front, 3 left hind, 4 right
    hind; x forward; lengths in the env's unit (one stride per unit time).

    Decision points are the touchdowns (events), so a step is one foot's step; between
    two of them feet only lift off, at the times the agent chose, and the margin is
    exact from the ends of the constant-support pieces. Events within ``EVENT_TOL``
    (1e-9) of a touchdown are part of its instant, placements first (``docs/model.md``),
    so a foot can be lifted at the very instant another is placed, as the singular
    optimum needs, even when the two times differ by rounding.

    ## Action Space

    ``Box(-1, 1, (2,), float32)`` for the deciding leg (``info["leg"]``, one-hot in the
    observation); values outside are clipped, non-finite ones raise ``ValueError``:

    | Index | Action          | Min | Max |
    |-------|-----------------|-----|-----|
    | 0     | stance fraction | -1  | 1   |
    | 1     | landing spot    | -1  | 1   |

    With ``u = (a + 1)/2``: the foot, now at ``x``, lifts off when it reaches ``x - u0 (x -
    lo)``, i.e. after covering the fraction ``u0`` of its way to the rear end ``lo`` of its
    workspace (``a0 = -1``: at once; ``a0 = 1``: at the rear end); ``1 - beta`` later it
    lands at ``lo + u1 (hi - lo)``, relative to the body. **The rear end of the workspace
    is binding:** no lift-off behind it can be expressed, so every stance ends inside
    the workspace; lifting too late for the other feet is what the margin punishes.
    The optimum lifts every foot at the rear end and lands it at the front end (the
    longest stroke), ``a = (1, 1)``: a natural encoding puts it on a corner, as the
    ordered encoding of CreepingGait-v0 does; that constant corner policy keeps the
    phases of the start and never reaches 0.95 of the optimum from 1000 random starts
    (``results/walk/baselines.json``).

    ## Observation Space

    ``Box`` of ``6 n + 4`` float32 (n = 4 shown; legs in groups of n):

    | Index | Observation                                | Min          | Max |
    |-------|--------------------------------------------|--------------|-----|
    | 0     | position of leg 1 in its workspace         | 0            | 1   |
    | 1     | position of leg 2 in its workspace         | 0            | 1   |
    | 2     | position of leg 3 in its workspace         | 0            | 1   |
    | 3     | position of leg 4 in its workspace         | 0            | 1   |
    | 4     | leg 1 supports                             | 0            | 1   |
    | 5     | leg 2 supports                             | 0            | 1   |
    | 6     | leg 3 supports                             | 0            | 1   |
    | 7     | leg 4 supports                             | 0            | 1   |
    | 8     | swing progress of leg 1                    | 0            | 1   |
    | 9     | swing progress of leg 2                    | 0            | 1   |
    | 10    | swing progress of leg 3                    | 0            | 1   |
    | 11    | swing progress of leg 4                    | 0            | 1   |
    | 12    | lift-off point of leg 1 in its workspace   | 0            | 1   |
    | 13    | lift-off point of leg 2 in its workspace   | 0            | 1   |
    | 14    | lift-off point of leg 3 in its workspace   | 0            | 1   |
    | 15    | lift-off point of leg 4 in its workspace   | 0            | 1   |
    | 16    | time since touchdown of leg 1              | 0            | 1   |
    | 17    | time since touchdown of leg 2              | 0            | 1   |
    | 18    | time since touchdown of leg 3              | 0            | 1   |
    | 19    | time since touchdown of leg 4              | 0            | 1   |
    | 20    | leg 1 decides                              | 0            | 1   |
    | 21    | leg 2 decides                              | 0            | 1   |
    | 22    | leg 3 decides                              | 0            | 1   |
    | 23    | leg 4 decides                              | 0            | 1   |
    | 24    | current margin                             | margin_floor | M   |
    | 25    | minimum margin of the scored window so far | margin_floor | M   |
    | 26    | time / episode length                      | 0            | 1   |
    | 27    | scored window has begun                    | 0            | 1   |

    Positions are ``(x - lo)/(hi - lo)``: of a supporting foot, of the landing spot of a
    swinging one. The lift-off point is 0 while swinging or deciding. Time since
    touchdown is divided by ``hi - lo`` (the longest a foot can support) and is 0 while
    swinging. Margins are in length units, clipped to ``[margin_floor, M]``, ``M`` the
    largest ``|x|`` of a workspace (2 by default); index 25 is ``M`` before the window.

    ## Rewards

    Let ``m(t)`` be the longitudinal margin (Def. 10) of the supporting feet and
    ``S(t) = max(min over the scored part [warmup, t] of m, margin_floor)``. Each step
    pays ``S(t') - S(t)`` (the first scored step pays ``S(t')``), so the episode return is
    ``S`` at the end: the minimum margin over the scored window, floored. A fall ends the
    episode with ``S = margin_floor``. No shaping.

    ## Starting State

    Every foot on the ground; ``start="random"``: leg i at x uniform in the front half
    ``[(lo + hi)/2, hi]`` of its workspace (``self.np_random``, seeded by
    ``reset(seed=...)``); ``start="center"``: every foot at the centre of its workspace.
    The first n steps decide legs 1..n at t = 0. ``reset(options={"positions": [...],
    "swing_left": [...]})`` sets the state exactly (``swing_left[i] > 0``: leg i + 1 is
    in the air and lands at ``positions[i]`` after that time; the scripted controller
    uses it).

    ## Episode End

    ``terminated`` when the time reaches ``warmup + window``, or at a fall: the
    supporting feet do not straddle the x axis (margin ``-inf``; e.g. both feet of one
    side in the air) for a positive time, in the warm-up too. Never truncated.

    ## Info

    Each key keeps one type (floats stay floats: ``inf`` / ``0`` where undefined), so
    that ``SyncVectorEnv`` can batch them; margins in length units, unfloored:

    * ``time``: the time of this decision point.
    * ``leg``: the leg (1..n) that decides next; 0 when the episode is over.
    * ``margin``: minimum margin over the scored window so far (``-inf`` after a fall);
      ``inf`` (the minimum of nothing) before the window.
    * ``margin_now``: margin of the current support at this instant (``-inf``: no straddle).
    * ``optimum``: best steady-state margin (``walk_optimum``); None if unknown.
    * ``fell``: whether the episode ended in a fall (the pattern did not straddle the axis).
    * ``sequence``: footfall sequence of the last complete cycle (Table I convention).
    * ``periodic``: the last two cycles are the same (events, times, places to 1e-6).
    * ``period``: length of the last cycle (time = stride length); 0 before one.
    * ``duty_factor``: of the last cycle, ``1 - swings (1 - beta)/(n T)``; 0 before one.
    * ``gait``: the last cycle as a gait formula dict in strides (present only when it
      is computed and every leg stepped exactly once in the cycle).

    The cycle keys (``sequence`` .. ``gait``) are computed at the end of an episode, and
    at every step with ``full_info=True``; otherwise they are None / False / 0 (and no
    ``gait``).

    ## Arguments

    {ARGUMENTS_TABLE}

    ## Version History

    * v0: initial version.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012

    def __init__(self, *, render_mode: str | None = None, **settings: Any) -> None:
        """Keywords: the settings of ``creep_env.spec.WalkSpec`` (see Arguments)."""
        self.task = WalkTask(WalkSpec.from_kwargs(settings, who="CreepingGaitWalk-v0"))
        self.full_info = self.task.spec.full_info
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode = {render_mode!r}; choose one of "
                f"{', '.join(self.metadata['render_modes'])} or None"
            )
        self.render_mode = render_mode
        self.action_space = self.task.action_space()  # type: ignore[assignment]
        self.observation_space = self.task.observation_space()  # type: ignore[assignment]
        self._n = self.task.n_legs
        self.state = WalkState(self.task, 1, record=True)
        """The machine: one row of the compiled step (``walk_kernel``)."""
        st = self.state
        self.p, self.down = st.p[0], st.down[0]
        self.lift_x, self.target = st.lift_x[0], st.target[0]
        """Supporting foot: its anchor (x = p - t) and lift-off point; every foot: where
        it lands after its next (or current) swing (views of the state's row)."""
        self.land_t, self.lift_t, self.td_t = st.land_t[0], st.lift_t[0], st.td_t[0]
        self._row = np.zeros(1, dtype=np.intp)
        self._act = np.zeros((1, 2))
        self._done = True

    # ------------------------------------------------------------ reset / state
    @property
    def t(self) -> float:
        """The time of this decision point."""
        return float(self.state.t[0])

    @property
    def queue(self) -> list[int]:
        """Legs (indices) that touched down at this instant and still have to decide."""
        return [i for i in range(self._n) if self.state.pend[0, i]]

    @property
    def events(self) -> list[Event]:
        """Every lift-off and touchdown of the episode so far."""
        return self.state.events(0)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        """Start walking: every foot down (see Starting State); leg 1 decides first."""
        if seed is not None:
            super().reset(seed=seed)
        task, n = self.task, self._n
        if options and ("positions" in options or "swing_left" in options):
            pos, left = self._check_state(options)
        else:
            pos = task.start_positions(self.np_random)
            left = [0.0] * n
        if all(v > 0.0 for v in left):
            raise ValueError("at least one foot must be on the ground at the start")
        self.state.start(self._row, np.array([pos]), np.array([left]))
        self._done = False
        return self.state.obs[0].copy(), self._info(False)

    def _check_state(self, options: dict[str, Any]) -> tuple[list[float], list[float]]:
        task, n = self.task, self._n
        try:
            pos = [_finite(f"positions[{i}]", v) for i, v in enumerate(options["positions"])]
            raw = options.get("swing_left", [0.0] * n)
            left = [_finite(f"swing_left[{i}]", v) for i, v in enumerate(raw)]
        except (KeyError, TypeError):
            raise ValueError(
                "options need 'positions' (and optionally 'swing_left'), n numbers each"
            ) from None
        if len(pos) != n or len(left) != n:
            raise ValueError(f"positions and swing_left need {n} entries each")
        for i in range(n):
            if not task.lo[i] <= pos[i] <= task.hi[i]:
                raise ValueError(
                    f"positions[{i}] = {pos[i]} is outside leg {i + 1}'s workspace "
                    f"[{task.lo[i]}, {task.hi[i]}]"
                )
            if not 0.0 <= left[i] <= task.swing:
                raise ValueError(f"swing_left[{i}] = {left[i]} must be in [0, 1 - beta]")
        return pos, left

    def _info(self, final: bool) -> dict[str, Any]:
        st = self.state
        info: dict[str, Any] = {
            "time": float(st.t[0]),
            "leg": int(st.leg[0]),
            "margin": float(st.low[0]),
            "margin_now": float(st.m_now[0]),
            "optimum": self.task.optimum,
            "fell": bool(st.fell[0]),
        }
        if final or self.full_info:
            info.update(cycle_summary(self.events, self._n, self.task.swing, self.task.delta))
            if info["gait"] is None:  # a key is a dict or absent (SyncVectorEnv batches it)
                del info["gait"]
        else:
            info.update(sequence=None, periodic=False, period=0.0, duty_factor=0.0)
        return info

    # ------------------------------------------------------------------- step
    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[ObsArray, SupportsFloat, bool, bool, dict[str, Any]]:
        """The deciding leg's lift-off point and landing spot; walk to the next touchdown."""
        if self._done:
            raise gym.error.ResetNeeded("the episode is over: call reset()")
        try:
            a0, a1 = action.tolist() if isinstance(action, np.ndarray) else action
            a0, a1 = float(a0), float(a1)
        except (TypeError, ValueError):
            raise ValueError(f"action must have 2 entries, got {action!r}") from None
        if not (-math.inf < a0 < math.inf and -math.inf < a1 < math.inf):
            raise ValueError(f"action {[a0, a1]} is not finite")
        act = self._act
        act[0, 0] = a0
        act[0, 1] = a1
        return self._step(False)

    def step_exact(
        self, lift: float, land: float
    ) -> tuple[ObsArray, float, bool, bool, dict[str, Any]]:
        """The step of a decoded action: the deciding leg lifts off at ``lift`` and lands
        at ``land`` (both inside its workspace). The scripted controller's step."""
        if self._done:
            raise gym.error.ResetNeeded("the episode is over: call reset()")
        k = self.queue[0]
        lo, hi = self.task.lo[k], self.task.hi[k]
        if not (lo <= lift <= hi and lo <= land <= hi):
            raise ValueError(
                f"lift-off {lift} and landing {land} must lie in leg {k + 1}'s workspace "
                f"[{lo}, {hi}]"
            )
        self._act[0, 0], self._act[0, 1] = lift, land
        return self._step(True)

    def _step(self, exact: bool) -> tuple[ObsArray, float, bool, bool, dict[str, Any]]:
        st = self.state
        st.step(self._act, exact)
        self._done = done = bool(st.done[0])
        return st.obs[0].copy(), float(st.reward[0]), done, False, self._info(done)

    def score_so_far(self) -> float | None:
        """The floored minimum margin of the scored window so far (None before it)."""
        s = float(self.state.score[0])
        return None if math.isnan(s) else s

    # ---------------------------------------------------------------- render
    def render(self) -> NDArray[np.uint8] | None:
        """``rgb_array``: the machine from above (feet, workspaces, support pattern, COG
        and the current margin), uint8 ``(H, W, 3)``."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; returning None")
            return None
        from creep_env.envs.walk_render import render_walk

        return render_walk(self)


_RENDER_ROW = ("render_mode", "str \\| None", "None", '"rgb_array" (top view, like Fig. 3)')
ARGUMENTS_TABLE = arguments_table(spec=WalkSpec, extra=[_RENDER_ROW])
"""The walking env's Arguments table (its docstring's, ``docs/walk.md``'s)."""
with_arguments_table(CreepingGaitWalkEnv, ARGUMENTS_TABLE)


# -------------------------------------------------------- scripted controller
class GaitController:
    """Executes a regular gait formula in the walking env, at stride ``stride``.

    The env's swing time must be the formula's, ``stride * (1 - beta_gait) = 1 - beta``.
    Leg i lifts off when its foot reaches ``stride * (gamma_i - beta)`` and lands at
    ``stride * gamma_i``: a constant decision per leg. The env treats events within
    ``EVENT_TOL`` of a touchdown as part of its instant, so the singular optima (a foot
    placed as another is lifted) run as one instant, placements first.
    """

    def __init__(self, gait: GaitFormula, task: WalkTask, stride: float = 1.0) -> None:
        if not gait.is_regular:
            raise GaitError("the scripted controller runs regular gaits (one duty factor)")
        if gait.n_legs != task.n_legs:
            raise GaitError(f"the gait has {gait.n_legs} legs, the env {task.n_legs}")
        self.stride = _finite("stride", stride)
        if not self.stride > 0.0:
            raise GaitError(f"stride = {self.stride} must be > 0")
        b = gait.beta[0]
        if abs(self.stride * (1.0 - b) - task.swing) > 1e-12:
            raise GaitError(
                f"the gait's swing stride * (1 - beta) = {self.stride * (1.0 - b):.12g} is not "
                f"the env's 1 - beta = {task.swing:.12g}"
            )
        if list(gait.delta) != list(task.delta):
            raise GaitError("the gait's delta must be the geometry's lateral offsets (Eq. 23)")
        L = self.stride
        for i in range(gait.n_legs):
            lo, hi = task.lo[i], task.hi[i]
            top, bottom = L * gait.gamma[i], L * (gait.gamma[i] - b)
            if top > hi + 1e-12 or bottom < lo - 1e-12:
                raise GaitError(
                    f"leg {i + 1}'s stroke [{bottom:.6g}, {top:.6g}] does not fit its "
                    f"workspace [{lo:g}, {hi:g}]"
                )
        self.gait, self.task = gait, task
        self.land = [min(task.hi[i], max(task.lo[i], L * g)) for i, g in enumerate(gait.gamma)]
        self.lift_point = [
            min(task.hi[i], max(task.lo[i], L * (g - b))) for i, g in enumerate(gait.gamma)
        ]

    def start(self) -> dict[str, list[float]]:
        """Reset options: the gait's state at the middle of its longest support phase."""
        from creep_env.margins import support_phases

        g, L, task = self.gait, self.stride, self.task
        phases = support_phases(g)
        ph = max(phases, key=lambda q: q.duration)
        tau0 = 0.5 * (ph.t_start + ph.t_end)
        b = g.beta[0]
        pos, left = [], []
        for i in range(g.n_legs):
            u = (tau0 - g.phi[i]) % 1.0
            if u <= b:
                pos.append(min(task.hi[i], max(task.lo[i], L * (g.gamma[i] - u))))
                left.append(0.0)
            else:
                pos.append(self.land[i])
                left.append(min(task.swing, L * (1.0 - u)))
        return {"positions": pos, "swing_left": left}

    def act(self, env: CreepingGaitWalkEnv) -> tuple[float, float]:
        """``(lift-off x, landing x)`` of the deciding leg: the formula's, scaled."""
        i = env.queue[0]
        return self.lift_point[i], self.land[i]


def fit_geometry(
    gait: GaitFormula, stride: float = 1.0, geometry: LegGeometry | None = None
) -> tuple[LegGeometry, dict[int, tuple[float, float]]]:
    """``geometry`` (None: ``LegGeometry.default``) widened just enough that every leg's
    stroke ``stride * [gamma_i - beta, gamma_i]`` fits its workspace and with the gait's
    lateral offset, and ``{leg: (lo, hi)}`` of the legs whose workspace changed (their old
    one). Same-side workspaces may then overlap: ``replay_gait`` checks the gait for
    interference (Eq. 50-51) instead."""
    base = LegGeometry.default(gait.n_legs) if geometry is None else geometry
    b, L = gait.beta[0], stride
    hips, reach, changed = [], [], {}
    for leg in range(1, gait.n_legs + 1):
        lo, hi = base.workspace(leg)
        g = gait.gamma[leg - 1]
        new_lo, new_hi = min(lo, L * (g - b)), max(hi, L * g)
        if (new_lo, new_hi) != (lo, hi):
            changed[leg] = (lo, hi)
        hips.append(0.5 * (new_lo + new_hi))
        reach.append(0.5 * (new_hi - new_lo))
    half_width = abs(gait.delta[0]) if gait.delta[0] != 0.0 else base.half_width
    return LegGeometry(hips, reach, half_width), changed


@dataclass(frozen=True)
class ReplayResult:
    """A gait formula run by ``GaitController``: the episode return and the formula's margin."""

    episode_return: float
    margin_longitudinal: float
    sequence: str | None
    periodic: bool
    fell: bool
    steps: int

    def to_dict(self) -> dict[str, Any]:
        """JSON keys ``return``, ``margin_longitudinal`` (None for -inf), ``sequence``,
        ``periodic``, ``fell``, ``steps``."""
        m = self.margin_longitudinal
        return {
            "return": self.episode_return,
            "margin_longitudinal": m if math.isfinite(m) else None,
            "sequence": self.sequence,
            "periodic": self.periodic,
            "fell": self.fell,
            "steps": self.steps,
        }


def replay_gait(
    gait: GaitFormula,
    *,
    stride: float = 1.0,
    cycles: int = 3,
    geometry: LegGeometry | None = None,
    margin_floor: float | None = None,
) -> ReplayResult:
    """Run ``gait`` for ``cycles`` cycles in the walking env (no warm-up: the controller
    starts on the gait) and return its episode return next to ``stride *
    min_longitudinal_margin(gait)`` (the formula's exact margin in the env's units).
    ``geometry``: the env's, in its length units (None: the default; ``fit_geometry``
    widens one to fit the gait); where same-side workspaces overlap the gait must not
    interfere (Eq. 50-51), as the env then does not prevent it. ``margin_floor``: the
    env's (None: its default)."""
    from creep_env.margins import min_longitudinal_margin

    cycles = count_arg("cycles", cycles, 1)
    L = _finite("stride", stride)
    if not L > 0.0:
        raise GaitError(f"stride = {L} must be > 0")
    beta_env = 1.0 - L * (1.0 - gait.beta[0])
    if not 0.0 < beta_env < 1.0:
        raise GaitError(f"stride {L:g} gives the env a swing outside (0, 1); beta_env = {beta_env}")
    floor: dict[str, Any] = {} if margin_floor is None else {"margin_floor": margin_floor}
    overlap = geometry is not None and geometry.same_side_overlap() is not None
    if overlap and gait.is_regular:
        clearance = float(regular_min_clearance([gait.beta[0]], [gait.gamma], [gait.phi])[0])
        if clearance < -EVENT_TOL:
            raise GaitError(
                f"the gait interferes (Eq. 50-51: a hind foot passes the one ahead of it by "
                f"{-clearance:.3g} strides), so its legs' workspaces cannot overlap"
            )
    env = CreepingGaitWalkEnv(
        beta=beta_env,
        n_legs=gait.n_legs,
        geometry=geometry,
        warmup=0.0,
        window=cycles * L,
        overlap_ok=overlap,
        **floor,
    )
    ctl = GaitController(gait, env.task, L)
    env.reset(options=ctl.start())
    total, steps = 0.0, 0
    info: dict[str, Any] = {}
    done = False
    while not done:
        _, r, done, _, info = env.step_exact(*ctl.act(env))
        total += r
        steps += 1
    m = min_longitudinal_margin(gait)
    return ReplayResult(total, L * m, info["sequence"], bool(info["periodic"]), info["fell"], steps)
