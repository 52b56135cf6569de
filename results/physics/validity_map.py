"""Where quasi-static analysis ends: a validity map over period x duty factor.

For the crawl (Eq. 78) and the optimal 1342 gait (`creep table`), walked for two
cycles at each period and duty factor, the map shows

* measured minus kinematic minimum longitudinal margin (the COG's projection in the
  measured support pattern: McGhee & Frank's quasi-static criterion), and whether
  the machine tipped over;
* the dynamic criterion beside it: the minimum longitudinal margin of the support
  pattern around the centre of pressure of the contact forces (the ZMP), and the
  largest distance between the centre of pressure and the COG's projection.

Where the two margins agree the paper's analysis describes the machine; where the
centre of pressure leaves the COG the inertial forces matter.

    python results/physics/validity_map.py --out results/physics/validity_map

writes validity_map.png, validity_map.md and validity_map.json (a few minutes).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from creep_env.margins import min_longitudinal_margin
from creep_env.oracle import optimise_sequence
from creep_env.paper import eq78_gait
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.walk import walk

PERIODS = [0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 8.0]
BETAS = [0.76, 0.8, 0.85, 0.9, 0.95, 0.99]


def _num(x: float) -> float | str:
    return x if math.isfinite(x) else ("inf" if x > 0 else "-inf")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/physics/validity_map", help="output stem")
    ap.add_argument("--cycles", type=float, default=2.0)
    args = ap.parse_args(argv)
    machine = Machine(MachineSpec.for_legs(4))
    rows: list[dict[str, Any]] = []
    gaits = {"crawl (Eq. 78)": eq78_gait, "1342 (optimum)": None}
    total = len(gaits) * len(BETAS) * len(PERIODS)
    for name in gaits:
        for beta in BETAS:
            if name.startswith("crawl"):
                gait = eq78_gait(beta)
            else:
                g = optimise_sequence("1342", beta).gait
                assert g is not None
                gait = g
            kin = min_longitudinal_margin(gait)
            for period in PERIODS:
                res = walk(gait, args.cycles, machine=machine, period_s=period)
                meas = res.min_margin_longitudinal
                rows.append(
                    {
                        "gait": name,
                        "beta": beta,
                        "period_s": period,
                        "kinematic": kin,
                        "measured": _num(meas),
                        "error": meas - kin if math.isfinite(meas) else None,
                        "tipped": res.tipped,
                        "stable": res.stable,
                        "cop_margin": _num(res.min_cop_margin_longitudinal),
                        "cop_offset": res.max_cop_offset,
                        "max_tilt_rad": res.max_tilt_rad,
                    }
                )
                print(f"[{len(rows)}/{total}] {name} beta={beta} P={period}", file=sys.stderr)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(rows, indent=1))

    fig, axes = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    for r_i, name in enumerate(gaits):
        sub = [r for r in rows if r["gait"] == name]
        err = np.full((len(BETAS), len(PERIODS)), np.nan)
        cop = np.full_like(err, np.nan)
        for r in sub:
            i, j = BETAS.index(r["beta"]), PERIODS.index(r["period_s"])
            e = r["error"]
            err[i, j] = -0.3 if e is None else max(-0.3, min(0.3, e))
            c = r["cop_margin"]
            cm = -0.3 if isinstance(c, str) else c
            cop[i, j] = max(-0.3, min(0.3, cm - r["kinematic"]))
        for c_i, (data, title) in enumerate(
            [
                (err, "measured - kinematic margin (COG, quasi-static)"),
                (cop, "CoP margin - kinematic margin (dynamic)"),
            ]
        ):
            ax = axes[r_i, c_i]
            im = ax.imshow(data, cmap="RdBu", vmin=-0.1, vmax=0.1, aspect="auto", origin="lower")
            ax.set_xticks(range(len(PERIODS)), [f"{p:g}" for p in PERIODS])
            ax.set_yticks(range(len(BETAS)), [f"{b:g}" for b in BETAS])
            ax.set_xlabel("period (s per cycle)")
            ax.set_ylabel("duty factor beta")
            ax.set_title(f"{name}: {title}", fontsize=9)
            for r in sub:
                i, j = BETAS.index(r["beta"]), PERIODS.index(r["period_s"])
                v = data[i, j]
                mark = "TIP" if r["tipped"] else ("" if r["stable"] else "unst.")
                label = f"{v:+.3f}\n{mark}" if mark else f"{v:+.3f}"
                ax.text(j, i, label, ha="center", va="center", fontsize=6)
            fig.colorbar(im, ax=ax, label="strides (clipped to +-0.1 in colour)")
    fig.suptitle(
        "Where quasi-static analysis ends: crawl and 1342 walked in MuJoCo (2 cycles each; "
        "-0.3 = margin -inf)",
        fontsize=10,
    )
    fig.savefig(out.with_suffix(".png"), dpi=110)

    lines = [
        "# Validity map: period x duty factor",
        "",
        f"`python results/physics/validity_map.py --out {args.out}` ({args.cycles:g} cycles each).",
        "",
        "error = measured - kinematic minimum longitudinal margin (strides, COG in the measured",
        "support pattern); CoP margin = the same margin around the centre of pressure of the",
        "contact forces; CoP offset = largest CoP - COG distance (strides); verdict from the walk.",
        "",
        "| gait | beta | period (s) | kinematic | measured | error | verdict | CoP margin "
        "| CoP offset |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:

        def f(x: Any) -> str:
            return f"{x:+.4f}" if isinstance(x, float) else str(x)

        verdict = "tipped" if r["tipped"] else "stable" if r["stable"] else "unstable"
        err_s = f(r["error"]) if r["error"] is not None else "-"
        lines.append(
            f"| {r['gait']} | {r['beta']:g} | {r['period_s']:g} | {f(r['kinematic'])} "
            f"| {f(r['measured'])} | {err_s} | {verdict} | {f(r['cop_margin'])} "
            f"| {r['cop_offset']:.4f} |"
        )
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
