"""The ideal legged machine (Def. 1) as a MuJoCo model: structure and named reads."""

from __future__ import annotations

import importlib.util
import xml.etree.ElementTree as ET

import numpy as np
import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.gait import GaitError
from creep_env.geometry import LegGeometry
from creep_env.physics.model import Machine, MachineSpec, build_mjcf

pytestmark = pytest.mark.physics


def _standing(n_legs: int) -> Machine:
    machine = Machine(MachineSpec.for_legs(n_legs))
    hips = machine.spec.hip_positions_m()
    feet = np.column_stack([hips, np.zeros(n_legs)])
    machine.pose(feet)
    machine.step(250)
    return machine


@pytest.mark.parametrize("n_legs", [4, 6])
def test_model_builds_and_stands_on_every_foot(n_legs: int) -> None:
    machine = _standing(n_legs)
    m = machine.model
    assert m.nu == 6 * n_legs  # x, y, z servo per leg, and a feed-forward force each
    assert m.nv == 6 + 3 * n_legs  # free body + three slides per leg
    assert sorted(machine.contact_points()) == list(range(1, n_legs + 1))
    assert machine.tilt() < 1e-3
    assert not machine.body_touches_floor()
    # feet do not sink: penetration well under a millimetre
    depth = [-machine.data.contact[k].dist for k in range(machine.data.ncon)]
    assert 0.0 < max(depth) < 2e-4


def test_legs_are_nearly_massless_and_the_cog_is_the_body_origin() -> None:
    spec = MachineSpec.for_legs(4)
    machine = Machine(spec)
    total = float(np.sum(machine.model.body_mass))
    assert total == pytest.approx(spec.body_mass_kg * (1.0 + 4e-4))
    machine.pose(np.column_stack([spec.hip_positions_m(), np.zeros(4)]))
    com = machine.com_position()
    body = machine.body_position()
    # the feet hang below the hips: the COM is below the body origin by a hair
    assert np.allclose(com[:2], body[:2], atol=1e-5)
    assert abs(com[2] - body[2]) < 1e-3 * spec.body_height_m


def test_named_reads_follow_the_feet_and_return_copies() -> None:
    machine = _standing(4)
    feet = machine.foot_positions()
    points = machine.contact_points()
    for leg, p in points.items():
        assert p[:2] == pytest.approx(feet[leg - 1, :2], abs=1e-6)
    com = machine.com_projection()
    com[0] += 1.0
    feet[0, 0] += 1.0
    assert machine.com_projection()[0] != com[0]
    assert machine.foot_positions()[0, 0] != feet[0, 0]


def test_foot_targets_move_the_feet() -> None:
    machine = Machine(MachineSpec.for_legs(4))
    hips = machine.spec.hip_positions_m()
    feet = np.column_stack([hips, np.zeros(4)])
    feet[3, 0] += 0.3 * machine.spec.stride_m  # leg 4 forward: COG inside legs 1, 3, 4
    machine.pose(feet)
    feet[1, 2] = 0.03  # lift leg 2 by 3 cm
    machine.set_foot_targets(feet)
    machine.step(200)
    assert sorted(machine.contact_points()) == [1, 3, 4]
    lifted = machine.foot_positions()[1, 2] - machine.spec.foot_radius_m
    assert lifted == pytest.approx(0.03, abs=2e-3)


def test_simulation_is_deterministic() -> None:
    a, b = _standing(4), _standing(4)
    assert np.array_equal(a.data.qpos, b.data.qpos)


def test_mjcf_is_generated_from_the_parameters() -> None:
    geometry = LegGeometry([1.0, 1.0, 0.0, 0.0, -1.0, -1.0], 0.5, 0.3)
    spec = MachineSpec(geometry, stride_m=0.5, body_mass_kg=7.0)
    root = ET.fromstring(build_mjcf(spec))
    assert len(root.findall(".//body[@name='torso']/body")) == 6
    leg5 = root.find(".//body[@name='leg5']")
    assert leg5 is not None
    x, y, _ = (float(v) for v in leg5.attrib["pos"].split())
    assert (x, y) == pytest.approx((-0.5, 0.15))  # hip of leg 5: x = -1 stride, left
    inertial = root.find(".//body[@name='torso']/inertial")
    assert inertial is not None and float(inertial.attrib["mass"]) == 7.0


def test_spec_rejects_bad_parameters() -> None:
    with pytest.raises(GaitError, match="stride_m"):
        MachineSpec.for_legs(4, stride_m=-1.0)
    with pytest.raises(GaitError, match="body_height_m"):
        MachineSpec.for_legs(4, body_height_m=0.01)
