"""The leaderboard of the registered tasks: normalised scores over seeds, with the
field's statistics (interquartile mean and 95% bootstrap intervals, as rliable).

    creep sweep configs/benchmark/sweep.yaml --max-parallel 1
    python -m agents.leaderboard runs/benchmark --out results/benchmark

Every finished run (``evaluation.json``) below the folders is matched to the registered
id whose configuration it trained on (``creep_env.envs.TASK_KWARGS``: encoding, legs,
beta or beta range); runs of other configurations are ignored. Per run:

* **score**: the final deterministic policy's normalised score (``creep_env.score``) at
  each evaluation beta, averaged over them (one beta for a fixed-beta id, the 12-point
  grid over [0.76, 0.98] for ``CreepingGaitContext-v0``);
* **success**: the run's own criterion (``agents.evaluate``: at every evaluation beta
  one of the oracle's best sequences with at least 99% of the optimal margin);
* **env steps / wall time to 99%**: the first learning-curve evaluation that met it.

Per (id, algorithm): the IQM of the seeds' scores (``scipy.stats.trim_mean(x, 0.25)``,
rliable's definition) with a 95% percentile-bootstrap interval over seeds (10,000
resamples, fixed seed), the mean, the success rate, the median steps and wall time to
99% over the seeds that got there. Per algorithm over ids: the IQM of all (id, seed)
scores with a stratified bootstrap (seeds resampled within each id), again as rliable.
rliable itself is not a dependency: it pulls arch (and statsmodels), seaborn, pandas
and absl-py for these few lines. ``scipy.stats.bootstrap`` (percentile method, one
sample per stratum) draws the same resamples and gives the same intervals to 1e-16
(``tests/test_leaderboard.py``), but it refuses strata of one run.

Outputs in ``--out``: ``leaderboard.md``, ``leaderboard.json``, ``runs.csv`` (one row per
run) and ``leaderboard.png`` (IQM and interval per id and algorithm).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.extras import MissingExtra, needs_extra, require
from creep_env.markdown import markdown_table

__all__ = ["bootstrap_ci", "collect_runs", "iqm", "main", "task_of"]

ALGO_ORDER = ("ppo", "a2c", "sac", "td3", "cma", "random", "oracle")
N_BOOT = 10_000
BOOT_SEED = 0

FloatArray = NDArray[np.float64]


def iqm(x: Sequence[float] | FloatArray) -> float:
    """Interquartile mean: the mean of the middle 50% (``trim_mean(x, 0.25)``)."""
    from scipy.stats import trim_mean

    return float(trim_mean(np.asarray(x, dtype=np.float64), 0.25))


def bootstrap_ci(
    groups: Sequence[Sequence[float]], n_boot: int = N_BOOT, seed: int = BOOT_SEED
) -> tuple[float, float]:
    """95% percentile interval of the IQM over all values, resampling with replacement
    within each group (stratified bootstrap; one group: the plain bootstrap)."""
    # Ours, not scipy.stats.bootstrap: equal intervals, but scipy refuses one-run groups.
    from scipy.stats import trim_mean

    rng = np.random.default_rng(seed)
    arrays = [np.asarray(g, dtype=np.float64) for g in groups if len(g)]
    samples = np.concatenate(
        [a[rng.integers(0, len(a), size=(n_boot, len(a)))] for a in arrays], axis=1
    )
    stats = trim_mean(samples, 0.25, axis=1)
    lo, hi = np.percentile(stats, [2.5, 97.5])
    return float(lo), float(hi)


def task_of(cfg: dict[str, Any]) -> str | None:
    """The registered id whose configuration ``cfg`` (a run's resolved config) trained on."""
    from creep_env.envs import MUJOCO_ENV_ID, TASK_KWARGS

    env = cfg.get("env", {})
    br = env.get("beta_range")
    for env_id, kw in TASK_KWARGS.items():
        if env_id == MUJOCO_ENV_ID or env.get("kwargs"):
            continue
        if env.get("encoding", "ordered") != kw.get("encoding", "ordered"):
            continue
        if int(env.get("n_legs", 4)) != kw.get("n_legs", 4):
            continue
        want = kw.get("beta_range")
        if want is not None:
            if br is not None and tuple(br) == tuple(want):
                return env_id
        elif br is None and env.get("beta") is not None and math.isclose(env["beta"], 0.9):
            return env_id
    return None


def collect_runs(roots: Sequence[Path]) -> list[dict[str, Any]]:
    """One record per finished run below ``roots`` that matches a registered id."""
    from creep_env import score

    out = []
    for root in roots:
        for path in sorted(root.rglob("evaluation.json")):
            data = json.loads(path.read_text(encoding="utf-8"))
            env_id = task_of(data["config"])
            if env_id is None or data.get("algo") == "oracle":
                continue
            scores = [
                score(env_id, float(p["reward"]), beta=float(p["beta"])) for p in data["points"]
            ]
            out.append(
                {
                    "env_id": env_id,
                    "algo": data["algo"],
                    "seed": int(data["seed"]),
                    "score": float(np.mean(scores)),
                    "score_min": float(np.min(scores)),
                    "success": bool(data["success"]),
                    "ratio_min": float(data["ratio_min"]),
                    "env_steps": int(data["env_steps"]),
                    "wall_time": float(data["wall_time"]),
                    "steps_to_99": data.get("steps_to_success"),
                    "wall_to_99": data.get("wall_to_success"),
                    "sequences": "/".join(data.get("sequences", [])),
                    "run_dir": str(path.parent),
                }
            )
    return out


def _order(algos: Sequence[str]) -> list[str]:
    return sorted(set(algos), key=lambda a: (ALGO_ORDER.index(a) if a in ALGO_ORDER else 99, a))


def summarise(runs: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Per (id, algo) and per algo statistics (see the module)."""
    by: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in runs:
        by[(r["env_id"], r["algo"])].append(r)
    cells = []
    for (env_id, algo), rs in sorted(by.items()):
        s = [r["score"] for r in rs]
        ok = [r for r in rs if r["steps_to_99"] is not None]
        lo, hi = bootstrap_ci([s])
        cells.append(
            {
                "env_id": env_id,
                "algo": algo,
                "n_seeds": len(rs),
                "seeds": sorted(r["seed"] for r in rs),
                "iqm": iqm(s),
                "ci95": [lo, hi],
                "mean": float(np.mean(s)),
                "min": float(np.min(s)),
                "success_rate": sum(r["success"] for r in rs) / len(rs),
                "n_success": sum(r["success"] for r in rs),
                "env_steps": int(np.median([r["env_steps"] for r in rs])),
                "steps_to_99_median": float(np.median([r["steps_to_99"] for r in ok]))
                if ok
                else None,
                "wall_to_99_median": float(np.median([r["wall_to_99"] for r in ok]))
                if ok
                else None,
                "n_reached_99": len(ok),
                "wall_time_median": float(np.median([r["wall_time"] for r in rs])),
            }
        )
    overall = []
    for algo in _order([r["algo"] for r in runs]):
        groups = [[r["score"] for r in rs] for (e, a), rs in sorted(by.items()) if a == algo]
        flat = [x for g in groups for x in g]
        lo, hi = bootstrap_ci(groups)
        ids = sorted(e for (e, a) in by if a == algo)
        overall.append(
            {
                "algo": algo,
                "ids": ids,
                "n_runs": len(flat),
                "iqm": iqm(flat),
                "ci95": [lo, hi],
                "success_rate": sum(r["success"] for r in runs if r["algo"] == algo) / len(flat),
            }
        )
    return {"cells": cells, "overall": overall}


def _f(x: float | None, spec: str) -> str:
    return "-" if x is None else format(x, spec)


_CELL_HEADER = (
    "id", "algorithm", "seeds", "score IQM [95% CI]", "mean", "worst", "success",
    "env steps (budget)", "steps to 99% (median)", "wall to 99% (median, s)", "wall per run (s)",
)  # fmt: skip
_OVERALL_HEADER = ("algorithm", "ids", "runs", "score IQM [95% CI]", "success")


def _cell_row(c: dict[str, Any]) -> list[str]:
    return [
        f"`{c['env_id']}`", c["algo"], str(c["n_seeds"]),
        f"{c['iqm']:.3f} [{c['ci95'][0]:.3f}, {c['ci95'][1]:.3f}]", f"{c['mean']:.3f}",
        f"{c['min']:.3f}", f"{c['n_success']}/{c['n_seeds']}", f"{c['env_steps']:,}",
        f"{_f(c['steps_to_99_median'], ',.0f')} ({c['n_reached_99']}/{c['n_seeds']})",
        _f(c["wall_to_99_median"], ".1f"), f"{c['wall_time_median']:.1f}",
    ]  # fmt: skip


def _overall_row(o: dict[str, Any]) -> list[str]:
    ids = ", ".join(i.removeprefix("creep_env/") for i in o["ids"])
    ci = f"{o['iqm']:.3f} [{o['ci95'][0]:.3f}, {o['ci95'][1]:.3f}]"
    return [o["algo"], ids, str(o["n_runs"]), ci, f"{o['success_rate']:.0%}"]


def markdown(summary: dict[str, Any], budgets: dict[str, int]) -> str:
    """The tables of ``leaderboard.md``."""
    cells = sorted(
        summary["cells"],
        key=lambda c: (c["env_id"], ALGO_ORDER.index(c["algo"]) if c["algo"] in ALGO_ORDER else 99),
    )
    lines = [
        markdown_table(_CELL_HEADER, [_cell_row(c) for c in cells]),
        "Over ids (IQM of every run's score, stratified bootstrap over seeds within ids):",
        "",
        markdown_table(_OVERALL_HEADER, [_overall_row(o) for o in summary["overall"]]),
        "Score 0 is the mean return of the uniform random policy, 1 the optimum "
        "(`creep_env.score`); `random` is random *search* (the best of the budget's uniform "
        "samples), `cma` CMA-ES. Success: the run's own criterion (one of the oracle's best "
        "sequences with >= 99% of the optimal margin at every evaluation beta).",
    ]
    if budgets:
        lines += ["", "Budgets (env steps per run, from the run configs): " + ", ".join(
            f"{a} {n:,}" for a, n in sorted(budgets.items())
        ) + "."]  # fmt: skip
    return "\n".join(lines) + "\n"


def figure(summary: dict[str, Any], path: Path) -> None:
    """IQM and 95% interval per id (rows) and algorithm (colours)."""
    with needs_extra("train", "drawing figures"):
        import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ids = sorted({c["env_id"] for c in summary["cells"]})
    algos = _order([c["algo"] for c in summary["cells"]])
    fig, axes = plt.subplots(1, len(ids) + 1, figsize=(3.2 * (len(ids) + 1), 3.2), sharey=True)
    colours = plt.get_cmap("tab10")
    for ax, env_id in zip(axes[:-1], ids, strict=True):
        for k, algo in enumerate(algos):
            c = next(
                (c for c in summary["cells"] if c["env_id"] == env_id and c["algo"] == algo), None
            )
            if c is None:
                continue
            lo, hi = c["ci95"]
            ax.errorbar([c["iqm"]], [k], xerr=[[c["iqm"] - lo], [hi - c["iqm"]]], fmt="o",
                        color=colours(k), capsize=3)  # fmt: skip
        ax.set_title(env_id.removeprefix("creep_env/"), fontsize=9)
    ax = axes[-1]
    for k, algo in enumerate(algos):
        o = next((o for o in summary["overall"] if o["algo"] == algo), None)
        if o is not None:
            lo, hi = o["ci95"]
            ax.errorbar([o["iqm"]], [k], xerr=[[o["iqm"] - lo], [hi - o["iqm"]]], fmt="s",
                        color=colours(k), capsize=3)  # fmt: skip
    ax.set_title("over ids", fontsize=9)
    for ax in axes:
        ax.axvline(1.0, color="0.6", lw=0.8, ls="--")
        ax.axvline(0.0, color="0.8", lw=0.8, ls=":")
        ax.set_xlabel("normalised score (IQM, 95% CI)", fontsize=8)
    axes[0].set_yticks(range(len(algos)), algos)
    axes[0].invert_yaxis()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m agents.leaderboard", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("roots", nargs="+", type=Path, help="folders holding finished runs")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    args = p.parse_args(argv)
    try:
        require("train", "the leaderboard figure", "matplotlib")
    except MissingExtra as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    missing = [r for r in args.roots if not r.is_dir()]
    if missing:
        print(f"error: no such folder: {missing[0]}", file=sys.stderr)
        return 2
    runs = collect_runs(args.roots)
    if not runs:
        print("error: no finished run of a registered task below the folders", file=sys.stderr)
        return 2
    summary = summarise(runs)
    budgets: dict[str, int] = {}
    for r in runs:
        budgets[r["algo"]] = max(budgets.get(r["algo"], 0), r["env_steps"])
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    with (out / "runs.csv").open("w", newline="", encoding="utf-8") as fh:
        keys = [k for k in runs[0] if k != "run_dir"]
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in sorted(runs, key=lambda r: (r["env_id"], r["algo"], r["seed"])):
            w.writerow(r)
    (out / "leaderboard.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    (out / "leaderboard.md").write_text(markdown(summary, budgets), encoding="utf-8")
    figure(summary, out / "leaderboard.png")
    print(markdown(summary, budgets), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
