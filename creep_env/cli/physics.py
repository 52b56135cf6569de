"""``creep probe``, ``creep walk``, ``creep render``: the MuJoCo experiments.

MuJoCo is imported inside the handlers, so ``creep --help`` works without it.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from creep_env.cli.core import json_number, read_gait
from creep_env.gait import GaitError, GaitFormula

__all__ = ["LIMITS", "MAX_SIM_STEPS", "MAX_VIDEO_BYTES", "MAX_VIDEO_FRAMES", "register"]

LIMITS: dict[str, tuple[float, float]] = {
    "--cycles": (0.01, 1000.0),
    "--period": (0.1, 3600.0),
    "--stride": (0.01, 10.0),
    "--fps": (1.0, 120.0),
    "--speed": (0.01, 100.0),
    "--width": (16, 1280),
    "--height": (16, 960),
    "--t": (0.0, 1.0),
}
"""The range of every numeric flag of ``probe``, ``walk`` and ``render`` (inclusive),
checked before any work; ``--hold`` is (0, 60] s (``probe``). The frame is at most
MuJoCo's offscreen buffer of the models (1280 x 960)."""

MAX_SIM_STEPS = 1_000_000
"""Most MuJoCo steps one ``walk`` or ``render`` may take (~1 min on one core): the step
is the smaller of 2 ms and a fiftieth of the shortest swing, (1 - beta) x period / 50,
so a duty factor near 1 takes many steps per cycle."""

MAX_VIDEO_FRAMES = 3000
"""Most frames one video may hold (2 min at 25 fps)."""

MAX_VIDEO_BYTES = 2_000_000_000
"""Most bytes of frames held in memory before the video is encoded."""


def _ranged(name: str, value: float) -> float:
    """``value`` if it lies in ``LIMITS[name]``; else one line naming the range."""
    lo, hi = LIMITS[name]
    if not (math.isfinite(value) and lo <= value <= hi):
        raise GaitError(f"{name} {value:g} is outside [{lo:g}, {hi:g}]")
    return value


def _sim_steps(gait: GaitFormula, cycles: float, period_s: float, timestep_s: float) -> int:
    """MuJoCo steps of a walk (``creep_env.physics.walk``'s time step rule)."""
    from creep_env.physics.walk import SETTLE_S, SWING_STEPS

    swings = [(1.0 - b) * period_s for b in gait.beta if b < 1.0]
    dt = min([timestep_s, *(sw / SWING_STEPS for sw in swings)])
    return math.ceil((cycles * period_s + SETTLE_S) / dt)


def _check_budget(args: argparse.Namespace, gait: GaitFormula, cycles: float, period: float,
                  video: str | None, timestep_s: float = 0.002) -> None:  # fmt: skip
    """Refuse, before any work, a walk or video beyond ``MAX_SIM_STEPS``,
    ``MAX_VIDEO_FRAMES`` or ``MAX_VIDEO_BYTES``, saying what to change."""
    steps = _sim_steps(gait, cycles, period, timestep_s)
    if steps > MAX_SIM_STEPS:
        raise GaitError(
            f"{cycles:g} cycles of {period:g} s at duty factor {max(gait.beta):.12g} take "
            f"{steps:,} simulation steps, more than {MAX_SIM_STEPS:,} (MAX_SIM_STEPS): give "
            "fewer --cycles, a shorter --period or a duty factor further from 1"
        )
    if video is None:
        return
    fps = _ranged("--fps", args.fps)
    speed = _ranged("--speed", args.speed)
    width = int(_ranged("--width", args.width))
    height = int(_ranged("--height", args.height))
    frames = math.ceil(cycles * period / speed * fps)
    if frames > MAX_VIDEO_FRAMES or frames * width * height * 3 > MAX_VIDEO_BYTES:
        raise GaitError(
            f"the video would hold {frames:,} frames of {width} x {height}, more than "
            f"{MAX_VIDEO_FRAMES:,} frames or {MAX_VIDEO_BYTES / 1e9:g} GB: give fewer "
            "--cycles, a lower --fps or a higher --speed"
        )
    from creep_env.physics.render import check_video_path

    check_video_path(video)


def _spec(args: argparse.Namespace, gait: GaitFormula) -> Any:
    from creep_env.geometry import LegGeometry
    from creep_env.physics.model import MachineSpec

    if args.geometry is None:
        if gait.n_legs < 4 or gait.n_legs % 2:
            raise GaitError(
                f"the default machine needs an even number of legs >= 4, the gait has "
                f"{gait.n_legs}; pass --geometry FILE"
            )
        geometry = LegGeometry.default(gait.n_legs)
    else:
        from creep_env.cli.core import read_geometry

        geometry = read_geometry(args.geometry)  # guarded: size, UTF-8, depth, types
        if geometry.n_legs != gait.n_legs:
            raise GaitError(f"the geometry has {geometry.n_legs} legs, the gait {gait.n_legs}")
    stride = 0.4 if args.stride is None else _ranged("--stride", args.stride)
    return MachineSpec(geometry, stride_m=stride)


def _positive(name: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0.0):
        raise GaitError(f"{name} = {value} must be a positive number")
    return value


def _cmd_probe(args: argparse.Namespace) -> int:
    from creep_env.physics.probe import LOAD_S, probe

    gait = read_gait(args.file)
    _ranged("--t", args.t)  # one cycle; t = 1 is t = 0 of the next
    hold = None if args.hold is None else _positive("--hold", args.hold)
    res = probe(gait, args.t, _spec(args, gait), hold_s=hold)
    if args.json:
        print(json.dumps(res.to_dict(), indent=2, allow_nan=False))
        return 0
    verdict = "stable" if res.stable else "NOT stable"
    print(
        f"t = {res.t:.6f}: {verdict} (Definition 3: loaded over {LOAD_S:g} s, then "
        f"{res.hold_s:g} s of gravity)"
    )
    if res.tip_time_s is not None:
        print(f"  tipped at                     {res.tip_time_s:.3f} s")
    print(f"  legs on the ground (formula)  {list(res.stance_legs)}")
    print(f"  feet touching (MuJoCo)        {list(res.contact_legs)}")
    if res.lost_legs:
        print(f"  lost contact                  {list(res.lost_legs)}")
    print(f"  tilt (max)                    {res.tilt_rad:.5f} rad ({res.max_tilt_rad:.5f})")
    print(
        f"  static margin                 {res.margin_static:+.5f} measured, "
        f"{res.kinematic_static:+.5f} formula (strides)"
    )
    print(
        f"  longitudinal margin           {res.margin_longitudinal:+.5f} measured, "
        f"{res.kinematic_longitudinal:+.5f} formula (strides)"
    )
    return 0


def _print_walk(res: Any, video: str | None) -> None:
    if res.tipped:
        state = "TIPPED: unstable"
    elif res.stable:
        state = "statically stable throughout (walked without tipping)"
    else:
        state = (
            "NOT statically stable: the measured margin went negative (the COG left the "
            "support pattern), although the body did not tip over"
        )
    print(f"{res.cycles:g} cycles of {res.period_s:g} s: {state}")
    if res.tipped:
        print(f"  tipped at t                   {res.tip_time:.4f} cycles")
    dist = f"{res.distance_strides:.4f} strides ({res.distance_m:.4f} m)"
    print(f"  distance                      {dist}")
    print(f"  max tilt                      {res.max_tilt_rad:.5f} rad")
    print(f"  min longitudinal margin       {res.min_margin_longitudinal:+.5f} strides (measured)")
    print(f"  min static margin             {res.min_margin_static:+.5f} strides (measured)")
    print(f"  real-time factor              {res.real_time_factor:.1f}")
    if video:
        print(f"  video                         {video}")


def _walk_dict(res: Any, video: str | None) -> dict[str, Any]:
    out: dict[str, Any] = res.to_dict()
    for key in ("min_margin_longitudinal", "min_margin_static"):
        out[key] = json_number(res.__getattribute__(key))
    out["video"] = video
    return out


def _run_walk(args: argparse.Namespace, video: str | None) -> int:
    gait = read_gait(args.file)
    spec = _spec(args, gait)
    cycles = _ranged("--cycles", args.cycles)
    period = _ranged("--period", 4.0 if args.period is None else args.period)
    _check_budget(args, gait, cycles, period, video, spec.timestep_s)
    if video is None:
        from creep_env.physics.walk import walk

        res = walk(gait, cycles, spec, period_s=period)
        written = None
    else:
        from creep_env.physics.render import record_walk

        res, path, _ = record_walk(
            gait, video, cycles, spec, period_s=period, fps=args.fps, speed=args.speed,
            width=args.width, height=args.height,
        )  # fmt: skip
        written = str(path)
    if args.json:
        print(json.dumps(_walk_dict(res, written), indent=2, allow_nan=False))
    else:
        _print_walk(res, written)
    return 0


def _cmd_walk(args: argparse.Namespace) -> int:
    if args.robot is not None:
        return _run_robot(args)
    return _run_walk(args, args.video)


def _run_robot(args: argparse.Namespace) -> int:
    from creep_env.physics.robots import ROBOT_PERIOD_S, record_robot_walk, walk_robot

    gait = read_gait(args.file)
    if args.geometry is not None:
        raise GaitError("--geometry is for the ideal machine; --robot ant has its own legs")
    cycles = _ranged("--cycles", args.cycles)
    period = ROBOT_PERIOD_S if args.period is None else _ranged("--period", args.period)
    stride = _ranged("--stride", 0.3 if args.stride is None else args.stride)
    _check_budget(args, gait, cycles, period, args.video)
    if args.video is None:
        res = walk_robot(gait, args.robot, cycles, period_s=period, stride_m=stride)
        written = None
    else:
        res, written, _ = record_robot_walk(
            gait, args.video, args.robot, cycles, period_s=period, fps=args.fps,
            speed=args.speed, width=args.width, height=args.height,
        )  # fmt: skip
    if args.json:
        out = res.to_dict()
        out["video"] = written
        print(json.dumps(out, indent=2))
        return 0
    if res.tipped:
        state = "TIPPED: unstable"
    elif res.stable:
        state = "statically stable throughout (walked without tipping)"
    else:
        state = "NOT statically stable: the measured margin went negative, no tip"
    print(f"{args.robot}: {res.cycles:g} cycles of {res.period_s:g} s: {state}")
    if res.tipped:
        print(f"  tipped at t                   {res.tip_time:.4f} cycles")
    print(f"  distance                      {res.distance_strides:.4f} strides of {stride:g} m")
    print(f"  max tilt                      {res.max_tilt_rad:.5f} rad")
    print(f"  min longitudinal margin       {res.min_margin_longitudinal:+.5f} strides (measured)")
    print(
        f"  kinematic margin              {res.kinematic_margin_longitudinal:+.5f} strides "
        "(the gait mapped onto the robot's feet)"
    )
    print(f"  max foot error                {res.max_foot_error_m:.4f} m (x, z)")
    print(f"  max lateral error (stance)    {res.max_lateral_error_m:.4f} m (hip arcs)")
    torques = ", ".join(f"{k} {v:.1f}" for k, v in sorted(res.peak_torque_nm.items()))
    print(f"  peak joint torques (N m)      {torques} (limit 150)")
    if written:
        print(f"  video                         {written}")
    return 0


def _cmd_render(args: argparse.Namespace) -> int:
    return _run_walk(args, args.out)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="GAIT.json", help="gait formula JSON, or - for stdin")
    p.add_argument(
        "--stride",
        type=float,
        default=None,
        metavar="M",
        help="stride length, metres, 0.01-10 (0.4; with --robot 0.3)",
    )
    p.add_argument(
        "--geometry",
        metavar="FILE",
        help="LegGeometry JSON: hips and workspaces in strides (default: LegGeometry.default)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")


def _video_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--fps", type=float, default=25.0, help="video frame rate, 1-120 (25)")
    p.add_argument(
        "--speed", type=float, default=2.0, help="simulated seconds per video second, 0.01-100 (2)"
    )
    p.add_argument("--width", type=int, default=640, help="frame width, pixels, 16-1280 (640)")
    p.add_argument("--height", type=int, default=480, help="frame height, pixels, 16-960 (480)")


def register(sub: Any) -> None:
    """Add ``probe``, ``walk`` and ``render`` to the ``creep`` parser."""
    p = sub.add_parser(
        "probe",
        help="Definition 3 in MuJoCo: is the machine stable at time t?",
        description="Pose the ideal machine at time T of the gait (supporting feet on the "
        "floor, swing feet lifted), hold the legs, let the feet take the weight smoothly "
        "and let gravity act; "
        "report the verdict, the tilt and the margins measured from MuJoCo's contacts and "
        "centre of mass (strides).",
    )
    _common(p)
    p.add_argument("--t", type=float, required=True, metavar="T", help="time in cycles, 0-1")
    p.add_argument(
        "--hold",
        type=float,
        default=None,
        metavar="S",
        help="seconds of gravity after loading (default: long enough to tip at the "
        "kinematic margin, 0.5-5 s)",
    )
    p.set_defaults(handler=_cmd_probe)

    w = sub.add_parser(
        "walk",
        help="walk a gait in MuJoCo: distance, tilt, measured margins, tipping",
        description="Execute the gait quasi-statically with the free body carried by its "
        "feet; report distance, maximum tilt, minimum measured margins and whether it tipped.",
    )
    _common(w)
    w.add_argument("--cycles", type=float, default=3.0, help="gait cycles, 0.01-1000 (3)")
    w.add_argument(
        "--period", type=float, default=None, help="seconds per cycle, 0.1-3600 (4; with --robot 8)"
    )
    w.add_argument("--video", metavar="FILE", help="also write a video (.mp4 or .gif)")
    w.add_argument(
        "--robot",
        choices=["ant"],
        default=None,
        help="walk with an articulated robot instead of the ideal machine: Gymnasium's Ant "
        "(revolute joints and limits, feet by inverse kinematics; docs/physics.md)",
    )
    _video_options(w)
    w.set_defaults(handler=_cmd_walk)

    r = sub.add_parser(
        "render",
        help="video of the machine walking a gait (.mp4 or .gif)",
        description="Walk the gait and write a video, with the measured support pattern "
        "(green: COG inside, red: outside) and the COG projection (yellow) on the floor.",
    )
    _common(r)
    r.add_argument("--out", required=True, metavar="FILE", help="output .mp4 or .gif")
    r.add_argument("--cycles", type=float, default=2.0, help="gait cycles, 0.01-1000 (2)")
    r.add_argument("--period", type=float, default=4.0, help="seconds per cycle, 0.1-3600 (4)")
    _video_options(r)
    r.set_defaults(handler=_cmd_render)
