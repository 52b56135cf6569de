"""``creep train | evaluate | baseline | compare | demo``: the agents of ``agents/``.

The handlers import ``agents`` (and through it torch and stable-baselines3) lazily,
so the core commands work without the ``[train]`` extra.
"""

from __future__ import annotations

import argparse
import os
import shutil
from pathlib import Path
from typing import Any

__all__ = ["register"]

_DEMO_MARKER = ".creep-demo"


class AgentsCommandError(ValueError):
    """A bad command-line argument of the agents commands (one line, exit status 2)."""


def _need_train_extra() -> None:
    from creep_env.extras import require

    require("train", "this command", "stable_baselines3", "torch", "yaml", "tqdm", "matplotlib")


def _argv(args: argparse.Namespace) -> list[str]:
    """The command as parsed (equivalent to what was typed, also when ``main`` is called
    with an argument list instead of ``sys.argv``)."""
    out = ["creep", args.command]
    if getattr(args, "algo", None) and args.command == "baseline":
        out.append(args.algo)
    for opt in ("config", "seed", "out", "resume"):
        value = getattr(args, opt, None)
        if value is not None:
            out += [f"--{opt}", str(value)]
    for item in getattr(args, "set", None) or []:
        out += ["--set", item]
    if getattr(args, "quiet", False):
        out.append("--quiet")
    return out


def _load(args: argparse.Namespace, algo: str | None = None) -> Any:
    from agents.config import load_config, parse_override

    overrides = dict(parse_override(s) for s in (args.set or []))
    if args.seed is not None:
        if args.seed < 0:
            raise AgentsCommandError(f"--seed must be >= 0, got {args.seed}")
        overrides["seed"] = args.seed
    if algo is not None:
        overrides["algo"] = algo
    from agents.preflight import check_budgets

    cfg = load_config(_config_file(args.config), overrides)
    check_budgets(cfg, args.config)  # before the run folder exists
    return cfg


def _config_file(ref: str) -> Path:
    """--config as a file: a path, or the name of a maintained config (shipped or here).
    A missing *.yaml path is left to ``load_config``, which says it cannot read it."""
    from creep_env.config_files import ConfigNotFoundError, find_config, resolve_config

    if find_config(ref) is None and Path(ref).suffix in (".yaml", ".yml"):
        return Path(ref)
    try:
        return resolve_config(ref)
    except ConfigNotFoundError as exc:
        raise AgentsCommandError(f"--config {exc}") from None


def _default_out(cfg: Any) -> Path:
    return Path("runs") / str(cfg.name) / f"seed_{cfg.seed}"


def _print_evaluation(ev: dict[str, Any], run_dir: Path) -> None:
    from agents.evaluate import markdown_points
    from agents.walk import episodes_markdown

    walking = "episodes" in ev  # the walking env's evaluation (agents.walk)
    print(episodes_markdown(ev) if walking else markdown_points(ev["points"]), end="")
    verdict = "success" if ev["success"] else "no success"
    reached = (
        f"; met the criterion at {ev['steps_to_success']:,} env steps, "
        f"{ev['wall_to_success']:.1f} s"
        if ev.get("steps_to_success") is not None
        else ""
    )
    print(
        f"{verdict}: worst margin / optimum {ev['ratio_min']:.4f} over {len(ev['points'])} "
        f"beta(s), {ev['env_steps']:,} env steps, {ev['wall_time']:.1f} s{reached}"
    )
    print(f"run folder: {run_dir}")


def _recorded(run: Path, flag: str = "") -> Any:
    """The config a run folder was made with (complete, checked: ``recorded_config``)."""
    from agents.config import config_from_dict
    from agents.runs import recorded_config

    data = recorded_config(run)
    if data is None:
        raise AgentsCommandError(f"{flag}{run}: no config.yaml there (not a run folder)")
    return config_from_dict(data, str(run / "config.yaml"))


def _loaded_source(run: Path, cfg: Any, load: Any) -> Any:
    """``load(run, cfg)`` (``agents.evaluate.load_source``), with a torn or edited
    ``model.zip`` / ``best_action.json`` as one line naming the file."""
    from agents.config import RL_ALGOS

    name = "model.zip" if cfg.algo in RL_ALGOS else "best_action.json"
    try:
        return load(run, cfg)
    except ValueError as exc:
        if f"no {name}" in str(exc):
            raise
        why = " ".join(str(exc).split())[:120]
    except Exception as exc:  # torch's and zipfile's many error types for a torn file
        why = " ".join(str(exc).split())[:120] or type(exc).__name__
    raise AgentsCommandError(f"{run / name}: cannot be loaded (torn or edited?): {why}")


def _cmd_train(args: argparse.Namespace) -> int:
    _need_train_extra()
    from agents.train import train

    if args.resume is not None:
        if args.config or args.set or args.seed is not None or args.out:
            raise AgentsCommandError(
                "--resume DIR takes the config from DIR/config.yaml; drop --config, --seed, "
                "--set and --out"
            )
        run = Path(args.resume)
        cfg = _recorded(run, "--resume ")
        ev = train(cfg, run, argv=_argv(args), resume=True, quiet=args.quiet)
    else:
        if not args.config:
            raise AgentsCommandError("--config FILE is required (or --resume DIR)")
        cfg = _load(args)
        from agents.config import RL_ALGOS

        if cfg.algo not in RL_ALGOS:
            raise AgentsCommandError(
                f"{args.config} is a {cfg.algo} config: use `creep baseline {cfg.algo}`"
            )
        run = Path(args.out) if args.out else _default_out(cfg)
        ev = train(cfg, run, argv=_argv(args), resume=False, quiet=args.quiet)
    _print_evaluation(ev, run)
    return 0


def _cmd_baseline(args: argparse.Namespace) -> int:
    _need_train_extra()
    from agents.baselines import run_baseline

    cfg = _load(args, algo=args.algo)
    run = Path(args.out) if args.out else _default_out(cfg)
    ev = run_baseline(cfg, run, argv=_argv(args), quiet=args.quiet)
    _print_evaluation(ev, run)
    return 0


def _cmd_evaluate(args: argparse.Namespace) -> int:
    _need_train_extra()
    import json

    from agents.evaluate import (
        evaluate_points,
        load_source,
        make_task,
        markdown_points,
        plot_gaits,
        summary_of,
    )
    from agents.runs import OutputSet

    run = Path(args.run_dir)
    cfg = _recorded(run)
    if cfg.walking:
        return _evaluate_walk(args, run, cfg)
    betas = args.beta if args.beta else cfg.eval_betas()
    for b in betas:
        if not 0.75 < b < 1.0:
            raise AgentsCommandError(f"--beta {b}: must be in (0.75, 1) (creeping gaits)")
    source = _loaded_source(run, cfg, load_source)
    task = make_task(cfg)
    points = evaluate_points(source, task, betas, cfg.eval.success_fraction)
    out = Path(args.out) if args.out else run / "evaluate"
    data = {"run_dir": str(run), **summary_of(points), "points": points}
    outputs = OutputSet(out, stale=["gait.png"])  # one set: never new tables, old figure
    try:
        outputs.json("evaluate.json", data)
        outputs.text("evaluate.md", markdown_points(points))
        if not args.no_figure:
            plot_gaits(task, points, outputs.path("gait.png"))
        outputs.commit()
    finally:
        outputs.discard()
    if args.json:
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print(markdown_points(points), end="")
        print(
            f"success at {sum(p['success'] for p in points)}/{len(points)} betas; written to {out}"
        )
    return 0


def _evaluate_walk(args: argparse.Namespace, run: Path, cfg: Any) -> int:
    import json

    from agents.walk import episodes_markdown, evaluate_run

    if args.beta:
        raise AgentsCommandError("--beta: a walking run is evaluated at its env.beta")
    out = Path(args.out) if args.out else run / "evaluate"
    data = evaluate_run(run, cfg, out)
    if args.json:
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print(episodes_markdown(data), end="")
        print(f"success: {data['success']} ({data['scored_starts']} starts); written to {out}")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    _need_train_extra()
    from agents.compare import compare_runs, markdown_table

    out = Path(args.out)
    summaries = compare_runs(args.run_dirs, out, figures=not args.no_figures)
    print(markdown_table(summaries), end="")
    print(f"written to {out}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    _need_train_extra()
    from agents.baselines import run_baseline
    from agents.compare import compare_runs, markdown_table
    from agents.config import check_runnable, load_config
    from agents.preflight import check_budgets
    from agents.train import train

    out = Path(args.out)
    if out.exists() and not (out / _DEMO_MARKER).exists():
        raise AgentsCommandError(
            f"--out {out} exists and is not a demo folder; choose another --out"
        )
    # everything that can be checked is, before the previous demo is removed
    config = _config_file(args.config)
    cfg = load_config(config, {"seed": args.seed})
    oracle = load_config(config, {"seed": args.seed, "algo": "oracle"})
    check_runnable(cfg, str(config))
    check_budgets(cfg, str(config))
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    (out / _DEMO_MARKER).write_text("written by creep demo; removed by the next demo\n")
    print(f"demo: training {config} (seed {cfg.seed}, {cfg.total_steps:,} env steps)")
    ev = train(cfg, out / "ppo", argv=_argv(args), quiet=args.quiet)
    _print_evaluation(ev, out / "ppo")
    run_baseline(oracle, out / "oracle", argv=_argv(args), quiet=True)
    summaries = compare_runs([out / "ppo", out / "oracle"], out / "compare")
    print()
    print(markdown_table(summaries), end="")
    print(f"comparison with the analytic optimum written to {out / 'compare'}")
    return 0 if ev["success"] else 1


def _add_run_args(p: argparse.ArgumentParser, need_config: bool) -> None:
    """Add the arguments ``train`` and ``baseline`` share (config, seed, overrides, folder)."""
    p.add_argument(
        "--config", required=need_config, help="experiment config: a YAML file or a name (default)"
    )
    p.add_argument("--seed", type=int, default=None, help="seed (overrides the config)")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a config key, e.g. --set ppo.learning_rate=1e-3 (repeatable)",
    )
    p.add_argument("--out", default=None, help="run folder (default runs/NAME/seed_N)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _add_train(sub: Any) -> None:
    """Add ``creep train``: PPO from a config into a run folder (``--resume`` continues one)."""
    p = sub.add_parser(
        "train",
        help="train PPO from a config into a run folder",
        description="Train PPO (stable-baselines3) on creep_env/CreepingGait-v0. The run "
        "folder gets the resolved config, the command, checkpoints, TensorBoard logs, the "
        "learning curve (progress.csv), the model and the final evaluation.",
    )
    _add_run_args(p, need_config=False)
    p.add_argument("--resume", metavar="DIR", default=None, help="continue the run in DIR")
    p.set_defaults(handler=_cmd_train)


def _add_baseline(sub: Any) -> None:
    """Add ``creep baseline``: the non-learning references, with a run folder like train's."""
    p = sub.add_parser(
        "baseline",
        help="random search, CMA-ES or the exact oracle, with a run folder like train's",
    )
    p.add_argument("algo", choices=("random", "cma", "oracle"), help="which baseline")
    _add_run_args(p, need_config=True)
    p.set_defaults(handler=_cmd_baseline)


def _add_evaluate(sub: Any) -> None:
    """Add ``creep evaluate``: one run's deterministic policy over beta."""
    p = sub.add_parser(
        "evaluate",
        help="the deterministic policy's gait at each beta, with its margin and gaps",
        description="Evaluate a run's deterministic policy: sequence, gait name, margin, "
        "gap to beta - 3/4 and to its sequence's Table I value, and a figure of the gait "
        "next to Eq. 78's. Writes evaluate.json, evaluate.md and gait.png.",
    )
    p.add_argument("run_dir", help="run folder of creep train or creep baseline")
    p.add_argument("--beta", type=float, nargs="+", help="duty factors (default: the config's)")
    p.add_argument("--out", default=None, help="output folder (default RUN_DIR/evaluate)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--no-figure", action="store_true", help="skip gait.png")
    p.set_defaults(handler=_cmd_evaluate)


def _add_compare(sub: Any) -> None:
    """Add ``creep compare``: one table and figures over many runs and seeds."""
    p = sub.add_parser(
        "compare",
        help="one table and figures over runs and seeds",
        description="Find finished runs in and below the given folders and write compare.md, "
        "compare.json, margin_vs_beta.png and learning_curves.png.",
    )
    p.add_argument("run_dirs", nargs="+", help="run folders, or folders holding run folders")
    p.add_argument("--out", default=os.path.join("runs", "compare"), help="output folder")
    p.add_argument("--no-figures", action="store_true", help="tables only")
    p.set_defaults(handler=_cmd_compare)


def _add_demo(sub: Any) -> None:
    """Add ``creep demo``: the main job (train, evaluate, compare with the optimum)."""
    p = sub.add_parser(
        "demo",
        help="the main job: train the default config, evaluate, compare with the optimum",
    )
    p.add_argument("--config", default="default", help="config file or name (default: default)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=os.path.join("runs", "demo"))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(handler=_cmd_demo)


def register(sub: Any) -> None:
    """Add ``train``, ``evaluate``, ``baseline``, ``compare`` and ``demo`` to ``creep``."""
    _add_train(sub)
    _add_baseline(sub)
    _add_evaluate(sub)
    _add_compare(sub)
    _add_demo(sub)
