"""Walking rollouts: the machine executes a gait quasi-statically in MuJoCo.

The body is free; only its feet carry it. At every time step each foot is
commanded, in the body frame, to where the kinematic gait formula puts it
(``trajectory.foot_motion``, with the targets' velocities and accelerations fed
forward): a supporting foot moves backwards at one stride per cycle relative to the
body (Eq. 2-3), so with the foot held on the floor by friction the body moves
forward one stride per cycle; a swing foot is lifted, carried forward and put down
at rest on its next touchdown point, on time. Supporting feet carry their static
share of the weight, handed over smoothly around touchdowns and lift-offs
(``foot_loads``). A short swing shortens the time step (``SWING_STEPS``). The walk
starts at speed (``Machine.launch``) at ``start_time(gait)``. A cycle lasts
``period_s`` seconds.

Measured along the way, every ``SAMPLE`` cycles: the body tilt, the longitudinal and
static margins of the measured support pattern (the feet on the floor) around the
machine's centre of mass (strides), and the same margin around the centre of
pressure of the contact forces (a dynamic criterion). The minima skip the samples
within ``EVENT_GUARD`` cycles of a touchdown or lift-off of the gait formula (the
pattern is in transition then) and within ``LAUNCH_GUARD`` of the start. Outside
these windows the feet on the floor should be the formula's; ``support_agreement``
reports how often they are.

The machine has *tipped* when the body tilts by more than ``TILT_LIMIT_RAD``, or the
body touches the floor; it is *stable* when it did not tip and the measured margin
never went below zero.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import longitudinal_margin, static_margin
from creep_env.physics.model import GRAVITY_M_PER_S2, Machine, MachineSpec
from creep_env.physics.probe import TILT_LIMIT_RAD
from creep_env.physics.trajectory import foot_motion, min_jerk

__all__ = [
    "AFTER_TIP_S",
    "EVENT_GUARD",
    "LAUNCH_GUARD",
    "LOAD_SHIFT",
    "PERIOD_S",
    "SAMPLE",
    "SETTLE_S",
    "SWING_STEPS",
    "WalkResult",
    "foot_loads",
    "start_time",
    "walk",
]

PERIOD_S = 4.0
"""Default duration of one gait cycle, seconds (one stride per cycle)."""

SETTLE_S = 0.25
"""Time the machine stands in its t = 0 pose before it starts walking, seconds."""

SAMPLE = 0.001
"""Interval between measurements of tilt and margins, cycles (4 ms at 4 s a cycle)."""

SWING_STEPS = 50
"""A swing lasts at least this many time steps: for short swings (high duty factors,
short periods) the time step shrinks below ``MachineSpec.timestep_s``, so that the
servos follow the fast feet and put them down at rest."""

EVENT_GUARD = 0.005
"""Samples this close (cycles) to an event of the gait formula are not measured: a
foot takes a few milliseconds to load or unload. The guard scales with the period:
the COG moves about one stride per cycle against the feet, so skipping
``EVENT_GUARD`` cycles hides at most ``EVENT_GUARD`` strides of margin."""

AFTER_TIP_S = 1.0
"""How long a rollout continues after the machine tipped (to film the fall)."""

FrameCallback = Callable[[Machine, float], None]
"""Called as ``callback(machine, t)`` with the gait time ``t`` in cycles."""


@dataclass(frozen=True, slots=True)
class WalkResult:
    """Outcome of a walking rollout (margins in strides, angles in radians)."""

    cycles: float
    """Gait cycles executed (fewer than asked if the machine tipped)."""
    period_s: float
    distance_m: float
    """Forward travel of the body (along its initial heading), metres."""
    distance_strides: float
    max_tilt_rad: float
    min_margin_longitudinal: float
    """Minimum measured longitudinal margin (Def. 10), away from the events."""
    min_margin_static: float
    """Minimum measured static margin (Def. 4), away from the events."""
    tipped: bool
    tip_time: float | None
    """Gait time at which the machine tipped (cycles, the formula's clock; a walk
    starts at ``start_time(gait)``), or None."""
    tip_margin_longitudinal: float | None
    """Longitudinal margin measured when the tip was detected (no event guard), or None."""
    tip_margin_static: float | None
    """Static margin measured when the tip was detected, or None."""
    support_agreement: float
    """Fraction of the measured samples at which the feet on the floor were the gait's."""
    sim_time_s: float
    wall_time_s: float
    min_cop_margin_longitudinal: float = math.inf
    """Dynamic criterion: minimum longitudinal margin of the measured support pattern
    around the centre of pressure of the contact forces (the ZMP) instead of the COG's
    projection, strides, away from the events. Near zero the machine is about to roll
    over an edge whatever the COG does."""
    max_cop_offset: float = 0.0
    """Largest distance between the centre of pressure and the COG's projection,
    strides, away from the events: zero in quasi-static motion; the inertial forces'
    share."""

    @property
    def stable(self) -> bool:
        """Statically stable throughout: the machine did not tip and the measured
        longitudinal margin never went below zero (the COG's projection stayed inside
        the measured support pattern, Theorem 1). A negative measured margin is
        unstable however little the body tilted."""
        return not self.tipped and self.min_margin_longitudinal > 0.0

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0.0 else math.inf

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dict (infinite margins as "inf" / "-inf")."""

        def num(x: float) -> float | str:
            return ("inf" if x > 0 else "-inf") if math.isinf(x) else x

        return {
            "cycles": self.cycles,
            "period_s": self.period_s,
            "distance_m": self.distance_m,
            "distance_strides": self.distance_strides,
            "max_tilt_rad": self.max_tilt_rad,
            "min_margin_longitudinal": num(self.min_margin_longitudinal),
            "min_margin_static": num(self.min_margin_static),
            "tipped": self.tipped,
            "stable": self.stable,
            "tip_time": self.tip_time,
            "tip_margin_longitudinal": None
            if self.tip_margin_longitudinal is None
            else num(self.tip_margin_longitudinal),
            "tip_margin_static": None
            if self.tip_margin_static is None
            else num(self.tip_margin_static),
            "support_agreement": self.support_agreement,
            "min_cop_margin_longitudinal": num(self.min_cop_margin_longitudinal),
            "max_cop_offset": self.max_cop_offset,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "real_time_factor": self.real_time_factor,
        }


LAUNCH_GUARD = 0.02
"""Samples this soon (cycles) after the launch are not measured: the sudden start
rings the body for some 50 ms (the launch is in the middle of the longest interval
without events, far from where the margins are smallest)."""

LOAD_SHIFT = 0.01
"""Cycles over which a foot takes its load after touchdown and sheds it before lift-off
(the weights of ``foot_loads``): a foot released at full load rings the stiff body."""


def foot_loads(
    gait: GaitFormula, t: float, feet_xy: npt.NDArray[np.float64], weight: float
) -> npt.NDArray[np.float64]:
    """``(n,)`` vertical loads (N) for the feet at ``feet_xy`` (``(n, 2)``, metres from
    the COG) at gait time ``t``: the least-norm loads, weighted by each supporting
    foot's share ``w_i`` (0 for a swing foot, rising from 0 to 1 over ``LOAD_SHIFT``
    after touchdown and falling back to 0 before lift-off), that carry ``weight``
    without a moment about the COG (``f = W A^T (A W A^T)^-1 b``). A foot about to
    lift has already handed its load to the others, as a quasi-static walker does;
    never negative (clipped when the COG is outside the pattern)."""
    n = gait.n_legs
    w = np.zeros(n)
    # never longer than a quarter of the shortest swing (a singular gait exchanges
    # feet at one instant, and short swings leave little time)
    shift = min([LOAD_SHIFT, *(0.25 * (1.0 - b) for b in gait.beta if b < 1.0)])
    for i in range(n):
        beta = gait.beta[i]
        u = (t - gait.phi[i]) % 1.0
        if beta >= 1.0:
            w[i] = 1.0
        elif u <= beta:
            w[i] = max(1e-6, min_jerk(u / shift)[0] * min_jerk((beta - u) / shift)[0])
    a = np.vstack([np.ones(n), feet_xy[:, 0], feet_xy[:, 1]]) * w
    b = np.array([weight, 0.0, 0.0])
    try:
        lam = np.linalg.solve(a @ np.vstack([np.ones(n), feet_xy[:, 0], feet_xy[:, 1]]).T, b)
    except np.linalg.LinAlgError:
        return np.zeros(n)
    loads = a.T @ lam
    if np.any(loads < 0.0):
        loads = np.clip(loads, 0.0, None)
        total = float(loads.sum())
        loads = loads * (weight / total) if total > 0.0 else loads
    return np.asarray(loads, dtype=np.float64)


def start_time(gait: GaitFormula) -> float:
    """Gait time (cycles, in [0, 1)) at which a walk starts: the middle of the longest
    interval without a touchdown or lift-off, so the machine is launched (and its
    tip time counted) from a settled support pattern, far from any event."""
    times = sorted({e.time % 1.0 for e in gait.events()})
    if not times:
        return 0.0
    gaps = [(times[(i + 1) % len(times)] - a) % 1.0 or 1.0 for i, a in enumerate(times)]
    i = max(range(len(times)), key=lambda j: gaps[j])
    return (times[i] + 0.5 * gaps[i]) % 1.0


def walk(
    gait: GaitFormula,
    cycles: float = 3.0,
    spec: MachineSpec | None = None,
    *,
    machine: Machine | None = None,
    period_s: float = PERIOD_S,
    sample: float = SAMPLE,
    tilt_limit_rad: float = TILT_LIMIT_RAD,
    on_frame: FrameCallback | None = None,
    frame_s: float = 1.0 / 30.0,
    stop_on_tip: bool = True,
) -> WalkResult:
    """Walk ``cycles`` cycles of ``gait`` and measure tilt and margins.

    ``on_frame`` (for videos) is called every ``frame_s`` seconds of simulated time,
    from the first settled pose on. With ``stop_on_tip`` the rollout ends
    ``AFTER_TIP_S`` after the machine tipped (at once if there is no ``on_frame``).
    """
    if machine is None:
        machine = Machine(spec if spec is not None else MachineSpec.for_legs(gait.n_legs))
    spec = machine.spec
    if machine.n_legs != gait.n_legs:
        raise GaitError(f"the machine has {machine.n_legs} legs, the gait {gait.n_legs}")
    for name, value in (("cycles", cycles), ("period_s", period_s), ("sample", sample)):
        if not (math.isfinite(value) and value > 0.0):
            raise GaitError(f"{name} = {value} must be a positive number")
    swings = [(1.0 - b) * period_s for b in gait.beta if b < 1.0]
    dt = min([spec.timestep_s, *(sw / SWING_STEPS for sw in swings)])
    wall0 = time.perf_counter()
    machine.set_timestep(dt)
    try:
        return _walk(
            gait, cycles, machine, period_s, dt, sample * period_s, tilt_limit_rad, on_frame,
            frame_s, stop_on_tip, wall0,
        )  # fmt: skip
    finally:
        machine.set_timestep(spec.timestep_s)


def _walk(
    gait: GaitFormula,
    cycles: float,
    machine: Machine,
    period_s: float,
    dt: float,
    sample_s: float,
    tilt_limit_rad: float,
    on_frame: FrameCallback | None,
    frame_s: float,
    stop_on_tip: bool,
    wall0: float,
) -> WalkResult:
    """``walk`` after its checks, at the timestep ``dt``: settle, launch, walk, measure."""
    lam, lift = machine.spec.stride_m, machine.spec.lift_height_m
    weight = float(np.sum(machine.model.body_mass)) * GRAVITY_M_PER_S2
    t0 = start_time(gait)
    settle_steps = round(SETTLE_S / dt)
    frame_every = max(1, round(frame_s / dt))
    _settle(machine, gait, t0, period_s, weight, settle_steps, on_frame, frame_every)
    start = machine.body_position()
    heading0 = machine.heading()
    # a flying start: body and feet at their walking velocities (see Machine.launch)
    machine.launch(lam / period_s, foot_motion(gait, t0, lam, lift, period_s)[1])

    sample_every = max(1, round(sample_s / dt))
    tail_s = AFTER_TIP_S if on_frame is not None else 0.0
    # the guard never hides more than a fifth of the shortest swing
    guard = min([EVENT_GUARD, *(0.2 * (1.0 - b) for b in gait.beta if b < 1.0)])
    events = [e.time for e in gait.events()]
    w = _WalkWatch(max_tilt=machine.tilt())
    stop_s = math.inf  # simulated walking time at which to stop (after a tip)
    k = 0
    t = 0.0
    n_steps = round(cycles * period_s / dt)
    while k < n_steps and k * dt < stop_s:
        k += 1
        t = t0 + k * dt / period_s
        pos, vel, acc = foot_motion(gait, t, lam, lift, period_s)
        machine.set_foot_targets(pos, vel, acc, foot_loads(gait, t, pos[:, :2], weight))
        machine.step()
        if on_frame is not None and k % frame_every == 0:
            on_frame(machine, t)
        if k % sample_every:
            continue
        if _sample(machine, gait, t, t0, guard, events, tilt_limit_rad, w) and stop_on_tip:
            stop_s = k * dt + tail_s
    distance = _distance_m(start, machine.body_position(), heading0)
    return _walk_result(w, t - t0, period_s, distance, lam, (settle_steps + k) * dt, wall0)


def _distance_m(
    start: npt.NDArray[np.float64], end: npt.NDArray[np.float64], heading0: float
) -> float:
    """Distance (m) from ``start`` to ``end`` along the initial heading ``heading0``."""
    c, s = math.cos(heading0), math.sin(heading0)
    return float(c * (end[0] - start[0]) + s * (end[1] - start[1]))


def _walk_result(
    w: _WalkWatch,
    cycles: float,
    period_s: float,
    distance: float,
    lam: float,
    sim_time_s: float,
    wall0: float,
) -> WalkResult:
    """The ``WalkResult`` of a walk of ``cycles`` cycles from what ``w`` recorded."""
    return WalkResult(
        cycles=cycles,
        period_s=period_s,
        distance_m=float(distance),
        distance_strides=float(distance / lam),
        max_tilt_rad=w.max_tilt,
        min_margin_longitudinal=float(w.min_lon),
        min_margin_static=float(w.min_sta),
        tipped=w.tip_t is not None,
        tip_time=w.tip_t,
        tip_margin_longitudinal=None if w.tip_margins is None else float(w.tip_margins[0]),
        tip_margin_static=None if w.tip_margins is None else float(w.tip_margins[1]),
        support_agreement=w.matched / w.samples if w.samples else 0.0,
        min_cop_margin_longitudinal=float(w.min_cop),
        max_cop_offset=w.max_cop_off,
        sim_time_s=sim_time_s,
        wall_time_s=time.perf_counter() - wall0,
    )


def _settle(
    machine: Machine,
    gait: GaitFormula,
    t0: float,
    period_s: float,
    weight: float,
    settle_steps: int,
    on_frame: FrameCallback | None,
    frame_every: int,
) -> None:
    """Pose the machine at gait time ``t0`` with its feet loaded as ``foot_loads`` says and
    let it settle for ``settle_steps`` steps (frames show the settling, at time ``t0``)."""
    lam, lift = machine.spec.stride_m, machine.spec.lift_height_m
    pos0 = foot_motion(gait, t0, lam, lift, period_s)[0]
    machine.pose(pos0)
    machine.set_foot_targets(pos0, loads=foot_loads(gait, t0, pos0[:, :2], weight))
    for k in range(settle_steps):
        machine.step()
        if on_frame is not None and k % frame_every == 0:
            on_frame(machine, t0)


@dataclass
class _WalkWatch:
    """Running extremes and counts of a walk (``WalkResult``'s fields), updated per sample."""

    max_tilt: float
    min_lon: float = math.inf
    min_sta: float = math.inf
    min_cop: float = math.inf
    max_cop_off: float = 0.0
    matched: int = 0
    """Samples whose feet on the floor are the gait's support pattern."""
    samples: int = 0
    tip_t: float | None = None
    tip_margins: tuple[float, float] | None = None


def _sample(
    machine: Machine,
    gait: GaitFormula,
    t: float,
    t0: float,
    guard: float,
    events: list[float],
    tilt_limit_rad: float,
    w: _WalkWatch,
) -> bool:
    """Update ``w`` at gait time ``t``: the tilt always; until a tip, the measured support
    and margins (away from support events and the launch, where contacts ring) and the
    tip test. True if the machine tipped at this sample."""
    tilt = machine.tilt()
    w.max_tilt = max(w.max_tilt, tilt)
    if w.tip_t is not None:
        return False
    phase = t % 1.0
    near = min(min(abs(phase - e), 1.0 - abs(phase - e)) for e in events)
    if near >= guard and t - t0 >= LAUNCH_GUARD:  # the launch rings briefly
        _measure_support(machine, gait, phase, w)
    if tilt > tilt_limit_rad or machine.body_touches_floor():
        w.tip_t = t
        w.tip_margins = machine.measured_margins()
        return True
    return False


def _measure_support(machine: Machine, gait: GaitFormula, phase: float, w: _WalkWatch) -> None:
    """Count whether the feet on the floor are the gait's support pattern at ``phase`` and
    update the measured margins: around the COG, and around the centre of pressure."""
    w.samples += 1
    support = machine.support_points_strides()
    w.matched += tuple(support) == gait.support(phase)
    pts = list(support.values())
    lon, sta = longitudinal_margin(pts), static_margin(pts)
    w.min_lon = min(w.min_lon, lon)
    w.min_sta = min(w.min_sta, sta)
    cop = machine.centre_of_pressure()
    if cop is None:
        w.min_cop = -math.inf
    else:
        cx, cy = machine.to_strides(cop)
        w.max_cop_off = max(w.max_cop_off, math.hypot(cx, cy))
        w.min_cop = min(w.min_cop, longitudinal_margin([(x - cx, y - cy) for x, y in pts]))
