"""Theorem 7's second half, checked by search over *irregular* quadruped gaits.

The paper's proof (Eq. 72-73): the margin never falls when a duty factor grows, so an
irregular gait with duty factors ``beta_i`` is no more stable than the regular one at
``beta_m = max_i beta_i``; for 1324, 1432 and 1234 Table I bounds that by
``beta_m - 1 < 0``. So no creeping, non-interfering (Eq. 50-51) gait of these
sequences, regular or not, has a margin above ``beta_m - 1``, while 1342 and 1243
(and the crawl 1423) have gaits with a positive margin.

The search space is every creeping gait of one footfall sequence, built so by
construction: per-leg swing times ``u_i = 1 - beta_i`` with ``sum u_i <= 1``, the
swings laid out in touch-down order with free slack between them (so at most one foot
is ever up), and free foot placements ``gamma_i``; feet at ``+-0.25`` (Eq. 23). A gait
whose feet interfere is not a gait of the theorem and is scored below every other.
Random search and CMA-ES maximise ``margin - (beta_m - 1)``, the amount by which a
gait would break the bound; every gait evaluated is checked against it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

from creep_env.gait import GaitFormula
from creep_env.margins import interference, min_longitudinal_margin

BOUNDED = ("1324", "1432", "1234")
POSITIVE = ("1342", "1243")
DELTA = (0.25, -0.25, 0.25, -0.25)
DIM = 4 + 1 + 4 + 4
"""Swing shares (4), total swing time (1), slack shares (4), placements (4)."""
REACH = 3.0
"""Placements range over ``[-REACH, REACH]`` strides (the bound needs no body)."""
U_MIN = 0.01
"""Shortest swing (``beta_i <= 0.99``). The theorem is about ``beta < 1``; a swing
shorter than the evaluator's event tolerance would be skipped as an instant and the
foot counted as always down, a gait with no swing at all."""
LOGIT = 10.0
"""Coordinates of the point are clipped to ``[-LOGIT, LOGIT]`` (keeps every swing and
slack share above ~1e-9, so phases stay in [0, 1) in floating point)."""
FLOOR = -10.0
"""Scores (excess, margin) below this, ``-inf`` included, count as this."""
INTERFERING = -20.0
"""Score of a gait whose feet interfere (outside the theorem): below every other."""


def _softmax(z: NDArray[np.float64]) -> NDArray[np.float64]:
    e = np.exp(z - z.max())
    out: NDArray[np.float64] = e / e.sum()
    return out


def decode(sequence: str, x: NDArray[np.float64]) -> GaitFormula:
    """The creeping gait of ``sequence`` that the unconstrained point ``x`` stands for."""
    legs = [int(c) for c in sequence]
    x = np.clip(x, -LOGIT, LOGIT)
    # sum of the swing times, in (4 U_MIN, 1); each swing at least U_MIN
    total = 4 * U_MIN + (1.0 - 4 * U_MIN) / (1.0 + math.exp(-float(x[4])))
    u = U_MIN + _softmax(x[:4]) * (total - 4 * U_MIN)  # swing time of leg i + 1
    slack = _softmax(x[5:9]) * (1.0 - total)  # idle time after each swing
    gamma = REACH * np.tanh(x[9:13])
    # swing k (leg legs[k]) ends at its touch-down p_k; leg 1 touches down at 0, its
    # swing is the last of the cycle: [1 - u_1, 1)
    phi = [0.0] * 4
    t = slack[0]
    for k in range(1, 4):
        leg = legs[k]
        t += u[leg - 1]
        phi[leg - 1] = t
        t += slack[k]
    beta = [float(min(1.0, 1.0 - ui)) for ui in u]
    return GaitFormula(beta, [float(g) for g in gamma], DELTA, phi)


def excess(sequence: str, x: NDArray[np.float64]) -> tuple[float, GaitFormula]:
    """``margin - (beta_m - 1)`` of the gait of ``x`` (INTERFERING if its feet cross)."""
    gait = decode(sequence, x)
    assert gait.sequence == sequence and gait.is_creeping
    if interference(gait).interferes:
        return INTERFERING, gait
    m = min_longitudinal_margin(gait)
    return max(m - (max(gait.beta) - 1.0), FLOOR), gait


def random_search(sequence: str, n: int, seed: int) -> tuple[float, float]:
    """Best excess over the bound and best margin of ``n`` random gaits."""
    rng = np.random.default_rng(seed)
    best_excess, best_margin = -math.inf, -math.inf
    for _ in range(n):
        x = rng.normal(0.0, 1.5, DIM)
        e, gait = excess(sequence, x)
        best_excess = max(best_excess, e)
        if e > INTERFERING:
            best_margin = max(best_margin, max(min_longitudinal_margin(gait), FLOOR))
    return best_excess, best_margin


def cma_search(
    sequence: str, seed: int, iters: int, objective: str = "excess"
) -> tuple[float, float]:
    """CMA-ES maximising the excess over the bound (or the margin itself); returns the
    best excess and the best margin of every gait it evaluated."""
    cma = pytest.importorskip("cma")
    es = cma.CMAEvolutionStrategy(
        np.zeros(DIM), 1.0, {"seed": seed + 1, "verbose": -9, "maxiter": iters, "popsize": 16}
    )
    best_excess, best_margin = -math.inf, -math.inf
    while not es.stop():
        xs = es.ask()
        scores = []
        for x in xs:
            e, gait = excess(sequence, np.asarray(x))
            m = max(min_longitudinal_margin(gait), FLOOR) if e > INTERFERING else INTERFERING
            best_excess = max(best_excess, e)
            best_margin = max(best_margin, m)
            scores.append(-(e if objective == "excess" else m))
        es.tell(xs, scores)
    return best_excess, best_margin


def test_decode_builds_creeping_irregular_gaits_of_the_sequence() -> None:
    rng = np.random.default_rng(0)
    for seq in (*BOUNDED, *POSITIVE, "1423"):
        for _ in range(20):
            g = decode(seq, rng.normal(0.0, 1.5, DIM))
            assert g.sequence == seq and g.is_creeping and not g.is_regular
            assert sum(1.0 - b for b in g.beta) <= 1.0 + 1e-12


def test_regular_table_i_gait_is_on_the_bound() -> None:
    """Eq. 73 is tight: the LP optimum of 1432 at beta = 0.9 has margin beta - 1, excess 0
    (so a search could reach the bound; it never gets above it)."""
    from creep_env.oracle import optimise_sequence

    for seq in BOUNDED:
        g = optimise_sequence(seq, 0.9).gait
        assert g is not None
        assert min_longitudinal_margin(g) == pytest.approx(0.9 - 1.0, abs=1e-9)


@pytest.mark.parametrize("seq", BOUNDED)
def test_no_irregular_gait_beats_beta_max_minus_one(seq: str) -> None:
    best_random, _ = random_search(seq, 300, seed=1)
    best_cma, _ = cma_search(seq, seed=1, iters=30)
    assert best_random <= 1e-9, f"{seq}: a random gait exceeds beta_m - 1 by {best_random}"
    assert best_cma <= 1e-9, f"{seq}: CMA-ES exceeds beta_m - 1 by {best_cma}"


@pytest.mark.parametrize("seq", POSITIVE)
def test_1342_and_1243_reach_positive_margins(seq: str) -> None:
    """The same search space holds gaits of 1342 and 1243 with a positive margin (so
    above ``beta_m - 1``: the search can break the bound where the theorem says it can).
    CMA-ES on the margin itself, restarted with a new seed until it finds one."""
    found = []
    for seed in range(1, 5):
        _, best_margin = cma_search(seq, seed=seed, iters=100, objective="margin")
        found.append(best_margin)
        if best_margin > 0.0:
            break
    assert max(found) > 0.0, f"{seq}: best margins {found}"


@pytest.mark.slow
@pytest.mark.parametrize("seq", BOUNDED)
def test_no_irregular_gait_beats_the_bound_bigger_search(seq: str) -> None:
    best_random, _ = random_search(seq, 10_000, seed=11)
    assert best_random <= 1e-9
    for seed in range(3):
        best_cma, _ = cma_search(seq, seed=100 + seed, iters=300)
        assert best_cma <= 1e-9, f"{seq}, CMA-ES seed {seed}: excess {best_cma}"
