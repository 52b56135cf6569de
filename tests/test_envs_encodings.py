"""Action encodings: the paper's optima are inside them exactly, every creeping sequence is
reachable, the batched decoder equals the single one, and the raw snap is needed."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from creep_env import GaitFormula, interference, min_longitudinal_margin
from creep_env.batch import batch_min_longitudinal_margin
from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.encodings import make_encoding
from creep_env.geometry import LegGeometry
from creep_env.oracle import best_creeping_gait, optimise_sequence
from creep_env.paper import TABLE_I, eq38_gait, eq78_gait, table_i_margin

BETAS = [0.76, 0.8, 0.83, 0.9, 0.95, 0.99]
SEQUENCES = list(TABLE_I)
ONE_STRIDE = LegGeometry([0.5, 0.5, -0.5, -0.5], 0.5)
"""Front [0, 1], hind [-1, 0]: strokes of one stride (too short for the Table I optima
of 1342 and 1243 above beta = 5/6)."""
TWO_STRIDES = LegGeometry([1.0, 1.0, -1.0, -1.0], 1.0)
"""Front [0, 2], hind [-2, 0]: room for every Table I optimum."""


def _f32(values: list[float]) -> np.ndarray:
    return np.array(values, dtype=np.float32)


def hand_action(encoding: str, beta: float, placement: list[float]) -> np.ndarray:
    """Eq. 38's crawl 1423 (phi = 1/2, beta, beta - 1/2) written by hand."""
    if encoding == "ordered":
        # legs 2, 3, 4 sort keys -> order 4, 2, 3; gap weights (1/2, 0, 1/2, 0)
        return _f32([0.0, 1.0, -1.0, 0.0, -1.0, 0.0, -1.0, *placement])
    # phases phi = (a + 1)/2, rounded to float32 (snapped back to the lift-offs)
    return _f32([0.0, 2.0 * beta - 1.0, 2.0 * (beta - 0.5) - 1.0, *placement])


def _step(env: CreepingGaitEnv, action: np.ndarray, beta: float) -> tuple[float, dict]:  # type: ignore[type-arg]
    env.reset(seed=0, options={"beta": beta})
    _, reward, *_, info = env.step(action)
    return float(reward), info


def _close_gaits(a: GaitFormula, b: GaitFormula, tol: float = 1e-12) -> bool:
    return all(
        np.allclose(getattr(a, k), getattr(b, k), atol=tol, rtol=0)
        for k in ("beta", "gamma", "delta", "phi")
    )


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
@pytest.mark.parametrize("beta", BETAS)
@pytest.mark.parametrize("geometry", [None, ONE_STRIDE, TWO_STRIDES])
def test_hand_built_eq78_action_reaches_optimum(
    encoding: str, beta: float, geometry: LegGeometry | None
) -> None:
    env = CreepingGaitEnv(encoding=encoding, beta=beta, geometry=geometry)
    # Eq. 78: gamma = (beta, beta, 0, 0): front at the bottom of [0, 1], hind at the top
    action = hand_action(encoding, beta, [-1.0, -1.0, 1.0, 1.0])
    reward, info = _step(env, action, beta)
    assert reward == pytest.approx(beta - 0.75, abs=1e-12)
    gait = GaitFormula.from_dict(info["gait"])
    assert _close_gaits(gait, eq78_gait(beta))
    assert gait.gamma == (beta, beta, 0.0, 0.0)  # exactly
    assert info["sequence"] == "1423" and info["gait_name"] == "crawl"
    assert info["singular"] and info["creeping"]
    assert info["regret"] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
@pytest.mark.parametrize("beta", BETAS)
@pytest.mark.parametrize(("geometry", "a"), [(ONE_STRIDE, 0.5), (TWO_STRIDES, 1.0)])
def test_hand_built_eq38_action_reaches_optimum(
    encoding: str, beta: float, geometry: LegGeometry, a: float
) -> None:
    env = CreepingGaitEnv(encoding=encoding, beta=beta, geometry=geometry)
    # placements 0 = mid-workspace: gamma = (a + beta/2, ., -a + beta/2, .) with
    # a = half the workspace length (Eq. 38)
    action = hand_action(encoding, beta, [0.0, 0.0, 0.0, 0.0])
    reward, info = _step(env, action, beta)
    assert reward == pytest.approx(beta - 0.75, abs=1e-12)
    assert _close_gaits(GaitFormula.from_dict(info["gait"]), eq38_gait(beta, a=a))
    assert info["optimum"] == pytest.approx(beta - 0.75, abs=1e-15)


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
def test_encode_eq38_family_round_trip(encoding: str) -> None:
    enc = make_encoding(encoding, 4, ONE_STRIDE)
    rng = np.random.default_rng(0)
    for beta in BETAS:
        for a in rng.uniform(beta / 2, 1 - beta / 2, 5):
            target = eq38_gait(beta, a=float(a))
            gait = enc.decode(enc.encode(target), beta)
            assert gait.sequence == "1423"
            assert min_longitudinal_margin(gait) == pytest.approx(beta - 0.75, abs=1e-12)
            assert np.allclose(gait.gamma, target.gamma, atol=1e-6)


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
@pytest.mark.parametrize("beta", [0.8, 0.9, 0.95])
@pytest.mark.parametrize("sequence", SEQUENCES)
def test_each_sequence_reaches_table_i(encoding: str, beta: float, sequence: str) -> None:
    env = CreepingGaitEnv(encoding=encoding, beta=beta, geometry=TWO_STRIDES)
    best = optimise_sequence(sequence, beta, TWO_STRIDES)
    assert best.gait is not None
    reward, info = _step(env, env.encoding.encode(best.gait), beta)
    assert info["sequence"] == sequence
    assert info["creeping"]
    # float32 actions: Table I to 1e-6 strides
    assert reward == pytest.approx(table_i_margin(sequence, beta), abs=1e-6)
    assert info["table_i"] == pytest.approx(table_i_margin(sequence, beta))
    assert info["sequence_optimum"] == pytest.approx(table_i_margin(sequence, beta), abs=1e-9)


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
def test_all_six_creeping_sequences_reachable_at_random(encoding: str) -> None:
    enc = make_encoding(encoding, 4)
    rng = np.random.default_rng(1)
    acts = rng.uniform(-1, 1, (4000, enc.dim))
    if encoding == "raw":  # creeping needs gaps >= 1 - beta: spread the phases
        acts[:, :3] = rng.permuted(np.tile([-0.5, 0.0, 0.5], (4000, 1)), axis=1)
    seen = set()
    for a in acts[:400]:
        gait = enc.decode(a, 0.95)
        if gait.is_creeping:
            seen.add(gait.sequence)
    assert seen == set(SEQUENCES)


def test_ordered_encoding_is_creeping_and_non_interfering_by_construction() -> None:
    rng = np.random.default_rng(2)
    for n in (4, 6):
        enc = make_encoding("ordered", n)
        for a in rng.uniform(-1, 1, (150, enc.dim)):
            beta = float(rng.uniform(1 - 1 / n, 1.0))
            gait = enc.decode(a, beta)
            assert gait.is_creeping
            assert not interference(gait).interferes
            for leg in range(1, n + 1):
                lo, hi = enc.geometry.workspace(leg)
                g = gait.gamma[leg - 1]
                assert lo - 1e-12 <= g - beta and g <= hi + 1e-12


def test_ordered_all_minus_one_weights_give_equal_gaps() -> None:
    enc = make_encoding("ordered", 4)
    gait = enc.decode(_f32([0.0, 1.0, -1.0, -1, -1, -1, -1, 0, 0, 0, 0]), 0.9)
    assert gait.phi == pytest.approx((0.0, 0.5, 0.75, 0.25))  # gaps 1/4: the Fig. 1 crawl
    assert gait.sequence == "1423"


def test_ordered_order_ties_go_to_lower_leg() -> None:
    enc = make_encoding("ordered", 4)
    gait = enc.decode(_f32([0.3, 0.3, 0.3, 0, 0, 0, 0, 0, 0, 0, 0]), 0.9)
    assert gait.sequence == "1234"


@pytest.mark.parametrize("beta", BETAS)
def test_raw_without_snap_misses_singular_optimum(beta: float) -> None:
    """The pitfall the snap solves: float32 phases land next to the singular optimum."""
    action = hand_action("raw", beta, [-1.0, -1.0, 1.0, 1.0])
    snapped = make_encoding("raw", 4).decode(action, beta)
    plain = make_encoding("raw", 4, snap_tol=0.0).decode(action, beta)
    assert snapped.phi[2] == beta  # exactly at leg 1's lift-off
    late = plain.phi[2] > beta
    if late:  # a touchdown after the lift-off: two left feet up, off the axis
        assert min_longitudinal_margin(plain) == -np.inf
    assert min_longitudinal_margin(snapped) == pytest.approx(beta - 0.75, abs=1e-12)


def test_raw_without_snap_fails_for_some_beta() -> None:
    plain = make_encoding("raw", 4, snap_tol=0.0)
    margins = [
        min_longitudinal_margin(plain.decode(hand_action("raw", b, [-1, -1, 1, 1]), b))
        for b in np.linspace(0.76, 0.99, 24)
    ]
    assert min(margins) == -np.inf


def test_raw_snap_tolerance() -> None:
    enc = make_encoding("raw", 4)
    beta = 0.9
    for offset, snapped in ((4e-7, True), (-4e-7, True), (3e-6, False), (-3e-6, False)):
        a = np.array([0.0, 2 * (beta + offset) - 1, 2 * (beta - 0.5) - 1, -1, -1, 1, 1])
        gait = enc.decode(a, beta)
        assert (gait.phi[2] == beta) is snapped
    # leg 1's touchdown is fixed: the other leg moves so that it lifts off at t = 0
    a = np.array([0.0, 2 * (0.1 + 2e-7) - 1, 0.5, 0, 0, 0, 0])
    gait = enc.decode(a, beta)
    assert gait.phi[2] == pytest.approx(0.1, abs=1e-15)
    assert (gait.phi[2] + beta) % 1.0 == pytest.approx(0.0, abs=1e-15)
    # chains through leg 1 and a cycle of links decode the same in the batch
    chain = np.array([[0.0, 2 * (0.1 + 2e-7) - 1, 2 * (0.2 - 3e-7) - 1, 0, 0, 0, 0]])
    cycle = np.array([[2 * 0.25 - 1, 2 * 0.5 - 1, 2 * (0.75 + 1e-7) - 1, 0, 0, 0, 0]])
    for acts, b in ((np.vstack([a, chain[0]]), beta), (cycle, 0.75)):
        *_, p = enc.decode_batch(acts, b)
        for k in range(len(acts)):
            assert tuple(p[k]) == enc.decode(acts[k], b).phi
    assert enc.decode(cycle[0], 0.75).phi == (0.0, 0.25, 0.5, 0.75)


@pytest.mark.parametrize("encoding", ["ordered", "raw"])
@pytest.mark.parametrize("n_legs", [4, 6])
def test_decode_batch_equals_decode_bitwise(encoding: str, n_legs: int) -> None:
    enc = make_encoding(encoding, n_legs)
    rng = np.random.default_rng(4)
    bsz = 600
    acts = rng.uniform(-1.2, 1.2, (bsz, enc.dim)).astype(np.float32)
    beta = rng.uniform(1 - 1 / n_legs, 1.0, bsz)
    if encoding == "raw":
        # near-singular rows: Eq. 38 / oracle optima plus float32 noise
        target = (
            eq38_gait(0.9)
            if n_legs == 4
            else best_creeping_gait(6, 0.9, LegGeometry.default(6)).gait
        )
        assert target is not None
        base = enc.encode(target)
        acts[::3] = base + rng.normal(0, 1e-7, (len(acts[::3]), enc.dim)).astype(np.float32)
        beta[::3] = 0.9
    acts[::7, 0] = acts[::7, 1]  # ties
    b, g, d, p = enc.decode_batch(acts, beta)
    for k in range(bsz):
        gait = enc.decode(acts[k], float(beta[k]))
        assert gait.phi == tuple(p[k]) and gait.gamma == tuple(g[k])
        assert gait.delta == tuple(d[k]) and gait.beta == tuple(b[k])
    single = [min_longitudinal_margin(GaitFormula(b[k], g[k], d[k], p[k])) for k in range(bsz)]
    batch = batch_min_longitudinal_margin(b, g, d, p)
    assert np.allclose(batch, single, atol=1e-12, rtol=0)


def test_n6_oracle_optimum_reachable() -> None:
    best = best_creeping_gait(6, 0.9, LegGeometry.default(6))
    assert best.gait is not None and best.margin is not None
    for encoding in ("ordered", "raw"):
        env = CreepingGaitEnv(encoding=encoding, n_legs=6, beta=0.9)
        reward, info = _step(env, env.encoding.encode(best.gait), 0.9)
        assert reward == pytest.approx(best.margin, abs=1e-6)
        assert info["optimum"] == pytest.approx(best.margin, abs=1e-12)
        assert info["regret"] == pytest.approx(0.0, abs=1e-6)


def test_make_encoding_errors() -> None:
    with pytest.raises(ValueError, match="unknown encoding"):
        make_encoding("phases", 4)
    with pytest.raises(ValueError, match="even number"):
        make_encoding("raw", 7)
    enc = make_encoding("ordered", 4)
    with pytest.raises(ValueError, match="non-finite"):
        enc.decode([0.0] * 10 + [np.nan], 0.9)
    with pytest.raises(ValueError, match=r"shape \(B, 11\)"):
        enc.decode_batch(np.zeros((3, 10)), 0.9)
    with pytest.raises(ValueError, match="non-finite"):
        enc.decode_batch(np.full((2, 11), np.inf), 0.9)


@settings(max_examples=150, deadline=None)
@given(
    action=st.lists(st.floats(-2.0, 2.0, width=32), min_size=11, max_size=11),
    beta=st.floats(0.75, 0.999999),  # swings shorter than EVENT_TOL count as instants
)
def test_ordered_decode_properties(action: list[float], beta: float) -> None:
    enc = make_encoding("ordered", 4)
    gait = enc.decode(np.array(action, dtype=np.float32), beta)
    assert gait.is_creeping
    assert not interference(gait).interferes
    assert gait.sequence in SEQUENCES
    m = min_longitudinal_margin(gait)
    assert m <= beta - 0.75 + 1e-12  # nothing beats Table I's crawl (beta < 1)
    _, g, _, p = enc.decode_batch(np.array([action], dtype=np.float32), beta)
    assert tuple(p[0]) == gait.phi and tuple(g[0]) == gait.gamma


@settings(max_examples=150, deadline=None)
@given(
    action=st.lists(st.floats(-1.0, 1.0, width=32), min_size=7, max_size=7),
    beta=st.floats(0.05, 1.0),
)
def test_raw_decode_properties(action: list[float], beta: float) -> None:
    enc = make_encoding("raw", 4)
    gait = enc.decode(np.array(action, dtype=np.float32), beta)
    assert not interference(gait).interferes
    raw_phi = [0.0] + [((a + 1.0) * 0.5) % 1.0 for a in np.float32(action[:3]).tolist()]
    for got, want in zip(gait.phi, raw_phi, strict=True):  # a snap moves a phase <= ~4e-6
        assert min(abs(got - want), 1 - abs(got - want)) <= 4 * enc.snap_tol + 1e-12
    *_, p = enc.decode_batch(np.array([action], dtype=np.float32), beta)
    assert tuple(p[0]) == gait.phi


@pytest.mark.parametrize("n_legs", [4, 6, 8])
def test_ordered_decoder_twins_equal_the_reference(n_legs: int) -> None:
    """``creep_env.engine``'s ordered decoder three times: the numpy batch
    (``ordered_phases_batch``) and the compiled twin inside the step (``ordered_gait``)
    equal the reference ``ordered_phases`` bit for bit, ties of keys, all-zero weights
    and touchdown times that round to 1 included."""
    from creep_env.engine import ordered_gait, ordered_phases, ordered_phases_batch

    enc = make_encoding("ordered", n_legs)
    rng = np.random.default_rng(n_legs)
    bsz = 400
    acts = rng.uniform(-1.0, 1.0, (bsz, enc.dim))
    beta = rng.uniform(1 - 1 / n_legs, 1.0, bsz)
    acts[::5, 0] = acts[::5, 1]  # tied keys
    acts[1::7, n_legs - 1 : 2 * n_legs - 1] = -1.0  # every weight 0: equal gaps
    beta[2::9] = np.nextafter(1.0, 0.0)  # no swing, last gap 0: touchdowns round to 1
    acts[2::9, 2 * n_legs - 2] = -1.0
    acts[3::11, : n_legs - 1] = 1.0  # every key on the face
    batch = ordered_phases_batch(acts, beta, n_legs)
    rows = np.array([enc.placement_lo, enc.placement_span, enc.delta])
    gait = np.zeros((4, n_legs))
    order = np.zeros(n_legs - 1, dtype=np.int64)
    clamped = 0
    for k in range(bsz):
        phi, by_key = ordered_phases(acts[k].tolist(), float(beta[k]), n_legs)
        assert batch[k].tolist() == phi, k
        ordered_gait(np.ascontiguousarray(acts[k]), float(beta[k]), rows, gait, order)
        assert gait[3].tolist() == phi, k
        assert gait[1].tolist() == enc.decode_order(acts[k].tolist(), float(beta[k]))[0]
        if len(set(phi)) == n_legs:  # the compiled order is by (phi, leg): equal here
            assert tuple(order.tolist()) == by_key
        clamped += phi.count(np.nextafter(1.0, 0.0)) > 0
    assert clamped > 0
