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
import tempfile
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import numpy.typing as npt

from creep_env.extras import needs_extra
from creep_env.gait import GaitError, GaitFormula
from creep_env.margins import convex_hull, longitudinal_margin
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.walk import PERIOD_S, WalkResult, walk

with needs_extra("physics", "MuJoCo physics (CreepingGaitMujoco-v0, creep probe / walk / render)"):
    import mujoco

__all__ = [
    "VIDEO_FPS",
    "VIDEO_SPEED",
    "FrameRenderer",
    "RenderError",
    "annotate",
    "convex_hull",
    "draw_labels",
    "project_points",
    "record_walk",
    "walk_caption",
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
CAMERA_ELEVATION_DEG = -30.0
INSET_FRACTION = 0.36
"""Side of the inset plan view, as a fraction of the frame height."""
INSET_HALF_STRIDES = 1.6
"""Half the width of the inset plan view, strides (around the COG)."""

_STABLE_RGBA = np.array([0.1, 0.7, 0.2, 1.0], dtype=np.float32)
_UNSTABLE_RGBA = np.array([0.85, 0.1, 0.1, 1.0], dtype=np.float32)
_COG_RGBA = np.array([1.0, 0.8, 0.0, 1.0], dtype=np.float32)
_LEG_RGBA = np.array([0.35, 0.35, 0.35, 1.0], dtype=np.float32)
_EYE3 = np.eye(3).reshape(-1)


class RenderError(OSError):
    """No OpenGL context could be made, or a video could not be written."""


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
        elif len(hull) == 1:  # one foot down: a red ring around it
            ring_geom = self._add_geom(mujoco.mjtGeom.mjGEOM_CYLINDER, _UNSTABLE_RGBA)
            if ring_geom is not None:
                ring_geom.size[:] = (2.0 * EDGE_RADIUS_M, 2.0 * EDGE_RADIUS_M, 0.5 * z)
                ring_geom.pos[:] = (hull[0][0], hull[0][1], 0.5 * z)
        # swing feet: a thin plumb line to the floor shows how high each one is
        for foot, clear in zip(m.foot_positions(), m.foot_clearances(), strict=True):
            if clear > 0.003:
                floor = np.array([foot[0], foot[1], z])
                self._add_segment(foot, floor, 0.0012, _LEG_RGBA)
        disc = self._add_geom(mujoco.mjtGeom.mjGEOM_CYLINDER, _COG_RGBA)
        if disc is not None:
            disc.size[:] = (COG_DISC_RADIUS_M, COG_DISC_RADIUS_M, 0.5 * z)
            disc.pos[:] = (com[0], com[1], 0.5 * z)
        self._add_segment(com, np.array([com[0], com[1], z]), 0.0015, _COG_RGBA)

    def render(self, caption: Sequence[str] | None = None) -> npt.NDArray[np.uint8]:
        """The current state as an ``(height, width, 3)`` uint8 RGB image; with
        ``caption`` (lines of text, e.g. from ``walk_caption``) the frame also gets
        the leg numbers at the feet, the caption and the inset plan view
        (``annotate``)."""
        body = self.machine.body_position()
        self._camera.lookat[:] = (body[0], body[1], 0.5 * max(body[2], 0.0))
        self._renderer.update_scene(self.machine.data, self._camera, self._option)
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self._decorate()
        frame = np.asarray(self._renderer.render(), dtype=np.uint8)
        if caption is None:
            return frame
        return annotate(frame, self.machine, self.project(self.machine.foot_positions()), caption)

    def project(self, points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """``(k, 2)`` pixel coordinates (x right, y down) of world ``points`` ``(k, 3)``
        in the last rendered view (NaN behind the camera)."""
        return project_points(self._renderer, points)


def project_points(renderer: Any, points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Pixel coordinates of world ``points`` in the last view of a ``mujoco.Renderer``
    (its scene's first OpenGL camera and frustum)."""
    cam = renderer.scene.camera[0]
    pos = np.asarray(cam.pos, dtype=np.float64)
    fwd = np.asarray(cam.forward, dtype=np.float64)
    up = np.asarray(cam.up, dtype=np.float64)
    right = np.cross(fwd, up)
    rel = np.asarray(points, dtype=np.float64) - pos
    z = rel @ fwd
    near = float(cam.frustum_near)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = (rel @ right) * near / z
        y = (rel @ up) * near / z
    top, bottom = float(cam.frustum_top), float(cam.frustum_bottom)
    w, h = renderer.width, renderer.height
    half_w = float(cam.frustum_width) or 0.5 * (top - bottom) * w / h  # 0: the aspect
    left = float(cam.frustum_center) - half_w
    px = (x - left) / (2.0 * half_w) * w
    py = (top - y) / (top - bottom) * h
    out = np.column_stack([px, py])
    out[z <= 0.0] = np.nan
    return out


def draw_labels(
    frame: npt.NDArray[np.uint8], points_px: npt.NDArray[np.float64], caption: Sequence[str]
) -> npt.NDArray[np.uint8]:
    """``frame`` with leg numbers beside ``points_px`` (row ``i``: leg ``i + 1``) and
    ``caption`` in a box at the top left."""
    with needs_extra("physics", "drawing video frames"):
        from PIL import Image, ImageDraw

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img, "RGBA")
    _labels(draw, points_px, caption, frame.shape[1], frame.shape[0])
    return np.asarray(img, dtype=np.uint8)


def _labels(
    draw: Any, points_px: npt.NDArray[np.float64], caption: Sequence[str], w: int, h: int
) -> Any:
    small = _font(max(10, h // 34))
    for leg, (x, y) in enumerate(points_px, start=1):
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        tx, ty = x + 6, y - 22
        draw.rectangle((tx - 2, ty - 1, tx + 12, ty + 15), fill=(255, 255, 255, 210))
        draw.text((tx, ty), str(leg), fill=(0, 0, 0, 255), font=small)
    big = _font(max(11, h // 30))
    line_h = max(13, h // 26)
    draw.rectangle((4, 4, int(0.62 * w), 8 + line_h * len(caption)), fill=(255, 255, 255, 200))
    for i, line in enumerate(caption):
        draw.text((8, 6 + i * line_h), line, fill=(0, 0, 0, 255), font=big)
    return small


def walk_caption(gait: GaitFormula, t: float, machine: Machine, period_s: float) -> list[str]:
    """Caption of a walking frame: the gait, the time in the cycle and the margin
    measured now (longitudinal, Def. 10, of the measured support pattern)."""
    pts = list(machine.support_points_strides().values())
    lon = longitudinal_margin(pts)
    margin = f"{lon:+.3f}" if math.isfinite(lon) else ("-inf" if lon < 0 else "+inf")
    name = f" ({gait.name})" if gait.name else ""
    betas = sorted(set(gait.beta))
    beta = f"{betas[0]:g}" if len(betas) == 1 else "/".join(f"{b:g}" for b in gait.beta)
    return [
        f"sequence {gait.sequence}{name}, beta = {beta}",
        f"t = {t % 1.0:.3f} cycle  ({t * period_s:5.2f} s, {period_s:g} s/cycle)",
        f"margin {margin} strides (measured)",
    ]


def _font(size: int) -> Any:
    with needs_extra("physics", "drawing video frames"):
        from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: one bitmap size
        return ImageFont.load_default()


def annotate(
    frame: npt.NDArray[np.uint8],
    machine: Machine,
    feet_px: npt.NDArray[np.float64],
    caption: Sequence[str],
) -> npt.NDArray[np.uint8]:
    """Draw on ``frame``: the leg numbers at the feet (``feet_px``, pixels), the
    ``caption`` at the top left and an inset plan view of the support pattern at
    the bottom right, as in the paper's Fig. 1 and Fig. 3: the body, the legs from
    hip to foot, feet on the floor filled and lifted ones open, the measured
    support pattern (green with the COG inside, red outside) and the COG (yellow),
    forward up."""
    with needs_extra("physics", "drawing video frames"):
        from PIL import Image, ImageDraw

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img, "RGBA")
    h, w = frame.shape[:2]
    small = _labels(draw, feet_px, caption, w, h)
    _draw_inset(img, machine, small)
    return np.asarray(img, dtype=np.uint8)


def _draw_inset(img: Any, machine: Machine, font: Any) -> None:
    with needs_extra("physics", "drawing video frames"):
        from PIL import Image, ImageDraw

    w, h = img.size
    side = int(INSET_FRACTION * h)
    inset = Image.new("RGBA", (side, side), (255, 255, 255, 230))
    draw = ImageDraw.Draw(inset, "RGBA")
    x0 = y0 = 0
    scale = side / (2.0 * INSET_HALF_STRIDES)
    cx, cy = side / 2.0, side / 2.0

    def px(p: tuple[float, float]) -> tuple[float, float]:  # plan (x fwd, y left) -> pixels
        return cx - p[1] * scale, cy - p[0] * scale

    lam = machine.spec.stride_m
    body = machine.body_position()
    hl, hw = machine.body_half_size_m()
    corners = [(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)]
    heading = machine.heading()
    c, s = math.cos(heading), math.sin(heading)
    world = [np.array([body[0] + c * a - s * b, body[1] + s * a + c * b]) for a, b in corners]
    draw.polygon([px(machine.to_strides(p)) for p in world], fill=(90, 130, 200, 90))
    support = machine.support_points_strides()
    hull = convex_hull(list(support.values()))
    inside = len(hull) >= 3 and all(
        (q[0] - p[0]) * (-p[1]) - (q[1] - p[1]) * (-p[0]) > 0.0
        for p, q in zip(hull, hull[1:] + hull[:1], strict=True)
    )
    colour = (30, 170, 60) if inside else (215, 30, 30)
    if len(hull) >= 3:
        draw.polygon([px(p) for p in hull], fill=(*colour, 70), outline=(*colour, 255))
    elif len(hull) == 2:
        draw.line([px(p) for p in hull], fill=(*colour, 255), width=3)
    feet = machine.foot_positions()
    hips = machine.hip_positions()
    for leg in range(1, machine.n_legs + 1):
        f = px(machine.to_strides(feet[leg - 1]))
        hp = px(machine.to_strides(hips[leg - 1]))
        draw.line([hp, f], fill=(110, 110, 110, 255), width=2)
        r = max(3, side // 40)
        box = (f[0] - r, f[1] - r, f[0] + r, f[1] + r)
        if leg in support:
            draw.ellipse(box, fill=(0, 0, 0, 255))
        else:
            draw.ellipse(box, outline=(0, 0, 0, 255), width=2)
        draw.text((f[0] + r + 1, f[1] - 2 * r - 2), str(leg), fill=(0, 0, 0, 255), font=font)
    r = max(3, side // 30)
    draw.ellipse((cx - r, cy - r, cx + r, cy + r), fill=(255, 205, 0, 255), outline=(0, 0, 0))
    draw.line([(x0 + 8, y0 + 22), (x0 + 8, y0 + 8)], fill=(0, 0, 0, 255), width=2)
    draw.polygon([(x0 + 4, y0 + 12), (x0 + 12, y0 + 12), (x0 + 8, y0 + 5)], fill=(0, 0, 0, 255))
    draw.text((x0 + 14, y0 + 4), f"plan, 1 stride = {lam:g} m", fill=(0, 0, 0, 255), font=font)
    draw.rectangle((0, 0, side - 1, side - 1), outline=(0, 0, 0, 255))
    img.paste(inset, (w - side - 6, h - side - 6), inset)


def check_video_path(path: str | Path) -> Path:
    """``path`` if a video can be written there: a .mp4 or .gif name (not a folder) in
    an existing, writable folder; else ``GaitError`` (checked before the walk)."""
    out = Path(path)
    if out.suffix.lower() not in (".mp4", ".gif") or str(path).endswith(("/", "\\")):
        raise GaitError(f"{path}: the video must be a .mp4 or a .gif file")
    if out.is_dir():
        raise GaitError(f"{out} is a folder; give a file name ending in .mp4 or .gif")
    folder = out.parent
    if not folder.is_dir():
        raise GaitError(f"{out}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise GaitError(f"{out}: the folder {folder} is not writable")
    return out


def write_video(frames: Sequence[npt.NDArray[np.uint8]], path: str | Path, fps: float) -> Path:
    """Write ``frames`` to ``path``: an MP4 (H.264, via imageio-ffmpeg) or a GIF.

    The format follows the suffix (``.mp4`` or ``.gif``); a bad suffix, folder or frame
    rate raises ``GaitError`` (a ``ValueError``), a failure to write ``RenderError``. The
    file is encoded under a temporary name beside it and renamed when complete.
    """
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise GaitError(f"{out}: the video must be a .mp4 or a .gif file")
    if not frames:
        raise GaitError(f"{out}: no frames to write")
    if not (math.isfinite(fps) and fps > 0.0):
        raise GaitError(f"fps = {fps} must be a positive number")
    check_video_path(out)
    # a temporary name in the same folder, renamed when complete: a kill while encoding
    # leaves the previous video as it was
    fd, name = tempfile.mkstemp(prefix=f".{out.stem}.", suffix=f".part{suffix}", dir=out.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        _encode(frames, tmp, suffix, fps)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, out)
    except (OSError, RuntimeError, ValueError) as exc:
        raise RenderError(f"{out}: cannot write the video: {exc}") from exc
    finally:
        tmp.unlink(missing_ok=True)
    return out


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _encode(frames: Sequence[npt.NDArray[np.uint8]], out: Path, suffix: str, fps: float) -> None:
    """Encode ``frames`` into ``out``: H.264 MP4 (imageio-ffmpeg) or GIF, by ``suffix``."""
    with needs_extra("physics", "writing videos"):
        import imageio.v2 as iio

    if suffix == ".mp4":
        writer = iio.get_writer(
            out, format="FFMPEG", mode="I", fps=fps, codec="libx264", quality=7,
            macro_block_size=1, ffmpeg_log_level="error",
        )  # fmt: skip
    else:
        writer = iio.get_writer(out, format="GIF", mode="I", duration=1000.0 / fps, loop=0)
    with writer:
        for frame in frames:
            writer.append_data(frame)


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
    annotated: bool = True,
) -> tuple[WalkResult, Path, int]:
    """Walk ``gait`` (see ``walk``) and write a video of it to ``path`` (.mp4 / .gif).

    A frame is taken every ``speed / fps`` simulated seconds; ``annotated`` frames
    carry the leg numbers, the time in the cycle, the current margin and the inset
    plan view (``annotate``). Returns the rollout's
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

        def grab(m: Machine, t: float) -> None:
            caption = walk_caption(gait, t, m, period_s) if annotated else None
            frames.append(renderer.render(caption))

        result = walk(
            gait, cycles, machine=machine, period_s=period_s, on_frame=grab, frame_s=speed / fps
        )
    return result, write_video(frames, path, fps), len(frames)
