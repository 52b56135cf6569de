"""``creep margin`` and ``creep table``: the core commands, which need only numpy, scipy and
gymnasium."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable
from typing import Any

from creep_env.gait import COORD_LIMIT, MAX_LEGS, GaitError, GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.margins import interference, margin_trace

__all__ = [
    "gait_report",
    "json_number",
    "parse_beta",
    "read_gait",
    "read_geometry",
    "register",
    "table_report",
]


def json_number(x: float) -> float | str:
    """A float for JSON: infinities become the strings "inf" / "-inf"."""
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def _read_text(source: str) -> tuple[str, str]:
    """``(text, where)`` of a file path, or of stdin for ``-``."""
    where = "stdin" if source == "-" else source
    try:
        if source == "-":
            if sys.stdin is None:
                raise GaitError("stdin is closed: give a file, or pipe the JSON into `-`")
            raw = sys.stdin.buffer.read(MAX_INPUT_BYTES + 1)
        else:
            with open(source, "rb") as fh:
                raw = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise GaitError(f"cannot read {where}: {exc.strerror}") from None
    if len(raw) > MAX_INPUT_BYTES:
        raise GaitError(f"{where}: larger than {MAX_INPUT_BYTES:,} bytes; not a gait or geometry")
    try:
        return raw.decode("utf-8"), where
    except UnicodeDecodeError as exc:
        raise GaitError(f"{where}: not UTF-8 text (byte {exc.start})") from None


MAX_INPUT_BYTES = 1_000_000
"""Largest gait or geometry JSON read (a file, or stdin for ``-``)."""


def read_gait(source: str) -> GaitFormula:
    """Read one gait formula as JSON from a file path, or from stdin for ``-``."""
    text, where = _read_text(source)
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
        print(json.dumps(rep, indent=2, allow_nan=False))
    else:
        _print_report(rep)
    return 0


# ------------------------------------------------------------------- table
_TABLE_BETAS = (0.8, 0.85, 0.9, 0.95)


def parse_beta(text: str) -> float:
    """A duty factor from the command line: a number in (0, 1]."""
    try:
        beta = float(text)
    except ValueError:
        raise GaitError(f"--beta {text!r} is not a number") from None
    if not (math.isfinite(beta) and 0.0 < beta <= 1.0):
        raise GaitError(f"--beta {text} is outside (0, 1]")
    return beta


def _parse_legs(text: str | None, geometry: LegGeometry | None) -> int:
    if text is None:
        return geometry.n_legs if geometry is not None else 4
    digits = text.strip().lstrip("+-")
    if not digits.isdigit():
        raise GaitError(f"--legs {text!r} is not an integer")
    if len(digits) > 3 or int(text) > MAX_LEGS:  # before any cost: no huge int, no (n-1)!
        raise GaitError(f"--legs {text}: the table stops at {MAX_LEGS} legs (MAX_LEGS)")
    n = int(text)
    if n < 4 or n % 2:
        raise GaitError(f"--legs {n}: the table needs an even number of legs >= 4")
    if geometry is not None and geometry.n_legs != n:
        raise GaitError(f"--legs {n} but the geometry has {geometry.n_legs} legs")
    return n


def read_geometry(source: str) -> LegGeometry:
    """A LegGeometry from a JSON file (keys ``hip_x``, ``reach``, ``half_width``)."""
    text, where = _read_text(source)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GaitError(f"{where}: not valid JSON: {exc.msg} at line {exc.lineno}") from None
    except RecursionError:
        raise GaitError(f"{where}: not a geometry: the JSON is nested too deeply") from None
    try:
        geometry = LegGeometry.from_dict(data)
    except (TypeError, ValueError) as exc:
        raise GaitError(f"{where}: bad geometry: {exc}") from None
    far = max(abs(h) + r for h, r in zip(geometry.hip_x, geometry.reach, strict=True))
    if far > COORD_LIMIT:  # a workspace's end would be a foot position out of range
        raise GaitError(
            f"{where}: bad geometry: a workspace reaches {far:g} strides from the COG, "
            f"beyond COORD_LIMIT = {COORD_LIMIT:g} (|hip_x| + reach)"
        )
    return geometry


_PROGRESS_MIN_LPS = 1000
"""``creep table`` shows a progress line on a terminal from this many LPs per beta on
(8 legs: 5040, ~10 s per beta)."""


def _progress_line(beta: float) -> Callable[[int, int], None] | None:
    """A progress line on stderr for ranking many LPs at ``beta``, if it is a terminal."""
    if not sys.stderr.isatty():
        return None

    def show(done: int, total: int) -> None:
        if total < _PROGRESS_MIN_LPS:
            return
        if done % max(1, total // 100) == 0 or done == total:
            end = "\n" if done == total else ""
            sys.stderr.write(f"\rcreep table: beta={beta:g}: {done}/{total} LPs{end}")
            sys.stderr.flush()

    return show


def table_report(n_legs: int, betas: list[float], geometry: LegGeometry | None) -> dict[str, Any]:
    """Closed form (Table I) beside the oracle for every creeping sequence and beta.

    JSON-ready; the keys are documented in ``docs/oracle.md``.
    """
    from creep_env.oracle import rank_sequences
    from creep_env.paper import CRAWL, TABLE_I

    rows: list[dict[str, Any]] = []
    for beta in betas:
        ranked = rank_sequences(n_legs, beta, geometry, progress=_progress_line(beta))
        margins = [r.margin for r in ranked if r.margin is not None]
        top = max(margins) if margins else None
        for rank, r in enumerate(ranked, start=1):
            form = TABLE_I.get(r.sequence) if n_legs == 4 else None
            closed = form(beta) if form is not None and 0.75 <= beta < 1.0 else None
            diff = r.margin - closed if r.margin is not None and closed is not None else None
            rows.append(
                {
                    "beta": beta,
                    "rank": rank,
                    "sequence": r.sequence,
                    "name": r.name,
                    "crawl": n_legs == 4 and r.sequence == CRAWL,
                    "best": top is not None and r.margin is not None and r.margin >= top - 1e-9,
                    "table_i": str(form) if form is not None else None,
                    "closed_form_margin": closed,
                    "status": r.status,
                    "oracle_margin": r.margin,
                    "difference": diff,
                    "certificate_ok": r.certificate_ok(),
                    "message": r.message,
                    "gait": r.gait.to_dict() if r.gait is not None else None,
                }
            )
    return {
        "n_legs": n_legs,
        "geometry": geometry.to_dict() if geometry is not None else None,
        "betas": betas,
        "n_sequences": len(rows) // len(betas) if betas else 0,
        "rows": rows,
    }


def _print_table(rep: dict[str, Any], top: int | None) -> None:
    n = rep["n_legs"]
    geo = rep["geometry"]
    print(
        f"creep table: optimum longitudinal stability margin (strides, Eq. 6) of the "
        f"{rep['n_sequences']} creeping sequences of {n} legs"
    )
    if geo is None:
        print("geometry: none (the paper's problem: Eq. 23 feet, no interference Eq. 50-51)")
    else:
        hips = ", ".join(f"{h:g}" for h in geo["hip_x"])
        reach = ", ".join(f"{r:g}" for r in geo["reach"])
        print(f"geometry: hip_x [{hips}], reach [{reach}] strides (+ Eq. 50-51)")
    closed = "Table I = McGhee & Frank's closed form; " if n == 4 else ""
    print(f"{closed}oracle = LP optimum (HiGHS); cert = duality check")
    print()
    paper = n == 4
    closed_hdr = f"  {'Table I':<14}  {'closed':>9}" if paper else ""
    diff_hdr = f"  {'diff':>9}" if paper else ""
    print(
        f"{'beta':>5}  {'rank':>4}  {'sequence':<8}  {'name':<5}{closed_hdr}"
        f"  {'oracle':>9}{diff_hdr}  cert  note"
    )
    last = None
    shown = 0
    for row in rep["rows"]:
        if row["beta"] != last:
            if last is not None:
                _print_more(rep, last, shown)
                print()
            last, shown = row["beta"], 0
        if top is not None and shown >= top:
            continue
        shown += 1

        def num(v: float | None) -> str:
            return f"{v:+.6f}" if v is not None else "-"

        diff = f"{row['difference']:+.1e}" if row["difference"] is not None else "-"
        notes = [label for label in ("crawl", "best") if row[label]]
        if row["difference"] is not None and abs(row["difference"]) > 1e-9:
            notes.append(
                "below Table I: the workspaces exclude its optimum"
                if row["difference"] < 0 and geo is not None
                else "DISAGREES with Table I"
            )
        if row["status"] != "optimal":
            notes.append(row["message"])
        cert = "ok" if row["certificate_ok"] else ("-" if row["status"] != "optimal" else "FAIL")
        closed = f"  {row['table_i'] or '-':<14}  {num(row['closed_form_margin']):>9}"
        print(
            f"{row['beta']:5.3g}  {row['rank']:4d}  {row['sequence']:<8}"
            f"  {row['name'] if row['name'] != row['sequence'] else '':<5}"
            f"{closed if paper else ''}  {num(row['oracle_margin']):>9}"
            f"{f'  {diff:>9}' if paper else ''}  {cert:<4}  {', '.join(notes)}".rstrip()
        )
    if last is not None:
        _print_more(rep, last, shown)


def _print_more(rep: dict[str, Any], beta: float, shown: int) -> None:
    hidden = rep["n_sequences"] - shown
    if hidden > 0:
        print(f"{'':5}  ({hidden} more sequences at beta={beta:g}: --top 0 or --json for all)")


def _cmd_table(args: argparse.Namespace) -> int:
    named = args.geometry in (None, "default", "none")
    geometry = None if named else read_geometry(args.geometry)
    n = _parse_legs(args.legs, geometry)
    if args.geometry == "default" or (args.geometry is None and n > 4):
        geometry = LegGeometry.default(n)
    if args.beta:
        betas = [parse_beta(b) for b in args.beta]
    else:
        betas = [b for b in _TABLE_BETAS if b >= 1.0 - 1.0 / n] or [0.95]
    try:
        top = int(args.top) if args.top is not None else (None if n == 4 else 10)
    except ValueError:
        raise GaitError(f"--top {args.top!r} is not an integer") from None
    if top is not None and top < 0:
        raise GaitError(f"--top {top} must be >= 0")
    rep = table_report(n, betas, geometry)
    if args.json:
        print(json.dumps(rep, indent=2, allow_nan=False))
    else:
        _print_table(rep, top or None)
    return 0


def register(sub: Any) -> None:
    """Add ``margin`` and ``table`` to the ``creep`` parser."""
    p = sub.add_parser(
        "margin",
        help="exact margins of one gait formula (JSON)",
        description="Read a gait formula as JSON (keys beta, gamma, delta, phi) and print its "
        "sequence, flags, minimum longitudinal and static margins and critical times.",
    )
    p.add_argument("file", nargs="?", default="-", help="JSON file, or - for stdin (default)")
    p.add_argument("--json", action="store_true", help="print JSON (keys in the README)")
    p.set_defaults(handler=_cmd_margin)

    t = sub.add_parser(
        "table",
        help="Table I beside the LP oracle for every creeping sequence",
        description="For each creeping footfall sequence and duty factor: the closed form of "
        "Table I (4 legs), the LP oracle's optimum margin, their difference and the duality "
        "check, best sequence marked. Default: 4 legs without a body geometry (the paper's "
        "problem); more legs use the default geometry (docs/oracle.md).",
    )
    t.add_argument(
        "--beta", nargs="+", metavar="B", help="duty factors in (0, 1] (default 0.8 0.85 0.9 0.95)"
    )
    t.add_argument("--legs", metavar="N", help="even number of legs, 4 to 8 (default 4)")
    t.add_argument(
        "--geometry",
        metavar="FILE",
        help="LegGeometry JSON (hip_x, reach, half_width), 'default' or 'none' "
        "(default: none for 4 legs, LegGeometry.default(N) otherwise)",
    )
    t.add_argument(
        "--top", metavar="K", help="text: the K best per beta, 0 for all (default 10 for N > 4)"
    )
    t.add_argument("--json", action="store_true", help="JSON, every sequence (docs/oracle.md)")
    t.set_defaults(handler=_cmd_table)
