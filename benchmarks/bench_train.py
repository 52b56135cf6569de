"""Speed and success of the best PPO configuration on this machine (issue 4 goals).

Run ``python benchmarks/bench_train.py`` (``--quick``: two seeds at beta 0.80 only;
``--config results/experiment/configs/ppo_ordered_sb3_defaults.yaml`` for the SB3-default control).
Each run is a full ``creep train`` of ``configs/ppo_ordered.yaml`` in a temporary
folder, one after the other, with one torch thread. It prints, per run, the learned
sequence, the worst margin / (beta - 3/4), the env steps and wall time at which the
learning curve first met the success criterion, and the run's wall time; then the goals
and pass/fail:

* success (sequence 1423 and margin >= 0.99 (beta - 3/4)) in >= 90% of the runs at
  every beta;
* within 300k env steps and 3 minutes of wall time per run.

Wall times depend on what else the machine runs; the committed table in
``results/README.md`` gives those of the committed experiment.
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

import torch

from agents.config import load_config
from agents.train import train

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "ppo_ordered.yaml"
MAX_STEPS = 300_000
MAX_WALL = 180.0
MIN_SUCCESS = 0.9


def main() -> int:
    """Run the benchmark; exit status 1 if a goal is missed."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="two seeds at beta 0.80")
    parser.add_argument("--seeds", type=int, default=3, help="seeds per beta")
    parser.add_argument("--betas", type=float, nargs="+", default=[0.80, 0.85, 0.90, 0.95])
    parser.add_argument("--config", type=Path, default=CONFIG, help="a fixed-beta PPO config")
    args = parser.parse_args()
    betas = [0.80] if args.quick else args.betas
    seeds = 2 if args.quick else args.seeds
    torch.set_num_threads(1)
    print(f"{platform.processor() or platform.machine()}, torch {torch.__version__}, 1 thread")
    print(f"config {args.config.name}; {seeds} seed(s) at beta {', '.join(map(str, betas))}")
    print(f"{'beta':>5} {'seed':>4} {'seq':>5} {'ratio':>7} {'steps to 99%':>12} "
          f"{'s to 99%':>8} {'steps':>7} {'wall s':>7} {'steps/s':>8}")  # fmt: skip
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for beta in betas:
            wins = 0
            for seed in range(seeds):
                cfg = load_config(
                    CONFIG, {"env.beta": beta, "seed": seed, "log.tensorboard": False}
                )
                t0 = time.perf_counter()
                ev = train(cfg, Path(tmp) / f"{beta}_{seed}", argv=["bench_train"], quiet=True)
                wall = time.perf_counter() - t0
                wins += bool(ev["success"])
                s99 = ev["steps_to_success"]
                w99 = ev["wall_to_success"]
                print(
                    f"{beta:5.2f} {seed:4d} {'/'.join(ev['sequences']):>5} {ev['ratio_min']:7.4f} "
                    f"{'-' if s99 is None else f'{s99:,}':>12} "
                    f"{'-' if w99 is None else f'{w99:.1f}':>8} {ev['env_steps']:7,} "
                    f"{wall:7.1f} {ev['env_steps'] / wall:8.0f}",
                    flush=True,
                )
                ok &= ev["env_steps"] <= MAX_STEPS and wall <= MAX_WALL
            rate = wins / seeds
            ok &= rate >= MIN_SUCCESS
            print(f"beta {beta:.2f}: success {wins}/{seeds} (goal >= {MIN_SUCCESS:.0%})")
    print(f"goals: success >= {MIN_SUCCESS:.0%} at every beta, <= {MAX_STEPS:,} env steps and "
          f"<= {MAX_WALL:.0f} s per run: {'PASS' if ok else 'FAIL'}")  # fmt: skip
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
