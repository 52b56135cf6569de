"""D7 (MuJoCo part) of issue 10: MuJoCo's own instability warnings are an error, not a
verdict; the hold time is bounded."""

from __future__ import annotations

import importlib.util

import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("needs the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.geometry import LegGeometry
from creep_env.paper import eq78_gait
from creep_env.physics.model import MachineSpec
from creep_env.physics.probe import MAX_HOLD_S, UnstableSimulation, probe


def test_unstable_simulation_is_an_error_not_a_verdict(capfd: pytest.CaptureFixture[str]) -> None:
    # a stride of 1e12 m gives servo targets MuJoCo flags as "huge value in CTRL"; it then
    # resets the state, which used to read as a machine standing still ("stable")
    spec = MachineSpec(LegGeometry.default(4), stride_m=1e12)
    with pytest.raises(UnstableSimulation, match="unstable simulation"):
        probe(eq78_gait(0.9), 0.1, spec)
    out, err = capfd.readouterr()
    assert "WARNING" not in out + err  # MuJoCo's own message is folded into the error


def test_probe_still_gives_verdicts_after_an_unstable_one() -> None:
    with pytest.raises(UnstableSimulation):
        probe(eq78_gait(0.9), 0.1, MachineSpec(LegGeometry.default(4), stride_m=1e12))
    assert probe(eq78_gait(0.9), 0.1).stable


def test_hold_is_bounded() -> None:
    with pytest.raises(ValueError, match="hold_s"):
        probe(eq78_gait(0.9), 0.1, hold_s=MAX_HOLD_S * 10)
