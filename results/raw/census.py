"""How much each action encoding gives away: uniform random actions and box corners.

Run from the repository root: ``.venv/bin/python results/raw/census.py`` (``make
results`` writes its output to ``results/raw/census.md``). For each encoding
(``ordered``, ``raw``) and duty factor it draws N uniform actions in the box (seeded),
decodes them with the environment's own decoder and evaluates them with the exact
batched margin, and reports the share that is creeping (Def. 5: at most one foot in the
air), has the crawl's sequence 1423, has a positive margin, reaches 99% of the optimum
``beta - 3/4`` (the success criterion of the runs), and the best of the N. It then
evaluates every corner of the box (2^11 for the ordered encoding, 2^7 for the raw one).
"""

from __future__ import annotations

import itertools
import sys

import numpy as np
from numpy.typing import NDArray

from creep_env.batch import batch_min_longitudinal_margin
from creep_env.envs.creeping_gait import GaitTask
from creep_env.gait import EVENT_TOL, GaitFormula

BETAS = (0.80, 0.85, 0.90, 0.95)
N = 81_920  # the random-search baseline's budget (configs/random.yaml)
SEED = 0
CRAWL = (1, 4, 2, 3)


def touchdown_order(phi: NDArray[np.float64]) -> NDArray[np.intp]:
    """Each row's legs in touchdown order, ties by leg number (GaitFormula.sequence_legs)."""
    order: NDArray[np.intp] = np.argsort(phi, axis=1, kind="stable") + 1
    return order


def creeping(beta: NDArray[np.float64], phi: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Def. 5 for regular gaits: no two swings (length 1 - beta) overlap by more than
    EVENT_TOL (the model's event grouping)."""
    s = 1.0 - beta[:, 0]
    lift = np.mod(phi + beta, 1.0)
    ok = np.ones(phi.shape[0], dtype=bool)
    n = phi.shape[1]
    for i, j in itertools.combinations(range(n), 2):
        d = np.mod(lift[:, j] - lift[:, i], 1.0)
        ok &= (d >= s - EVENT_TOL) & (d <= 1.0 - s + EVENT_TOL)
    return ok


def evaluate(task: GaitTask, actions: NDArray[np.float32], beta: float) -> dict[str, float]:
    b, g, d, p = task.encoding.decode_batch(actions, np.full(len(actions), beta))
    m = batch_min_longitudinal_margin(b, g, d, p, validate=False)
    seq = touchdown_order(p)
    crawl = np.all(seq == np.array(CRAWL), axis=1)
    creep = creeping(b, p)
    for k in range(min(2000, len(actions))):  # the vector tests against the model's own
        gait = GaitFormula(b[k, 0], g[k].tolist(), d[k].tolist(), p[k].tolist())
        assert bool(creep[k]) == gait.is_creeping, k
        assert tuple(seq[k]) == gait.sequence_legs, k
    opt = beta - 0.75
    return {
        "creeping": float(creep.mean()),
        "1423": float(crawl.mean()),
        "positive": float((m > 0).mean()),
        "non_straddling": float(np.isneginf(m).mean()),
        "at_99": float((crawl & (m >= 0.99 * opt)).mean()),
        "best": float(m.max() / opt),
        "n": float(len(actions)),
    }


def main() -> None:
    rng = np.random.default_rng(SEED)
    out = sys.stdout
    out.write("# How much each encoding gives away\n\n")
    out.write("`.venv/bin/python results/raw/census.py > results/raw/census.md`\n\n")
    out.write(
        f"Uniform random actions in the box, {N:,} per row (seed {SEED}), decoded by the "
        "environment's encoder and evaluated exactly; `best` is the best of the N as a "
        "fraction of the optimum `beta - 3/4`; `at 99%` the share that would pass the "
        "success criterion (sequence 1423, margin >= 0.99 of the optimum).\n\n"
    )
    out.write(
        "| encoding | beta | creeping | sequence 1423 | positive margin | no straddle (-inf) "
        "| at 99% | best of N / optimum |\n|---|---|---|---|---|---|---|---|\n"
    )
    corners: dict[str, list[str]] = {}
    for enc in ("ordered", "raw"):
        for beta in BETAS:
            task = GaitTask(beta=beta, encoding=enc, full_info=False)
            dim = task.encoding.dim
            acts = rng.uniform(-1.0, 1.0, (N, dim)).astype(np.float32)
            r = evaluate(task, acts, beta)
            out.write(
                f"| {enc} | {beta:.2f} | {r['creeping']:.2%} | {r['1423']:.2%} | "
                f"{r['positive']:.2%} | {r['non_straddling']:.2%} | {r['at_99']:.4%} | "
                f"{r['best']:.4f} |\n"
            )
            grid = np.array(list(itertools.product((-1.0, 1.0), repeat=dim)), dtype=np.float32)
            b, g, d, p = task.encoding.decode_batch(grid, np.full(len(grid), beta))
            m = batch_min_longitudinal_margin(b, g, d, p, validate=False)
            seq = touchdown_order(p)
            crawl = np.all(seq == np.array(CRAWL), axis=1)
            opt = beta - 0.75
            hit = crawl & (m >= 0.99 * opt)
            exact = np.abs(m - opt) <= 1e-12
            gaps = "-"
            if enc == "ordered":
                w = sorted({tuple(int(x) for x in row[dim - 8 : dim - 4]) for row in grid[hit]})
                gaps = ", ".join(str(x) for x in w) or "-"
            corners.setdefault(enc, []).append(
                f"| {enc} | {beta:.2f} | {len(grid)} | {int(crawl.sum())} | "
                f"{int((m > 0).sum())} | {int(hit.sum())} | {int(exact.sum())} | "
                f"{m.max() / opt:.4f} | {gaps} |\n"
            )
    out.write(
        "\n## Corners of the action box\n\nEvery corner (each action component -1 or +1); "
        "`at 99%` as above, `exact` within 1e-12 of `beta - 3/4`; for the ordered encoding "
        "the gap weights of the corners at 99%.\n\n"
        "| encoding | beta | corners | sequence 1423 | positive margin | at 99% | exact | "
        "best / optimum | gap weights at 99% |\n|---|---|---|---|---|---|---|---|---|\n"
    )
    for rows in corners.values():
        out.writelines(rows)


if __name__ == "__main__":
    main()
