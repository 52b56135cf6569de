"""``creep margin``: the core commands, which need only numpy, scipy and gymnasium."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import interference, margin_trace

__all__ = ["gait_report", "json_number", "read_gait", "register"]


def json_number(x: float) -> float | str:
    """A float for JSON: infinities become the strings "inf" / "-inf"."""
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def read_gait(source: str) -> GaitFormula:
    """Read one gait formula as JSON from a file path, or from stdin for ``-``."""
    if source == "-":
        text = sys.stdin.read()
        where = "stdin"
    else:
        try:
            with open(source, encoding="utf-8") as fh:
                text = fh.read()
        except OSError as exc:
            raise GaitError(f"cannot read {source}: {exc.strerror}") from None
        where = source
    try:
        return GaitFormula.from_json(text)
    except GaitError as exc:
        raise GaitError(f"{where}: {exc}") from None


def gait_report(gait: GaitFormula) -> dict[str, Any]:
    """Everything ``creep margin`` prints, as a JSON-ready dict (keys in the README)."""
    trace = margin_trace(gait)
    inter = interference(gait)
    return {
        "gait": gait.to_dict(),
        "n_legs": gait.n_legs,
        "sequence": gait.sequence,
        "gait_name": gait.name,
        "regular": gait.is_regular,
        "creeping": gait.is_creeping,
        "singular": gait.is_singular,
        "interference": inter.interferes,
        "interference_worst": inter.worst_violation,
        "interference_legs": list(inter.legs) if inter.interferes and inter.legs else None,
        "margin_longitudinal": json_number(trace.min_longitudinal),
        "margin_static": json_number(trace.min_static),
        "critical_times": list(trace.critical_times),
        "phases": [
            {
                "t_start": p.t_start,
                "t_end": p.t_end,
                "legs": list(p.legs),
                "longitudinal_start": json_number(p.longitudinal_start),
                "longitudinal_end": json_number(p.longitudinal_end),
                "static_start": json_number(p.static_start),
                "static_end": json_number(p.static_end),
            }
            for p in trace.phases
        ],
    }


def _print_report(rep: dict[str, Any]) -> None:
    def fmt(v: Any) -> str:
        return f"{v:+.6f}" if isinstance(v, float) else str(v)

    print(f"sequence            {rep['sequence']} ({rep['gait_name']}), {rep['n_legs']} legs")
    flags = ", ".join(
        f"{k}={'yes' if rep[k] else 'no'}" for k in ("regular", "creeping", "singular")
    )
    print(f"flags               {flags}")
    inter = (
        "no"
        if not rep["interference"]
        else (f"YES: legs {rep['interference_legs']} by {rep['interference_worst']:.6f} strides")
    )
    print(f"interference        {inter}")
    print(f"margin longitudinal {fmt(rep['margin_longitudinal'])} strides (Def. 10)")
    print(f"margin static       {fmt(rep['margin_static'])} strides (Def. 4)")
    times = ", ".join(f"{t:.6f}" for t in rep["critical_times"])
    print(f"critical times      {times}")
    print()
    print("   t_start     t_end  feet down   long. start   long. end  static start  static end")
    for p in rep["phases"]:
        legs = "".join(str(x) for x in p["legs"])
        print(
            f"  {p['t_start']:8.5f}  {p['t_end']:8.5f}  {legs:<9}"
            f"  {fmt(p['longitudinal_start']):>11} {fmt(p['longitudinal_end']):>11}"
            f"  {fmt(p['static_start']):>11} {fmt(p['static_end']):>11}"
        )


def _cmd_margin(args: argparse.Namespace) -> int:
    rep = gait_report(read_gait(args.file))
    if args.json:
        print(json.dumps(rep, indent=2))
    else:
        _print_report(rep)
    return 0


def register(sub: Any) -> None:
    """Add ``margin`` (and the other core commands) to the ``creep`` parser."""
    p = sub.add_parser(
        "margin",
        help="exact margins of one gait formula (JSON)",
        description="Read a gait formula as JSON (keys beta, gamma, delta, phi) and print its "
        "sequence, flags, minimum longitudinal and static margins and critical times.",
    )
    p.add_argument("file", nargs="?", default="-", help="JSON file, or - for stdin (default)")
    p.add_argument("--json", action="store_true", help="print JSON (keys in the README)")
    p.set_defaults(handler=_cmd_margin)
