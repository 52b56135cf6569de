"""Frames and videos of the machine, headless (EGL, or OSMesa as the fallback).

Each frame shows the MuJoCo scene plus decor drawn on the floor: the support
pattern (the convex hull of the measured foot-floor contacts; green when the centre
of gravity's projection is inside it, red when outside), the COG projection (a
yellow disc, with a plumb line from the centre of mass) and the legs (grey rods from
hip to foot; the model's legs are massless joints with nothing to see). The camera
follows the body from behind and to the left; shadows are off, so that
nothing hides the decor on the floor.

``creep_env.physics`` sets ``MUJOCO_GL`` before MuJoCo is imported (see there).
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType

import mujoco
import numpy as np
import numpy.typing as npt

from creep_env.gait import GaitError, GaitFormula
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.walk import PERIOD_S, WalkResult, walk

__all__ = [
    "VIDEO_FPS",
    "VIDEO_SPEED",
    "FrameRenderer",
    "RenderError",
    "convex_hull",
    "record_walk",
    "write_video",
]

FRAME_WIDTH_PX = 640
FRAME_HEIGHT_PX = 480
DECOR_HEIGHT_M = 0.0015
"""Height above the floor of the drawn support pattern and COG disc."""
EDGE_RADIUS_M = 0.007
COG_DISC_RADIUS_M = 0.025
LEG_RADIUS_M = 0.004
DECOR_EMISSION = 0.7
CAMERA_DISTANCE_M = 1.3
CAMERA_AZIMUTH_DEG = 135.0
CAMERA_ELEVATION_DEG = -55.0

_STABLE_RGBA = np.array([0.1, 0.7, 0.2, 1.0], dtype=np.float32)
_UNSTABLE_RGBA = np.array([0.85, 0.1, 0.1, 1.0], dtype=np.float32)
_COG_RGBA = np.array([1.0, 0.8, 0.0, 1.0], dtype=np.float32)
_LEG_RGBA = np.array([0.35, 0.35, 0.35, 1.0], dtype=np.float32)
_EYE3 = np.eye(3).reshape(-1)


class RenderError(OSError):
    """No OpenGL context could be made, or a video could not be written."""


def convex_hull(points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """Convex hull of 2-D points, counter-clockwise (monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0.0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0.0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


class FrameRenderer:
    """Renders RGB frames of a ``Machine`` with the support pattern and COG drawn.

    Use as a context manager (or call ``close``) to free the OpenGL context.
    """

    def __init__(
        self, machine: Machine, width: int = FRAME_WIDTH_PX, height: int = FRAME_HEIGHT_PX
    ) -> None:
        self.machine = machine
        try:
            self._renderer = mujoco.Renderer(machine.model, height=height, width=width)
        except Exception as exc:  # the backends raise several types
            backend = os.environ.get("MUJOCO_GL", "(unset)")
            raise RenderError(
                f"cannot create an OpenGL context (MUJOCO_GL={backend}): {exc}; headless, "
                "install libegl1 (MUJOCO_GL=egl) or libosmesa6 (MUJOCO_GL=osmesa) and set "
                "MUJOCO_GL before mujoco is first imported"
            ) from exc
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._camera.distance = CAMERA_DISTANCE_M
        self._camera.azimuth = CAMERA_AZIMUTH_DEG
        self._camera.elevation = CAMERA_ELEVATION_DEG
        self._option = mujoco.MjvOption()

    def __enter__(self) -> FrameRenderer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """Free the renderer's OpenGL resources."""
        self._renderer.close()

    def _add_geom(self, gtype: int, rgba: npt.NDArray[np.float32]) -> mujoco.MjvGeom | None:
        scene = self._renderer.scene
        if scene.ngeom >= scene.maxgeom:
            return None
        geom = scene.geoms[scene.ngeom]
        mujoco.mjv_initGeom(geom, gtype, np.zeros(3), np.zeros(3), _EYE3, rgba)
        geom.emission = DECOR_EMISSION  # flat colours, readable under any light
        geom.category = mujoco.mjtCatBit.mjCAT_DECOR
        scene.ngeom += 1
        return geom

    def _add_segment(
        self,
        a: npt.NDArray[np.float64],
        b: npt.NDArray[np.float64],
        radius: float,
        rgba: npt.NDArray[np.float32],
    ) -> None:
        if float(np.linalg.norm(b - a)) < 1e-9:
            return
        geom = self._add_geom(mujoco.mjtGeom.mjGEOM_CAPSULE, rgba)
        if geom is not None:
            mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, radius, a, b)

    def _decorate(self) -> None:
        m = self.machine
        for hip, foot in zip(m.hip_positions(), m.foot_positions(), strict=True):
            self._add_segment(hip, foot, LEG_RADIUS_M, _LEG_RGBA)
        com = m.com_position()
        pts = [(float(p[0]), float(p[1])) for p in m.contact_points().values()]
        hull = convex_hull(pts)
        inside = len(hull) >= 3 and all(
            (q[0] - p[0]) * (com[1] - p[1]) - (q[1] - p[1]) * (com[0] - p[0]) > 0.0
            for p, q in zip(hull, hull[1:] + hull[:1], strict=True)
        )
        rgba = _STABLE_RGBA if inside else _UNSTABLE_RGBA
        z = DECOR_HEIGHT_M
        if len(hull) >= 2:
            ring = hull + hull[:1] if len(hull) >= 3 else hull
            for p, q in itertools.pairwise(ring):
                self._add_segment(np.array([*p, z]), np.array([*q, z]), EDGE_RADIUS_M, rgba)
        disc = self._add_geom(mujoco.mjtGeom.mjGEOM_CYLINDER, _COG_RGBA)
        if disc is not None:
            disc.size[:] = (COG_DISC_RADIUS_M, COG_DISC_RADIUS_M, 0.5 * z)
            disc.pos[:] = (com[0], com[1], 0.5 * z)
        self._add_segment(com, np.array([com[0], com[1], z]), 0.0015, _COG_RGBA)

    def render(self) -> npt.NDArray[np.uint8]:
        """The current state as an ``(height, width, 3)`` uint8 RGB image."""
        body = self.machine.body_position()
        self._camera.lookat[:] = (body[0], body[1], 0.5 * max(body[2], 0.0))
        self._renderer.update_scene(self.machine.data, self._camera, self._option)
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self._decorate()
        return np.asarray(self._renderer.render(), dtype=np.uint8)


def write_video(frames: Sequence[npt.NDArray[np.uint8]], path: str | Path, fps: float) -> Path:
    """Write ``frames`` to ``path``: an MP4 (H.264, via imageio-ffmpeg) or a GIF.

    The format follows the suffix (``.mp4`` or ``.gif``); a bad suffix or frame rate
    raises ``GaitError`` (a ``ValueError``), a failure to write ``RenderError``.
    """
    import imageio.v2 as iio

    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise GaitError(f"{out}: the video must be a .mp4 or a .gif file")
    if not frames:
        raise GaitError(f"{out}: no frames to write")
    if not (math.isfinite(fps) and fps > 0.0):
        raise GaitError(f"fps = {fps} must be a positive number")
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        if suffix == ".mp4":
            with iio.get_writer(
                out,
                format="FFMPEG",
                mode="I",
                fps=fps,
                codec="libx264",
                quality=7,
                macro_block_size=1,
                ffmpeg_log_level="error",
            ) as writer:
                for frame in frames:
                    writer.append_data(frame)  # type: ignore[attr-defined]
        else:
            with iio.get_writer(out, format="GIF", mode="I", duration=1000.0 / fps, loop=0) as w:
                for frame in frames:
                    w.append_data(frame)  # type: ignore[attr-defined]
    except (OSError, RuntimeError, ValueError) as exc:
        raise RenderError(f"{out}: cannot write the video: {exc}") from exc
    return out


VIDEO_FPS = 25.0
"""Frame rate of the videos, frames per second."""

VIDEO_SPEED = 2.0
"""Simulated seconds per second of video (the walk is slow: a cycle lasts seconds)."""


def record_walk(
    gait: GaitFormula,
    path: str | Path,
    cycles: float = 2.0,
    spec: MachineSpec | None = None,
    *,
    period_s: float = PERIOD_S,
    fps: float = VIDEO_FPS,
    speed: float = VIDEO_SPEED,
    width: int = FRAME_WIDTH_PX,
    height: int = FRAME_HEIGHT_PX,
) -> tuple[WalkResult, Path, int]:
    """Walk ``gait`` (see ``walk``) and write a video of it to ``path`` (.mp4 / .gif).

    A frame is taken every ``speed / fps`` simulated seconds. Returns the rollout's
    result, the path written and the number of frames rendered (a GIF may store
    fewer: consecutive identical frames are merged).
    """
    for name, value in (("fps", fps), ("speed", speed)):
        if not (math.isfinite(value) and value > 0.0):
            raise GaitError(f"{name} = {value} must be a positive number")
    if Path(path).suffix.lower() not in (".mp4", ".gif"):
        raise GaitError(f"{path}: the video must be a .mp4 or a .gif file")
    machine = Machine(spec if spec is not None else MachineSpec.for_legs(gait.n_legs))
    frames: list[npt.NDArray[np.uint8]] = []
    with FrameRenderer(machine, width, height) as renderer:

        def grab(_machine: Machine, _t: float) -> None:
            frames.append(renderer.render())

        result = walk(
            gait, cycles, machine=machine, period_s=period_s, on_frame=grab, frame_s=speed / fps
        )
    return result, write_video(frames, path, fps), len(frames)
