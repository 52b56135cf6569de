"""Figures and the summary table of the walking experiment (results/walk/README.md).

Reads run folders written by ``creep train --config configs/ppo_walk.yaml`` and writes into
``results/walk/``: ``summary.json`` (every run: seed, beta, evaluation), ``curves.png``
(the deterministic policy's return from the evaluation start against env steps, the
optimum dashed), ``gaits.png`` (the learned steady cycle of every run as a gait diagram
next to Eq. 78's at its longest stroke), ``runs.md`` (the table of runs) and
``curves/*.csv`` (copies of the curves).

Run: ``python results/walk/plot.py runs/walk/*``.
"""

from __future__ import annotations

import csv
import json
import shutil
import sys
from pathlib import Path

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


def main(runs: list[str]) -> None:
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
        rows.append({"run": path.name, "evaluation": ev, "curve": curve, "cpu_seconds": cpu})
        (HERE / "curves").mkdir(exist_ok=True)
        shutil.copy(path / "progress.csv", HERE / "curves" / f"{path.name}.csv")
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
        }
        for r in rows
    ]
    (HERE / "summary.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for r in rows:
        c = r["curve"]
        steps = [int(x["env_steps"]) for x in c]
        ax.plot(steps, [float(x["margin_mean"]) for x in c], label=f"{r['run']} (deterministic)")
        opt = r["evaluation"]["optimum"]
        ax.axhline(opt, ls="--", lw=0.8, color="k")
    ax.set_xlabel("env steps (decisions)")
    ax.set_ylabel("return = window minimum margin")
    ax.set_ylim(-1.05, 0.55)
    ax.legend(fontsize=7)
    ax.set_title("PPO on CreepingGaitWalk-v0 (centre start); dashed: optimum (3 beta - 1)/4")
    fig.tight_layout()
    fig.savefig(HERE / "curves.png", dpi=90)
    plt.close(fig)
    betas = sorted({r["evaluation"]["beta"] for r in rows})
    learned = [r for r in rows if r["evaluation"]["episodes"][0]["gait"]]
    ncol = max(1, len(learned)) + len(betas)
    fig, axes = plt.subplots(1, ncol, figsize=(2.6 * ncol, 2.6), squeeze=False)
    k = 0
    for beta in betas:
        best = walk_optimum(beta, LegGeometry.default(4))
        assert best is not None
        gait = eq78_gait(1 - (1 - beta) / best[1])
        _bars(axes[0][k], gait, f"Eq. 78, beta={beta}: T={best[1]:.2f}, {best[0]:+.4f}")
        k += 1
    for r in learned:
        e = r["evaluation"]["episodes"][0]
        g = e["gait"]
        gait = GaitFormula(g["beta"], g["gamma"], g["delta"], g["phi"])
        _bars(
            axes[0][k],
            gait,
            f"{r['run']}: {e['sequence']}, T={e['period']:.2f}, {e['return']:+.4f}",
        )
        k += 1
    fig.tight_layout()
    fig.savefig(HERE / "gaits.png", dpi=90)
    plt.close(fig)
    lines = [
        "| run | beta | seed | steps | minutes | CPU minutes | centre start: sequence, periodic "
        "| return | ratio | success | random starts: periodic 1423 / fell (of 16) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for s in summary:
        c, rs = s["center"], s["random_starts"]
        lines.append(
            f"| {s['run']} | {s['beta']} | {s['seed']} | {s['steps']:,} | {s['seconds'] / 60:.0f} "
            f"| {'' if s['cpu_seconds'] is None else round(s['cpu_seconds'] / 60)} "
            f"| {c['sequence']}, {'periodic' if c['periodic'] else 'not periodic'} "
            f"| {c['return']:+.4f} | {s['ratio_min']:.3f} | {'yes' if s['success'] else 'no'} "
            f"| {rs['periodic_1423']} / {rs['fell']} |"
        )
    (HERE / "runs.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    for s in summary:
        print(json.dumps({k: s[k] for k in ("run", "sequences", "ratio_min", "success")}))


if __name__ == "__main__":
    main(sys.argv[1:])
