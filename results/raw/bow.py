"""How straight a contextual raw policy's mean gait is over beta: the phase error of the
touchdowns of legs 3 and 4 at each grid beta (results/raw/rounds/01-the-raw-encoding.md).

Run from the repository root: ``.venv/bin/python results/raw/bow.py RUN_DIR ...``
(``results/raw/make.sh`` writes its output to ``results/raw/bow.md``). For each finished
contextual run (its ``model.zip`` and ``evaluation.json``) and each beta of its
evaluation grid: the deterministic action (the policy's mean, clipped, as `creep
evaluate` takes it), its phases of legs 3 and 4 (``phase_actions: wrap``) minus those of
the oracle's optimal gait of sequence 1423 at that beta (an analysis of the answer, not
an input to any agent), in units of 1e-4 cycles (negative: early, the gentle side of the
kink; positive: late, past the cliff), and the evaluation's margin / optimum. Each
run's last checkpoints are listed too (``--every K``: every K-th), to show how the
error's profile over beta forms.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from creep_env.oracle import optimise_sequence

UNIT = 1e-4


def phase_errors(model_zip: Path, betas: NDArray[np.float64]) -> NDArray[np.float64]:
    """Phases of legs 2-4 of the mean action at ``betas`` minus the optimal crawl's."""
    from stable_baselines3 import PPO

    model = PPO.load(str(model_zip), device="cpu")
    act, _ = model.predict(betas.reshape(-1, 1).astype(np.float32), deterministic=True)
    phi = ((np.asarray(act, dtype=np.float64)[:, :3] + 1.0) / 2.0) % 1.0
    best = []
    for b in betas:
        opt = optimise_sequence("1423", float(b)).gait
        assert opt is not None
        best.append(np.asarray(opt.phi, dtype=np.float64)[1:4])
    err: NDArray[np.float64] = phi - np.array(best)
    return err


def row(label: str, err: NDArray[np.float64], leg: int) -> str:
    return f"| {label} | " + " | ".join(f"{x / UNIT:+.1f}" for x in err[:, leg - 2]) + " |"


def main(runs: list[Path], every: int) -> None:
    print("# The profile over beta of contextual raw policies' phase errors\n")
    print("`.venv/bin/python results/raw/bow.py RUNS` (docstring: the method). Phase of the")
    print("mean action minus the optimal crawl's, in 1e-4 cycles (negative: early).\n")
    for run in runs:
        ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
        betas = np.array([p["beta"] for p in ev["points"]], dtype=np.float64)
        ratios = [p["ratio"] for p in ev["points"]]
        cks = sorted(
            (run / "checkpoints").glob("step_*.zip"),
            key=lambda p: int(re.findall(r"step_(\d+)", p.name)[0]),
        )
        shown = cks[::-1][:: max(1, every)][:3][::-1]
        print(f"## {run}\n")
        print("| env steps: leg | " + " | ".join(f"{b:.2f}" for b in betas) + " |")
        print("|---|" + "---|" * len(betas))
        for ck in shown:
            step = re.findall(r"step_(\d+)", ck.name)[0]
            err = phase_errors(ck, betas)
            for leg in (3, 4):
                print(row(f"{int(step):,}: leg {leg}", err, leg))
        err = phase_errors(run / "model.zip", betas)
        for leg in (3, 4):
            print(row(f"final: leg {leg}", err, leg))
        cells = " | ".join("-inf" if r is None else f"{r:.4f}" for r in ratios)
        print(f"| final: margin / optimum | {cells} |\n")


if __name__ == "__main__":
    args = sys.argv[1:]
    k = 1
    if args[:1] == ["--every"]:
        k, args = int(args[1]), args[2:]
    main([Path(p) for p in args], k)
