"""Bodies whose same-side workspaces overlap (the tight hexapod of results/hexapod):
the environments check Eq. 50-51 per gait and an interfering gait is infeasible."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from creep_env.envs.creeping_gait import CreepingGaitEnv
from creep_env.envs.encodings import make_encoding
from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.geometry import LegGeometry, regular_min_clearance
from creep_env.margins import interference
from creep_env.oracle import optimise_sequence, rank_sequences

TIGHT = LegGeometry([0.5, 0.5, 0.0, 0.0, -0.5, -0.5], 0.5)
"""results/hexapod/geometry_tight.json: workspaces one stride long, overlapping by half."""
QUAD_OVERLAP = LegGeometry([0.75, 0.75, -0.25, -0.25], 0.75)


def test_overlap_is_found_and_disjoint_bodies_have_none() -> None:
    assert TIGHT.same_side_overlap() == (1, 3)
    assert QUAD_OVERLAP.same_side_overlap() == (1, 3)
    for n in (4, 6, 8):
        assert LegGeometry.default(n).same_side_overlap() is None


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from([TIGHT, QUAD_OVERLAP, LegGeometry.default(6)]),
    st.floats(0.84, 0.99),
    st.integers(0, 2**32 - 1),
    st.sampled_from(["ordered", "raw"]),
)
def test_closed_form_clearance_equals_the_model(
    geo: LegGeometry, beta: float, seed: int, encoding: str
) -> None:
    enc = make_encoding(encoding, geo.n_legs, geo)
    rng = np.random.default_rng(seed)
    acts = rng.uniform(-1.0, 1.0, (20, enc.dim))
    acts[:5] = np.round(acts[:5])  # box faces: singular gaits, coincident events
    for a in acts:
        gait = enc.decode(a, beta)
        ref = interference(gait).min_clearance
        c = regular_min_clearance([beta], [gait.gamma], [gait.phi])[0]
        assert c == ref or abs(c - ref) <= 1e-9


def test_env_declares_interfering_gaits_infeasible_single_and_vector_agree() -> None:
    kw = {"beta": 0.9, "n_legs": 6, "geometry": TIGHT, "full_info": False}
    env = CreepingGaitEnv(**kw)  # type: ignore[arg-type]
    venv = CreepingGaitVectorEnv(256, **kw)  # type: ignore[arg-type]
    venv.reset(seed=0)
    rng = np.random.default_rng(3)
    acts = rng.uniform(-1, 1, (256, 17)).astype(np.float32)
    _, vr, _, _, vinfo = venv.step(acts)
    bad = vinfo["final_info"]["interference"]
    assert 0 < bad.sum() < 256
    assert np.all(vr[bad] == -1.0)
    for a, r, b in zip(acts, vr, bad, strict=True):
        env.reset(seed=0)
        _, r1, _, _, info = env.step(a)
        assert info["interference"] == bool(b)
        assert r1 == r
        gait = env.task.encoding.decode(a, 0.9)
        assert bool(b) == interference(gait).interferes
        if b:
            assert info["margin_longitudinal"] is None and info["floored"]


@pytest.mark.parametrize("beta", [0.85, 0.9, 0.95])
def test_the_oracles_best_on_the_tight_body_is_reachable(beta: float) -> None:
    best = rank_sequences(6, beta, TIGHT)[0]
    env = CreepingGaitEnv(beta=beta, n_legs=6, geometry=TIGHT, full_info=False)
    env.reset(seed=0)
    res = optimise_sequence(best.sequence, beta, TIGHT)
    gait = res.gait
    assert gait is not None
    a = env.task.encoding.encode(gait)
    _, r, _, _, info = env.step(a)
    assert info["sequence"] == best.sequence and not info["interference"]
    assert r == pytest.approx(best.margin, abs=1e-6)
    # the wave gait 164253, the default body's winner, is infeasible here
    assert optimise_sequence("164253", beta, TIGHT).status == "infeasible"


def test_misordered_workspaces_are_refused() -> None:
    geo = LegGeometry([0.0, 0.0, 0.5, 0.5], 1.0)  # the hind legs reach further forward
    with pytest.raises(ValueError, match="reaches ahead"):
        CreepingGaitEnv(geometry=geo)
