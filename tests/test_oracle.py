"""The LP oracle against Table I, the exact evaluator, duality and Eq. 74-78."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from scipy.optimize import linprog

from creep_env.enumeration import creeping_sequences, parse_sequence
from creep_env.gait import GaitError, GaitFormula, sequence_string
from creep_env.geometry import LegGeometry
from creep_env.margins import interference, min_longitudinal_margin
from creep_env.oracle import (
    OracleResult,
    _build,
    _fix_stride,
    best_creeping_gait,
    optimise_sequence,
    optimise_stride,
    rank_sequences,
)
from creep_env.paper import TABLE_I, crawl_critical_margins, eq78_gait, max_stride, table_i_margin

BETAS = [float(b) for b in np.linspace(0.75, 1.0, 27)[1:-1]]  # 25 values in (3/4, 1)
MIRROR_PAIRS = [("1432", "1234"), ("1342", "1243"), ("1423", "1423"), ("1324", "1324")]


def mirror_sequence(seq: str, n: int) -> str:
    """Touch-down order of the left-right mirror image, restarted at leg 1."""
    swapped = [leg + 1 if leg % 2 else leg - 1 for leg in parse_sequence(seq, n)]
    k = swapped.index(1)
    return sequence_string(swapped[k:] + swapped[:k])


def check_gait(r: OracleResult, tol: float = 1e-9) -> GaitFormula:
    """The oracle's gait realises its sequence, creeps, does not interfere and has the
    LP's margin under the exact evaluator."""
    assert r.status == "optimal" and r.margin is not None and r.gait is not None
    g = r.gait
    assert g.sequence == r.sequence and g.is_regular and g.beta[0] == r.beta
    assert g.is_creeping
    assert not interference(g).interferes
    assert min_longitudinal_margin(g) == pytest.approx(r.margin, abs=tol)
    assert r.certificate_ok()
    return g


# -------------------------------------------------------------------- Table I
@pytest.mark.parametrize("sequence", list(TABLE_I))
def test_table_i_reproduced(sequence: str) -> None:
    for beta in BETAS:
        r = optimise_sequence(sequence, beta)
        assert r.margin == pytest.approx(table_i_margin(sequence, beta), abs=1e-9)
        check_gait(r)


@pytest.mark.parametrize("beta", BETAS)
def test_crawl_optimum_has_eq38_phases(beta: float) -> None:
    """Theorem 6: phases (1/2, beta, beta - 1/2); the feet satisfy gamma1 + gamma4 =
    gamma2 + gamma3 = beta (Eq. 38 is the case gamma1 = gamma2, see docs/oracle.md)."""
    g = check_gait(optimise_sequence("1423", beta))
    assert g.phi == pytest.approx((0, 0.5, beta, beta - 0.5), abs=1e-9)
    assert g.gamma[0] + g.gamma[3] == pytest.approx(beta, abs=1e-9)
    assert g.gamma[1] + g.gamma[2] == pytest.approx(beta, abs=1e-9)
    assert min(crawl_critical_margins(g)) == pytest.approx(beta - 0.75, abs=1e-9)


def _face_range(beta: float, column: np.ndarray) -> tuple[float | None, float | None]:
    """Min and max of ``column @ z`` over the crawl LP's optimal face (None: unbounded)."""
    lp = _fix_stride(_build((1, 4, 2, 3), beta, None))
    s_row = np.zeros(lp.A.shape[1])
    s_row[-1] = -1.0
    a = np.vstack([lp.A, s_row])
    b = np.append(lp.b, -(beta - 0.75) + 1e-10)
    out: list[float | None] = []
    for sign in (1.0, -1.0):
        res = linprog(sign * column, A_ub=a, b_ub=b, bounds=[(None, None)] * len(column))
        out.append(sign * res.fun if res.status == 0 else None)
    return out[0], out[1]


@pytest.mark.parametrize("beta", [0.8, 0.9, 0.97])
def test_crawl_optimal_face(beta: float) -> None:
    """Over all optimal crawls the phases are unique (Theorem 6), but gamma1 - gamma2 is
    not: the optimum is a 2-parameter family, wider than Eq. 38's."""
    eye = np.eye(8)  # z = (gamma1..4, p1..p3 = phi4, phi2, phi3, s)
    for col, value in ((4, beta - 0.5), (5, 0.5), (6, beta)):
        lo, hi = _face_range(beta, eye[col])
        assert lo == pytest.approx(value, abs=1e-7) and hi == pytest.approx(value, abs=1e-7)
    assert _face_range(beta, eye[0] - eye[1]) == (None, None)
    a1, a2 = beta / 2 + 0.15, beta / 2 + 0.05  # a1 + a2 >= beta, a1 != a2
    g = GaitFormula(
        beta,
        [beta / 2 + a1, beta / 2 + a2, beta / 2 - a2, beta / 2 - a1],
        [0.25, -0.25, 0.25, -0.25],
        [0, 0.5, beta, beta - 0.5],
    )
    assert not interference(g).interferes
    assert min_longitudinal_margin(g) == pytest.approx(beta - 0.75, abs=1e-12)


def test_crawl_duals_are_the_binding_constraints_of_theorem6() -> None:
    """f1, f4, f5, f8 bind (Eq. 42-49) with (36) and the left side of (37), weight 1/4 each."""
    r = optimise_sequence("1423", 0.9)
    binding = {k for k, v in r.duals.items() if v > 1e-9}
    assert binding == {
        "rear at liftoff of leg 4",  # f1
        "front at touchdown of leg 2",  # f4
        "rear at liftoff of leg 3",  # f5
        "front at touchdown of leg 1",  # f8
        "liftoff of leg 2 after touchdown of leg 4",  # Eq. 36
        "touchdown of leg 3 before liftoff of leg 1",  # Eq. 37, beta >= phi3
    }
    assert all(v == pytest.approx(0.25) for k, v in r.duals.items() if k in binding)
    assert all(v >= -1e-12 for v in r.duals.values())
    margins = [v for k, v in r.duals.items() if k.startswith(("front", "rear"))]
    assert sum(margins) == pytest.approx(1.0)  # stationarity in s


def test_certificate_is_checked_not_stored() -> None:
    r = optimise_sequence("1342", 0.9)
    assert r.certificate_ok()
    assert r.margin is not None
    assert not dataclasses.replace(r, margin=r.margin + 1e-3).certificate_ok()
    y = r._y
    assert y is not None
    assert not dataclasses.replace(r, _y=np.zeros_like(y)).certificate_ok()
    assert not dataclasses.replace(r, _y=-y).certificate_ok()  # wrong sign: dual infeasible


@pytest.mark.parametrize(("a", "b"), MIRROR_PAIRS)
def test_mirror_pairs_have_equal_margins(a: str, b: str) -> None:
    assert mirror_sequence(a, 4) == b
    for beta in BETAS[::4]:
        ra, rb = optimise_sequence(a, beta), optimise_sequence(b, beta)
        assert ra.margin == pytest.approx(rb.margin, abs=1e-9)
        assert ra.gait is not None
        assert ra.gait.mirrored().sequence == b
        assert min_longitudinal_margin(ra.gait.mirrored()) == pytest.approx(rb.margin, abs=1e-9)


# --------------------------------------------------------------- geometries
def test_quadruped_default_geometry_is_table_i() -> None:
    """LegGeometry.default(4) (front [0, 2], hind [-2, 0]) keeps every Table I optimum."""
    geo = LegGeometry.default(4)
    for beta in BETAS:
        assert best_creeping_gait(4, beta, geo).sequence == "1423"
        for seq in TABLE_I:
            r = optimise_sequence(seq, beta, geo)
            check_gait(r)
            assert r.margin == pytest.approx(table_i_margin(seq, beta), abs=1e-9)
            assert r.gait is not None
            for leg in range(1, 5):
                lo, hi = geo.workspace(leg)
                gamma = r.gait.gamma[leg - 1]
                assert lo - 1e-9 <= gamma - beta and gamma <= hi + 1e-9


@pytest.mark.parametrize("beta", BETAS[::3])
def test_quadruped_with_one_stride_workspaces(beta: float) -> None:
    """Workspaces front [0, 1], hind [-1, 0] keep the crawl's optimum and the best gait;
    they only cut 1342/1243 above beta = 5/6, to 3/4 beta - 5/8 (see docs/oracle.md)."""
    geo = LegGeometry([0.5, 0.5, -0.5, -0.5], 0.5)
    best = best_creeping_gait(4, beta, geo)
    assert best.sequence == "1423"
    assert best.margin == pytest.approx(beta - 0.75, abs=1e-9)
    for seq in TABLE_I:
        r = optimise_sequence(seq, beta, geo)
        check_gait(r)
        assert r.margin is not None and r.gait is not None
        assert r.margin <= table_i_margin(seq, beta) + 1e-9  # a geometry only removes gaits
        if seq in ("1423", "1432", "1324", "1234") or beta <= 5 / 6:
            assert r.margin == pytest.approx(table_i_margin(seq, beta), abs=1e-9)
        else:
            assert r.margin == pytest.approx(0.75 * beta - 0.625, abs=1e-9)
        for leg in range(1, 5):
            lo, hi = geo.workspace(leg)
            assert lo - 1e-9 <= r.gait.gamma[leg - 1] - beta and r.gait.gamma[leg - 1] <= hi + 1e-9


def test_rank_and_best_quadruped() -> None:
    ranked = rank_sequences(4, 0.9)
    assert [r.sequence for r in ranked][:3] == ["1423", "1342", "1243"]
    assert [r.sequence for r in ranked][3:] == ["1432", "1324", "1234"]  # ties: Table I order
    assert best_creeping_gait(4, 0.9) is ranked[0]
    assert rank_sequences(4, 0.9) is not rank_sequences(4, 0.9)  # a fresh list each call
    assert optimise_sequence("1423", 0.9) is optimise_sequence([1, 4, 2, 3], 0.9)  # cached


# ------------------------------------------------------------- no optimum
@pytest.mark.parametrize("beta", [0.5, 0.7, 0.7499])
def test_infeasible_below_three_quarters(beta: float) -> None:
    for seq in TABLE_I:
        r = optimise_sequence(seq, beta)
        assert r.status == "infeasible" and r.margin is None and r.gait is None
        assert "needs beta >= 0.75" in r.message and seq in r.message
        assert not r.certificate_ok()


def test_beta_one_has_no_creeping_gait() -> None:
    r = optimise_sequence("1423", 1.0)
    assert r.status == "infeasible" and r.margin is None and "beta=1" in r.message


def test_geometry_too_small_is_infeasible() -> None:
    geo = LegGeometry([0.5, 0.5, -0.5, -0.5], 0.4)  # a stance of 0.9 needs reach 0.45
    r = optimise_sequence("1423", 0.9, geo)
    assert r.status == "infeasible" and r.margin is None
    assert "workspace" in r.message


def test_hexapod_unbounded_without_geometry() -> None:
    r = optimise_sequence("164253", 0.9)
    assert r.status == "unbounded" and r.margin is None and r.gait is None
    assert "no upper bound" in r.message and "LegGeometry" in r.message
    assert best_creeping_gait(6, 0.9).status == "unbounded"
    r = optimise_sequence("164253", 0.8)
    assert r.status == "infeasible" and "needs beta >= 0.833333" in r.message


@pytest.mark.parametrize("beta", [0.85, 0.9, 0.95])
def test_hexapod_with_default_geometry(beta: float) -> None:
    geo = LegGeometry.default(6)
    ranked = rank_sequences(6, beta, geo)
    assert len(ranked) == 120 and {r.sequence for r in ranked} == set(creeping_sequences(6))
    margins = [r.margin if r.margin is not None else np.nan for r in ranked]
    assert all(a >= b - 1e-9 for a, b in itertools.pairwise(margins))
    by_seq = {r.sequence: r.margin for r in ranked}
    for seq, m in by_seq.items():  # the geometry is left-right symmetric
        assert by_seq[mirror_sequence(seq, 6)] == pytest.approx(m, abs=1e-9)
    for r in ranked[:5] + ranked[-5:]:
        check_gait(r)
    assert all(r.certificate_ok() for r in ranked)
    best = best_creeping_gait(6, beta, geo)
    assert best.sequence == "164253"  # back-to-front wave on each side (results/hexapod)
    assert best.margin is not None and best.margin > ranked[1].margin + 1e-3  # type: ignore[operator]


# ---------------------------------------------------------------- Eq. 74-78
@pytest.mark.parametrize("beta", BETAS[::4])
@pytest.mark.parametrize("x_a", [0.3, 1.0])
def test_optimise_stride_is_eq76_and_eq78(beta: float, x_a: float) -> None:
    body = LegGeometry([x_a, x_a, -x_a, -x_a], x_a, half_width=0.2)  # [0, 2x_a], [-2x_a, 0]
    res = optimise_stride("1423", beta, body)
    assert res.status == "optimal" and res.certificate_ok() and res.stride is not None
    assert res.stride == pytest.approx(max_stride(x_a, beta), abs=1e-9)  # Eq. 76
    assert res.margin == pytest.approx(beta - 0.75, abs=1e-9)
    assert res.absolute_margin == pytest.approx(res.stride * (beta - 0.75), abs=1e-9)  # Eq. 74
    assert res.gait is not None
    ref = eq78_gait(beta)
    assert res.gait.gamma == pytest.approx(ref.gamma, abs=1e-9)  # Eq. 78
    assert res.gait.phi == pytest.approx(ref.phi, abs=1e-9)
    assert min_longitudinal_margin(res.gait) == pytest.approx(res.margin, abs=1e-9)
    assert not interference(res.gait).interferes


@pytest.mark.parametrize(
    ("seq", "body"),
    [
        ("1423", LegGeometry([1, 1, -1, -1], 1)),  # optimum where Eq. 75 binds
        ("1342", LegGeometry([1, 1, -1, -1], 1)),  # optimum inside the feasible strides
        ("1423", LegGeometry([0.6, 0.6, -0.6, -0.6], 1.0)),  # overlapping workspaces
    ],
)
def test_optimise_stride_equals_the_scan_over_lambda(seq: str, body: LegGeometry) -> None:
    beta = 0.9
    res = optimise_stride(seq, beta, body)
    assert res.status == "optimal" and res.certificate_ok()
    assert res.stride is not None and res.absolute_margin is not None
    scan = []
    for lam in np.linspace(0.2, 1.2, 21) * res.stride:
        r = optimise_sequence(seq, beta, body.scaled(1 / lam))
        scan.append(lam * r.margin if r.margin is not None else -np.inf)
    assert max(scan) <= res.absolute_margin + 1e-9
    at_best = optimise_sequence(seq, beta, body.scaled(1 / res.stride))
    assert at_best.margin is not None
    assert res.stride * at_best.margin == pytest.approx(res.absolute_margin, abs=1e-9)
    beyond = optimise_sequence(seq, beta, body.scaled(1 / (1.01 * res.stride)))
    assert beyond.margin is None or 1.01 * res.stride * beyond.margin < res.absolute_margin


# ----------------------------------------------------------------- errors
@pytest.mark.parametrize(
    ("args", "match"),
    [
        (("1443", 0.9), "permutation"),
        (("2143", 0.9), "start with leg 1"),
        (("14x3", 0.9), "leg numbers"),
        (("123", 0.9), "even number of legs"),
        (("1423", 1.5), "outside"),
        (("1423", "0.9"), "number"),
        (("1423", 0.9, LegGeometry.default(6)), "6 legs"),
    ],
)
def test_bad_input(args: tuple[object, ...], match: str) -> None:
    with pytest.raises(GaitError, match=match):
        optimise_sequence(*args)  # type: ignore[arg-type]


def test_bad_n_legs() -> None:
    for n in (3, 5, 2):
        with pytest.raises(GaitError, match="even"):
            rank_sequences(n, 0.9)


def test_hexapod_best_stride_is_standing_still() -> None:
    """A hexapod's absolute margin does not vanish with the stride: lambda * s*(lambda)
    falls from its value at lambda -> 0, and the stride LP says so in words."""
    body = LegGeometry.default(6)
    res = optimise_stride("164253", 0.9, body)
    assert res.status == "zero_stride" and res.stride == 0.0 and res.gait is None
    assert res.certificate_ok() and "stride 0" in res.message
    assert res.absolute_margin is not None
    values = []
    for lam in (0.01, 0.5, 1.0):
        r = optimise_sequence("164253", 0.9, body.scaled(1 / lam))
        assert r.margin is not None
        values.append(lam * r.margin)
    assert values == sorted(values, reverse=True)
    assert values[0] <= res.absolute_margin + 1e-9


def test_clear_cache_and_lp_size() -> None:
    from creep_env.oracle import clear_cache, optimise_sequence

    first = optimise_sequence("1423", 0.9)
    assert optimise_sequence("1423", 0.9) is first  # cached
    clear_cache()
    again = optimise_sequence("1423", 0.9)
    assert again is not first and again.margin == first.margin
    assert first.lp_size == (14, 8)  # 2n variables: gamma_1..4, three phases, the margin
    assert optimise_sequence("1423", 0.7 + 0.0).lp_size is None  # infeasible: no LP solved
