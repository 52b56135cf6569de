"""Why a Gaussian policy stops short of the raw encoding's optimum: the offset of the
expected reward's maximiser from the kink, against the exploration std.

Run from the repository root: ``.venv/bin/python results/raw/kink.py [--beta B]
[RUN_DIR ...]`` (``results/raw/make.sh`` writes its output to ``results/raw/kink.md``,
and with ``--beta 0.76`` to ``results/raw/kink_076.md``). At beta = 0.9 (or ``B``)
it takes the oracle's optimal crawl (an analysis of the answer, not an input to any
agent), encodes it as a raw action ``a*`` (``phase_actions="wrap"``) and evaluates the
continued margin (``reward="longitudinal_continued"``, the training reward):

* along the line ``a* + s u``, ``u`` moving the phases of legs 3 and 4 (the two
  touchdowns at a lift-off, i.e. the singular instants) by ``s`` action units
  (``s / 2`` cycles), the reward's slope on each side of the kink;
* for an isotropic Gaussian of std ``sigma`` (action units, all 7 components), the
  shift ``s`` that maximises the expected reward ``E[r(a* + s u + sigma z)]`` (a grid of
  ``s`` with common random numbers), and the deterministic reward at that mean as a
  fraction of the optimum: where the mean of a policy of that std settles.

Each ``RUN_DIR`` given is a finished PPO run: its final std (``exp`` of the policy's log
std, mean over the 7 components) and its deterministic margin / optimum (the worst over
its evaluation betas: for a contextual run over [0.76, 0.98], at 0.76) are listed
beside the prediction for that std.
"""

from __future__ import annotations

import io
import json
import sys
import zipfile
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.oracle import optimise_sequence

BETA = 0.9
N = 4096
SIGMAS = (0.1, 0.03, 0.01, 0.003, 0.001, 0.0003)
SEED = 0


def rewards(env: CreepingGaitVectorEnv, actions: NDArray[np.float64]) -> NDArray[np.float64]:
    """The continued margin of each action (rows), N at a time."""
    env.reset(seed=SEED)
    _, r, _, _, _ = env.step(actions.astype(np.float32))
    return np.asarray(r, dtype=np.float64)


def run_std(run: Path) -> tuple[float, float]:
    """Mean final std and the evaluation's worst margin / optimum of a finished run."""
    import torch

    with zipfile.ZipFile(run / "model.zip") as z:
        state = torch.load(io.BytesIO(z.read("policy.pth")), weights_only=False)
    std = float(state["log_std"].exp().mean())
    ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    return std, float(ev["ratio_min"])


def main(runs: list[Path], beta: float = BETA) -> None:
    env = CreepingGaitVectorEnv(
        N, beta=beta, encoding="raw", reward="longitudinal_continued", phase_actions="wrap"
    )
    best = optimise_sequence("1423", beta)
    assert best.gait is not None and best.margin is not None
    opt = best.margin
    a_star = env.encoding.encode(best.gait).astype(np.float64)
    u = np.zeros_like(a_star)
    u[1:3] = 1.0  # phases of legs 3 and 4 (components 2 and 3 of the action)

    print(f"# The kink of the raw optimum (beta = {beta}, optimum {opt:.4f} strides)\n")
    flag = "" if beta == BETA else f"--beta {beta} "
    print(f"`.venv/bin/python results/raw/kink.py {flag}RUNS` (docstring: the method).\n")
    print("Slope of the continued margin along `u` (legs 3 and 4 moved together):\n")
    print("| shift (cycles) | margin / optimum |\n|---|---|")
    for s in (-0.01, -0.001, 0.0, 0.001, 0.01):
        r = rewards(env, np.tile(a_star + 2.0 * s * u, (N, 1)))[0]
        print(f"| {s:+.3f} | {r / opt:.4f} |")
    print(
        "\nWhere the mean of a Gaussian policy of std sigma settles (the maximiser of the "
        "expected reward along `u`):\n"
    )
    print("| sigma (action units) | offset (cycles) | offset / sigma | margin / optimum |")
    print("|---|---|---|---|")
    rng = np.random.default_rng(SEED)
    pred: list[tuple[float, float]] = []
    for sigma in SIGMAS:
        z = rng.standard_normal((N, a_star.size)) * sigma
        grid = np.linspace(-4.0 * sigma, 1.0 * sigma, 41)
        means = [float(rewards(env, a_star + s * u + z).mean()) for s in grid]
        s_best = float(grid[int(np.argmax(means))])
        det = rewards(env, np.tile(a_star + s_best * u, (N, 1)))[0] / opt
        pred.append((sigma, det))
        print(f"| {sigma:g} | {s_best / 2:+.5f} | {s_best / sigma:+.2f} | {det:.4f} |")
    if runs:
        print("\nFinished runs (final std, mean over the 7 components):\n")
        print("| run | final std | measured margin / optimum | predicted (interpolated) |")
        print("|---|---|---|---|")
        xs = np.log([p[0] for p in pred][::-1])
        ys = np.array([p[1] for p in pred][::-1])
        for run in runs:
            std, ratio = run_std(run)
            guess = float(np.interp(np.log(std), xs, ys))
            print(f"| {run} | {std:.2e} | {ratio:.4f} | {guess:.4f} |")


if __name__ == "__main__":
    args = sys.argv[1:]
    b = BETA
    if args[:1] == ["--beta"]:
        b, args = float(args[1]), args[2:]
    main([Path(p) for p in args], b)
