"""Speed of the MuJoCo experiments: Definition 3 probes, walking rollouts, frames.

Run ``python benchmarks/bench_physics.py`` (``--quick`` for a shorter run, ``--json``
for machine-readable output). Timings are the best of several repeats on whatever
machine runs it; they are not part of the test suite. Measured:

* one probe (Definition 3 experiment: 0.2 s of loading, then a hold of 0.5-5 s scaled
  to the margin) on random (gait, time) pairs, reusing one built model, and the cost
  of building a model;
* a walking rollout of the optimal crawl (Eq. 78, beta = 0.9, 4 s per cycle):
  simulated seconds per wall-clock second (real-time factor);
* one episode of ``creep_env/CreepingGaitMujoco-v0`` (one cycle walked);
* one 640x480 frame with the decor (skipped when no OpenGL backend is available).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from creep_env.envs.mujoco import CreepingGaitMujocoEnv
from creep_env.paper import eq78_gait
from creep_env.physics.cases import random_pairs
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.probe import probe, probe_pose
from creep_env.physics.walk import walk


def best(fn: Callable[[], Any], repeat: int) -> float:
    """Best wall-clock seconds of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bench_probe(n_pairs: int, repeat: int) -> dict[str, float]:
    machine = Machine(MachineSpec.for_legs(4))
    pairs = random_pairs(n_pairs, seed=11)

    def run() -> None:
        for gait, t, _ in pairs:
            probe(gait, t, machine=machine)

    per_probe = best(run, repeat) / n_pairs
    build = best(lambda: Machine(MachineSpec.for_legs(4)), repeat * 3)
    return {"probe_ms": 1e3 * per_probe, "model_build_ms": 1e3 * build, "pairs": n_pairs}


def bench_walk(cycles: float, repeat: int) -> dict[str, float]:
    gait = eq78_gait(0.9)
    machine = Machine(MachineSpec.for_legs(4))
    results = [walk(gait, cycles, machine=machine) for _ in range(repeat)]
    fastest = min(results, key=lambda r: r.wall_time_s)
    return {
        "cycles": cycles,
        "sim_s": fastest.sim_time_s,
        "wall_s": fastest.wall_time_s,
        "real_time_factor": fastest.real_time_factor,
        "steps_per_s": fastest.sim_time_s / machine.spec.timestep_s / fastest.wall_time_s,
    }


def bench_env(repeat: int) -> dict[str, float]:
    env = CreepingGaitMujocoEnv()
    env.reset(seed=0)
    action = env.action_space.sample()

    def episode() -> None:
        env.reset()
        env.step(action)

    return {"episode_ms": 1e3 * best(episode, repeat)}


def bench_frame(repeat: int) -> dict[str, Any]:
    from creep_env.physics.render import FrameRenderer, RenderError

    machine = Machine(MachineSpec.for_legs(4))
    machine.pose(probe_pose(eq78_gait(0.9), 0.45, machine.spec))
    machine.step(20)
    try:
        renderer = FrameRenderer(machine)
    except RenderError as exc:
        return {"frame_ms": None, "skipped": str(exc)}
    with renderer:
        renderer.render()
        ms = 1e3 * best(renderer.render, repeat)
    return {"frame_ms": ms, "backend": os.environ.get("MUJOCO_GL")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer pairs and repeats")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args()
    import mujoco  # after creep_env.physics, which picks the headless GL backend

    n_pairs, repeat, cycles = (50, 2, 1.0) if args.quick else (300, 3, 3.0)
    out = {
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cpus",
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "probe": bench_probe(n_pairs, repeat),
        "walk": bench_walk(cycles, repeat),
        "env": bench_env(repeat),
        "frame": bench_frame(5 * repeat),
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return
    p, w, e, f = out["probe"], out["walk"], out["env"], out["frame"]
    print(f"MuJoCo {out['mujoco']} on {out['machine']}")
    print("| measurement | value |")
    print("|---|---|")
    print(
        "| probe (Def. 3: 0.2 s loading, hold scaled to the margin), per pair | "
        f"{p['probe_ms']:.2f} ms |"
    )
    print(f"| model build (MJCF -> MjModel) | {p['model_build_ms']:.2f} ms |")
    print(
        f"| walking rollout, crawl {w['cycles']:g} cycles x 4 s | "
        f"{w['real_time_factor']:.0f}x real time ({w['steps_per_s']:.0f} steps/s) |"
    )
    print(f"| CreepingGaitMujoco-v0 episode (1 cycle) | {e['episode_ms']:.0f} ms |")
    if f["frame_ms"] is None:
        print(f"| frame 640x480 | skipped: {f['skipped']} |")
    else:
        print(f"| frame 640x480 with decor ({f['backend']}) | {f['frame_ms']:.1f} ms |")


if __name__ == "__main__":
    main()
