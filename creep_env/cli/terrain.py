"""``creep terrain``: generate a terrain, solve its exact oracle, replay the oracle's walk.

* ``creep terrain generate --seed S [--density D]``: the terrain (and the start
  posture) ``creep_env/CreepingGaitTerrain-v0`` draws for seed S, as JSON.
* ``creep terrain oracle TERRAIN.json``: the MILP oracle (``creep_env.terrain_oracle``)
  from the file's start posture (or the env's start for ``--seed``); prints the value,
  the certificate and writes the plan with ``--out``.
* ``creep terrain replay ORACLE.json``: walks the plan in the env with exact steps and
  prints the episode return next to the oracle's value (they agree to 1e-9).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

__all__ = ["register"]

_SETTINGS = ("beta", "warmup", "window")


def _read_json(path: str) -> Any:
    try:
        if path == "-":
            text = sys.stdin.read()
        else:
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not JSON (line {exc.lineno}: {exc.msg})") from None


def _env(args: argparse.Namespace, density: float) -> Any:
    from creep_env.envs.terrain import CreepingGaitTerrainEnv

    return CreepingGaitTerrainEnv(
        beta=args.beta, warmup=args.warmup, window=args.window, density=density
    )


def _cmd_generate(args: argparse.Namespace) -> int:
    env = _env(args, args.density)
    env.reset(seed=args.seed)
    out = {
        "terrain": env.terrain.to_dict(),
        "start": [float(v) for v in env.walk.state.p[0]],
        "seed": args.seed,
        "density": args.density,
        **{k: getattr(args, k) for k in _SETTINGS},
    }
    print(json.dumps(out))
    return 0


def _terrain_and_start(args: argparse.Namespace) -> tuple[Any, list[float]]:
    from creep_env.terrain import Terrain

    data = _read_json(args.file)
    if isinstance(data, dict) and "terrain" in data:
        terrain = Terrain.from_dict(data["terrain"])
        start = data.get("start")
    else:
        terrain, start = Terrain.from_dict(data), None
    if start is None:
        env = _env(args, 0.0)
        env.reset(seed=args.seed)
        start = [float(v) for v in env.walk.state.p[0]]
    if not isinstance(start, list) or len(start) != 4:
        raise ValueError("'start' must list 4 foot positions (body x at t = 0)")
    return terrain, [float(v) for v in start]


def _cmd_oracle(args: argparse.Namespace) -> int:
    from creep_env.terrain_oracle import solve_terrain

    terrain, start = _terrain_and_start(args)
    if not 2 <= args.steps <= 200:
        raise ValueError(f"--steps {args.steps} is outside [2, 200]")
    res = solve_terrain(
        terrain,
        start,
        beta=args.beta,
        warmup=args.warmup,
        window=args.window,
        steps=args.steps,
        time_limit=args.time_limit,
    )
    record = {**res.to_dict(), "terrain": terrain.to_dict()}
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            json.dump(record, fh)
    if args.json:
        print(json.dumps(record))
        return 0 if res.status == "optimal" else 1
    print(f"oracle value         {res.value:+.12f}   ({res.status}, MILP gap 0)")
    print(f"steps in the plan    {len(res.plan)}   (slots {res.steps})")
    print(f"solve time           {res.seconds:.1f} s, {res.nodes} nodes")
    print(f"final LP duality gap {res.duality_gap:.1e}")
    return 0 if res.status == "optimal" else 1


def _cmd_replay(args: argparse.Namespace) -> int:
    from creep_env.envs.terrain import CreepingGaitTerrainEnv
    from creep_env.terrain import Terrain
    from creep_env.terrain_oracle import OracleResult, replay_plan

    data = _read_json(args.file)
    if not isinstance(data, dict) or "terrain" not in data:
        raise ValueError(f"{args.file} is not an oracle file (creep terrain oracle --out)")
    res = OracleResult.from_dict(data)
    terrain = Terrain.from_dict(data["terrain"])
    s = res.settings
    env = CreepingGaitTerrainEnv(beta=s["beta"], warmup=s["warmup"], window=s["window"])
    env.reset(options={"terrain": terrain, "positions": s["start"]})
    ret, info = replay_plan(env, res.plan)
    want = max(res.value, env.task.margin_floor)
    diff = ret - want
    if args.json:
        print(json.dumps({"return": ret, "oracle": want, "difference": diff, "fell": info["fell"]}))
    else:
        print(f"episode return       {ret:+.12f}   (fell: {'yes' if info['fell'] else 'no'})")
        print(f"oracle value         {want:+.12f}")
        print(f"difference           {diff:+.1e}")
    return 0 if math.isfinite(diff) and abs(diff) <= 1e-9 else 1


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--beta", type=float, default=0.9, help="duty factor of a unit walk (0.9)")
    p.add_argument("--warmup", type=float, default=6.0, help="unscored time (6)")
    p.add_argument("--window", type=float, default=6.0, help="scored time (6)")
    p.add_argument("--seed", type=int, default=0, help="seed of the env's start posture (0)")


def register(sub: Any) -> None:
    """Add ``terrain`` (generate, oracle, replay) to the ``creep`` parser."""
    p = sub.add_parser(
        "terrain",
        help="rough-ground walking: terrains, the exact oracle, its replay",
        description="creep_env/CreepingGaitTerrain-v0's terrains, the MILP oracle of one "
        "terrain (zero gap, HiGHS) and the replay of its walk in the env (docs/terrain.md).",
    )
    cmds = p.add_subparsers(dest="terrain_command", metavar="SUBCOMMAND", required=True)
    g = cmds.add_parser("generate", help="the terrain and start of a seed, as JSON")
    _common(g)
    g.add_argument("--density", type=float, default=0.2, help="forbidden fraction (0.2)")
    g.set_defaults(handler=_cmd_generate)
    o = cmds.add_parser("oracle", help="solve a terrain's oracle (MILP, zero gap)")
    o.add_argument("file", help="terrain JSON (or creep terrain generate's output), - for stdin")
    _common(o)
    o.add_argument("--steps", type=int, default=32, help="step slots, 2-200 (32)")
    o.add_argument("--time-limit", type=float, default=None, help="seconds for HiGHS")
    o.add_argument("--out", default=None, help="write the oracle file (for replay) here")
    o.add_argument("--json", action="store_true", help="print the oracle file as JSON")
    o.set_defaults(handler=_cmd_oracle)
    r = cmds.add_parser("replay", help="walk an oracle's plan in the env")
    r.add_argument("file", help="oracle JSON (creep terrain oracle --out)")
    r.add_argument("--json", action="store_true", help="print return, oracle, difference, fell")
    r.set_defaults(handler=_cmd_replay)
