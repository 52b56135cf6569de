"""The exact oracle of a terrain: the best minimum margin a creeping walk can hold over
the scored window, as a mixed-integer LP solved to zero gap (scipy's HiGHS ``milp``).

The problem (``docs/terrain.md``, "The oracle"): the machine of
``creep_env/CreepingGaitTerrain-v0`` starts with every foot down at the given
positions and takes up to ``steps`` steps, one foot in the air at a time (a *creeping*
walk: on a quadruped the only kind whose scored margin can be positive, since two feet
in the air leave a degenerate pattern). Step k lifts leg ``z_k`` at time ``l_k`` and
lands it at world x ``X_k`` at ``l_k + (1 - beta)``, on ground that bears weight, in
its workspace; no supporting foot passes its workspace's rear end before it is lifted.
The margin (Def. 10) of a fixed support is linear in the foot positions and the time,
and with one foot up it is the smallest the pattern has, so the minimum over the
scored window ``[warmup, warmup + window]`` is taken at the events inside it and at
the window's two ends. The binaries are the leg of each step, which stretch of free
ground it lands on, and which events lie inside the window; everything else is
linear. HiGHS solves it with ``mip_rel_gap = 0``; the binaries are then fixed and the
LP is solved again by the dual simplex with tight tolerances (its duality gap is
reported), so the decisions replay in the env to about 1e-12 (``replay_plan``).

Certified: the optimum over creeping walks with at most ``steps - 1`` lift-offs before
the window ends (the last step is required to start after it) and no event within
``HORIZON_GAP`` (1e-6) of the window's end. For ``warmup = 0`` on a
quadruped, every walk with a positive score creeps, so a positive value is then the
optimum over every decision sequence the env allows.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.geometry import LegGeometry
from creep_env.terrain import Terrain, TerrainError, track_of

__all__ = [
    "DEFAULT_STEPS",
    "HORIZON_GAP",
    "OracleResult",
    "PlanStep",
    "replay_plan",
    "solve_terrain",
]

DEFAULT_STEPS = 32
"""Default number of step slots (the last one starts after the window)."""
HORIZON_GAP = 1e-6
"""No event of a plan lies within this of the window's end: the env ends the episode
at the first decision at or after it without an event tolerance, so an event due at
the end itself may, by rounding, be taken 1e-15 before it and score a piece of that
length (with a foot lifted at that instant, a different support)."""


@dataclass(frozen=True)
class PlanStep:
    """One step of a plan: ``leg`` (1..n) lifts at ``lift_t`` and lands at world x
    ``land_x`` at ``lift_t + (1 - beta)``."""

    leg: int
    lift_t: float
    land_x: float


@dataclass(frozen=True)
class OracleResult:
    """The oracle's answer: ``value`` (the MILP optimum, unfloored), ``plan`` (the steps
    before the window's end), ``status``, ``seconds``, ``nodes``, the final LP's
    ``duality_gap`` and ``steps`` (the slots)."""

    value: float
    plan: tuple[PlanStep, ...]
    status: str
    seconds: float
    nodes: int
    duality_gap: float
    steps: int
    settings: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON form (``creep terrain oracle --json``)."""
        return {
            "value": self.value,
            "status": self.status,
            "seconds": self.seconds,
            "nodes": self.nodes,
            "duality_gap": self.duality_gap,
            "steps": self.steps,
            "settings": self.settings,
            "plan": [[s.leg, s.lift_t, s.land_x] for s in self.plan],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> OracleResult:
        """The inverse of ``to_dict`` (for ``creep terrain replay``)."""
        try:
            plan = tuple(PlanStep(int(a), float(b), float(c)) for a, b, c in data["plan"])
            return cls(
                float(data["value"]),
                plan,
                str(data["status"]),
                float(data["seconds"]),
                int(data["nodes"]),
                float(data["duality_gap"]),
                int(data["steps"]),
                dict(data["settings"]),
            )
        except (KeyError, TypeError, ValueError):
            raise TerrainError(
                "an oracle file needs 'value', 'plan' ([[leg, lift_t, land_x], ...]), 'status', "
                "'seconds', 'nodes', 'duality_gap', 'steps' and 'settings'"
            ) from None


class _Model:
    """A MILP being written: variables with bounds and rows ``lo <= a x <= hi``."""

    def __init__(self) -> None:
        self.lb: list[float] = []
        self.ub: list[float] = []
        self.integer: list[int] = []
        self.rows: list[tuple[dict[int, float], float, float]] = []

    def var(self, lb: float, ub: float, integer: bool = False) -> int:
        self.lb.append(lb)
        self.ub.append(ub)
        self.integer.append(1 if integer else 0)
        return len(self.lb) - 1

    def le(self, terms: dict[int, float], rhs: float) -> None:
        """``sum terms <= rhs``."""
        self.rows.append((terms, -math.inf, rhs))

    def eq(self, terms: dict[int, float], rhs: float) -> None:
        self.rows.append((terms, rhs, rhs))

    def matrix(self) -> tuple[Any, NDArray[np.float64], NDArray[np.float64]]:
        from scipy.sparse import csr_array

        data, ri, ci = [], [], []
        for r, (terms, _, _) in enumerate(self.rows):
            for j, v in terms.items():
                if v != 0.0:
                    data.append(v)
                    ri.append(r)
                    ci.append(j)
        a = csr_array((data, (ri, ci)), shape=(len(self.rows), len(self.lb)))
        lo = np.array([r[1] for r in self.rows])
        hi = np.array([r[2] for r in self.rows])
        return a, lo, hi


def _add(terms: dict[int, float], var: int, coef: float) -> None:
    terms[var] = terms.get(var, 0.0) + coef


@dataclass
class _Vars:
    """Indices of the model's variables (k = 1..K for the slots; W has k = 0 too)."""

    s: int
    lift: list[int]
    leg: list[list[int]]
    land: list[int]
    pos: list[list[int]]
    w_lift: list[int]
    w_land: list[int]
    h_lift: list[int]
    h_land: list[int]


def _side_order(n: int) -> tuple[list[int], list[int]]:
    """Left and right legs (0-based), front to back."""
    return [i for i in range(n) if i % 2 == 0], [i for i in range(n) if i % 2 == 1]


def _margin_rows(
    m: _Model, v: _Vars, k: int, up: int | None, tau: dict[int, float], tau0: float,
    relax: dict[int, float], relax0: float, big: float,
) -> None:  # fmt: skip
    """``s <= margin`` of the support of slot k's positions (``pos[k - 1]``) with leg
    ``up`` in the air (None: all down) at time ``tau0 + tau . x``, unless ``relax0 +
    relax . x > 0`` (then relaxed by ``big`` times it)."""
    n = len(v.pos[0])
    left, right = _side_order(n)
    lf = next(i for i in left if i != up)
    rf = next(i for i in right if i != up)
    lr = next(i for i in reversed(left) if i != up)
    rr = next(i for i in reversed(right) if i != up)
    for a, b, sign in ((lf, rf, -1.0), (lr, rr, 1.0)):
        # front: s - (W_a + W_b)/2 + tau <= 0 ; rear: s + (W_a + W_b)/2 - tau <= 0
        terms: dict[int, float] = {v.s: 1.0}
        _add(terms, v.pos[k - 1][a], 0.5 * sign)
        _add(terms, v.pos[k - 1][b], 0.5 * sign)
        for j, c in tau.items():
            _add(terms, j, -sign * c)
        for j, c in relax.items():
            _add(terms, j, -big * c)
        m.le(terms, sign * tau0 + big * relax0)


def _build(
    terrain: Terrain, start: list[float], beta: float, geo: LegGeometry, warmup: float,
    horizon: float, steps: int,
) -> tuple[_Model, _Vars]:  # fmt: skip
    n = geo.n_legs
    sw = 1.0 - beta
    lo = [geo.workspace(i + 1)[0] for i in range(n)]
    hi = [geo.workspace(i + 1)[1] for i in range(n)]
    t_max = horizon + (steps + 1) * sw + 1.0
    x_lo, x_hi = min(lo) - 1.0, t_max + max(hi) + 1.0
    big = 2.0 * (x_hi - x_lo) + 10.0
    m = _Model()
    bound = max(max(abs(x) for x in lo), max(abs(x) for x in hi))
    s = m.var(-bound - 1.0, bound)
    K = steps
    lift = [m.var(0.0, t_max) for _ in range(K + 1)]
    legs = [[m.var(0, 1, True) for _ in range(n)] for _ in range(K + 1)]
    land = [m.var(x_lo, x_hi) for _ in range(K + 1)]
    pos = [[m.var(start[i], start[i]) for i in range(n)]]
    pos += [[m.var(x_lo, x_hi) for _ in range(n)] for _ in range(K)]
    wl = [m.var(0, 1, True) for _ in range(K + 1)]
    wd = [m.var(0, 0)] + [m.var(0, 1, True) for _ in range(K)]  # wd[0]: time 0 counts as before
    hl = [m.var(0, 1, True) for _ in range(K + 1)]
    hd = [m.var(1, 1)] + [m.var(0, 1, True) for _ in range(K)]
    m.ub[hl[K]] = 0.0  # the last slot starts after the window
    v = _Vars(s, lift, legs, land, pos, wl, wd, hl, hd)
    for k in range(1, K + 1):
        _slot_rows(m, v, k, terrain, lo, hi, sw, warmup, horizon, big, t_max + sw + 1.0)
    # the unused slot 0 (indices kept 1-based): pin it
    m.ub[lift[0]] = 0.0
    for j in [*legs[0], land[0], wl[0], hl[0]]:
        m.ub[j] = 0.0
        m.lb[j] = 0.0
    return m, v


def _slot_rows(
    m: _Model, v: _Vars, k: int, terrain: Terrain, lo: list[float], hi: list[float],
    sw: float, warmup: float, horizon: float, big: float, big_t: float,
) -> None:  # fmt: skip
    """Every row of slot k: timing, window flags, leg choice, landing, workspaces, margins."""
    n = len(lo)
    lk, xk, z = v.lift[k], v.land[k], v.leg[k]
    if k > 1:
        m.le({v.lift[k - 1]: 1.0, lk: -1.0}, -sw)  # l_{k-1} + sw <= l_k
    m.eq(dict.fromkeys(z, 1.0), 1.0)
    # window flags: w = [event >= warmup], h = [event <= horizon], monotone; an event
    # time is in [0, t_max + sw], so this M is enough
    bt = big_t
    for e_const, w, h in ((0.0, v.w_lift[k], v.h_lift[k]), (sw, v.w_land[k], v.h_land[k])):
        m.le({lk: -1.0, w: bt}, bt - warmup + e_const)  # w=1 -> l + c >= warmup
        m.le({lk: 1.0, w: -bt}, warmup - e_const)  # w=0 -> l + c <= warmup
        # h=1 -> l + c <= horizon - gap ; h=0 -> l + c >= horizon + gap
        m.le({lk: 1.0, h: bt}, horizon - HORIZON_GAP + bt - e_const)
        m.le({lk: -1.0, h: -bt}, -horizon - HORIZON_GAP + e_const)
    m.le({v.w_land[k - 1]: 1.0, v.w_lift[k]: -1.0}, 0.0)
    m.le({v.w_lift[k]: 1.0, v.w_land[k]: -1.0}, 0.0)
    m.le({v.h_lift[k]: 1.0, v.h_land[k - 1]: -1.0}, 0.0)
    m.le({v.h_land[k]: 1.0, v.h_lift[k]: -1.0}, 0.0)
    for i in range(n):
        # unused slots after the window lift leg 1 (no symmetric choices)
        if i == 0:
            m.le({v.h_lift[k]: -1.0, z[0]: -1.0}, -1.0)
        wp, wn = v.pos[k - 1][i], v.pos[k][i]
        # positions: W_k = W_{k-1} unless leg i steps, then W_k = X_k
        m.le({wn: 1.0, wp: -1.0, z[i]: -big}, 0.0)
        m.le({wn: -1.0, wp: 1.0, z[i]: -big}, 0.0)
        m.le({wn: 1.0, xk: -1.0, z[i]: big}, big)
        m.le({wn: -1.0, xk: 1.0, z[i]: big}, big)
        # landing in the workspace: lo <= X - l - sw <= hi
        m.le({xk: 1.0, lk: -1.0, z[i]: big}, hi[i] + sw + big)
        m.le({xk: -1.0, lk: 1.0, z[i]: big}, -lo[i] - sw + big)
        # the lifted foot reaches its lift before its rear end (if lifted by the horizon)
        m.le({wp: -1.0, lk: 1.0, z[i]: big, v.h_lift[k]: big}, -lo[i] + 2 * big)
        m.le({wp: -1.0, z[i]: big, v.h_lift[k]: -big}, -lo[i] - horizon + big)
        # the others stay inside until the landing (or the horizon)
        m.le({wp: -1.0, lk: 1.0, z[i]: -big, v.h_land[k]: big}, -lo[i] - sw + big)
        m.le({wp: -1.0, z[i]: -big, v.h_land[k]: -big}, -lo[i] - horizon)
    _landing_rows(m, v, k, terrain, big)
    _window_rows(m, v, k, sw, warmup, horizon, big)


def _landing_rows(m: _Model, v: _Vars, k: int, terrain: Terrain, big: float) -> None:
    """A landing by the horizon is on free ground of its leg's track."""
    n = len(v.leg[k])
    xk = v.land[k]
    for track in (0, 1):
        side = [i for i in range(n) if track_of(i + 1) == track]
        free = terrain.free_intervals(track, -big, big)
        q = [m.var(0, 1, True) for _ in free]
        # sum q <= z_side ; sum q >= z_side - (1 - h_land)
        m.le({**dict.fromkeys(q, 1.0), **{v.leg[k][i]: -1.0 for i in side}}, 0.0)
        m.le(
            {**dict.fromkeys(q, -1.0), **{v.leg[k][i]: 1.0 for i in side}, v.h_land[k]: 1.0},
            1.0,
        )
        for qj, (a, b) in zip(q, free, strict=True):
            m.le({xk: -1.0, qj: big}, -a + big)
            m.le({xk: 1.0, qj: big}, b + big)


def _window_rows(
    m: _Model, v: _Vars, k: int, sw: float, warmup: float, horizon: float, big: float
) -> None:
    """``s <=`` the margin at slot k's events in the window, and at the window's ends
    where they fall in slot k's swing or in the four-foot piece before it."""
    n = len(v.leg[k])
    lk = v.lift[k]
    wl, wd, hl, hd = v.w_lift[k], v.w_land[k], v.h_lift[k], v.h_land[k]
    for i in range(n):
        zi = v.leg[k][i]
        for c, w, h in ((0.0, wl, hl), (sw, wd, hd)):  # the events, 3 feet
            _margin_rows(m, v, k, i, {lk: 1.0}, c, {zi: -1.0, w: -1.0, h: -1.0}, 3.0, big)
        # warmup / horizon inside the swing: ind = wd - wl / hl - hd
        _margin_rows(m, v, k, i, {}, warmup, {zi: -1.0, wd: -1.0, wl: 1.0}, 2.0, big)
        _margin_rows(m, v, k, i, {}, horizon, {zi: -1.0, hl: -1.0, hd: 1.0}, 2.0, big)
    # in the four-foot piece before the lift: ind = wl - wd[k-1] / hd[k-1] - hl
    _margin_rows(m, v, k, None, {}, warmup, {wl: -1.0, v.w_land[k - 1]: 1.0}, 1.0, big)
    _margin_rows(m, v, k, None, {}, horizon, {v.h_land[k - 1]: -1.0, hl: 1.0}, 1.0, big)


def solve_terrain(
    terrain: Terrain,
    start: list[float],
    *,
    beta: float = 0.9,
    geometry: LegGeometry | None = None,
    warmup: float = 6.0,
    window: float = 6.0,
    steps: int = DEFAULT_STEPS,
    time_limit: float | None = None,
) -> OracleResult:
    """The oracle's optimum and plan for ``terrain`` from the posture ``start`` (every
    foot down, body x of each leg at t = 0). ``steps``: slots (>= 2). ``time_limit``:
    seconds for HiGHS (None: none); a stopped solve has status ``"time limit"`` and no
    certificate. See the module docstring for what is certified."""
    from scipy.optimize import LinearConstraint, linprog, milp

    geo = LegGeometry.default(len(start)) if geometry is None else geometry
    if geo.n_legs != len(start):
        raise TerrainError(f"start has {len(start)} positions, the geometry {geo.n_legs} legs")
    if steps < 2:
        raise TerrainError(f"steps = {steps} must be >= 2")
    horizon = warmup + window
    t0 = time.perf_counter()
    m, v = _build(terrain, list(start), beta, geo, warmup, horizon, steps)
    a, lo, hi = m.matrix()
    c = np.zeros(len(m.lb))
    c[v.s] = -1.0
    options: dict[str, Any] = {"mip_rel_gap": 0.0, "presolve": True}
    if time_limit is not None:
        options["time_limit"] = float(time_limit)
    res = milp(
        c,
        constraints=LinearConstraint(a, lo, hi),
        integrality=np.array(m.integer),
        bounds=(np.array(m.lb), np.array(m.ub)),
        options=options,
    )
    settings = {"beta": beta, "warmup": warmup, "window": window, "start": list(start)}
    if res.x is None:
        status = "infeasible" if res.status == 2 else str(res.message)
        return OracleResult(-math.inf, (), status, time.perf_counter() - t0, 0, math.nan, steps,
                            settings)  # fmt: skip
    x = np.round(res.x)
    lb, ub = np.array(m.lb), np.array(m.ub)
    ints = np.array(m.integer, dtype=bool)
    lb[ints], ub[ints] = x[ints], x[ints]
    fin_lo, fin_hi = np.isfinite(lo), np.isfinite(hi)
    from scipy.sparse import vstack

    a_ub = vstack([a[fin_hi], -a[fin_lo]]).tocsr()
    b_ub = np.concatenate([hi[fin_hi], -lo[fin_lo]])
    lp = linprog(
        c,
        A_ub=a_ub,
        b_ub=b_ub,
        bounds=list(zip(lb, ub, strict=True)),
        method="highs-ds",
        options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10},
    )
    sol = lp.x if lp.status == 0 else res.x
    gap = math.nan
    if lp.status == 0:
        dual = float(b_ub @ lp.ineqlin.marginals)
        dual += float(np.where(np.isfinite(lb), lb, 0.0) @ lp.lower.marginals)
        dual += float(np.where(np.isfinite(ub), ub, 0.0) @ lp.upper.marginals)
        gap = abs(float(lp.fun) - dual)
    plan = []
    for k in range(1, steps + 1):
        if sol[v.lift[k]] <= horizon and x[v.h_lift[k]] > 0.5:
            leg = 1 + int(np.argmax([x[j] for j in v.leg[k]]))
            plan.append(PlanStep(leg, float(sol[v.lift[k]]), float(sol[v.land[k]])))
    status = "optimal" if res.status == 0 else str(res.message)
    nodes = int(getattr(res, "mip_node_count", 0) or 0)
    return OracleResult(
        float(sol[v.s]), tuple(plan), status, time.perf_counter() - t0, nodes, gap, steps, settings
    )


def replay_plan(
    env: Any, plan: tuple[PlanStep, ...] | list[PlanStep]
) -> tuple[float, dict[str, Any]]:
    """Walk ``plan`` in a reset ``CreepingGaitTerrainEnv`` (its start the plan's) with
    exact steps; ``(return, last info)``. A leg with no step left lifts at its rear end
    (after the horizon, in a feasible plan)."""
    task = env.task
    queue: dict[int, list[PlanStep]] = {leg: [] for leg in range(1, task.n_legs + 1)}
    for step in sorted(plan, key=lambda s: s.lift_t):
        queue[step.leg].append(step)
    total, done, info = 0.0, False, {}
    sw = task.swing
    while not done:
        i = env.walk.queue[0]
        lo, hi = task.lo[i], task.hi[i]
        anchor = float(env.walk.state.p[0, i])
        now = float(env.walk.state.t[0])
        here = min(hi, max(lo, anchor - now))
        if queue[i + 1]:
            nxt = queue[i + 1].pop(0)
            lift = min(here, max(lo, anchor - nxt.lift_t))
            land = min(hi, max(lo, nxt.land_x - (nxt.lift_t + sw)))
        else:
            lift, land = lo, hi
        _, r, done, _, info = env.step_exact(lift, land)
        total += r
    return total, info
