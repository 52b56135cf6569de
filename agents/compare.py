"""Compare finished runs: one table (Markdown and JSON) and figures over runs and seeds.

Runs are grouped by configuration: (config name, algorithm, encoding, duty factor or
range); the seeds of a group are its samples. Per group the table gives the success
rate (the deterministic gait is one of the oracle's best sequences for the run's legs
and body, the crawl 1423 for the quadruped, with margin >= 99% of the optimum at every
evaluation beta; ``agents.evaluate``), the margin reached as a fraction of the optimum
(mean, standard deviation and worst over seeds), the env steps and the wall time at
which the learning curve first met the success criterion (median and range over the
seeds that did), and the sequences that failed runs settled in.

Outputs in ``out``: ``compare.md``, ``compare.json``, ``runs.csv`` (a row per run),
``curves.csv`` (every learning-curve row), ``margin_vs_beta.png`` (Table I's six lines,
or for other than four legs the oracle's optimum, and every learned point) and
``learning_curves.png`` (worst margin / optimum against env steps: median over seeds
and the range between the 25th and 75th percentiles, one panel per duty factor).
"""

from __future__ import annotations

import csv
import json
import math
import statistics
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from agents.config import WALK_ENV_ID
from agents.runs import (
    OutputSet,
    RunError,
    config_hash,
    find_runs,
    read_evaluation,
    recorded_config,
)
from creep_env.extras import needs_extra

__all__ = ["GroupSummary", "compare_runs", "load_run", "summarise"]


@dataclass
class RunRecord:
    """One finished run, as read from its folder."""

    run_dir: Path
    config: dict[str, Any]
    evaluation: dict[str, Any]
    curve: list[dict[str, str]]
    variant: str = ""
    """The settings that tell this run's configuration from others of the same name."""

    @property
    def n_legs(self) -> int:
        """Number of legs of the run's environment."""
        return int(self.config["env"].get("n_legs", 4))

    @property
    def group_key(self) -> GroupKey:
        """(name, variant, algo, encoding, beta label)."""
        env = self.config["env"]
        if env.get("beta_range") is not None:
            lo, hi = env["beta_range"]
            beta = f"[{lo:g}, {hi:g}]"
        else:
            beta = f"{env['beta']:g}"
        walking = env.get("id") == WALK_ENV_ID  # no encoding: the agent places the feet
        encoding = "walk" if walking else env["encoding"]
        return (self.config["name"], self.variant, self.config["algo"], encoding, beta)


GroupKey = tuple[str, str, str, str, str]

_NOT_A_VARIANT = (
    "seed",
    "env.beta",
    "env.beta_range",
    "env.encoding",
    "torch_threads",
    "log.",
    "eval.",
)
"""Config keys that do not define a configuration (seeds, the duty factor column, logging)."""


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, str]:
    out: dict[str, str] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(_flat(v, key + "."))
        else:
            out[key] = json.dumps(v)
    return out


def _relevant(key: str, algo: str) -> bool:
    """Whether a config key can matter to a run of ``algo`` (the algorithm has a column)."""
    if key in ("name", "algo"):
        return False
    if key.startswith("ppo."):
        return algo in ("ppo", "a2c")
    if key.startswith("offpolicy."):
        return algo in ("td3", "sac")
    if key.startswith("baseline."):
        return algo in ("random", "cma")
    return True


def assign_variants(runs: Sequence[RunRecord]) -> None:
    """Label runs of one config name by the keys whose values differ between them
    (``learning_rate=0.001``), so a hyperparameter grid gives one row per value."""
    by_name: dict[str, list[RunRecord]] = defaultdict(list)
    for r in runs:
        by_name[r.config["name"]].append(r)
    for rs in by_name.values():
        flats = [
            {
                k: v
                for k, v in _flat(r.config).items()
                if not k.startswith(_NOT_A_VARIANT) and _relevant(k, r.config["algo"])
            }
            for r in rs
        ]
        keys = sorted({k for f in flats for k in f})
        varying = [k for k in keys if len({f[k] for f in flats if k in f}) > 1]
        for r, f in zip(rs, flats, strict=True):
            r.variant = ",".join(
                f"{k.rsplit('.', 1)[-1]}={f[k].strip(chr(34))}" for k in varying if k in f
            )


@dataclass
class GroupSummary:
    """Statistics of one configuration over its seeds."""

    name: str
    variant: str
    algo: str
    encoding: str
    beta: str
    seeds: list[int]
    n_success: int
    ratio_mean: float
    ratio_std: float
    ratio_min: float
    steps_to_success: list[int]
    wall_to_success: list[float]
    total_steps: int
    wall_mean: float
    wall_max: float
    failed_sequences: dict[str, int]
    run_dirs: list[str] = field(default_factory=list)
    config_hashes: list[str] = field(default_factory=list)
    """The distinct ``seedless_hash`` of the group's runs (one, unless runs that differ
    only in logging or evaluation settings share the row)."""

    @property
    def n(self) -> int:
        """Number of seeds."""
        return len(self.seeds)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "name": self.name,
            "variant": self.variant,
            "algo": self.algo,
            "encoding": self.encoding,
            "beta": self.beta,
            "seeds": self.seeds,
            "n_runs": self.n,
            "n_success": self.n_success,
            "success_rate": self.n_success / self.n,
            "ratio_mean": self.ratio_mean,
            "ratio_std": self.ratio_std,
            "ratio_min": self.ratio_min,
            "steps_to_success": self.steps_to_success,
            "wall_to_success": self.wall_to_success,
            "total_steps": self.total_steps,
            "wall_mean": self.wall_mean,
            "wall_max": self.wall_max,
            "failed_sequences": self.failed_sequences,
            "run_dirs": self.run_dirs,
            "config_hashes": self.config_hashes,
        }


CURVE_SCHEMA = ("env_steps", "wall_time", "ratio_min")
"""The ``progress.csv`` columns a comparison reads, each a finite number."""


def _checked_curve(path: Path) -> list[dict[str, str]]:
    """``progress.csv`` rows, each with the numbers ``CURVE_SCHEMA`` names (one line
    naming the file, row and column otherwise); a torn last line is dropped."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            rows = list(reader)
            header = reader.fieldnames or []
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise RunError(f"{path}: cannot read the learning curve: {exc}") from None
    missing = [c for c in CURVE_SCHEMA if c not in header]
    if missing:
        raise RunError(f"{path}: line 1, column '{missing[0]}' is missing from the header")
    if rows and None in rows[-1].values():
        rows = rows[:-1]  # the torn last line of a killed run
    for k, row in enumerate(rows, 2):
        for col in CURVE_SCHEMA:
            try:
                ok = math.isfinite(float(row.get(col) or "nan"))
            except ValueError:
                ok = False
            if not ok:
                raise RunError(f"{path}: line {k}, column '{col}' is not a finite number")
    return rows


def load_run(run_dir: Path) -> RunRecord:
    """Read config.yaml, evaluation.json and progress.csv of one finished run, each
    through a guarded reader (no YAML aliases, typed keys, numeric curve columns)."""
    config = recorded_config(run_dir)
    if config is None:
        raise RunError(f"{run_dir}: no config.yaml; not a run folder")
    evaluation = read_evaluation(run_dir)
    curve_path = run_dir / "progress.csv"
    curve = _checked_curve(curve_path) if curve_path.exists() else []
    return RunRecord(run_dir, config, evaluation, curve)


def seedless_hash(config: dict[str, Any]) -> str:
    """``config_hash`` of a resolved config without its seed: the same for every seed of
    one configuration, different for any other setting (the table's 'config hash')."""
    return config_hash({k: v for k, v in config.items() if k != "seed"})


def summarise(runs: Sequence[RunRecord]) -> list[GroupSummary]:
    """One summary per configuration, in a stable order."""
    assign_variants(runs)
    groups: dict[GroupKey, list[RunRecord]] = defaultdict(list)
    for r in runs:
        groups[r.group_key].append(r)
    out: list[GroupSummary] = []
    for key in sorted(groups):
        rs = sorted(groups[key], key=lambda r: int(r.config["seed"]))
        ratios = [float(r.evaluation["ratio_min"]) for r in rs]
        ok = [bool(r.evaluation["success"]) for r in rs]
        failed: Counter[str] = Counter()
        for r, s in zip(rs, ok, strict=True):
            if not s:
                seqs = sorted({p["sequence"] for p in r.evaluation["points"]})
                failed["/".join(seqs)] += 1
        steps = [
            int(r.evaluation["steps_to_success"])
            for r in rs
            if r.evaluation.get("steps_to_success") is not None
        ]
        walls = [
            float(r.evaluation["wall_to_success"])
            for r in rs
            if r.evaluation.get("wall_to_success") is not None
        ]
        run_walls = [float(r.evaluation["wall_time"]) for r in rs]
        out.append(
            GroupSummary(
                *key,
                seeds=[int(r.config["seed"]) for r in rs],
                n_success=sum(ok),
                ratio_mean=statistics.fmean(ratios),
                ratio_std=statistics.stdev(ratios) if len(ratios) > 1 else 0.0,
                ratio_min=min(ratios),
                steps_to_success=steps,
                wall_to_success=walls,
                total_steps=max(int(r.evaluation["env_steps"]) for r in rs),
                wall_mean=statistics.fmean(run_walls),
                wall_max=max(run_walls),
                failed_sequences=dict(failed.most_common()),
                run_dirs=[str(r.run_dir) for r in rs],
                config_hashes=sorted({seedless_hash(r.config) for r in rs}),
            )
        )
    return out


def _median_range(xs: Sequence[float], fmt: str) -> str:
    if not xs:
        return "-"
    med = statistics.median(xs)
    if len(xs) == 1:
        return format(med, fmt)
    return f"{format(med, fmt)} [{format(min(xs), fmt)}, {format(max(xs), fmt)}]"


def markdown_table(summaries: Sequence[GroupSummary]) -> str:
    """The comparison as a Markdown table (one row per configuration)."""
    head = (
        "| config | algo | encoding | beta | success | margin / optimum: mean ± sd (worst) "
        "| env steps to 99%: median [min, max] | wall s to 99% | wall s per run (max) "
        "| budget | failed runs settled in | config hash |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for s in summaries:
        failed = ", ".join(f"{k} ×{v}" for k, v in s.failed_sequences.items()) or "-"
        reached = f" ({len(s.steps_to_success)}/{s.n})" if s.steps_to_success else ""
        name = f"{s.name} ({s.variant})" if s.variant else s.name
        rows.append(
            f"| {name} | {s.algo} | {s.encoding} | {s.beta} | {s.n_success}/{s.n} "
            f"| {s.ratio_mean:.4f} ± {s.ratio_std:.4f} ({s.ratio_min:.4f}) "
            f"| {_median_range(s.steps_to_success, ',.0f')}{reached} "
            f"| {_median_range(s.wall_to_success, '.1f')} "
            f"| {s.wall_mean:.1f} ({s.wall_max:.1f}) | {s.total_steps:,} | {failed} "
            f"| {' '.join(s.config_hashes)} |"
        )
    return head + "\n".join(rows) + "\n"


_FLOOR = -0.25


def _label(key: GroupKey) -> str:
    name, variant, algo, encoding, _ = key
    who = name if algo in name else f"{name}/{algo}"
    return f"{who}{' ' + variant if variant else ''} ({encoding})"


def plot_margin_vs_beta(runs: Sequence[RunRecord], path: Path) -> None:
    """Table I's six lines (quadrupeds) or the oracle's optimum (other morphologies) and
    every run's evaluated points."""
    if any(r.n_legs != 4 for r in runs):
        _plot_margin_vs_beta_oracle(runs, path)
        return
    with needs_extra("train", "drawing figures"):
        import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from creep_env.paper import TABLE_I

    fig, ax = plt.subplots(figsize=(8.0, 5.0))
    b = np.linspace(0.75, 1.0, 200)
    styles = {"1423": ("k", "-"), "1342": ("tab:red", "--"), "1432": ("tab:gray", ":")}
    names = {
        "1423": "1423 crawl: β − 3/4",
        "1342": "1342, 1243: 3/2 β − 5/4",
        "1432": "1432, 1324, 1234: β − 1",
    }
    for seq, form in TABLE_I.items():
        if seq in styles:
            c, ls = styles[seq]
            ax.plot(b, [form(x) for x in b], color=c, ls=ls, lw=1.2, label=f"Table I {names[seq]}")
    _scatter_points(ax, runs, _FLOOR)
    ax.set_xlim(0.75, 1.0)
    ax.set_ylim(_FLOOR - 0.02, 0.27)
    ax.axhline(0.0, color="0.8", lw=0.8)
    ax.set_xlabel("duty factor β")
    ax.set_ylabel("minimum longitudinal margin (strides)")
    ax.set_title(
        "Learned gaits against Table I (deterministic policy, every seed)\n"
        f"margins below {_FLOOR} (or -inf) are drawn at {_FLOOR}",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def _scatter_points(ax: Any, runs: Sequence[RunRecord], floor: float) -> None:
    methods = sorted({r.group_key[:4] for r in runs})  # one colour per method, any beta
    markers = "o^sDvP*X"
    for k, method in enumerate(methods):
        pts = [p for r in runs if r.group_key[:4] == method for p in r.evaluation["points"]]
        jitter = (k - (len(methods) - 1) / 2) * min(0.0015, 0.012 / max(len(methods), 1))
        ax.scatter(
            [p["beta"] + jitter for p in pts],
            [floor if p["margin"] is None else max(p["margin"], floor) for p in pts],
            s=14,
            marker=markers[k % len(markers)],
            alpha=0.6,
            label=_label((*method, "")),
            zorder=3,
        )


_CURVE_POINTS = 17
"""Betas of the dense oracle curve, from ``1 - 1/n`` to 0.99."""
_DENSE_CURVE_MAX_SEQUENCES = 120
"""Draw the oracle's optimum on a dense beta grid when a morphology has at most this many
creeping sequences (hexapods: 120 LPs per beta); above it (octopods: 5040) only at the
evaluated betas, from the optima stored in the runs."""


def _runner_up(n: int, geometry: Any, beta: float, best: float) -> float:
    """The best optimum of a sequence that is not among the best ones (NaN if none)."""
    from creep_env.oracle import rank_sequences

    for r in rank_sequences(n, beta, geometry):
        if r.status == "optimal" and r.margin is not None and best - r.margin > 1e-9:
            return float(r.margin)
    return math.nan


def _oracle_curve(
    n: int, geometry: Any, rs: Sequence[RunRecord]
) -> tuple[list[float], list[float], list[str]]:
    """The oracle's best margin over beta for ``n`` legs and ``geometry``, and its best
    sequences: dense where the oracle is cheap, else the optima the runs' evaluations
    stored."""
    import numpy as np

    from agents.evaluate import oracle_best

    if math.factorial(n - 1) <= _DENSE_CURVE_MAX_SEQUENCES:
        grid = [float(x) for x in np.linspace(1.0 - 1.0 / n, 0.99, _CURVE_POINTS)]
        answers = [oracle_best(n, geometry, b) for b in grid]
        xs = [b for b, a in zip(grid, answers, strict=True) if a.margin is not None]
        ys = [a.margin for a in answers if a.margin is not None]
        return xs, ys, sorted({q for a in answers for q in a.sequences})
    points = [p for r in rs for p in r.evaluation["points"]]
    stored = sorted({(float(p["beta"]), float(p["optimum"])) for p in points})
    seqs = sorted({q for p in points for q in p.get("best_sequences", [])})
    return [b for b, _ in stored], [m for _, m in stored], seqs


def _plot_margin_vs_beta_oracle(runs: Sequence[RunRecord], path: Path) -> None:
    """The oracle's best margin against beta for every (legs, body) among the runs, its
    best sequences named, and every run's evaluated points."""
    with needs_extra("train", "drawing figures"):
        import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from agents.config import config_from_dict
    from agents.evaluate import make_task

    fig, ax = plt.subplots(figsize=(8.0, 5.0))
    bodies: dict[tuple[int, Any], list[RunRecord]] = defaultdict(list)
    for r in runs:
        task = make_task(config_from_dict(r.config, str(r.run_dir / "config.yaml")))
        bodies[(task.n_legs, task.geometry)].append(r)
    lows, highs = [], []
    for (n, geometry), rs in sorted(bodies.items(), key=lambda kv: kv[0][0]):
        xs, ys, seqs = _oracle_curve(n, geometry, rs)
        if math.factorial(n - 1) <= _DENSE_CURVE_MAX_SEQUENCES:
            second = [_runner_up(n, geometry, b, m) for b, m in zip(xs, ys, strict=True)]
            ax.plot(xs, second, color="0.5", ls=":", lw=1.0,
                    label=f"oracle, {n} legs: the best other sequence")  # fmt: skip
        shown = ", ".join(seqs[:4]) + (f" + {len(seqs) - 4} more" if len(seqs) > 4 else "")
        dots = "." if len(xs) < _CURVE_POINTS else None
        ax.plot(xs, ys, "k-" if n == 6 else "k--", lw=1.2, marker=dots,
                label=f"oracle, {n} legs: {shown}")  # fmt: skip
        lows.append(min(ys))
        highs.append(max(ys))
    floor = round(min(lows) - 0.5, 1)
    _scatter_points(ax, runs, floor)
    ax.set_xlim(min(1.0 - 1.0 / n for n, _ in bodies) - 0.01, 1.0)
    ax.set_ylim(floor - 0.02, max(highs) + 0.05)
    ax.set_xlabel("duty factor β")
    ax.set_ylabel("minimum longitudinal margin (strides)")
    ax.set_title(
        "Learned gaits against the oracle's optimum (deterministic policy, every seed)\n"
        f"margins below {floor:g} (or -inf) are drawn at {floor:g}",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_learning_curves(runs: Sequence[RunRecord], path: Path) -> None:
    """Worst margin / optimum against env steps: median and interquartile band per group."""
    with needs_extra("train", "drawing figures"):
        import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    quadrupeds = all(r.n_legs == 4 for r in runs)
    panels = sorted({r.group_key[4] for r in runs})
    ncol = min(len(panels), 3)
    nrow = math.ceil(len(panels) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.4 * nrow), squeeze=False)
    for ax, beta in zip(axes.flat, panels, strict=False):
        keys = sorted({r.group_key for r in runs if r.group_key[4] == beta})
        for key in keys:
            curves = [
                (
                    np.array([float(row["env_steps"]) for row in r.curve]),
                    np.array([float(row["ratio_min"]) for row in r.curve]),
                )
                for r in runs
                if r.group_key == key and r.curve and int(r.evaluation["env_steps"]) > 0
            ]
            if not curves:
                continue
            hi = max(c[0][-1] for c in curves)
            grid = np.linspace(0.0, hi, 100)
            ys = np.array([np.interp(grid, x, np.maximum(y, -1.0)) for x, y in curves])
            med = np.median(ys, axis=0)
            (line,) = ax.plot(grid, med, lw=1.3, label=f"{_label(key)} n={len(curves)}")
            ax.fill_between(
                grid,
                np.percentile(ys, 25, axis=0),
                np.percentile(ys, 75, axis=0),
                color=line.get_color(),
                alpha=0.2,
            )
        ax.axhline(0.99, color="k", lw=0.7, ls=":")
        ax.set_ylim(-1.05, 1.05)
        ax.set_title(f"β = {beta}", fontsize=9)
        ax.set_xlabel("env steps")
        ax.set_ylabel("margin / (β − 3/4), worst β" if quadrupeds else "margin / optimum, worst β")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, loc="lower right")
        else:
            ax.text(0.5, 0.5, "no learning curve\n(oracle only)", ha="center",
                    transform=ax.transAxes)  # fmt: skip
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    fig.suptitle("Learning curves: median over seeds, band = 25th-75th percentile", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _joined(xs: Sequence[float]) -> str:
    return "/".join(f"{x:.6g}" for x in xs)


def write_run_tables(runs: Sequence[RunRecord], out: OutputSet) -> None:
    """``runs.csv`` (one row per run; ``phi`` and ``gamma`` of the gait at the first
    evaluation beta) and ``curves.csv`` (every learning-curve row), the data behind the
    table and the figures."""
    import csv
    import io

    def table(header: list[str], rows: list[list[Any]]) -> str:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
        return buf.getvalue()

    head = ["name", "variant", "algo", "encoding", "beta", "seed"]
    run_rows, curve_rows = [], []
    for r in sorted(runs, key=lambda r: (r.group_key, int(r.config["seed"]))):
        key = [*r.group_key[:1], r.variant, *r.group_key[2:], int(r.config["seed"])]
        ev = r.evaluation
        first = ev["points"][0] if ev["points"] else {}
        gait = first.get("gait") or {"phi": [], "gamma": []}  # walking: maybe no cycle
        run_rows.append(
            [*key, int(ev["success"]), ev["ratio_min"], "/".join(ev["sequences"]),
             ev.get("steps_to_success"), ev.get("wall_to_success"), ev["env_steps"],
             ev["wall_time"], _joined(gait["phi"]), _joined(gait["gamma"]), str(r.run_dir),
             config_hash(r.config)]
        )  # fmt: skip
        for row in r.curve:
            curve_rows.append([*key, row["env_steps"], row["wall_time"], row["ratio_min"]])
    out.text(
        "runs.csv",
        table(
            [*head, "success", "ratio_min", "sequences", "steps_to_success",
             "wall_to_success", "env_steps", "wall_time", "phi", "gamma", "run_dir",
             "config_hash"],
            run_rows,
        ),
    )  # fmt: skip
    out.text("curves.csv", table([*head, "env_steps", "wall_time", "ratio_min"], curve_rows))


def compare_runs(
    paths: Sequence[str | Path], out: str | Path, *, figures: bool = True
) -> list[GroupSummary]:
    """Find the finished runs under ``paths`` and write the comparison into ``out``."""
    dirs = find_runs(paths)
    if not dirs:
        raise RunError(
            f"no finished runs under {', '.join(map(str, paths))} (a run is finished when "
            "its evaluation.json exists)"
        )
    cwd = Path.cwd()
    runs = [load_run(d.relative_to(cwd) if d.is_relative_to(cwd) else d) for d in dirs]
    summaries = summarise(runs)  # also labels the variants the figures use
    md = "# Comparison\n\n" + markdown_table(summaries)
    if all(r.n_legs == 4 for r in runs):
        success = (
            "\nSuccess: the deterministic gait is the crawl (1423) with margin >= 99% of "
            "beta - 3/4 at every evaluation beta."
        )
    else:
        success = (
            "\nSuccess: the deterministic gait is one of the oracle's best sequences for the "
            "run's legs and body (the crawl 1423 for the quadruped) with margin >= 99% of "
            "the oracle's optimum at every evaluation beta."
        )
    md += success + (
        " Margin / optimum is the worst over the "
        "evaluation betas of each run. Steps and wall time to 99%: first learning-curve "
        "evaluation meeting the success criterion, over the seeds that met it.\n"
    )
    md += (
        "Config hash: the first 12 hex digits of the SHA-256 of the resolved config "
        "without its seed (`runs.csv` gives each run's, seed included, as in sweep.json).\n"
    )
    # one set: a kill while the figures are drawn leaves the previous set as it was
    outputs = OutputSet(out, stale=FIGURES)
    try:
        outputs.text("compare.md", md)
        outputs.json("compare.json", {"groups": [s.to_dict() for s in summaries]})
        write_run_tables(runs, outputs)
        if figures:
            plot_margin_vs_beta(runs, outputs.path(FIGURES[0]))
            plot_learning_curves(runs, outputs.path(FIGURES[1]))
        outputs.commit()
    finally:
        outputs.discard()
    return summaries


FIGURES = ("margin_vs_beta.png", "learning_curves.png")
"""The figures of a comparison (removed from ``out`` by a comparison without them)."""
