"""Markdown summary of the hexapod study, computed from the LP oracle.

Run from the repository root: ``.venv/bin/python results/hexapod/summarise.py``
(``make.sh`` writes its output to ``summary.md``). For every ``geometry_*.json``
beside this script it ranks the 120 creeping sequences with
``creep_env.oracle.rank_sequences`` at beta = 0.85, 0.9, 0.95 and prints

* the bodies (hips, reach, workspaces);
* per body and beta: the best sequence(s) with ties, the margin, the runner-up(s)
  and their margin, the lead, the number of infeasible sequences and the worst
  feasible margin;
* per body: whether the winner's margin equals the fitted formula
  ``3 beta / 4 + (d + r - 3/2) / 2`` (d = spacing of the hip pairs, r = reach) at
  ten betas in [5/6, 1), checked numerically, never assumed.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from creep_env.geometry import LegGeometry
from creep_env.oracle import OracleResult, rank_sequences

HERE = Path(__file__).resolve().parent
ORDER = ("default", "compact", "wide", "long_reach", "close")
"""Bodies shown first, in this order; any other ``geometry_*.json`` follows, sorted."""
TABLE_BETAS = (0.85, 0.9, 0.95)
CHECK_BETAS = tuple(5 / 6 + k / 60 for k in range(10))  # 10 values in [5/6, 1)
TIE = 1e-9  # margins this close are ties (as in rank_sequences)
FORMULA_TOL = 1e-9
MAX_LISTED = 4  # runner-up ties listed before "+ k more"


@dataclass(frozen=True)
class Body:
    name: str
    file: str
    geometry: LegGeometry


def load_bodies() -> list[Body]:
    """Every ``geometry_*.json`` here; ``geometry_default.json`` must be the library default."""
    found = {p.stem.removeprefix("geometry_"): p for p in HERE.glob("geometry_*.json")}
    names = [n for n in ORDER if n in found] + sorted(set(found) - set(ORDER))
    bodies = [
        Body(n, found[n].name, LegGeometry.from_dict(json.loads(found[n].read_text())))
        for n in names
    ]
    for b in bodies:
        if b.name == "default" and b.geometry != LegGeometry.default(6):
            sys.exit(f"{b.file} is not LegGeometry.default(6) = {LegGeometry.default(6)}")
    return bodies


def fmt(x: float) -> str:
    """A margin or coordinate, at most 6 decimals, no trailing zeros."""
    text = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def frac(x: float) -> str:
    return str(Fraction(x).limit_denominator(1000))


def pairs(g: LegGeometry) -> str:
    return ", ".join(fmt(h) for h in g.hip_x[::2])


def reach_text(g: LegGeometry) -> str:
    return fmt(g.reach[0]) if len(set(g.reach)) == 1 else ", ".join(fmt(r) for r in g.reach)


def workspaces(g: LegGeometry) -> str:
    spans = [g.workspace(leg) for leg in range(1, g.n_legs + 1, 2)]  # left legs, front to rear
    return " / ".join(f"[{fmt(lo)}, {fmt(hi)}]" for lo, hi in spans)


def neighbours(g: LegGeometry) -> str:
    """How the workspaces of consecutive legs on one side meet."""
    overlaps = [g.workspace(leg + 2)[1] - g.workspace(leg)[0] for leg in range(1, g.n_legs - 1, 2)]
    lo, hi = min(overlaps), max(overlaps)
    if abs(hi) <= TIE and abs(lo) <= TIE:
        return "adjacent"
    amount = fmt(abs(lo)) if hi - lo <= TIE else f"{fmt(abs(lo))} to {fmt(abs(hi))}"
    if lo > TIE:
        return f"overlap {amount}"
    if hi < -TIE:
        return f"gaps of {amount}"
    return "mixed"


def spacing_and_reach(g: LegGeometry) -> tuple[float, float] | None:
    """(d, r) for a body with hips d, 0, -d (pairs) and one reach; None otherwise."""
    if g.n_legs != 6 or len(set(g.reach)) != 1:
        return None
    h = g.hip_x
    if not (h[0] == h[1] and h[2] == h[3] and h[4] == h[5]):
        return None
    d = h[0] - h[2]
    if abs(h[2]) > TIE or abs(h[4] + h[0]) > TIE or d <= 0:
        return None
    return d, g.reach[0]


def levels(ranked: list[OracleResult]) -> list[list[OracleResult]]:
    """Optimal results grouped into margin levels, best first (ties within TIE)."""
    groups: list[list[OracleResult]] = []
    for r in ranked:
        if r.margin is None:
            continue
        if groups and groups[-1][0].margin is not None and groups[-1][0].margin - r.margin <= TIE:
            groups[-1].append(r)
        else:
            groups.append([r])
    return groups


def names(group: list[OracleResult], limit: int | None = None) -> str:
    seqs = [r.sequence for r in group]
    if limit is None or len(seqs) <= limit:
        return ", ".join(seqs)
    return ", ".join(seqs[:limit]) + f" + {len(seqs) - limit} more"


def summary_rows(bodies: list[Body]) -> tuple[list[str], int, int]:
    """Markdown rows of the main table, the number of optimal results, and the number
    whose duality certificate failed."""
    rows: list[str] = []
    n_optimal = n_failed = 0
    for b in bodies:
        for beta in TABLE_BETAS:
            ranked = rank_sequences(6, beta, b.geometry)
            optimal = [r for r in ranked if r.status == "optimal"]
            n_optimal += len(optimal)
            n_failed += sum(not r.certificate_ok() for r in optimal)
            unbounded = sum(r.status == "unbounded" for r in ranked)
            infeasible = sum(r.status == "infeasible" for r in ranked)
            groups = levels(ranked)
            if unbounded:
                cells = ["unbounded", "-", "-", "-", "-"]
            elif not groups:
                cells = ["none feasible", "-", "-", "-", "-"]
            else:
                best = groups[0]
                assert best[0].margin is not None
                if len(groups) > 1:
                    second = groups[1]
                    assert second[0].margin is not None
                    runner = names(second, MAX_LISTED)
                    runner_margin = fmt(second[0].margin)
                    lead = fmt(best[0].margin - second[0].margin)
                else:
                    runner, runner_margin, lead = "-", "-", "-"
                cells = [names(best), fmt(best[0].margin), runner, runner_margin, lead]
            last = optimal[-1].margin if optimal else None
            worst = fmt(last) if last is not None else "-"
            rows.append(
                f"| {b.name} | {beta:g} | " + " | ".join(cells) + f" | {infeasible} | {worst} |"
            )
    return rows, n_optimal, n_failed


def formula_row(b: Body) -> str:
    """The winner over CHECK_BETAS and whether its margin is 3 beta/4 + (d + r - 3/2)/2."""
    winners: list[str] = []
    errors: list[tuple[float, float, float | None]] = []  # beta, formula, oracle
    dr = spacing_and_reach(b.geometry)
    for beta in CHECK_BETAS:
        groups = levels(rank_sequences(6, beta, b.geometry))
        winners.append(names(groups[0]) if groups else "none")
        if dr is not None:
            predicted = 0.75 * beta + (dr[0] + dr[1] - 1.5) / 2
            top = groups[0][0].margin if groups else None
            errors.append((beta, predicted, top))
    distinct = list(dict.fromkeys(winners))
    won = (
        f"{distinct[0]} at all {len(CHECK_BETAS)}"
        if len(distinct) == 1
        else "; ".join(f"{w} at {winners.count(w)}" for w in distinct)
    )
    if dr is None:
        why = "not applicable (hips not d, 0, -d with one reach)"
        return f"| {b.name} | - | - | {won} | - | {why} |"
    d, r = dr
    const = (d + r - 1.5) / 2
    form = "3 beta/4" + ("" if const == 0 else f" {'+' if const > 0 else '-'} {frac(abs(const))}")
    bad = [(beta, p, m) for beta, p, m in errors if m is None or abs(m - p) > FORMULA_TOL]
    if not bad:
        worst = max(abs(m - p) for _, p, m in errors if m is not None)
        verdict = f"holds at all {len(CHECK_BETAS)} (max error {worst:.0e})"
    else:
        beta, p, m = bad[0]
        got = fmt(m) if m is not None else "no feasible gait"
        verdict = (
            f"**does not hold** at {len(bad)} of {len(CHECK_BETAS)}; "
            f"e.g. beta = {beta:.4f}: oracle {got}, formula {fmt(p)}"
        )
    return f"| {b.name} | {fmt(d)} | {fmt(r)} | {won} | {form} | {verdict} |"


def winner_detail(b: Body, beta: float) -> list[str]:
    """One optimal gait formula of the winner (the LP's vertex) and its binding rows."""
    groups = levels(rank_sequences(6, beta, b.geometry))
    if not groups:
        return [f"No feasible sequence on the {b.name} body at beta = {beta:g}."]
    r = groups[0][0]
    assert r.gait is not None and r.margin is not None
    gamma = ", ".join(fmt(g) for g in r.gait.gamma)
    phi = ", ".join(fmt(p) for p in r.gait.phi)
    lines = [
        f"Winner on the {b.name} body at beta = {beta:g}: {r.sequence}, margin {fmt(r.margin)}; "
        f"one optimal formula (the LP's vertex), legs 1..6: gamma = ({gamma}), "
        f"phi = ({phi}). Binding constraints (shadow price, margin gained per stride "
        "of relaxation):",
        "",
    ]
    lines += [f"- {v:.4f} {name}" for name, v in r.duals.items() if abs(v) > TIE]
    return lines


def main() -> None:
    bodies = load_bodies()
    out: list[str] = [
        "<!-- generated by results/hexapod/summarise.py (via make.sh); do not edit -->",
        "",
        "Bodies (strides; hip_x per pair front / middle / rear, workspaces of the left legs "
        "1, 3, 5; the right legs' are the same):",
        "",
        "| body | file | hip_x | reach | workspaces | neighbouring workspaces |",
        "|---|---|---|---|---|---|",
    ]
    for b in bodies:
        note = " (= `LegGeometry.default(6)`)" if b.name == "default" else ""
        out.append(
            f"| {b.name} | `{b.file}`{note} | {pairs(b.geometry)} | {reach_text(b.geometry)} "
            f"| {workspaces(b.geometry)} | {neighbours(b.geometry)} |"
        )
    rows, n_optimal, n_failed = summary_rows(bodies)
    out += [
        "",
        "Optimum minimum longitudinal margin (strides) over the 120 creeping sequences; "
        f"ties within {TIE:g}; lead = best - runner-up:",
        "",
        "| body | beta | best sequence(s) | margin | runner-up(s) | runner-up margin | lead "
        "| infeasible | worst feasible |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        f"Duality certificates: {n_optimal - n_failed} of {n_optimal} optimal results pass"
        + ("." if n_failed == 0 else f"; **{n_failed} FAIL**."),
        "",
        f"Winner's margin against `3 beta/4 + (d + r - 3/2)/2` (d = hip pair spacing, "
        f"r = reach) at the {len(CHECK_BETAS)} betas 5/6 + k/60, k = 0..9 "
        f"(tolerance {FORMULA_TOL:g}):",
        "",
        "| body | d | r | winner (number of betas) | formula | check |",
        "|---|---|---|---|---|---|",
        *(formula_row(b) for b in bodies),
        "",
        *winner_detail(bodies[0], 0.9),
    ]
    print("\n".join(out))


if __name__ == "__main__":
    main()
