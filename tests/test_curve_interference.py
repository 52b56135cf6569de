"""Learning-curve rows judge a gait as the environment does: an interfering gait (Eq.
50-51, overlapping workspaces) has margin -inf there, so it is never a curve's margin, a
restart's pick or a success (issue 26's tight-body diagnosis found the curve crediting
them)."""

from __future__ import annotations

import numpy as np

from agents.config import ExperimentConfig
from agents.evaluate import ActionSource, curve_point
from creep_env.envs.creeping_gait import GaitTask
from creep_env.geometry import LegGeometry

TIGHT = LegGeometry([0.5, 0.5, 0.0, 0.0, -0.5, -0.5], 0.5)


def _centre_action(sequence: str) -> np.ndarray:
    """Equal gaps, centred placements, legs in ``sequence``'s order (free keys)."""
    rank = {int(leg): k for k, leg in enumerate(sequence)}
    keys = [(-1.0 + 2.0 * rank[leg] / 6) * 999.0 for leg in range(2, 7)]
    return np.array([*keys, *[0.0] * 12], dtype=np.float32)


def test_interfering_gait_gets_the_floor_in_a_curve_row() -> None:
    task = GaitTask(n_legs=6, beta=0.9, geometry=TIGHT, key_actions="free", full_info=False)
    action = _centre_action("134625")
    reward, info = task.evaluate_action(action, 0.9)
    assert info["interference"] and reward == task.margin_floor
    row = curve_point(ActionSource(action), task, [0.9], ExperimentConfig())
    assert row["margin_mean"] == task.margin_floor
    assert row["ratio_min"] == -1.0
    assert row["sequences"] == "134625"


def test_feasible_gait_keeps_its_margin_in_a_curve_row() -> None:
    task = GaitTask(n_legs=6, beta=0.9, geometry=TIGHT, key_actions="free", full_info=False)
    action = _centre_action("143625")
    reward, info = task.evaluate_action(action, 0.9)
    assert not info["interference"] and reward > 0.0
    row = curve_point(ActionSource(action), task, [0.9], ExperimentConfig())
    assert np.isclose(row["margin_mean"], reward)
    assert np.isclose(row["ratio_min"], reward / 0.2)
