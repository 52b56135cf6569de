"""The ideal legged locomotion machine of Definition 1 as a MuJoCo model.

Def. 1: "a rigid body to which are attached a specified number n of massless legs.
The length of each leg is arbitrarily controllable. Each leg contacts the
supporting surface at a point and can exert an arbitrary force directed into this
surface." The model, generated in code from a ``MachineSpec``:

* the body: a box on a free joint, its centre of gravity at the body frame origin;
* each leg: one foot body hanging from its hip with three prismatic joints
  (x, y, z in the body frame), each driven by a stiff position actuator, so the
  foot can be put anywhere (the leg's length is arbitrary); the foot is a small
  sphere whose mass is ``1e-4`` of the body's (the legs are nearly massless;
  joint armature, which adds no weight, keeps the stiff servos stable);
* the floor: a plane with high friction; point contacts (``condim=3``: a foot
  pushes and rubs but applies no moment to the floor, as Def. 1 requires).

``Machine`` is the physics layer: it owns ``MjModel`` / ``MjData`` and exposes
named reads (``foot_positions()``, ``contact_points()``, ``com_projection()``,
``tilt()``) and the margins measured from them. Space in MuJoCo is in metres; the
machine's stride length ``stride_m`` (lambda, Def. 6) converts to strides.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from creep_env.extras import needs_extra
from creep_env.gait import GaitError
from creep_env.geometry import LegGeometry
from creep_env.margins import longitudinal_margin, static_margin

with needs_extra("physics", "MuJoCo physics (CreepingGaitMujoco-v0, creep probe / walk / render)"):
    import mujoco

__all__ = [
    "CONTACT_GAP_M",
    "GRAVITY_M_PER_S2",
    "Machine",
    "MachineSpec",
    "build_inertia",
    "build_mjcf",
]

GRAVITY_M_PER_S2 = 9.81
CONTACT_GAP_M = 0.0005
"""A foot still touches the floor (Def. 3's "remain in contact") when its lowest point
is within this distance of it. On four feet the machine is statically indeterminate:
with compliant servos one foot may carry no load and hover microns above the floor,
so MuJoCo reports no contact for it although it has not left the floor; a tipping
machine lifts its foot by centimetres."""

_FOOT_GROUP = 2  # contype/conaffinity bits: feet and body touch the floor only
_FLOOR_GROUP = 1


@dataclass(frozen=True, slots=True)
class MachineSpec:
    """Parameters of the machine; lengths in metres unless the name says strides.

    Args:
        geometry: hip positions along the body and foot workspaces, strides
            (``LegGeometry``); the hips sit at ``y = +-half_width``.
        stride_m: stride length lambda in metres: one stride of the gait formula.
        body_mass_kg: mass of the rigid body.
        body_height_m: height of the centre of gravity above the floor when every
            foot is on the ground (before the servos' sag under load).
        body_thickness_m: vertical size of the body box.
        foot_radius_m: radius of the foot spheres (point-like feet).
        foot_mass_kg: mass of a foot; ``None`` gives ``1e-4 * body_mass_kg``.
        leg_stiffness_n_per_m: gain of each leg joint's position servo.
        leg_damping_ratio: damping of the servos, as a fraction of critical damping
            for the body's mass shared by three feet.
        leg_armature_kg: armature of each leg joint (inertia without weight).
        lift_height_m: height of a swing foot above the floor.
        friction: sliding friction coefficient of feet on the floor.
        timestep_s: simulation time step.
    """

    geometry: LegGeometry
    stride_m: float = 0.4
    body_mass_kg: float = 10.0
    body_height_m: float = 0.15
    body_thickness_m: float = 0.04
    foot_radius_m: float = 0.008
    foot_mass_kg: float | None = None
    leg_stiffness_n_per_m: float = 1e6
    leg_damping_ratio: float = 1.0
    leg_armature_kg: float = 12.0
    lift_height_m: float = 0.04
    friction: float = 1.5
    timestep_s: float = 0.002
    contact_solref: tuple[float, float] = field(default=(0.004, 1.0))

    def __post_init__(self) -> None:
        positive = {
            "stride_m": self.stride_m,
            "body_mass_kg": self.body_mass_kg,
            "body_height_m": self.body_height_m,
            "body_thickness_m": self.body_thickness_m,
            "foot_radius_m": self.foot_radius_m,
            "leg_stiffness_n_per_m": self.leg_stiffness_n_per_m,
            "leg_armature_kg": self.leg_armature_kg,
            "lift_height_m": self.lift_height_m,
            "friction": self.friction,
            "timestep_s": self.timestep_s,
        }
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0.0):
                raise GaitError(f"{name} = {value} must be a positive number")
        if self.foot_mass_kg is not None and not self.foot_mass_kg > 0.0:
            raise GaitError(f"foot_mass_kg = {self.foot_mass_kg} must be > 0")
        if self.body_height_m <= self.foot_radius_m + 0.5 * self.body_thickness_m:
            raise GaitError(
                f"body_height_m = {self.body_height_m} leaves no room for the legs under the body"
            )

    @classmethod
    def for_legs(cls, n_legs: int, **kwargs: float) -> MachineSpec:
        """The default machine with ``n_legs`` legs (``LegGeometry.default``)."""
        return cls(LegGeometry.default(n_legs), **kwargs)  # type: ignore[arg-type]

    @property
    def n_legs(self) -> int:
        """Number of legs."""
        return self.geometry.n_legs

    @property
    def foot_mass(self) -> float:
        """Mass of one foot, kg."""
        return 1e-4 * self.body_mass_kg if self.foot_mass_kg is None else self.foot_mass_kg

    @property
    def servo_damping(self) -> float:
        """Velocity gain of the leg servos, N s/m: ``leg_damping_ratio`` times critical
        damping of the body's mass on three legs."""
        return (
            self.leg_damping_ratio
            * 2.0
            * math.sqrt(self.leg_stiffness_n_per_m * self.body_mass_kg / 3.0)
        )

    def hip_positions_m(self) -> npt.NDArray[np.float64]:
        """``(n, 2)`` hip positions ``(x, y)`` in the body frame, metres."""
        g = self.geometry
        return np.array(
            [(g.hip_x[i] * self.stride_m, d * self.stride_m) for i, d in enumerate(g.delta())]
        )


def _fmt(*values: float) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def _body_box(spec: MachineSpec) -> tuple[float, float, float]:
    """Half sizes (length, width, thickness) of the body box, metres."""
    lam = spec.stride_m
    g = spec.geometry
    half_len = max(abs(h) + r for h, r in zip(g.hip_x, g.reach, strict=True)) * lam * 0.85
    half_wid = g.half_width * lam * 0.45  # a narrow spine: the feet stay in view
    return half_len, half_wid, 0.5 * spec.body_thickness_m


def build_inertia(spec: MachineSpec) -> tuple[float, float, float]:
    """Principal moments of inertia of the body (a uniform box), kg m^2."""
    half_len, half_wid, half_th = _body_box(spec)
    m = spec.body_mass_kg
    return (
        m / 3.0 * (half_wid**2 + half_th**2),
        m / 3.0 * (half_len**2 + half_th**2),
        m / 3.0 * (half_len**2 + half_wid**2),
    )


def build_mjcf(spec: MachineSpec) -> str:
    """MJCF text of the machine described by ``spec`` (legs named ``leg1``..``legn``)."""
    root = ET.Element("mujoco", model=f"ideal_machine_{spec.n_legs}_legs")
    _add_settings(root, spec)
    torso = _add_world(root, spec)
    actuators = ET.SubElement(root, "actuator")
    feedforward: list[str] = []
    for i, (hx, hy) in enumerate(spec.hip_positions_m()):
        feedforward += _add_leg(torso, actuators, spec, i + 1, hx, hy)
    for joint in feedforward:  # after the servos: ctrl[3n:] are the feed-forward forces
        ET.SubElement(actuators, "motor", name=f"{joint}_ff", joint=joint)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def _add_settings(root: ET.Element, spec: MachineSpec) -> None:
    """Add the simulation options (timestep, gravity, integrator, friction cone), the
    offscreen buffer, the floor's checker texture and the default geom (no collisions
    unless a geom asks for them; the contact's friction and softness)."""
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    ET.SubElement(
        root,
        "option",
        timestep=_fmt(spec.timestep_s),
        gravity=_fmt(0.0, 0.0, -GRAVITY_M_PER_S2),
        integrator="implicitfast",
        cone="elliptic",
    )
    visual = ET.SubElement(root, "visual")
    ET.SubElement(visual, "global", offwidth="1280", offheight="960")
    ET.SubElement(visual, "quality", shadowsize="1024")
    asset = ET.SubElement(root, "asset")
    ET.SubElement(
        asset,
        "texture",
        name="grid",
        type="2d",
        builtin="checker",
        rgb1="0.82 0.84 0.86",
        rgb2="0.72 0.74 0.77",
        width="256",
        height="256",
    )
    ET.SubElement(
        asset, "material", name="floor", texture="grid", texrepeat=_fmt(5.0, 5.0), texuniform="true"
    )
    default = ET.SubElement(root, "default")
    ET.SubElement(
        default,
        "geom",
        contype="0",
        conaffinity="0",
        condim="3",
        friction=_fmt(spec.friction, 0.005, 0.0001),
        solref=_fmt(*spec.contact_solref),
        solimp=_fmt(0.99, 0.999, 0.001, 0.5, 2.0),
    )


def _add_world(root: ET.Element, spec: MachineSpec) -> ET.Element:
    """Add the light, the floor and the free torso (a uniform box whose mass and inertia
    are the whole body's, with a site at the COG); return the torso's element."""
    half_len, half_wid, half_th = _body_box(spec)
    ixx, iyy, izz = build_inertia(spec)
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(
        world, "light", pos=_fmt(0.0, 0.0, 3.0), dir=_fmt(0.0, 0.0, -1.0), diffuse=".8 .8 .8"
    )
    ET.SubElement(
        world,
        "geom",
        name="floor",
        type="plane",
        size=_fmt(0.0, 0.0, 0.05),
        material="floor",
        contype=str(_FLOOR_GROUP),
        conaffinity=str(_FOOT_GROUP),
    )
    torso = ET.SubElement(world, "body", name="torso", pos=_fmt(0.0, 0.0, spec.body_height_m))
    ET.SubElement(torso, "freejoint", name="root")
    ET.SubElement(
        torso,
        "inertial",
        pos=_fmt(0.0, 0.0, 0.0),
        mass=_fmt(spec.body_mass_kg),
        diaginertia=_fmt(ixx, iyy, izz),
    )
    ET.SubElement(
        torso,
        "geom",
        name="body",
        type="box",
        size=_fmt(half_len, half_wid, half_th),
        rgba="0.25 0.45 0.75 0.25",
        mass="0",
        contype=str(_FOOT_GROUP),
    )
    ET.SubElement(torso, "site", name="cog", size=_fmt(0.01), rgba="1 0.8 0 1")
    return torso


def _add_hip(torso: ET.Element, leg: int, hx: float, hy: float, half_th: float) -> None:
    """Add leg ``leg``'s hip site under the body at ``(hx, hy)`` and a strut (visual only)
    from the spine to it."""
    ET.SubElement(
        torso,
        "site",
        name=f"hip{leg}",
        pos=_fmt(hx, hy, -half_th),
        size=_fmt(0.012),
        rgba="0.15 0.15 0.15 1",
    )
    ET.SubElement(  # visual only: a strut from the spine to the hip
        torso,
        "geom",
        name=f"strut{leg}",
        type="capsule",
        fromto=_fmt(hx, 0.0, -half_th, hx, hy, -half_th),
        size=_fmt(0.006),
        mass="0",
        rgba="0.25 0.45 0.75 1",
    )


def _add_leg(
    torso: ET.Element, actuators: ET.Element, spec: MachineSpec, leg: int, hx: float, hy: float
) -> list[str]:
    """Add leg ``leg`` with its hip at ``(hx, hy)`` (metres): the hip (``_add_hip``), a
    foot sphere on three slide joints (x, y, z) and a position servo on each; return the
    joint names (their feed-forward motors come after all the servos)."""
    lam = spec.stride_m
    leg_drop = spec.body_height_m - spec.foot_radius_m
    reach = max(spec.geometry.reach) * lam
    _add_hip(torso, leg, hx, hy, _body_box(spec)[2])
    foot = ET.SubElement(torso, "body", name=f"leg{leg}", pos=_fmt(hx, hy, -leg_drop))
    joints: list[str] = []
    for axis, vec in (("x", (1.0, 0.0, 0.0)), ("y", (0.0, 1.0, 0.0)), ("z", (0.0, 0.0, 1.0))):
        ET.SubElement(
            foot,
            "joint",
            name=f"leg{leg}_{axis}",
            type="slide",
            axis=_fmt(*vec),
            armature=_fmt(spec.leg_armature_kg),
            range=_fmt(-4.0 * reach - lam, 4.0 * reach + lam),
            limited="false",
        )
        ET.SubElement(
            actuators,
            "position",
            name=f"leg{leg}_{axis}",
            joint=f"leg{leg}_{axis}",
            kp=_fmt(spec.leg_stiffness_n_per_m),
            kv=_fmt(spec.servo_damping),
        )
        joints.append(f"leg{leg}_{axis}")
    ET.SubElement(
        foot,
        "geom",
        name=f"foot{leg}",
        type="sphere",
        size=_fmt(spec.foot_radius_m),
        mass=_fmt(spec.foot_mass),
        rgba="0.1 0.1 0.35 1" if leg % 2 else "0.45 0.1 0.45 1",
        contype=str(_FOOT_GROUP),
    )
    return joints


class Machine:
    """A MuJoCo instance of the machine: model, data, poses and named reads.

    Foot positions given to and read from the machine are relative to the ground
    point below the body origin, metres: row ``i`` is leg ``i + 1``, ``(x, y, z)``
    in the body frame, ``z`` the height of the foot's lowest point above the floor
    for a level body at ``body_height_m`` (``z = 0``: the foot touches the floor).
    """

    def __init__(self, spec: MachineSpec) -> None:
        self.spec = spec
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(spec))
        self.data = mujoco.MjData(self.model)
        n = spec.n_legs
        m = self.model
        self.torso_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "torso")
        self.floor_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        self.body_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "body")
        self.foot_geoms = np.array(
            [
                mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"foot{leg}")
                for leg in range(1, n + 1)
            ]
        )
        self._leg_of_geom = {int(gid): i + 1 for i, gid in enumerate(self.foot_geoms)}
        self.hip_sites = np.array(
            [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"hip{leg}") for leg in range(1, n + 1)]
        )
        qadr = []
        for leg in range(1, n + 1):
            for axis in "xyz":
                jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"leg{leg}_{axis}")
                qadr.append(int(m.jnt_qposadr[jid]))
        self._leg_qpos = np.array(qadr).reshape(n, 3)
        self._leg_dof = np.array(
            [
                int(m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"leg{leg}_{a}")])
                for leg in range(1, n + 1)
                for a in "xyz"
            ]
        ).reshape(n, 3)
        hips = spec.hip_positions_m()
        drop = spec.body_height_m - spec.foot_radius_m
        self._foot_origin = np.column_stack([hips, np.full(n, -drop)])
        self._body_height = spec.body_height_m

    # ------------------------------------------------------------------ control
    @property
    def n_legs(self) -> int:
        """Number of legs."""
        return self.spec.n_legs

    @property
    def time_s(self) -> float:
        """Simulation time, seconds."""
        return float(self.data.time)

    def _joint_targets(self, feet: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        lift = np.array([0.0, 0.0, self.spec.foot_radius_m - self._body_height])
        body_frame = feet + lift
        return np.asarray(body_frame - self._foot_origin, dtype=np.float64)

    def set_foot_targets(
        self,
        feet: npt.NDArray[np.float64],
        velocity: npt.NDArray[np.float64] | None = None,
        acceleration: npt.NDArray[np.float64] | None = None,
        loads: npt.NDArray[np.float64] | None = None,
    ) -> None:
        """Command every foot to ``feet`` (``(n, 3)``, body frame, see the class).

        ``velocity`` (m/s) and ``acceleration`` (m/s^2) of the targets, when given,
        are fed forward: each joint gets the force ``kv v + (armature + foot mass) a``
        besides its servo's ``kp (q* - q) - kv q'``, so a foot follows a moving target
        without lag (a servo alone trails a target moving at ``v`` by ``kv v / kp``).
        ``loads`` (``(n,)``, newtons) push the feet down with their share of the
        weight, so the servos carry it without deflecting.
        """
        n3 = 3 * self.n_legs
        self.data.ctrl[:n3] = self._joint_targets(np.asarray(feet, dtype=np.float64)).reshape(-1)
        ff = np.zeros(n3)
        if velocity is not None:
            ff += self.spec.servo_damping * np.asarray(velocity, dtype=np.float64).reshape(-1)
        if acceleration is not None:
            inertia = self.model.dof_armature[self._leg_dof.reshape(-1)] + self.spec.foot_mass
            ff += inertia * np.asarray(acceleration, dtype=np.float64).reshape(-1)
        if loads is not None:
            ff[2::3] -= np.asarray(loads, dtype=np.float64)
        self.data.ctrl[n3:] = ff

    @property
    def timestep_s(self) -> float:
        """The current simulation time step, seconds."""
        return float(self.model.opt.timestep)

    def set_timestep(self, dt: float) -> None:
        """Use the time step ``dt`` (at most ``spec.timestep_s``), with the leg joints'
        armature scaled by ``(dt / spec.timestep_s)^2``: the servos stay as stable as
        at the nominal step (their period in steps is unchanged) while the legs get
        lighter, so that short swings are followed closely and land softly."""
        if not (math.isfinite(dt) and 0.0 < dt <= self.spec.timestep_s):
            raise GaitError(f"dt = {dt} must be in (0, {self.spec.timestep_s}] seconds")
        scale = (dt / self.spec.timestep_s) ** 2
        self.model.opt.timestep = dt
        self.model.dof_armature[self._leg_dof.reshape(-1)] = self.spec.leg_armature_kg * scale

    def pose(self, feet: npt.NDArray[np.float64]) -> None:
        """Reset to a level, motionless body at ``body_height_m`` above the origin
        with the feet at ``feet`` and the servos holding them there (Def. 3)."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[0:3] = (0.0, 0.0, self._body_height)
        self.data.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        q = self._joint_targets(np.asarray(feet, dtype=np.float64))
        self.data.qpos[self._leg_qpos.reshape(-1)] = q.reshape(-1)
        self.data.qvel[:] = 0.0
        self.data.ctrl[:] = 0.0
        self.data.ctrl[: q.size] = q.reshape(-1)
        mujoco.mj_forward(self.model, self.data)

    def launch(self, body_velocity_x: float, foot_velocity: npt.NDArray[np.float64]) -> None:
        """Give the (level, resting) body the forward velocity ``body_velocity_x`` (m/s,
        along its x axis) and the feet the body-frame velocities ``foot_velocity``
        (``(n, 3)``, m/s), in one instant. A foot on the floor moving back at
        ``body_velocity_x`` stays at rest over the ground, so no contact is disturbed:
        a walk starts at its steady speed, without the push of an acceleration."""
        mat = self.data.xmat[self.torso_id].reshape(3, 3)
        self.data.qvel[0:3] = mat[:, 0] * body_velocity_x
        self.data.qvel[3:6] = 0.0
        fv = np.asarray(foot_velocity, dtype=np.float64).reshape(-1)
        self.data.qvel[self._leg_dof.reshape(-1)] = fv
        mujoco.mj_forward(self.model, self.data)

    def step(self, n_steps: int = 1) -> None:
        """Advance the simulation by ``n_steps`` time steps."""
        mujoco.mj_step(self.model, self.data, nstep=n_steps)

    # ------------------------------------------------------------ named reads
    def body_position(self) -> npt.NDArray[np.float64]:
        """World position of the body origin, metres."""
        return np.array(self.data.xpos[self.torso_id], dtype=np.float64)

    def foot_positions(self) -> npt.NDArray[np.float64]:
        """``(n, 3)`` world positions of the foot centres, metres."""
        return np.array(self.data.geom_xpos[self.foot_geoms], dtype=np.float64)

    def hip_positions(self) -> npt.NDArray[np.float64]:
        """``(n, 3)`` world positions of the hips, metres."""
        return np.array(self.data.site_xpos[self.hip_sites], dtype=np.float64)

    def foot_clearances(self) -> npt.NDArray[np.float64]:
        """``(n,)`` height of each foot's lowest point above the floor, metres
        (negative: penetration)."""
        return self.foot_positions()[:, 2] - self.spec.foot_radius_m

    def feet_on_floor(self) -> tuple[int, ...]:
        """Legs whose feet are within ``CONTACT_GAP_M`` of the floor."""
        clear = self.foot_clearances()
        return tuple(i + 1 for i in range(self.n_legs) if clear[i] <= CONTACT_GAP_M)

    def contact_points(self) -> dict[int, npt.NDArray[np.float64]]:
        """``{leg: (x, y, z)}``: world points where feet push on the floor, metres.

        These are MuJoCo's foot-floor contacts (``data.contact``, which has a contact
        only where the surfaces meet); several contacts of one foot are averaged.
        """
        sums: dict[int, tuple[npt.NDArray[np.float64], int]] = {}
        d = self.data
        floor = self.floor_geom
        for k in range(d.ncon):
            con = d.contact[k]
            g1, g2 = int(con.geom1), int(con.geom2)
            other = g2 if g1 == floor else g1 if g2 == floor else -1
            leg = self._leg_of_geom.get(other)
            if leg is None:
                continue
            pos = np.array(con.pos, dtype=np.float64)
            if leg in sums:
                total, count = sums[leg]
                sums[leg] = (total + pos, count + 1)
            else:
                sums[leg] = (pos, 1)
        return {leg: total / count for leg, (total, count) in sorted(sums.items())}

    def centre_of_pressure(self) -> npt.NDArray[np.float64] | None:
        """``(x, y)``: world centre of pressure of the foot-floor contacts (the point
        about which their normal forces have no moment; on a flat floor the ZMP),
        metres, or None without a loaded contact. In quasi-static motion it is the
        COG's projection; inertial forces move it away."""
        d = self.data
        floor = self.floor_geom
        force = np.zeros(6)
        total = 0.0
        moment = np.zeros(2)
        for k in range(d.ncon):
            con = d.contact[k]
            g1, g2 = int(con.geom1), int(con.geom2)
            other = g2 if g1 == floor else g1 if g2 == floor else -1
            if other not in self._leg_of_geom:
                continue
            mujoco.mj_contactForce(self.model, d, k, force)
            fn = float(force[0])
            if fn > 0.0:
                total += fn
                moment += fn * np.asarray(con.pos[:2], dtype=np.float64)
        return moment / total if total > 0.0 else None

    def body_half_size_m(self) -> tuple[float, float]:
        """Half length and half width of the body box, metres."""
        half_len, half_wid, _ = _body_box(self.spec)
        return half_len, half_wid

    def to_strides(self, point: npt.NDArray[np.float64]) -> tuple[float, float]:
        """World floor point ``(x, y)`` in the frame of Def. 7 (origin at the COG's
        projection, x along the heading), strides."""
        com = self.com_projection()
        c, s = math.cos(self.heading()), math.sin(self.heading())
        dx, dy = float(point[0] - com[0]), float(point[1] - com[1])
        lam = self.spec.stride_m
        return (c * dx + s * dy) / lam, (-s * dx + c * dy) / lam

    def body_touches_floor(self) -> bool:
        """Whether the body box itself touches the floor (the machine has fallen)."""
        d = self.data
        for k in range(d.ncon):
            pair = {int(d.contact[k].geom1), int(d.contact[k].geom2)}
            if pair == {self.floor_geom, self.body_geom}:
                return True
        return False

    def com_position(self) -> npt.NDArray[np.float64]:
        """World position of the whole machine's centre of mass (body and feet)."""
        return np.array(self.data.subtree_com[self.torso_id], dtype=np.float64)

    def com_projection(self) -> npt.NDArray[np.float64]:
        """``(x, y)``: vertical projection of the centre of gravity on the floor, metres."""
        return self.com_position()[:2].copy()

    def tilt(self) -> float:
        """Angle between the body's z axis and the vertical, radians."""
        zz = float(self.data.xmat[self.torso_id][8])
        return math.acos(max(-1.0, min(1.0, zz)))

    def heading(self) -> float:
        """Yaw of the body's x axis projected on the floor, radians (0 = world x)."""
        mat = self.data.xmat[self.torso_id]
        return math.atan2(float(mat[3]), float(mat[0]))

    # ------------------------------------------------------------------ margins
    def support_points(self) -> dict[int, npt.NDArray[np.float64]]:
        """``{leg: (x, y, z)}``: the measured support pattern's vertices, metres: every
        foot within ``CONTACT_GAP_M`` of the floor, at its MuJoCo contact point if it has
        one, else at its lowest point (an unloaded foot of a four-footed stance that
        hovers microns above the floor still supports the machine the moment it rocks)."""
        points = self.contact_points()
        feet = self.foot_positions()
        for leg in self.feet_on_floor():
            if leg not in points:
                p = feet[leg - 1].copy()
                p[2] -= self.spec.foot_radius_m
                points[leg] = p
        return dict(sorted(points.items()))

    def support_points_strides(self) -> dict[int, tuple[float, float]]:
        """``{leg: (x, y)}`` of the measured support pattern (``support_points``),
        strides, in the frame of Def. 7: origin at the COG projection, x along the
        body's heading."""
        com = self.com_projection()
        c, s = math.cos(self.heading()), math.sin(self.heading())
        out: dict[int, tuple[float, float]] = {}
        for leg, p in self.support_points().items():
            dx, dy = p[0] - com[0], p[1] - com[1]
            out[leg] = (
                (c * dx + s * dy) / self.spec.stride_m,
                (-s * dx + c * dy) / self.spec.stride_m,
            )
        return out

    def measured_margins(self) -> tuple[float, float]:
        """``(longitudinal, static)`` margins (Def. 10, Def. 4) of the measured support
        pattern around the measured COG projection, strides."""
        pts = list(self.support_points_strides().values())
        return longitudinal_margin(pts), static_margin(pts)
