"""Gymnasium's Ant walks a gait through inverse kinematics: the crawl walks, 1324 tips."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.cli import main
from creep_env.gait import GaitError
from creep_env.paper import eq78_gait
from creep_env.physics.cases import GAIT_1324
from creep_env.physics.robots import ANT_TORQUE_LIMIT_NM, AntRobot, ant_xml_path, walk_robot

pytestmark = pytest.mark.physics


def test_the_ant_is_gymnasiums_with_its_joints_and_limits() -> None:
    assert Path(ant_xml_path()).name == "ant.xml"
    ant = AntRobot()
    m = ant.model
    assert m.nu == 8 and m.njnt == 9  # free joint + hip and ankle per leg
    for leg in range(1, 5):
        hip, ankle = ant.ranges[leg]
        assert np.allclose(np.degrees(hip), [-30.0, 30.0])
        assert np.isclose(abs(np.degrees(ankle)).min(), 30.0)
        assert np.isclose(abs(np.degrees(ankle)).max(), 70.0)
    assert np.allclose(m.actuator_forcerange, [[-ANT_TORQUE_LIMIT_NM, ANT_TORQUE_LIMIT_NM]] * 8)


def test_inverse_kinematics_reaches_the_crawls_feet_within_the_joint_ranges() -> None:
    ant = AntRobot()
    gait = eq78_gait(0.9)
    for t in np.linspace(0.0, 1.0, 41):
        for leg, target in ant.targets(gait, float(t), 8.0, 0.05).items():
            q = ant.ik(leg, target)
            lo, hi = ant.ranges[leg][:, 0], ant.ranges[leg][:, 1]
            assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
            p = ant._foot(leg, q)
            err = float(np.hypot(p[0] - target[0], p[2] - target[2]))
            if gait.in_stance(leg, float(t)):
                assert err < 1e-4  # supporting feet exactly where the gait puts them
            else:  # a lifted foot at the front of its stroke meets the hip's 30 degrees
                assert err < 0.02


def test_the_crawl_walks_and_1324_tips() -> None:
    crawl = walk_robot(eq78_gait(0.9), cycles=1.0)
    assert crawl.stable and not crawl.tipped
    assert crawl.distance_strides == pytest.approx(1.0, abs=0.1)
    assert abs(crawl.min_margin_longitudinal - crawl.kinematic_margin_longitudinal) < 0.02
    assert 0.0 < max(crawl.peak_torque_nm.values()) <= ANT_TORQUE_LIMIT_NM
    seq = walk_robot(GAIT_1324, cycles=1.0)
    assert seq.tipped and not seq.stable and seq.min_margin_longitudinal < 0.0
    assert seq.kinematic_margin_longitudinal < 0.0


def test_cli_walks_the_robot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "g.json"
    path.write_text(GAIT_1324.to_json())
    assert main(["walk", str(path), "--robot", "ant", "--cycles", "1", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["robot"] == "ant" and rep["tipped"] is True
    assert set(rep["peak_torque_nm"]) == {f"{j}_{i}" for j in ("hip", "ankle") for i in range(1, 5)}
    with pytest.raises(GaitError, match="robot"):
        walk_robot(GAIT_1324, "spot")
