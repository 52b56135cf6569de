"""An articulated quadruped walks a gait: Gymnasium's Ant with inverse kinematics.

The ideal machine of Definition 1 has massless legs whose feet go anywhere. A robot
RL researchers know, Gymnasium's ``Ant`` (``gymnasium/envs/mujoco/assets/ant.xml``,
shipped in the gymnasium wheel: no download), has four legs of two revolute joints
each (a hip turning about the vertical, range +-30 degrees, and an ankle, range 30-70
degrees), capsule links with mass, and motors limited to 150 N m (gear 150, control
+-1). ``AntRobot`` loads that model unchanged except for the controller: each joint
is driven by a position servo whose force is clipped to the Ant's own limit, and
the joint targets come from inverse kinematics of the gait's foot targets.

Mapping a gait onto the Ant: its legs stick out diagonally, so each foot strokes
fore and aft around a *nominal* position (hip angle 0, ankle at the stance height
``stance_height_m``): foot ``i`` is at ``nominal_i + lambda (x_i(t) - c_i)`` along
x, ``c_i`` the centre of its stroke (``gamma_i - beta_i / 2``), and lifted by the
swing profile of ``trajectory.foot_motion``. The inverse kinematics solves the x
and z of each foot exactly (two joints, two equations); y follows: with a hip that
only turns, the foot moves on an arc, not a straight line (the sagitta is the
robot's lateral error). The gait the Ant *should* execute is therefore the mapped
gait ``AntRobot.mapped_gait(gait)`` (same duty factors and phases, ``gamma`` and
``delta`` moved to the nominal feet), whose kinematic margins are the reference.

Where the Ant cannot follow the ideal machine:

* reach: the ankle range fixes the stance height to 0.29-0.61 m and each foot's
  radial distance to its hip; the hip range (+-30 degrees) bounds a stroke to about
  +-0.3 m around the nominal foot;
* kinematics: feet sweep arcs about the hips (lateral error of the sagitta); lifting
  a foot (ankle up) also moves it outwards;
* leg mass: the legs weigh as much as the torso, so the centre of mass moves with
  every swing: the measured margin (COM of the whole robot, ``subtree_com``) differs
  from the mapped gait's, which puts the COG at the torso's centre.
"""

from __future__ import annotations

import math
import os
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from creep_env.extras import needs_extra
from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import longitudinal_margin, min_longitudinal_margin
from creep_env.physics.trajectory import foot_motion

with needs_extra("physics", "MuJoCo physics (CreepingGaitMujoco-v0, creep probe / walk / render)"):
    import mujoco

__all__ = [
    "ROBOTS",
    "ROBOT_PERIOD_S",
    "AntRobot",
    "RobotWalkResult",
    "ant_xml_path",
    "walk_robot",
]

ROBOTS = ("ant",)
"""Names accepted by ``walk_robot`` and ``creep walk --robot``."""

ANT_TORQUE_LIMIT_NM = 150.0
NOMINAL_HIP_DEG = 17.5
"""Hip angle of the nominal feet: the legs turned sideways from the Ant's diagonals, as
far as the +-30 degree range leaves room for a stroke of 0.27 m."""
ANT_KP = float(os.environ.get("ANT_KP", "3000"))
ANT_KV = float(os.environ.get("ANT_KV", "60"))
"""The Ant's actuator limit: gear 150 times control range 1."""

# our legs (1 left front, 2 right front, 3 left hind, 4 right hind; x forward) on the
# Ant's joints: its legs point to (+x, +y), (-x, +y), (-x, -y), (+x, -y)
_ANT_LEGS = {1: ("hip_1", "ankle_1", "left_ankle_geom"),
             2: ("hip_4", "ankle_4", "fourth_ankle_geom"),
             3: ("hip_2", "ankle_2", "right_ankle_geom"),
             4: ("hip_3", "ankle_3", "third_ankle_geom")}  # fmt: skip
_FOOT_RADIUS_M = 0.08
ANT_CONTACT_GAP_M = 0.002
"""A foot supports the Ant when its tip is within this distance of its resting height."""
TILT_LIMIT_RAD = 0.05
"""The Ant has tipped when its torso tilts by more than this (as the ideal machine,
``probe.TILT_LIMIT_RAD``), or anything but a foot touches the floor. A tipping Ant
falls onto its lifted foot, 5 cm up, some 0.06 rad."""
ROBOT_PERIOD_S = 8.0
"""Default cycle of a robot walk: at 4 s the swing of a heavy leg rocks the Ant off a
supporting foot for a moment (measured margin -0.22 for the crawl), at 8 s it does not."""

FrameCallback = Callable[["AntRobot", float], None]


def ant_xml_path() -> str:
    """Path of ``ant.xml`` in the installed gymnasium package."""
    import gymnasium

    path = os.path.join(os.path.dirname(gymnasium.__file__), "envs", "mujoco", "assets", "ant.xml")
    if not os.path.exists(path):
        raise GaitError(f"gymnasium's ant.xml is not installed at {path}")
    return path


def _ant_mjcf(timestep_s: float) -> str:
    root = ET.parse(ant_xml_path()).getroot()
    option = root.find("option")
    assert option is not None
    option.set("timestep", f"{timestep_s:g}")
    option.set("integrator", "implicitfast")
    actuator = root.find("actuator")
    assert actuator is not None
    joints = [m.get("joint") for m in actuator]
    for m in list(actuator):
        actuator.remove(m)
    for joint in joints:  # position servos with the Ant's torque limit
        ET.SubElement(
            actuator, "position", joint=str(joint), kp=f"{ANT_KP:g}", kv=f"{ANT_KV:g}",
            forcelimited="true", forcerange=f"{-ANT_TORQUE_LIMIT_NM:g} {ANT_TORQUE_LIMIT_NM:g}",
        )  # fmt: skip
    for body in root.iter("body"):  # a site at each foot tip
        for geom in body.findall("geom"):
            name = geom.get("name", "")
            if name.endswith("ankle_geom"):
                end = geom.get("fromto", "").split()[3:]
                ET.SubElement(body, "site", name=f"tip_{name}", pos=" ".join(end), size="0.02")
    return ET.tostring(root, encoding="unicode")


@dataclass(frozen=True, slots=True)
class RobotWalkResult:
    """Outcome of a robot's walk (margins in strides of ``stride_m``)."""

    robot: str
    cycles: float
    period_s: float
    stride_m: float
    distance_strides: float
    tipped: bool
    tip_time: float | None
    min_margin_longitudinal: float
    """Minimum measured longitudinal margin (COM of the whole robot, foot contacts)."""
    kinematic_margin_longitudinal: float
    """Minimum longitudinal margin of the mapped gait (the ideal machine's)."""
    max_tilt_rad: float
    peak_torque_nm: dict[str, float] = field(default_factory=dict)
    """Largest absolute actuator torque per joint, N m (limit 150)."""
    max_foot_error_m: float = 0.0
    """Largest distance between a foot and its target (x and z), metres."""
    max_lateral_error_m: float = 0.0
    """Largest lateral distance of a stance foot from its nominal line (the arc)."""
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0

    @property
    def stable(self) -> bool:
        """Did not tip, and the measured margin never went below zero."""
        return not self.tipped and self.min_margin_longitudinal > 0.0

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dict (infinite margins as strings)."""

        def num(x: float) -> float | str:
            return ("inf" if x > 0 else "-inf") if math.isinf(x) else x

        return {
            "robot": self.robot,
            "cycles": self.cycles,
            "period_s": self.period_s,
            "stride_m": self.stride_m,
            "distance_strides": self.distance_strides,
            "tipped": self.tipped,
            "stable": self.stable,
            "tip_time": self.tip_time,
            "min_margin_longitudinal": num(self.min_margin_longitudinal),
            "kinematic_margin_longitudinal": num(self.kinematic_margin_longitudinal),
            "max_tilt_rad": self.max_tilt_rad,
            "peak_torque_nm": self.peak_torque_nm,
            "max_foot_error_m": self.max_foot_error_m,
            "max_lateral_error_m": self.max_lateral_error_m,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
        }


class AntRobot:
    """Gymnasium's Ant with position servos and foot inverse kinematics."""

    def __init__(
        self, stride_m: float = 0.3, stance_height_m: float = 0.5, timestep_s: float = 0.002
    ) -> None:
        self.stride_m = stride_m
        self.model = mujoco.MjModel.from_xml_string(_ant_mjcf(timestep_s))
        self.data = mujoco.MjData(self.model)
        self._kin = mujoco.MjData(self.model)  # for inverse kinematics, torso at the origin
        m = self.model
        self.torso_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "torso")
        self.floor_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        self.joints: dict[int, tuple[int, int]] = {}
        self.qadr: dict[int, tuple[int, int]] = {}
        self._dof: dict[int, tuple[int, int]] = {}
        self.ranges: dict[int, npt.NDArray[np.float64]] = {}
        self.foot_geom: dict[int, int] = {}
        self.tip_site: dict[int, int] = {}
        self.act: dict[int, tuple[int, int]] = {}
        for leg, (hip, ankle, geom) in _ANT_LEGS.items():
            jh = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, hip)
            ja = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, ankle)
            self.joints[leg] = (jh, ja)
            self.qadr[leg] = (int(m.jnt_qposadr[jh]), int(m.jnt_qposadr[ja]))
            self._dof[leg] = (int(m.jnt_dofadr[jh]), int(m.jnt_dofadr[ja]))
            self.ranges[leg] = np.array([m.jnt_range[jh], m.jnt_range[ja]])
            self.foot_geom[leg] = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, geom)
            self.tip_site[leg] = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"tip_{geom}")
            acts = [a for a in range(m.nu) if int(m.actuator_trnid[a, 0]) in (jh, ja)]
            by_joint = {int(m.actuator_trnid[a, 0]): a for a in acts}
            self.act[leg] = (by_joint[jh], by_joint[ja])
        self._leg_of_geom = {g: leg for leg, g in self.foot_geom.items()}
        foot = self.foot_geom[1]
        self._margin = float(m.geom_margin[foot] + m.geom_margin[self.floor_geom])
        self.stance_height_m = stance_height_m
        # nominal feet: the hip turned by NOMINAL_HIP_DEG towards the side (so the
        # strokes run more nearly fore and aft), the ankle that puts the foot on the floor
        self.nominal: dict[int, npt.NDArray[np.float64]] = {}
        self._q: dict[int, npt.NDArray[np.float64]] = {}
        for leg in _ANT_LEGS:
            lo, hi = self.ranges[leg][1]
            side = 1.0 if leg % 2 else -1.0
            options = []
            for turn in (math.radians(NOMINAL_HIP_DEG), -math.radians(NOMINAL_HIP_DEG)):
                ankles = np.linspace(lo, hi, 401)
                heights = [self._foot(leg, np.array([turn, a]))[2] for a in ankles]
                best = float(ankles[int(np.argmin(np.abs(np.array(heights) + self._drop())))])
                q = np.array([turn, best])
                options.append((side * float(self._foot(leg, q)[1]), q))
            q = max(options, key=lambda o: o[0])[1]
            self._q[leg] = q
            self.nominal[leg] = self._foot(leg, q)

    def _drop(self) -> float:
        """Foot tip site below the torso centre when the foot rests on the floor."""
        return self.stance_height_m - _FOOT_RADIUS_M - self._margin

    def _foot(self, leg: int, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Foot tip in the torso frame (torso at the origin, level) for joint angles ``q``."""
        d = self._kin
        d.qpos[:] = 0.0
        d.qpos[3] = 1.0
        ah, aa = self.qadr[leg]
        d.qpos[ah], d.qpos[aa] = q
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)
        return np.array(d.site_xpos[self.tip_site[leg]], dtype=np.float64)

    def ik(self, leg: int, target: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Joint angles (hip, ankle) putting the foot tip's x and z at ``target``
        (torso frame), within the joint ranges (Gauss-Newton, warm-started)."""
        q = self._q[leg].copy()
        lo, hi = self.ranges[leg][:, 0], self.ranges[leg][:, 1]
        for _ in range(8):
            p = self._foot(leg, q)
            err = np.array([target[0] - p[0], target[2] - p[2]])
            if float(np.abs(err).max()) < 1e-6:
                break
            jacp = np.zeros((3, self.model.nv))
            mujoco.mj_jacSite(self.model, self._kin, jacp, None, self.tip_site[leg])
            dh, da = self._dof[leg]
            jac = jacp[[0, 2]][:, [dh, da]]
            step = np.linalg.lstsq(jac, err, rcond=None)[0]
            q = np.clip(q + step, lo, hi)
        self._q[leg] = q
        return q

    def mapped_gait(self, gait: GaitFormula) -> GaitFormula:
        """The gait the Ant executes, as a gait formula of the ideal machine: duty
        factors and phases of ``gait``, strokes centred on the nominal feet."""
        lam = self.stride_m
        gamma = []
        delta = []
        for i in range(4):
            c = gait.gamma[i] - 0.5 * gait.beta[i]
            gamma.append(self.nominal[i + 1][0] / lam + gait.gamma[i] - c)
            delta.append(self.nominal[i + 1][1] / lam)
        return GaitFormula(list(gait.beta), gamma, delta, list(gait.phi))

    def targets(
        self, gait: GaitFormula, t: float, period_s: float, lift_m: float
    ) -> dict[int, npt.NDArray[np.float64]]:
        """Foot tip targets in the torso frame at gait time ``t``."""
        pos = foot_motion(gait, t, self.stride_m, lift_m, period_s)[0]
        out = {}
        for i in range(4):
            c = (gait.gamma[i] - 0.5 * gait.beta[i]) * self.stride_m
            target = self.nominal[i + 1].copy()
            target[0] += pos[i, 0] - c
            target[2] += pos[i, 2]
            out[i + 1] = target
        return out

    def command(self, targets: dict[int, npt.NDArray[np.float64]]) -> None:
        """Set the servos to the inverse kinematics of ``targets``."""
        for leg, target in targets.items():
            q = self.ik(leg, target)
            ah, aa = self.act[leg]
            self.data.ctrl[ah], self.data.ctrl[aa] = q

    def pose(self, targets: dict[int, npt.NDArray[np.float64]]) -> None:
        """Reset: torso level at the stance height, joints at the IK of ``targets``."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[0:3] = (0.0, 0.0, self.stance_height_m + 0.002)
        self.data.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        for leg, target in targets.items():
            q = self.ik(leg, target)
            ah, aa = self.qadr[leg]
            self.data.qpos[ah], self.data.qpos[aa] = q
        self.command(targets)
        mujoco.mj_forward(self.model, self.data)

    # reads
    def tilt(self) -> float:
        zz = float(self.data.xmat[self.torso_id][8])
        return math.acos(max(-1.0, min(1.0, zz)))

    def heading(self) -> float:
        mat = self.data.xmat[self.torso_id]
        return math.atan2(float(mat[3]), float(mat[0]))

    def support(self) -> tuple[dict[int, npt.NDArray[np.float64]], bool]:
        """``({leg: point}, other)``: the feet on the floor, at the lowest point of their
        tips (within ``ANT_CONTACT_GAP_M`` of where the Ant's contacts act: its geoms
        have 1 cm contact margins, so a resting foot floats 2 cm above the floor's
        surface and MuJoCo's contact list flickers there), and whether anything but a
        foot touches the floor."""
        d = self.data
        rest = _FOOT_RADIUS_M + self._margin
        points = {}
        for leg, site in self.tip_site.items():
            p = np.array(d.site_xpos[site], dtype=np.float64)
            if p[2] - rest <= ANT_CONTACT_GAP_M:
                points[leg] = p
        other = False
        for k in range(d.ncon):
            con = d.contact[k]
            g1, g2 = int(con.geom1), int(con.geom2)
            if self.floor_geom not in (g1, g2):
                continue
            g = g2 if g1 == self.floor_geom else g1
            if g not in self._leg_of_geom and float(con.dist) < float(con.includemargin):
                other = True
        return points, other

    def measured_margin(self) -> float:
        """Longitudinal margin of the loaded foot contacts around the whole robot's
        centre of mass, strides (frame of Def. 7)."""
        points, _ = self.support()
        com = self.data.subtree_com[self.torso_id]
        c, s = math.cos(self.heading()), math.sin(self.heading())
        lam = self.stride_m
        pts = []
        for p in points.values():
            dx, dy = p[0] - com[0], p[1] - com[1]
            pts.append(((c * dx + s * dy) / lam, (-s * dx + c * dy) / lam))
        return longitudinal_margin(pts)


def walk_robot(
    gait: GaitFormula,
    robot: str = "ant",
    cycles: float = 2.0,
    *,
    period_s: float = ROBOT_PERIOD_S,
    stride_m: float = 0.3,
    lift_m: float = 0.05,
    on_frame: FrameCallback | None = None,
    frame_s: float = 1.0 / 30.0,
) -> RobotWalkResult:
    """Walk ``gait`` (4 legs) with an articulated robot (``ROBOTS``); see the module."""
    _check_walk_args(gait, robot, cycles, period_s, stride_m)
    wall0 = time.perf_counter()
    ant = AntRobot(stride_m=stride_m)
    m, d = ant.model, ant.data
    dt = float(m.opt.timestep)
    from creep_env.physics.walk import start_time

    t0 = start_time(gait)
    ant.pose(ant.targets(gait, t0, period_s, lift_m))
    frame_every = max(1, round(frame_s / dt))
    for k in range(round(1.0 / dt)):  # settle one second
        mujoco.mj_step(m, d)
        if on_frame is not None and k % frame_every == 0:
            on_frame(ant, t0)
    start = np.array(d.xpos[ant.torso_id])
    w = _drive_robot(
        ant, gait, t0, round(cycles * period_s / dt), period_s, lift_m, on_frame, frame_every
    )
    end = np.array(d.xpos[ant.torso_id])
    c, s = math.cos(ant.heading()), math.sin(ant.heading())
    dist = c * (end[0] - start[0]) + s * (end[1] - start[1])
    names = [
        mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, int(m.actuator_trnid[a, 0]))
        for a in range(m.nu)
    ]
    return RobotWalkResult(
        robot=robot,
        cycles=w.t - t0,
        period_s=period_s,
        stride_m=stride_m,
        distance_strides=float(dist / stride_m),
        tipped=w.tip_t is not None,
        tip_time=w.tip_t,
        min_margin_longitudinal=float(w.min_lon),
        kinematic_margin_longitudinal=min_longitudinal_margin(ant.mapped_gait(gait)),
        max_tilt_rad=w.max_tilt,
        peak_torque_nm={str(n): float(v) for n, v in zip(names, w.peak, strict=True)},
        max_foot_error_m=w.max_err,
        max_lateral_error_m=w.max_lat,
        sim_time_s=float(d.time),
        wall_time_s=time.perf_counter() - wall0,
    )


def _check_walk_args(
    gait: GaitFormula, robot: str, cycles: float, period_s: float, stride_m: float
) -> None:
    """Reject an unknown robot, a gait without 4 legs and non-positive durations or strides
    with a one-line ``GaitError``."""
    if robot not in ROBOTS:
        raise GaitError(f"unknown robot {robot!r}; choose one of {', '.join(ROBOTS)}")
    if gait.n_legs != 4:
        raise GaitError(f"the {robot} has 4 legs, the gait {gait.n_legs}")
    for name, value in (("cycles", cycles), ("period_s", period_s), ("stride_m", stride_m)):
        if not (math.isfinite(value) and value > 0.0):
            raise GaitError(f"{name} = {value} must be a positive number")


@dataclass
class _RobotWatch:
    """Running extremes of a robot walk (``walk_robot``'s result fields), updated as it goes."""

    t: float
    """Gait time reached, cycles."""
    peak: npt.NDArray[np.float64]
    """Largest absolute force of each actuator so far."""
    min_lon: float = math.inf
    max_tilt: float = 0.0
    max_err: float = 0.0
    max_lat: float = 0.0
    tip_t: float | None = None


def _drive_robot(
    ant: AntRobot,
    gait: GaitFormula,
    t0: float,
    n_steps: int,
    period_s: float,
    lift_m: float,
    on_frame: FrameCallback | None,
    frame_every: int,
) -> _RobotWatch:
    """Command the gait's foot targets for ``n_steps`` MuJoCo steps from gait time ``t0``,
    recording the actuators' peak forces every step and the rest every few (``_sample``);
    stop early if the robot tips."""
    m, d = ant.model, ant.data
    dt = float(m.opt.timestep)
    events = [e.time for e in gait.events()]
    sample_every = max(1, round(0.002 * period_s / dt))
    w = _RobotWatch(t=t0, peak=np.zeros(m.nu))
    k = 0
    while k < n_steps:
        k += 1
        t = t0 + k * dt / period_s
        w.t = t
        targets = ant.targets(gait, t, period_s, lift_m)
        ant.command(targets)
        mujoco.mj_step(m, d)
        w.peak = np.maximum(w.peak, np.abs(d.actuator_force))
        if on_frame is not None and k % frame_every == 0:
            on_frame(ant, t)
        if k % sample_every:
            continue
        if _sample(ant, gait, t, t0, targets, events, w):
            break
    return w


def _sample(
    ant: AntRobot,
    gait: GaitFormula,
    t: float,
    t0: float,
    targets: dict[int, npt.NDArray[np.float64]],
    events: list[float],
    w: _RobotWatch,
) -> bool:
    """Update ``w`` with the tilt, the foot errors and (away from support events, where the
    contact set changes) the measured margin at gait time ``t``; True if the robot tipped."""
    d = ant.data
    guard = 0.01
    tilt = ant.tilt()
    w.max_tilt = max(w.max_tilt, tilt)
    for leg, target in targets.items():
        p = ant._foot(leg, np.array([d.qpos[ant.qadr[leg][0]], d.qpos[ant.qadr[leg][1]]]))
        w.max_err = max(w.max_err, math.hypot(p[0] - target[0], p[2] - target[2]))
        if gait.in_stance(leg, t):
            w.max_lat = max(w.max_lat, abs(p[1] - ant.nominal[leg][1]))
    _, other = ant.support()
    if tilt > TILT_LIMIT_RAD or other:
        w.tip_t = t
        return True
    phase = t % 1.0
    near = min(min(abs(phase - e), 1.0 - abs(phase - e)) for e in events)
    if near >= guard and t - t0 >= guard:
        w.min_lon = min(w.min_lon, ant.measured_margin())
    return False


def record_robot_walk(
    gait: GaitFormula,
    path: str,
    robot: str = "ant",
    cycles: float = 1.0,
    *,
    period_s: float = ROBOT_PERIOD_S,
    fps: float = 25.0,
    speed: float = 4.0,
    width: int = 480,
    height: int = 360,
) -> tuple[RobotWalkResult, str, int]:
    """Walk ``gait`` with the robot and write a video (.mp4 / .gif): the leg numbers at
    the feet, the gait, the time in the cycle and the measured margin on screen."""
    from creep_env.physics.render import RenderError, draw_labels, write_video

    frames: list[npt.NDArray[np.uint8]] = []
    state: dict[str, object] = {}
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.distance, camera.azimuth, camera.elevation = 3.2, 135.0, -25.0

    def grab(ant: AntRobot, t: float) -> None:
        if "renderer" not in state:
            try:
                state["renderer"] = mujoco.Renderer(ant.model, height=height, width=width)
            except Exception as exc:  # the backends raise several types
                raise RenderError(f"cannot create an OpenGL context: {exc}") from exc
        renderer = state["renderer"]
        assert isinstance(renderer, mujoco.Renderer)
        body = ant.data.xpos[ant.torso_id]
        camera.lookat[:] = (body[0], body[1], 0.3)
        renderer.update_scene(ant.data, camera)
        frame = np.asarray(renderer.render(), dtype=np.uint8)
        from creep_env.physics.render import project_points

        tips = np.array([ant.data.site_xpos[ant.tip_site[leg]] for leg in range(1, 5)])
        lon = ant.measured_margin()
        margin = f"{lon:+.3f}" if math.isfinite(lon) else "-inf"
        caption = [
            f"Gymnasium Ant, sequence {gait.sequence}, beta = {gait.beta[0]:g}",
            f"t = {t % 1.0:.3f} cycle  ({period_s:g} s/cycle)",
            f"margin {margin} strides (measured, {ant.stride_m:g} m)",
        ]
        frames.append(draw_labels(frame, project_points(renderer, tips), caption))

    try:
        result = walk_robot(
            gait, robot, cycles, period_s=period_s, on_frame=grab, frame_s=speed / fps
        )
    finally:
        renderer = state.get("renderer")
        if isinstance(renderer, mujoco.Renderer):
            renderer.close()
    out = write_video(frames, path, fps)
    return result, str(out), len(frames)
