"""Margin against beta for both encodings' learned gaits (results/raw/margin_vs_beta.png).

Run from the repository root after ``creep compare`` has written
``results/raw/runs.csv``: ``.venv/bin/python results/raw/figures.py`` (results/make.sh).
It reads the committed run tables only: ``results/fixed_beta/runs.csv`` (the first
experiment: PPO with the ordered encoding, and the raw-encoding baseline, named
``ppo_raw`` there, now ``results/experiment/configs/ppo_raw_baseline.yaml``) and
``results/raw/runs.csv`` (``configs/ppo_raw.yaml`` and its ablation). Each point is one
run's final deterministic gait: margin = ratio_min * (beta - 3/4), drawn at -0.15 when
below (floored runs).
"""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = Path(__file__).resolve().parents[2]
LOW = -0.15
MAIN = {
    "reward": "longitudinal_continued",
    "phase_actions": "wrap",
    "log_std_final": "-8.0",
}
"""configs/ppo_raw.yaml's values of the settings its ablation varies."""


def is_main(variant: str) -> bool:
    """Whether a run of ``ppo_raw`` has the configuration's own settings."""
    pairs = [kv.split("=", 1) for kv in variant.split(",") if "=" in kv]
    return all(MAIN.get(k, v) == v for k, v in pairs)


def rows(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8") as f:
        return list(csv.DictReader(f))


def main() -> None:
    first = rows(ROOT / "results/fixed_beta/runs.csv")
    raw = rows(ROOT / "results/raw/runs.csv")
    series = [
        ("PPO, ordered encoding (first experiment)", "o", "tab:blue",
         [r for r in first if r["name"] == "ppo_ordered"]),
        ("PPO, raw, baseline settings (ppo_raw_baseline)", "x", "tab:red",
         [r for r in first if r["name"] == "ppo_raw"]),
        ("PPO, raw, configs/ppo_raw.yaml", "^", "tab:green",
         [r for r in raw if r["name"] == "ppo_raw" and is_main(r["variant"])]),
    ]  # fmt: skip
    fig, ax = plt.subplots(figsize=(7, 4.5))
    b = [0.76, 0.99]
    ax.plot(b, [x - 0.75 for x in b], "k-", lw=1, label="optimum beta - 3/4 (crawl 1423)")
    for k, (label, marker, color, rs) in enumerate(series):
        xs = [float(r["beta"]) + (k - 1) * 0.004 for r in rs]
        ys = [max(float(r["ratio_min"]) * (float(r["beta"]) - 0.75), LOW) for r in rs]
        ax.scatter(xs, ys, marker=marker, color=color, s=22, label=f"{label}: {len(rs)} runs")
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_xlabel("duty factor beta")
    ax.set_ylabel("final margin, strides (floored runs at -0.15)")
    ax.set_ylim(LOW - 0.01, 0.26)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("Learned gaits: ordered vs raw encoding (one point per run)")
    fig.tight_layout()
    fig.savefig(ROOT / "results/raw/margin_vs_beta.png", dpi=120)


if __name__ == "__main__":
    main()
