"""Theorem 1 in MuJoCo on random poses with uneven lateral offsets (issue 14, part 2).

Draws ``--pairs`` random (gait, time) pairs from ``creep_env.physics.cases.uneven_pairs``
(each foot's lateral offset on its own in [0.05, 0.5] strides, 30 % irregular gaits,
duty factors 0.5-1, any support pattern), runs the Definition 3 experiment
(``probe``: feet loaded smoothly, hold scaled to the margin) on each, and compares the
verdict with the sign of the kinematic static margin. Also ``--near`` pairs drawn
from the band 0 < |margin| < 0.005 strides, where compliance decides.

    python results/physics/theorem1_probe.py --out results/physics/theorem1_probe

writes theorem1_probe.json and theorem1_probe.md (about a minute on one core).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from pathlib import Path
from typing import Any

from creep_env.physics.cases import uneven_pairs
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.probe import probe

BAND = 0.005


def run(pairs: list[Any], machine: Machine, label: str) -> list[dict[str, Any]]:
    rows = []
    for k, (gait, t, margin) in enumerate(pairs):
        r = probe(gait, t, machine=machine)
        stable_kin = margin > 0.0
        row: dict[str, Any] = {
            "kinematic_static": margin,
            "stance": len(r.stance_legs),
            "stable": r.stable,
            "agree": r.stable == stable_kin,
            "tip_time_s": r.tip_time_s,
            "hold_s": r.hold_s,
            "error_static": None,
            "error_longitudinal": None,
        }
        if r.stable and stable_kin:
            row["error_static"] = abs(r.margin_static - margin)
            if math.isfinite(r.kinematic_longitudinal):
                row["error_longitudinal"] = abs(r.margin_longitudinal - r.kinematic_longitudinal)
        rows.append(row)
        if (k + 1) % 50 == 0:
            print(f"{label}: {k + 1}/{len(pairs)}", file=sys.stderr, flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/physics/theorem1_probe", help="output stem")
    ap.add_argument("--pairs", type=int, default=500)
    ap.add_argument("--near", type=int, default=100)
    ap.add_argument("--seed", type=int, default=14)
    args = ap.parse_args(argv)
    machine = Machine(MachineSpec.for_legs(4))
    main_rows = run(uneven_pairs(args.pairs, args.seed), machine, "pairs")
    near_pairs = []
    seed = args.seed + 1
    while len(near_pairs) < args.near:
        near_pairs += [p for p in uneven_pairs(2000, seed) if abs(p[2]) < BAND]
        seed += 1
    near_rows = run(near_pairs[: args.near], machine, "near")

    far = [r for r in main_rows if abs(r["kinematic_static"]) >= BAND]
    errs_s = [r["error_static"] for r in main_rows if r["error_static"] is not None]
    errs_l = [r["error_longitudinal"] for r in main_rows if r["error_longitudinal"] is not None]
    tips = [r["tip_time_s"] for r in main_rows if r["tip_time_s"] is not None]
    near_tips = [r["tip_time_s"] for r in near_rows if r["tip_time_s"] is not None]
    summary = {
        "seed": args.seed,
        "pairs": len(main_rows),
        "pairs_far": len(far),
        "agree_far": sum(r["agree"] for r in far),
        "agree_all": sum(r["agree"] for r in main_rows),
        "stable": sum(r["stable"] for r in main_rows),
        "three_or_four_feet": sum(r["stance"] >= 3 for r in main_rows),
        "max_error_static": max(errs_s),
        "max_error_longitudinal": max(errs_l),
        "tip_time_median_s": statistics.median(tips) if tips else None,
        "tip_time_max_s": max(tips) if tips else None,
        "near_pairs": len(near_rows),
        "near_agree": sum(r["agree"] for r in near_rows),
        "near_tip_time_max_s": max(near_tips) if near_tips else None,
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(
        json.dumps({"summary": summary, "pairs": main_rows, "near": near_rows}, indent=1)
    )
    s = summary
    table = [
        (
            "pairs (uneven lateral offsets, 30 % irregular)",
            f"{s['pairs']} ({s['three_or_four_feet']} on 3-4 feet, {s['stable']} stable)",
        ),
        (f"verdicts agree, abs(margin) >= {BAND}", f"{s['agree_far']} / {s['pairs_far']}"),
        ("verdicts agree, all", f"{s['agree_all']} / {s['pairs']}"),
        ("max error, static margin (stable poses)", f"{s['max_error_static']:.1e} strides"),
        (
            "max error, longitudinal margin (stable poses)",
            f"{s['max_error_longitudinal']:.1e} strides",
        ),
        (
            "tip time, median / max (unstable poses)",
            f"{s['tip_time_median_s']:.3f} / {s['tip_time_max_s']:.3f} s",
        ),
        (
            f"near the boundary, 0 < abs(margin) < {BAND}: verdicts agree",
            f"{s['near_agree']} / {s['near_pairs']}",
        ),
        ("near the boundary: latest tip", f"{s['near_tip_time_max_s']:.3f} s"),
    ]
    md = "\n".join(
        [
            "# Theorem 1 in MuJoCo, uneven lateral offsets",
            "",
            f"`python results/physics/theorem1_probe.py --out {args.out}` (seed {s['seed']}).",
            "",
            "| measure | value |",
            "|---|---|",
            *(f"| {k} | {v} |" for k, v in table),
            "",
            "Tip times count from the start of the 0.2 s loading ramp.",
            "",
        ]
    )
    out.with_suffix(".md").write_text(md)
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
