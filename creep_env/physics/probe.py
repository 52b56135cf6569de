"""Definition 3 as an experiment: is the machine statically stable at time t?

Def. 3: the machine "is statically stable at time t if all legs in contact with
the support plane at the given time remain in contact with that plane when all
legs of the machine are fixed at their locations at time t and the translational
and rotational velocities of the resulting rigid body are simultaneously reduced
to zero."

``probe`` does exactly that in MuJoCo: it poses the machine as the kinematic gait
formula has it at time ``t`` (supporting feet on the floor at Eq. 2-3's positions,
swing feet lifted), holds every leg with its servos and starts from rest. The
machine is not dropped onto its feet: an upward force at its centre of mass first
carries its whole weight and is withdrawn smoothly over ``LOAD_S`` (a minimum-jerk
ramp), so the feet take the load quasi-statically, as Def. 3's rigid body would
carry it at once. Then gravity alone acts for ``hold_s`` seconds; by default the
hold is long enough for a machine whose centre of gravity lies outside the pattern
by the kinematic margin to tip (``hold_for``). The verdict comes from the physics
only:

* every supporting foot is still on the floor at the end (within
  ``model.CONTACT_GAP_M``: on four feet one foot may carry no load);
* no lifted foot and not the body has touched the floor;
* the body never tilted by more than ``tilt_limit_rad``.

The margins reported are measured, not computed from the formula: the support
pattern is the hull of MuJoCo's foot-floor contact points and the centre of
gravity is the machine's centre of mass (``subtree_com``), both in metres and
converted to strides. Theorem 1 predicts the verdict from the sign of the
kinematic static margin (Def. 4); ``tests/test_physics_probe.py`` checks it.

When MuJoCo itself finds the simulation unstable (a NaN, an infinity or a huge value
in the positions, velocities, accelerations or controls; MuJoCo then resets the state,
which would read as a machine at rest) ``probe`` raises ``UnstableSimulation`` instead
of giving a verdict.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from creep_env.extras import needs_extra
from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import longitudinal_margin, static_margin
from creep_env.physics.model import GRAVITY_M_PER_S2, Machine, MachineSpec, build_inertia
from creep_env.physics.trajectory import foot_targets, min_jerk

with needs_extra("physics", "MuJoCo physics (CreepingGaitMujoco-v0, creep probe / walk / render)"):
    import mujoco

__all__ = [
    "AUTO_HOLD_CAP_S",
    "HOLD_S",
    "LOAD_S",
    "MAX_HOLD_S",
    "TILT_LIMIT_RAD",
    "ProbeResult",
    "UnstableSimulation",
    "hold_for",
    "probe",
    "probe_pose",
    "static_loads",
]

HOLD_S = 0.5
"""Shortest hold (seconds of gravity alone, after loading) before the verdict."""

LOAD_S = 0.2
"""Seconds over which the feet take the machine's weight (the support force's ramp)."""

AUTO_HOLD_CAP_S = 5.0
"""Longest automatic hold (``hold_for``), seconds: enough for a margin of 1e-9 strides."""

TILT_LIMIT_RAD = 0.05
"""Largest body tilt (radians, about 2.9 degrees) of a machine that stands.

A standing machine tilts by well under 1e-3 rad (the servos' and the floor's
compliance); a tipping one falls onto its lifted foot, some 0.1 rad or more."""

MAX_HOLD_S = 60.0
"""Longest hold accepted (seconds of simulated time, 30,000 steps of 2 ms)."""

_CHECK_EVERY = 5  # time steps between checks of tilt and stray contacts


@dataclass(frozen=True, slots=True)
class ProbeResult:
    """Outcome of one Definition 3 experiment (margins in strides, angles in radians)."""

    t: float
    stable: bool
    stance_legs: tuple[int, ...]
    """Legs on the ground at ``t`` according to the gait formula (posed on the floor)."""
    contact_legs: tuple[int, ...]
    """Legs whose feet touch the floor at the end of the hold, from MuJoCo's contacts."""
    lost_legs: tuple[int, ...]
    """Supporting legs whose feet left the floor (by more than ``CONTACT_GAP_M``)."""
    stray_contact: bool
    """A lifted foot or the body touched the floor during the hold."""
    tilt_rad: float
    """Body tilt at the end of the hold."""
    max_tilt_rad: float
    margin_longitudinal: float
    """Longitudinal margin (Def. 10) measured from contacts and centre of mass at the end."""
    margin_static: float
    """Static margin (Def. 4) measured from contacts and centre of mass at the end."""
    kinematic_longitudinal: float
    """Longitudinal margin of the gait formula's support pattern at ``t``."""
    kinematic_static: float
    """Static margin of the gait formula's support pattern at ``t`` (Theorem 1's sign)."""
    hold_s: float
    """Seconds of gravity alone after the loading ramp."""
    tip_time_s: float | None = None
    """Seconds after the start of the loading ramp at which a verdict criterion first
    failed (a supporting foot left the floor, a stray contact, the tilt limit), or None."""

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dict; infinite margins become the strings "inf" / "-inf"."""

        def num(x: float) -> float | str:
            return ("inf" if x > 0 else "-inf") if math.isinf(x) else x

        return {
            "t": self.t,
            "stable": self.stable,
            "stance_legs": list(self.stance_legs),
            "contact_legs": list(self.contact_legs),
            "lost_legs": list(self.lost_legs),
            "stray_contact": self.stray_contact,
            "tilt_rad": self.tilt_rad,
            "max_tilt_rad": self.max_tilt_rad,
            "margin_longitudinal": num(self.margin_longitudinal),
            "margin_static": num(self.margin_static),
            "kinematic_longitudinal": num(self.kinematic_longitudinal),
            "kinematic_static": num(self.kinematic_static),
            "hold_s": self.hold_s,
            "tip_time_s": self.tip_time_s,
        }


class UnstableSimulation(GaitError):
    """MuJoCo reported the simulation unstable: the experiment has no verdict."""


_INSTABILITY = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADCTRL,
)


@contextmanager
def _quiet_mujoco() -> Iterator[None]:
    """MuJoCo's own warnings (printed on stdout) are read from ``data.warning`` instead."""
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda _msg: None)
    try:
        yield
    finally:
        mujoco.set_mju_user_warning(previous)


def _check_stable(machine: Machine) -> None:
    """``UnstableSimulation`` if MuJoCo has flagged NaN, Inf or huge values so far."""
    for w in _INSTABILITY:
        stat = machine.data.warning[int(w)]
        if stat.number > 0:
            what = mujoco.mju_warningText(w, int(stat.lastinfo)).split(". ")[0]
            raise UnstableSimulation(
                f"MuJoCo reports an unstable simulation ({what}) at {machine.time_s:.4f} s: "
                "no verdict (the machine or pose is outside what the model can simulate)"
            )


def probe_pose(gait: GaitFormula, t: float, spec: MachineSpec) -> np.ndarray:
    """Foot positions of the probe at time ``t`` (``(n, 3)``, metres, see ``Machine``):
    supporting feet on the floor (Eq. 2-3), the others at their swing position and
    lifted by ``spec.lift_height_m``."""
    feet = foot_targets(gait, t, spec.stride_m, spec.lift_height_m)
    for i in range(gait.n_legs):
        feet[i, 2] = 0.0 if gait.in_stance(i + 1, t) else spec.lift_height_m
    return feet


def hold_for(
    margin_strides: float, spec: MachineSpec, tilt_limit_rad: float = TILT_LIMIT_RAD
) -> float:
    """Default hold for a pose whose kinematic static margin is ``margin_strides``:
    twice the time the rigid body, released at rest on an edge with its centre of
    gravity ``|margin|`` beyond it, takes to tilt by ``tilt_limit_rad``
    (``acosh(limit h / d) / sqrt(m g h / I)``, ``I`` its largest moment of inertia
    about the edge, so the estimate errs long); at least ``HOLD_S``,
    at most ``AUTO_HOLD_CAP_S``. A machine just outside its pattern tips slowly (0.7 s
    at 1e-4 strides); a fixed 0.5 s hold let it stand."""
    h = spec.body_height_m
    d = max(abs(margin_strides) * spec.stride_m, 1e-12) if math.isfinite(margin_strides) else h
    m = spec.body_mass_kg
    inertia = max(build_inertia(spec)) + m * h * h  # about the support edge, at least
    rate = math.sqrt(m * GRAVITY_M_PER_S2 * h / inertia)
    tip = math.acosh(max(1.0, tilt_limit_rad * h / d)) / rate
    return min(AUTO_HOLD_CAP_S, max(HOLD_S, 2.0 * tip))


def static_loads(feet_xy: np.ndarray, weight: float) -> np.ndarray:
    """Vertical loads (N) on feet at ``feet_xy`` (``(k, 2)``, metres, relative to the
    COG's projection) that carry ``weight`` without a moment about the COG: on three
    feet the unique solution, on four the one of a rigid plate on equal springs (the
    least-norm one, linear in the foot positions); never negative (non-negative least
    squares when the COG lies outside or near an edge). Empty on fewer than one foot."""
    k = len(feet_xy)
    if k == 0:
        return np.zeros(0)
    a = np.vstack([np.ones(k), feet_xy[:, 0], feet_xy[:, 1]])
    b = np.array([weight, 0.0, 0.0])
    loads = np.linalg.lstsq(a, b, rcond=None)[0]
    if np.any(loads < 0.0):
        from scipy.optimize import nnls

        scale = np.array([1.0, 10.0, 10.0])[:, None]  # metres vs newtons: rows of similar size
        loads = nnls(a * scale, b * scale[:, 0])[0]
    return np.asarray(loads, dtype=np.float64)


def probe(
    gait: GaitFormula,
    t: float,
    spec: MachineSpec | None = None,
    *,
    machine: Machine | None = None,
    hold_s: float | None = None,
    tilt_limit_rad: float = TILT_LIMIT_RAD,
) -> ProbeResult:
    """Run the Definition 3 experiment for ``gait`` at time ``t`` (cycles).

    Pass ``machine`` to reuse a built model (much faster for many probes); its spec
    is then used. The machine must have as many legs as the gait. ``hold_s=None``
    holds for ``hold_for(kinematic static margin)``.
    """
    if machine is None:
        machine = Machine(spec if spec is not None else MachineSpec.for_legs(gait.n_legs))
    spec = machine.spec
    if machine.n_legs != gait.n_legs:
        raise GaitError(f"the machine has {machine.n_legs} legs, the gait {gait.n_legs}")
    if not math.isfinite(t):
        raise GaitError(f"t = {t} is not finite")
    if hold_s is not None and not 0.0 < hold_s <= MAX_HOLD_S:
        raise GaitError(f"hold_s = {hold_s} must be in (0, {MAX_HOLD_S:g}] seconds")
    with _quiet_mujoco():
        return _probe(gait, t, machine, hold_s, tilt_limit_rad)


def _probe(
    gait: GaitFormula, t: float, machine: Machine, hold_s: float | None, tilt_limit_rad: float
) -> ProbeResult:
    """``probe`` after its checks: pose the machine, load it and hold, read the verdict."""
    spec = machine.spec
    t = t % 1.0
    stance = gait.support(t)
    kin_points = list(gait.foot_positions(t).values())
    kin_static = static_margin(kin_points)
    if hold_s is None:
        hold_s = hold_for(kin_static, spec, tilt_limit_rad)
    machine.pose(probe_pose(gait, t, spec))
    _check_stable(machine)
    dt = spec.timestep_s
    load_steps = round(LOAD_S / dt)
    n_steps = load_steps + max(1, round(hold_s / dt))
    hold = _load_and_hold(machine, gait, t, stance, load_steps, n_steps, tilt_limit_rad)
    contacts = tuple(machine.contact_points())
    on_floor = machine.feet_on_floor()
    lost = tuple(leg for leg in stance if leg not in on_floor)
    lon, sta = machine.measured_margins()
    tilt = machine.tilt()
    stable = not lost and not hold.stray and hold.max_tilt <= tilt_limit_rad
    return ProbeResult(
        t=t,
        stable=stable,
        stance_legs=stance,
        contact_legs=contacts,
        lost_legs=lost,
        stray_contact=hold.stray,
        tilt_rad=tilt,
        max_tilt_rad=hold.max_tilt,
        margin_longitudinal=float(lon),
        margin_static=float(sta),
        kinematic_longitudinal=longitudinal_margin(kin_points),
        kinematic_static=kin_static,
        hold_s=max(0, hold.done - load_steps) * dt,
        tip_time_s=None if hold.tip_step is None else hold.tip_step * dt,
    )


@dataclass(frozen=True)
class _Hold:
    """What the load-and-hold phase saw (steps in ``spec.timestep_s``)."""

    done: int
    """Steps simulated (fewer than asked if the machine fell)."""
    max_tilt: float
    """Largest body tilt seen, radians."""
    stray: bool
    """A lifted foot or the body touched the floor."""
    tip_step: int | None
    """First step at which the machine strayed, tilted too far or lost a supporting foot."""


def _load_and_hold(
    machine: Machine,
    gait: GaitFormula,
    t: float,
    stance: tuple[int, ...],
    load_steps: int,
    n_steps: int,
    tilt_limit_rad: float,
) -> _Hold:
    """Withdraw the support force at the centre of mass over ``load_steps`` while the
    stance motors push down with the static loads, then let gravity alone act, up to
    ``n_steps`` in all; watch for tilt, stray contacts and lost feet every few steps."""
    weight = float(np.sum(machine.model.body_mass)) * GRAVITY_M_PER_S2
    support = machine.data.xfrc_applied[machine.torso_id]
    # the stance legs' motors push their feet down with the static loads as the weight
    # comes on: the servos then hold the poses without deflecting (rigid legs, Def. 1)
    feet = probe_pose(gait, t, machine.spec)
    idx = [leg - 1 for leg in stance]
    loads = static_loads(feet[idx, :2], weight)
    n3 = 3 * gait.n_legs
    z_motor = np.array([n3 + 3 * i + 2 for i in idx], dtype=np.intp)
    swing = set(range(1, gait.n_legs + 1)) - set(stance)
    max_tilt = 0.0
    stray = False
    tip_step: int | None = None
    done = 0
    try:
        while done < n_steps:
            k = min(_CHECK_EVERY, n_steps - done)
            # the support force carries (1 - ramp) of the weight at the centre of mass
            ramp = min_jerk((done + k) / load_steps)[0] if load_steps else 1.0
            support[2] = weight * (1.0 - ramp)
            machine.data.ctrl[z_motor] = -ramp * loads
            machine.step(k)
            _check_stable(machine)
            done += k
            max_tilt = max(max_tilt, machine.tilt())
            if not stray:
                touching = set(machine.contact_points())
                stray = bool(touching & swing) or machine.body_touches_floor()
            if tip_step is None and (
                stray
                or max_tilt > tilt_limit_rad
                or any(leg not in machine.feet_on_floor() for leg in stance)
            ):
                tip_step = done
            if max_tilt > tilt_limit_rad and stray:
                break  # fallen: nothing left to learn
    finally:
        support[:] = 0.0
    return _Hold(done=done, max_tilt=max_tilt, stray=stray, tip_step=tip_step)
