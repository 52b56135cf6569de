"""``creep replay``: run a gait formula step by step in ``creep_env/CreepingGaitWalk-v0``.

The scripted controller (``creep_env.envs.walk.GaitController``) lifts every foot where
the formula lifts it and places it where the formula places it; the episode return
(the minimum longitudinal margin over the scored window, in the env's units) is printed
next to ``stride * min_longitudinal_margin`` of the formula. They agree to 1e-9 for
every creeping gait (``tests/test_walk.py``, ``tests/test_cli_replay.py``). Without
``--geometry`` the machine's default workspaces are widened to fit the gait
(``fit_geometry``) and the output says which legs' workspaces changed.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from creep_env.gait import GaitError
from creep_env.geometry import LegGeometry

__all__ = ["MAX_REPLAY_CYCLES", "MAX_REPLAY_EVENTS", "STRIDE_RANGE", "register"]

MAX_REPLAY_CYCLES = 5000
"""Most cycles of ``creep replay`` (about 4 env steps a cycle: ~5 s on one core)."""

MAX_REPLAY_EVENTS = 10_000_000
"""Most foot events a replay records (32 bytes each): a swing lasts 1 - beta of a cycle,
so a duty factor near 1 means many events per cycle."""

STRIDE_RANGE = (1e-3, 1e3)
"""The range of ``--stride`` (env units)."""


def _number(text: str, name: str, kind: type) -> Any:
    try:
        value = kind(text)
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise GaitError(f"{name} = {text!r} is not {what}") from None
    return value


def _widening_lines(geo: LegGeometry, widened: dict[int, tuple[float, float]]) -> list[str]:
    """One line per leg whose workspace ``fit_geometry`` widened: old -> new."""
    lines = []
    for leg, (lo, hi) in sorted(widened.items()):
        new_lo, new_hi = geo.workspace(leg)
        lines.append(f"  leg {leg}: [{lo:g}, {hi:g}] -> [{new_lo:.6g}, {new_hi:.6g}]")
    return lines


def _cmd_replay(args: argparse.Namespace) -> int:
    from creep_env.cli.core import read_gait, read_geometry
    from creep_env.envs.walk import fit_geometry, replay_gait

    gait = read_gait(args.file)
    cycles = _number(args.cycles, "--cycles", int)
    if not 1 <= cycles <= MAX_REPLAY_CYCLES:
        raise GaitError(f"--cycles {cycles} is outside [1, {MAX_REPLAY_CYCLES:,}]")
    stride = _number(args.stride, "--stride", float)
    if not (math.isfinite(stride) and STRIDE_RANGE[0] <= stride <= STRIDE_RANGE[1]):
        raise GaitError(
            f"--stride {stride:g} is outside [{STRIDE_RANGE[0]:g}, {STRIDE_RANGE[1]:g}]"
        )
    swing = 1.0 - max(gait.beta)
    events = 2 * gait.n_legs * (cycles / swing + 2) if swing > 0 else math.inf
    if events > MAX_REPLAY_EVENTS:
        raise GaitError(
            f"{cycles} cycles at duty factor {max(gait.beta):.12g} record {events:,.0f} foot "
            f"events, more than {MAX_REPLAY_EVENTS:,} (MAX_REPLAY_EVENTS): give fewer "
            "--cycles or a duty factor further from 1"
        )
    widened: dict[int, tuple[float, float]] = {}
    if args.geometry is None:
        geo, widened = fit_geometry(gait, stride)
    elif args.geometry == "default":
        geo = LegGeometry.default(gait.n_legs)
    else:
        geo = read_geometry(args.geometry)
    res = replay_gait(gait, stride=stride, cycles=cycles, geometry=geo)
    rep = res.to_dict()
    rep["stride"] = stride
    rep["cycles"] = cycles
    rep["geometry"] = geo.to_dict()
    rep["widened"] = {
        str(leg): {"from": list(old), "to": list(geo.workspace(leg))}
        for leg, old in sorted(widened.items())
    }
    if args.json:
        print(json.dumps(rep, indent=2, allow_nan=False))
        return 0
    if widened:
        print("workspaces widened to fit the gait (--geometry default to refuse instead):")
        print("\n".join(_widening_lines(geo, widened)))
    default_hw = LegGeometry.default(gait.n_legs).half_width if args.geometry is None else None
    if default_hw is not None and geo.half_width != default_hw:
        print(f"half width {default_hw:g} -> {geo.half_width:.6g} (the gait's |delta|)")
    m = rep["margin_longitudinal"]
    print(
        f"sequence             {res.sequence or '-'}   periodic={'yes' if res.periodic else 'no'}"
    )
    print(f"episode return       {res.episode_return:+.12f}   ({res.steps} steps, {cycles} cycles)")
    if m is None:
        print("formula margin       -inf (floored in the env)")
    else:
        print(f"formula margin       {m:+.12f}   (stride {stride:g} x min_longitudinal_margin)")
        print(f"difference           {res.episode_return - max(m, -1.0):+.1e}")
    if res.fell:
        print("the machine fell: its support did not straddle the x axis")
    return 0


def register(sub: Any) -> None:
    """Add ``replay`` to the ``creep`` parser."""
    p = sub.add_parser(
        "replay",
        help="run a gait formula step by step in the walking env",
        description="Run a regular gait formula (JSON, keys beta, gamma, delta, phi) in "
        "creep_env/CreepingGaitWalk-v0 with the scripted controller and print the episode "
        "return next to the formula's exact minimum longitudinal margin. The default "
        "workspaces are widened to fit the gait (the output names the legs), unless "
        "--geometry is given.",
    )
    p.add_argument("file", nargs="?", default="-", help="JSON file, or - for stdin (default)")
    p.add_argument(
        "--cycles", default="3", metavar="N", help=f"cycles to walk, 1-{MAX_REPLAY_CYCLES} (3)"
    )
    p.add_argument(
        "--stride",
        default="1",
        metavar="L",
        help="stride in env units, 0.001-1000 (default 1); the env's swing is L (1 - beta)",
    )
    p.add_argument(
        "--geometry",
        default=None,
        metavar="FILE",
        help="LegGeometry JSON of the walking machine (env length units), or 'default'; "
        "without it the default workspaces are widened to fit the gait",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="print JSON: return, margin_longitudinal, sequence, periodic, fell, steps, "
        "stride, cycles, geometry, widened (leg: from, to)",
    )
    p.set_defaults(handler=_cmd_replay)
