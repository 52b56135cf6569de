"""Figures and the summary table of the walking experiment (results/walk/README.md).

Reads run folders written by ``creep train --config configs/ppo_walk.yaml`` (or
``ppo_walk_baseline.yaml``) and writes into ``OUT`` (default ``results/walk/``):
``summary.json`` (every run: seed, beta, evaluation, CPU seconds from ``RUN.time``
beside the folder), ``curves.png`` (the deterministic policy's return from the
evaluation start against env steps, one panel per beta, the optimum dashed),
``gaits.png`` (the learned steady cycle of every run as a gait diagram next to Eq. 78's
at its longest stroke), ``runs.md`` (the table of runs) and ``curves/*.csv`` (copies of
the curves).

Run: ``python results/walk/plot.py [--out OUT] runs/walk/*``.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import shutil
import zipfile
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from creep_env.envs.walk import walk_optimum
from creep_env.gait import GaitFormula
from creep_env.geometry import LegGeometry
from creep_env.paper import eq78_gait

HERE = Path(__file__).resolve().parent


def _bars(ax: plt.Axes, gait: GaitFormula, title: str) -> None:
    for i in range(gait.n_legs):
        start, length = gait.phi[i], gait.beta[i]
        for s in (start - 1.0, start):
            ax.barh(i + 1, length, left=s, height=0.6, color=f"C{i}")
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(gait.n_legs + 0.6, 0.4)
    ax.set_yticks(range(1, gait.n_legs + 1))
    ax.set_title(title, size=9)
    ax.set_xlabel("phase (cycles)", size=8)


def checkpoint_stds(run: Path) -> list[dict[str, Any]]:
    """The policy's action std at each checkpoint of a run (``checkpoints/step_N.zip``)."""
    import torch

    out = []
    for z in sorted(run.glob("checkpoints/step_*.zip"), key=lambda p: int(p.stem[5:])):
        with zipfile.ZipFile(z) as f:
            state = torch.load(io.BytesIO(f.read("policy.pth")), weights_only=False)
        std = [round(math.exp(float(x)), 4) for x in state["log_std"]]
        out.append({"steps": int(z.stem[5:]), "std": std})
    return out


def main(runs: list[str], out: Path = HERE) -> None:
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for run in sorted(runs):
        path = Path(run)
        ev_path = path / "evaluation.json"
        if not ev_path.exists():
            continue
        ev = json.loads(ev_path.read_text(encoding="utf-8"))
        curve = list(csv.DictReader((path / "progress.csv").open(encoding="utf-8")))
        log = path.parent / f"{path.name}.time"  # /usr/bin/time -f %U of the run, if any
        cpu = float(log.read_text().split()[-1]) if log.exists() else None
        rows.append(
            {
                "run": path.name,
                "evaluation": ev,
                "curve": curve,
                "cpu_seconds": cpu,
                "stds": checkpoint_stds(path),
            }
        )
        (out / "curves").mkdir(exist_ok=True)
        shutil.copy(path / "progress.csv", out / "curves" / f"{path.name}.csv")
    summary = [
        {
            "run": r["run"],
            "seed": r["evaluation"]["seed"],
            "beta": r["evaluation"]["beta"],
            "seconds": round(r["evaluation"]["wall_time"]),
            "cpu_seconds": r["cpu_seconds"],
            "steps": r["evaluation"]["env_steps"],
            **{k: r["evaluation"][k] for k in ("sequences", "ratio_min", "success", "optimum")},
            "center": {
                k: r["evaluation"]["episodes"][0][k]
                for k in ("return", "ratio", "sequence", "periodic", "fell", "period")
            },
            "random_starts": {
                "periodic_1423": sum(
                    e["periodic"] and e["sequence"] == "1423"
                    for e in r["evaluation"]["episodes"][1:]
                ),
                "fell": sum(e["fell"] for e in r["evaluation"]["episodes"][1:]),
                "episodes": len(r["evaluation"]["episodes"]) - 1,
            },
            "std_at_checkpoints": r["stds"],
        }
        for r in rows
    ]
    (out / "summary.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    betas = sorted({r["evaluation"]["beta"] for r in rows})
    fig, axs = plt.subplots(1, len(betas), figsize=(7 * len(betas), 4.5), squeeze=False)
    for ax, beta in zip(axs[0], betas, strict=True):
        panel = [r for r in rows if r["evaluation"]["beta"] == beta]
        for i, r in enumerate(panel):
            c = r["curve"]
            steps = [int(x["env_steps"]) for x in c]
            style = "-" if i < 10 else "--"  # the colour cycle has 10 colours
            margins = [float(x["margin_mean"]) for x in c]
            ax.plot(steps, margins, lw=1, ls=style, label=r["run"])
            ax.axhline(r["evaluation"]["optimum"], ls="--", lw=0.8, color="k")
        ax.set_xlabel("env steps (decisions)")
        ax.set_ylabel("return = window minimum margin")
        ax.set_ylim(-1.05, 0.55)
        ax.legend(fontsize=6, ncol=2)
        ax.set_title(f"beta {beta}: deterministic policy, centre start; dashed: optimum")
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=90)
    plt.close(fig)
    learned = [r for r in rows if r["evaluation"]["episodes"][0]["gait"]]
    panels = len(betas) + len(learned)
    ncol = min(6, panels)
    nrow = math.ceil(panels / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(2.6 * ncol, 2.6 * nrow), squeeze=False)
    flat = [a for row in axes for a in row]
    k = 0
    for beta in betas:
        best = walk_optimum(beta, LegGeometry.default(4))
        assert best is not None
        gait = eq78_gait(1 - (1 - beta) / best[1])
        _bars(flat[k], gait, f"Eq. 78, beta={beta}: T={best[1]:.2f}, {best[0]:+.4f}")
        k += 1
    for r in learned:
        e = r["evaluation"]["episodes"][0]
        g = e["gait"]
        gait = GaitFormula(g["beta"], g["gamma"], g["delta"], g["phi"])
        _bars(
            flat[k], gait, f"{r['run']}: {e['sequence']}, T={e['period']:.2f}, {e['return']:+.4f}"
        )
        k += 1
    for a in flat[k:]:
        a.axis("off")
    fig.tight_layout()
    fig.savefig(out / "gaits.png", dpi=90)
    plt.close(fig)
    lines = [
        "| run | beta | seed | steps | minutes | CPU seconds | centre start: sequence, periodic "
        "| phases of legs 1-4 | return | ratio | success "
        "| random starts: periodic 1423 / fell (of 16) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for s, r in zip(summary, rows, strict=True):
        c, rs = s["center"], s["random_starts"]
        gait = r["evaluation"]["episodes"][0]["gait"]
        phases = ", ".join(f"{p:.3f}" for p in gait["phi"]) if gait else "-"
        lines.append(
            f"| {s['run']} | {s['beta']} | {s['seed']} | {s['steps']:,} | {s['seconds'] / 60:.0f} "
            f"| {'' if s['cpu_seconds'] is None else round(s['cpu_seconds'])} "
            f"| {c['sequence']}, {'periodic' if c['periodic'] else 'not periodic'} "
            f"| {phases} | {c['return']:+.4f} | {s['ratio_min']:.3f} "
            f"| {'yes' if s['success'] else 'no'} | {rs['periodic_1423']} / {rs['fell']} |"
        )
    (out / "runs.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    for s in summary:
        print(json.dumps({k: s[k] for k in ("run", "sequences", "ratio_min", "success")}))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="run folders")
    parser.add_argument("--out", type=Path, default=HERE, help="output folder")
    args = parser.parse_args()
    main(args.runs, args.out)
