"""Why PPO misses the tight hexapod body's best gaits (issue 26, item 1).

Run from the repository root: ``.venv/bin/python results/bodies/rounds/tight_diagnosis.py
> results/bodies/rounds/tight_diagnosis.md``. Everything is the environment's own
evaluation (``CreepingGaitVectorEnv``, ordered encoding, free keys, the tight body of
results/hexapod) and the oracle's ranking; nothing here is used in training.

1. The oracle on the tight body: how many sequences are feasible, the winners' optimal
   gaits (gamma, phi).
2. The action box: uniform draws and PPO's initial policy (N(0, 0.61) per component,
   the mean tanh(0) = 0): the share that interferes (Eq. 50-51), which same-side pair
   interferes (front/middle or middle/rear), the share with a positive margin, and per
   footfall sequence the share of its draws that are feasible.
3. The landscape near each winner's optimum and near 123465's (where PPO ends): the
   oracle's optimal gait encoded as an action, its sequence held (keys fixed), the 12
   timing and placement components perturbed by N(0, sigma^2): the mean reward and the
   interfering share at each sigma.
4. What the sort keys see: per feasible footfall sequence (keys fixed to it), the mean
   reward over timing and placement draws from PPO's initial policy, with the reward
   floor at -1 (the default) and at 0 (``margin_floor=0``), and the feasible share.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from creep_env.envs.encodings import OrderedEncoding
from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.geometry import LegGeometry, regular_min_clearance
from creep_env.oracle import rank_sequences

TIGHT = LegGeometry([0.5, 0.5, 0.0, 0.0, -0.5, -0.5], 0.5)
N_LEGS = 6
BETAS = (0.85, 0.9, 0.95)
N_DRAWS = 262_144
CHUNK = 65_536
SIGMAS = (0.01, 0.03, 0.1, 0.3, 0.61)
N_SHELL = 8192
N_SEQ = 4096
SEED = 0
PAIRS = {"front/middle": ((0, 2), (1, 3)), "middle/rear": ((2, 4), (3, 5))}
"""Same-side pairs by leg index (0-based): left and right."""
STUCK = "123465"
"""Where every PPO run on this body has ended (results/insects/README.md)."""


def _venv(beta: float, size: int) -> CreepingGaitVectorEnv:
    venv = CreepingGaitVectorEnv(
        size, beta=beta, n_legs=N_LEGS, geometry=TIGHT, key_actions="free", full_info=False
    )
    venv.reset(seed=SEED)
    return venv


def _evaluate(
    venv: CreepingGaitVectorEnv, acts: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.bool_], list[str], dict[str, NDArray[np.bool_]]]:
    """Reward, interference flags, sequences and per-pair interference of ``acts``."""
    _, reward, _, _, info = venv.step(acts.astype(np.float32))
    fin = info["final_info"]
    seqs = ["".join(map(str, q)) for q in fin["sequence_legs"]]
    enc = venv.encoding
    beta = float(venv.task.beta)
    b, g, _, p = enc.decode_batch(acts.astype(np.float32), beta)
    pair_bad = {}
    for name, pairs in PAIRS.items():
        bad = np.zeros(len(acts), dtype=bool)
        for i, j in pairs:  # columns (i, i, j): regular_min_clearance sees one pair only
            cols = [i, i, j]
            bad |= regular_min_clearance(b[:, cols], g[:, cols], p[:, cols]) < -1e-9
        pair_bad[name] = bad
    return reward, fin["interference"].copy(), seqs, pair_bad


def oracle_section() -> dict[float, list]:
    print("## 1. The oracle on the tight body\n")
    print("| beta | optimal | infeasible | best sequence(s) | optimum | 123465's optimum |")
    print("|---|---|---|---|---|---|")
    ranked_by_beta = {}
    for beta in BETAS:
        ranked = rank_sequences(N_LEGS, beta, TIGHT)
        ranked_by_beta[beta] = ranked
        ok = [r for r in ranked if r.status == "optimal"]
        best = ok[0].margin
        winners = [r.sequence for r in ok if best - r.margin <= 1e-9]
        stuck = next(r.margin for r in ok if r.sequence == STUCK)
        print(
            f"| {beta} | {len(ok)} | {len(ranked) - len(ok)} | {', '.join(winners)} | "
            f"{best:.4g} | {stuck:.4g} |"
        )
    print("\nOptimal gaits at beta = 0.9 (the LP's vertex; legs 1..6):\n")
    for r in ranked_by_beta[0.9][:4] + [x for x in ranked_by_beta[0.9] if x.sequence == STUCK]:
        g = r.gait
        print(
            f"- {r.sequence} ({r.margin:.4g}): gamma = ({', '.join(f'{v:.3g}' for v in g.gamma)}), "
            f"phi = ({', '.join(f'{v:.3g}' for v in g.phi)})"
        )
    print()
    return ranked_by_beta


def census_section() -> None:
    print("## 2. The action box\n")
    print(
        f"{N_DRAWS:,} draws per row (seed {SEED}); free keys. `interfere`: Eq. 50-51 "
        "violated (margin -inf, reward floor -1); `f/m`, `m/r`: the front/middle or the "
        "middle/rear pair of one side interferes (either side; both can); `other -inf`: "
        "feasible but a support pattern does not straddle the COG; `> 0`: positive margin; "
        "`winners`: share of draws in one of the four best sequences; `winners feasible`: "
        "of those, the share that is feasible; `123465 feasible` likewise.\n"
    )
    print(
        "| beta | draw | interfere | f/m | m/r | other -inf | > 0 | winners | "
        "winners feasible | 123465 feasible | feasible sequences seen |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rng = np.random.default_rng(SEED)
    for beta in BETAS:
        venv = _venv(beta, CHUNK)
        winners = {"143625", "152634", "154326", "162345"}
        enc = venv.encoding
        assert isinstance(enc, OrderedEncoding)
        low = enc.action_space.low.astype(float)
        high = enc.action_space.high.astype(float)
        for draw in ("uniform", "PPO initial"):
            tot = {
                k: 0 for k in ("bad", "fm", "mr", "other", "pos", "win", "win_ok", "st", "st_ok")
            }
            feasible_seqs: set[str] = set()
            for _ in range(N_DRAWS // CHUNK):
                if draw == "uniform":
                    acts = rng.uniform(low, high, (CHUNK, enc.dim))
                else:
                    acts = np.clip(rng.normal(0.0, math.exp(-0.5), (CHUNK, enc.dim)), low, high)
                reward, bad, seqs, pair = _evaluate(venv, acts)
                s = np.array(seqs)
                win = np.isin(s, list(winners))
                st = s == STUCK
                tot["bad"] += int(bad.sum())
                tot["fm"] += int(pair["front/middle"].sum())
                tot["mr"] += int(pair["middle/rear"].sum())
                tot["other"] += int(((reward <= -1.0) & ~bad).sum())
                tot["pos"] += int((reward > 0).sum())
                tot["win"] += int(win.sum())
                tot["win_ok"] += int((win & ~bad).sum())
                tot["st"] += int(st.sum())
                tot["st_ok"] += int((st & ~bad).sum())
                feasible_seqs.update(s[~bad].tolist())
            n = N_DRAWS
            print(
                f"| {beta} | {draw} | {tot['bad'] / n:.1%} | {tot['fm'] / n:.1%} | "
                f"{tot['mr'] / n:.1%} | {tot['other'] / n:.1%} | {tot['pos'] / n:.2%} | "
                f"{tot['win'] / n:.2%} | {tot['win_ok'] / max(tot['win'], 1):.1%} | "
                f"{tot['st_ok'] / max(tot['st'], 1):.1%} | {len(feasible_seqs)} |"
            )
    print()


def landscape_section(ranked_by_beta: dict[float, list]) -> None:
    print("## 3. Near the optima: the sequence held, timing and placements perturbed\n")
    print(
        f"Each row: the oracle's optimal gait of the sequence, encoded (free keys), then "
        f"{N_SHELL} draws with the 12 timing and placement components perturbed by "
        "N(0, sigma^2) (clipped to the box), the keys fixed. `mean`: mean reward; `bad`: "
        "interfering share.\n"
    )
    head = " | ".join(f"sigma {s}: mean, bad" for s in SIGMAS)
    print(f"| beta | sequence | optimum | at the optimum | {head} |")
    print("|---|---|---|---|" + "---|" * len(SIGMAS))
    rng = np.random.default_rng(SEED + 1)
    for beta in BETAS:
        ranked = ranked_by_beta[beta]
        best = ranked[0].margin
        rows = [r for r in ranked if r.status == "optimal" and best - r.margin <= 1e-9]
        rows += [r for r in ranked if r.sequence == STUCK]
        venv = _venv(beta, N_SHELL)
        one = _venv(beta, 1)
        enc = venv.encoding
        assert isinstance(enc, OrderedEncoding)
        k = N_LEGS - 1
        for r in rows:
            a0 = enc.encode(r.gait).astype(np.float64)
            a0[:k] *= 999.0  # free keys: the encoding's keys in [-1, 1], times the bound
            at, _, seqs0, _ = _evaluate(one, a0[None, :])
            cells = []
            for sigma in SIGMAS:
                acts = np.repeat(a0[None, :], N_SHELL, axis=0)
                acts[:, k:] = np.clip(
                    acts[:, k:] + rng.normal(0, sigma, (N_SHELL, enc.dim - k)), -1, 1
                )
                reward, bad, _, _ = _evaluate(venv, acts)
                cells.append(f"{reward.mean():+.3f}, {bad.mean():.0%}")
            print(
                f"| {beta} | {r.sequence} | {r.margin:.4g} | {at[0]:+.4g} ({seqs0[0]}) | "
                + " | ".join(cells)
                + " |"
            )
    print()


def sequence_section(ranked_by_beta: dict[float, list]) -> None:
    print("## 4. What the sort keys see: each sequence under PPO's initial noise\n")
    print(
        f"Per sequence (keys fixed to it), {N_SEQ} timing and placement draws from "
        "N(0, 0.61^2) clipped to the box (PPO's initial policy): the feasible share, the "
        "mean reward with the default floor -1 and with `margin_floor=0`, and the rank of "
        "that mean among the feasible sequences (1 = what the policy's gradient favours "
        "most). Shown: the four winners, the runner-up(s), 123465 and each floor's top "
        "three.\n"
    )
    print(
        "| beta | sequence | its optimum | feasible | mean, floor -1 | rank | "
        "mean, floor 0 | rank |"
    )
    print("|---|---|---|---|---|---|---|---|")
    rng = np.random.default_rng(SEED + 2)
    for beta in BETAS:
        ranked = [r for r in ranked_by_beta[beta] if r.status == "optimal"]
        venv = _venv(beta, N_SEQ)
        enc = venv.encoding
        k = N_LEGS - 1
        stats = {}
        for r in ranked:
            rank = {int(leg): pos for pos, leg in enumerate(r.sequence)}
            keys = [(-1.0 + 2.0 * rank[leg] / N_LEGS) * 999.0 for leg in range(2, N_LEGS + 1)]
            acts = np.empty((N_SEQ, enc.dim))
            acts[:, :k] = keys
            acts[:, k:] = np.clip(rng.normal(0.0, math.exp(-0.5), (N_SEQ, enc.dim - k)), -1, 1)
            reward, bad, _, _ = _evaluate(venv, acts)
            floor0 = np.where(bad, 0.0, np.maximum(reward, 0.0))
            stats[r.sequence] = (r.margin, 1.0 - bad.mean(), reward.mean(), floor0.mean())
        by_m1 = sorted(stats, key=lambda q: -stats[q][2])
        by_0 = sorted(stats, key=lambda q: -stats[q][3])
        best = ranked[0].margin
        second = max(m for m, *_ in stats.values() if best - m > 1e-9)
        show = [q for q in stats if best - stats[q][0] <= 1e-9 or abs(stats[q][0] - second) <= 1e-9]
        show += [STUCK, *by_m1[:3], *by_0[:3]]
        for q in dict.fromkeys(show):
            m, feas, mean1, mean0 = stats[q]
            print(
                f"| {beta} | {q} | {m:.4g} | {feas:.0%} | {mean1:+.3f} | {by_m1.index(q) + 1} | "
                f"{mean0:+.4f} | {by_0.index(q) + 1} |"
            )
    print()


def main() -> None:
    print("<!-- generated by results/bodies/rounds/tight_diagnosis.py; do not edit -->\n")
    ranked = oracle_section()
    census_section()
    landscape_section(ranked)
    sequence_section(ranked)


if __name__ == "__main__":
    main()
