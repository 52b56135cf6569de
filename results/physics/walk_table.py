"""Walk every optimal gait of `creep table` and Eq. 78 in MuJoCo; compare margins.

For each duty factor beta and period, the LP optimum of each of the six creeping
sequences of 4 legs (`creep table`, no body geometry) and Eq. 78's crawl walk
``--cycles`` cycles; the table lists the kinematic minimum longitudinal margin, the
measured one, their difference, and the verdict. A gait passes when its verdict
matches the sign of its kinematic margin and, if stable, the measured minimum is
within 0.01 strides of the kinematic one.

    python results/physics/walk_table.py --out results/physics/walk_table

writes walk_table.md and walk_table.json (a few minutes on one core).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from creep_env.margins import min_longitudinal_margin
from creep_env.oracle import rank_sequences
from creep_env.paper import eq78_gait
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.walk import walk

BETAS = [0.76, 0.8, 0.85, 0.9, 0.95, 0.97, 0.99]
PERIODS = [2.0, 4.0, 8.0]
TOL = 0.01


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/physics/walk_table", help="output stem")
    ap.add_argument("--beta", type=float, nargs="+", default=BETAS)
    ap.add_argument("--period", type=float, nargs="+", default=PERIODS)
    ap.add_argument("--cycles", type=float, default=2.0)
    args = ap.parse_args(argv)
    machine = Machine(MachineSpec.for_legs(4))
    rows = []
    total = len(args.beta) * len(args.period) * 7
    for beta in args.beta:
        gaits = [("Eq. 78", eq78_gait(beta))]
        gaits += [(r.sequence, r.gait) for r in rank_sequences(4, beta, None) if r.gait is not None]
        for period in args.period:
            for name, gait in gaits:
                kin = min_longitudinal_margin(gait)
                res = walk(gait, args.cycles, machine=machine, period_s=period)
                meas = res.min_margin_longitudinal
                err = meas - kin if math.isfinite(meas) else None
                if kin > 0.0:
                    ok = res.stable and err is not None and abs(err) <= TOL
                else:
                    ok = not res.stable
                rows.append(
                    {
                        "beta": beta,
                        "period_s": period,
                        "gait": name,
                        "kinematic": kin,
                        "measured": meas if math.isfinite(meas) else str(meas),
                        "error": err,
                        "tipped": res.tipped,
                        "stable": res.stable,
                        "max_tilt_rad": res.max_tilt_rad,
                        "ok": ok,
                    }
                )
                print(f"[{len(rows)}/{total}] beta={beta} P={period} {name}: ok={ok}",
                      file=sys.stderr, flush=True)  # fmt: skip
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    stable = [r for r in rows if r["kinematic"] > 0.0]
    errs = [abs(r["error"]) for r in stable if r["error"] is not None]
    summary = {
        "cycles": args.cycles,
        "gaits": len(rows),
        "ok": sum(r["ok"] for r in rows),
        "stable_gaits": len(stable),
        "max_abs_error_stable": max(errs) if errs else None,
        "unstable_gaits": len(rows) - len(stable),
        "unstable_reported_unstable": sum(not r["stable"] for r in rows if r["kinematic"] <= 0),
        "unstable_tipped": sum(r["tipped"] for r in rows if r["kinematic"] <= 0),
    }
    out.with_suffix(".json").write_text(json.dumps({"summary": summary, "rows": rows}, indent=1))
    lines = [
        "# Optimal gaits walked in MuJoCo",
        "",
        f"`python results/physics/walk_table.py --out {args.out}` ({args.cycles:g} cycles each).",
        "",
        f"{summary['ok']}/{summary['gaits']} pass; stable gaits: max |measured - kinematic| = "
        f"{summary['max_abs_error_stable']:.4f} strides; unstable gaits reported unstable: "
        f"{summary['unstable_reported_unstable']}/{summary['unstable_gaits']} "
        f"(tipped over: {summary['unstable_tipped']}).",
        "",
        "| beta | period (s) | gait | kinematic | measured | error | verdict | max tilt (rad) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        meas = r["measured"]
        m = f"{meas:+.4f}" if isinstance(meas, float) else meas
        e = f"{r['error']:+.4f}" if r["error"] is not None else "-"
        verdict = "tipped" if r["tipped"] else "stable" if r["stable"] else "unstable"
        lines.append(
            f"| {r['beta']:g} | {r['period_s']:g} | {r['gait']} | {r['kinematic']:+.4f} | {m} "
            f"| {e} | {verdict} | {r['max_tilt_rad']:.4f} |"
        )
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(json.dumps(summary, indent=1))
    return 0 if summary["ok"] == summary["gaits"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
