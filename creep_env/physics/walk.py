"""Walking rollouts: the machine executes a gait quasi-statically in MuJoCo.

The body is free; only its feet carry it. At every time step each foot is
commanded, in the body frame, to where the kinematic gait formula puts it
(``trajectory.foot_targets``): a supporting foot moves backwards at one stride per
cycle relative to the body (Eq. 2-3), so with the foot held on the floor by
friction the body moves forward one stride per cycle; a swing foot is lifted,
carried forward and placed at its next touchdown point. A cycle lasts
``period_s`` seconds (several seconds: slow enough for the motion to be
quasi-static, as the paper's stability analysis assumes).

Measured along the way, every ``sample_s`` seconds: the body tilt, and the
longitudinal and static margins of the support pattern formed by MuJoCo's
foot-floor contacts around the machine's centre of mass (strides). The minimum
margins skip the samples within ``EVENT_GUARD_S`` of a touchdown or lift-off of
the gait formula: while a foot is being put down or lifted (a few milliseconds,
and at the instants where a singular gait exchanges two feet) the pattern is in
transition. Outside these windows the feet on the floor should be the formula's;
``support_agreement`` reports how often they are (a tipping machine loses feet).

The machine has *tipped* when the body tilts by more than ``TILT_LIMIT_RAD``, or
the body touches the floor.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from creep_env.gait import GaitError, GaitFormula
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.probe import TILT_LIMIT_RAD
from creep_env.physics.trajectory import foot_targets

__all__ = ["AFTER_TIP_S", "EVENT_GUARD_S", "PERIOD_S", "SAMPLE_S", "SETTLE_S", "WalkResult", "walk"]

PERIOD_S = 4.0
"""Default duration of one gait cycle, seconds (one stride per cycle)."""

SETTLE_S = 0.25
"""Time the machine stands in its t = 0 pose before it starts walking, seconds."""

SAMPLE_S = 0.01
"""Interval between measurements of tilt and margins, seconds."""

EVENT_GUARD_S = 0.03
"""Samples this close (seconds) to an event of the gait formula are not measured."""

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
    """Gait time (cycles) at which the machine tipped, or None."""
    tip_margin_longitudinal: float | None
    """Longitudinal margin measured when the tip was detected (no event guard), or None."""
    tip_margin_static: float | None
    """Static margin measured when the tip was detected, or None."""
    support_agreement: float
    """Fraction of the measured samples at which the feet on the floor were the gait's."""
    sim_time_s: float
    wall_time_s: float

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
            "tip_time": self.tip_time,
            "tip_margin_longitudinal": None
            if self.tip_margin_longitudinal is None
            else num(self.tip_margin_longitudinal),
            "tip_margin_static": None
            if self.tip_margin_static is None
            else num(self.tip_margin_static),
            "support_agreement": self.support_agreement,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "real_time_factor": self.real_time_factor,
        }


def walk(
    gait: GaitFormula,
    cycles: float = 3.0,
    spec: MachineSpec | None = None,
    *,
    machine: Machine | None = None,
    period_s: float = PERIOD_S,
    sample_s: float = SAMPLE_S,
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
    for name, value in (("cycles", cycles), ("period_s", period_s), ("sample_s", sample_s)):
        if not (math.isfinite(value) and value > 0.0):
            raise GaitError(f"{name} = {value} must be a positive number")
    dt = spec.timestep_s
    lam, lift = spec.stride_m, spec.lift_height_m
    wall0 = time.perf_counter()

    machine.pose(foot_targets(gait, 0.0, lam, lift))
    settle_steps = round(SETTLE_S / dt)
    frame_every = max(1, round(frame_s / dt))
    for k in range(settle_steps):
        machine.step()
        if on_frame is not None and k % frame_every == 0:
            on_frame(machine, 0.0)
    start = machine.body_position()
    heading0 = machine.heading()

    n_steps = round(cycles * period_s / dt)
    sample_every = max(1, round(sample_s / dt))
    tail_steps = round(AFTER_TIP_S / dt) if on_frame is not None else 0
    events = [e.time for e in gait.events()]
    max_tilt = machine.tilt()
    min_lon = math.inf
    min_sta = math.inf
    matched = 0
    samples = 0
    tip_step: int | None = None
    tip_margins: tuple[float, float] | None = None
    k = 0
    while k < n_steps:
        k += 1
        t = k * dt / period_s
        machine.set_foot_targets(foot_targets(gait, t, lam, lift))
        machine.step()
        if on_frame is not None and k % frame_every == 0:
            on_frame(machine, t)
        if k % sample_every:
            continue
        tilt = machine.tilt()
        max_tilt = max(max_tilt, tilt)
        if tip_step is None:
            phase = t % 1.0
            near = min(min(abs(phase - e), 1.0 - abs(phase - e)) for e in events)
            if near * period_s >= EVENT_GUARD_S:
                samples += 1
                contacts = machine.contact_points()
                matched += tuple(contacts) == gait.support(phase)
                lon, sta = machine.measured_margins()
                min_lon = min(min_lon, lon)
                min_sta = min(min_sta, sta)
            if tilt > tilt_limit_rad or machine.body_touches_floor():
                tip_step = k
                tip_margins = machine.measured_margins()
                if stop_on_tip:
                    n_steps = min(n_steps, k + tail_steps)
    end = machine.body_position()
    c, s = math.cos(heading0), math.sin(heading0)
    distance = c * (end[0] - start[0]) + s * (end[1] - start[1])
    return WalkResult(
        cycles=k * dt / period_s,
        period_s=period_s,
        distance_m=float(distance),
        distance_strides=float(distance / lam),
        max_tilt_rad=max_tilt,
        min_margin_longitudinal=float(min_lon),
        min_margin_static=float(min_sta),
        tipped=tip_step is not None,
        tip_time=None if tip_step is None else tip_step * dt / period_s,
        tip_margin_longitudinal=None if tip_margins is None else float(tip_margins[0]),
        tip_margin_static=None if tip_margins is None else float(tip_margins[1]),
        support_agreement=matched / samples if samples else 0.0,
        sim_time_s=(settle_steps + k) * dt,
        wall_time_s=time.perf_counter() - wall0,
    )
