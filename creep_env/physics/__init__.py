"""MuJoCo physics for creep_env: the ideal legged machine (Def. 1), Definition 3 as
an experiment (``probe``), walking rollouts (``walk``) and videos (``render``). The
Gymnasium environment scored by the physics is ``creep_env.envs.mujoco`` (above this
package: physics imports no environment; ``creep_env.physics.env`` is its old import
path).

This package is the only place that imports MuJoCo; the rest of creep_env works
without it. Importing it picks a headless OpenGL backend for rendering when none is
chosen: on Linux without a display, ``MUJOCO_GL=egl`` if libEGL is installed, else
``osmesa`` if libOSMesa is (``MUJOCO_GL`` must be set before MuJoCo is imported;
set it yourself to override).
"""

from __future__ import annotations

import ctypes.util
import os
import sys


def _choose_gl_backend() -> None:
    if "MUJOCO_GL" in os.environ or not sys.platform.startswith("linux"):
        return
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return
    if ctypes.util.find_library("EGL"):
        os.environ["MUJOCO_GL"] = "egl"
    elif ctypes.util.find_library("OSMesa"):
        os.environ["MUJOCO_GL"] = "osmesa"


_choose_gl_backend()

from creep_env.physics.model import Machine, MachineSpec, build_mjcf  # noqa: E402
from creep_env.physics.probe import ProbeResult, probe  # noqa: E402
from creep_env.physics.walk import WalkResult, walk  # noqa: E402

__all__ = [
    "Machine",
    "MachineSpec",
    "ProbeResult",
    "WalkResult",
    "build_mjcf",
    "probe",
    "walk",
]
