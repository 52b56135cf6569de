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

__all__ = ["register"]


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
        try:
            with open(args.geometry, encoding="utf-8") as fh:
                geometry = LegGeometry.from_dict(json.load(fh))
        except OSError as exc:
            raise GaitError(f"cannot read {args.geometry}: {exc.strerror}") from None
        except (json.JSONDecodeError, KeyError, TypeError) as exc:
            raise GaitError(f"{args.geometry}: not a LegGeometry JSON ({exc})") from None
        if geometry.n_legs != gait.n_legs:
            raise GaitError(f"the geometry has {geometry.n_legs} legs, the gait {gait.n_legs}")
    return MachineSpec(geometry, stride_m=0.4 if args.stride is None else args.stride)


def _positive(name: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0.0):
        raise GaitError(f"{name} = {value} must be a positive number")
    return value


def _cmd_probe(args: argparse.Namespace) -> int:
    from creep_env.physics.probe import LOAD_S, probe

    gait = read_gait(args.file)
    if not math.isfinite(args.t):
        raise GaitError(f"--t {args.t} is not finite")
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
    cycles = _positive("--cycles", args.cycles)
    period = _positive("--period", 4.0 if args.period is None else args.period)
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
    cycles = _positive("--cycles", args.cycles)
    period = ROBOT_PERIOD_S if args.period is None else _positive("--period", args.period)
    stride = _positive("--stride", 0.3 if args.stride is None else args.stride)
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
        help="stride length, metres (0.4; with --robot 0.3)",
    )
    p.add_argument(
        "--geometry",
        metavar="FILE",
        help="LegGeometry JSON: hips and workspaces in strides (default: LegGeometry.default)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")


def _video_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--fps", type=float, default=25.0, help="video frame rate (25)")
    p.add_argument(
        "--speed", type=float, default=2.0, help="simulated seconds per video second (2)"
    )
    p.add_argument("--width", type=int, default=640, help="frame width, pixels (640)")
    p.add_argument("--height", type=int, default=480, help="frame height, pixels (480)")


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
    p.add_argument("--t", type=float, required=True, metavar="T", help="time in cycles")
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
    w.add_argument("--cycles", type=float, default=3.0, help="gait cycles (3)")
    w.add_argument(
        "--period", type=float, default=None, help="seconds per cycle (4; with --robot 8)"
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
    r.add_argument("--cycles", type=float, default=2.0, help="gait cycles (2)")
    r.add_argument("--period", type=float, default=4.0, help="seconds per cycle (4)")
    _video_options(r)
    r.set_defaults(handler=_cmd_render)
