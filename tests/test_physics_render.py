"""Headless frames and videos: non-blank, with the support pattern and COG drawn."""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

if importlib.util.find_spec("mujoco") is None:
    pytest.skip("the MuJoCo tests need the [physics] extra (mujoco)", allow_module_level=True)

from creep_env.envs.mujoco import CreepingGaitMujocoEnv
from creep_env.paper import eq78_gait
from creep_env.physics.cases import GAIT_1324
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.probe import probe_pose
from creep_env.physics.render import FrameRenderer, RenderError, record_walk

pytestmark = pytest.mark.physics

WIDTH, HEIGHT = 320, 240


@pytest.fixture
def machine_and_renderer() -> Iterator[tuple[Machine, FrameRenderer]]:
    machine = Machine(MachineSpec.for_legs(4))
    try:
        renderer = FrameRenderer(machine, WIDTH, HEIGHT)
    except RenderError as exc:
        if os.environ.get("CI"):
            raise  # CI installs libegl1 / libosmesa6: rendering must work there
        pytest.skip(f"no headless OpenGL backend here: {exc}")
    with renderer:
        yield machine, renderer


def _count(img: np.ndarray, colour: str) -> int:
    """Pixels of a decor colour: the floor and the body are grey and blue."""
    r, g, b = (img[..., k].astype(int) for k in range(3))
    if colour == "green":
        mask = (g > r + 60) & (g > b + 40)
    elif colour == "red":
        mask = (r > g + 60) & (r > b + 50)
    else:  # yellow
        mask = (r > b + 100) & (g > b + 80)
    return int(np.sum(mask))


def test_frame_is_not_blank_and_shows_a_green_pattern_when_stable(
    machine_and_renderer: tuple[Machine, FrameRenderer],
) -> None:
    machine, renderer = machine_and_renderer
    machine.pose(probe_pose(eq78_gait(0.9), 0.45, machine.spec))
    machine.step(50)
    img = renderer.render()
    assert img.shape == (HEIGHT, WIDTH, 3) and img.dtype == np.uint8
    assert float(img.std()) > 10.0
    assert _count(img, "green") > 100 and _count(img, "red") < 10
    assert _count(img, "yellow") > 20  # the COG projection


def test_pattern_turns_red_when_the_cog_is_outside(
    machine_and_renderer: tuple[Machine, FrameRenderer],
) -> None:
    machine, renderer = machine_and_renderer
    machine.pose(probe_pose(GAIT_1324, 0.96, machine.spec))
    machine.step(60)  # tipping: the far foot is off, two feet hold the edge
    assert len(machine.contact_points()) == 2
    img = renderer.render()
    assert _count(img, "red") > 100 and _count(img, "green") < 10


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_video_of_the_crawl(
    tmp_path: Path, suffix: str, machine_and_renderer: tuple[Machine, FrameRenderer]
) -> None:
    import imageio.v2 as iio

    out = tmp_path / f"crawl{suffix}"
    result, path, n_frames = record_walk(
        eq78_gait(0.9), out, 0.25, period_s=2.0, fps=10.0, speed=1.0, width=160, height=128
    )
    assert path == out and out.stat().st_size > 1000
    assert not result.tipped
    # 0.25 s of settling and 0.5 s of walking at 10 frames per simulated second
    assert n_frames == 3 + 5
    if suffix == ".mp4":
        # count with ffprobe-like parsing: imageio-ffmpeg 0.8.2's frame reader leaves
        # ffmpeg's pipes open (an unraisable ResourceWarning that is not ours)
        import imageio_ffmpeg

        assert out.read_bytes()[4:8] == b"ftyp"
        n_stored, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
        assert n_stored == n_frames and seconds == pytest.approx(n_frames / 10.0)
    else:  # the GIF writer merges the identical frames of the motionless start
        with iio.get_reader(out) as reader:
            frames = np.stack([np.asarray(f)[..., :3] for f in reader])
        assert 5 <= len(frames) <= n_frames
        assert frames.shape[1:3] == (128, 160)
        assert float(frames[-1].std()) > 10.0


def test_env_renders_rgb_array(machine_and_renderer: tuple[Machine, FrameRenderer]) -> None:
    env = CreepingGaitMujocoEnv(render_mode="rgb_array", cycles=0.25, width=WIDTH, height=HEIGHT)
    env.reset(seed=1)
    before = env.render()
    env.step(env.action_space.sample())
    after = env.render()
    assert before is not None and after is not None
    assert before.shape == after.shape == (HEIGHT, WIDTH, 3)
    assert float(after.std()) > 10.0
    env.close()


def test_annotated_frame_numbers_the_legs_and_shows_the_plan_view(
    machine_and_renderer: tuple[Machine, FrameRenderer],
) -> None:
    from creep_env.physics.render import INSET_FRACTION, walk_caption

    machine, renderer = machine_and_renderer
    gait = eq78_gait(0.9)
    machine.pose(probe_pose(gait, 0.45, machine.spec))
    machine.step(50)
    plain = renderer.render()
    caption = walk_caption(gait, 0.45, machine, 4.0)
    assert caption[0].startswith("sequence 1423 (crawl)") and "t = 0.450 cycle" in caption[1]
    assert "margin +0.2" in caption[2]  # Eq. 78 at t = 0.45: 0.2 strides
    img = renderer.render(caption)
    feet = renderer.project(machine.foot_positions())
    assert np.all(
        (feet[:, 0] > 0) & (feet[:, 0] < WIDTH) & (feet[:, 1] > 0) & (feet[:, 1] < HEIGHT)
    )
    side = int(INSET_FRACTION * HEIGHT)
    inset = img[HEIGHT - side - 6 : HEIGHT - 6, WIDTH - side - 6 : WIDTH - 6]
    assert _count(inset, "yellow") > 5 and _count(inset, "green") > 20  # COG, pattern
    assert np.any(img[:40, : WIDTH // 2] != plain[:40, : WIDTH // 2])  # the caption
    x, y = (int(v) for v in feet[0])
    label = (slice(max(0, y - 25), y), slice(x, min(WIDTH, x + 20)))
    assert np.any(img[label] != plain[label])  # leg 1's number beside its foot


def test_a_single_contact_is_marked(
    machine_and_renderer: tuple[Machine, FrameRenderer],
) -> None:
    machine, renderer = machine_and_renderer
    feet = probe_pose(eq78_gait(0.9), 0.45, machine.spec)
    feet[1:, 2] = 0.04  # only leg 1 down
    machine.pose(feet)
    machine.step(10)  # falling onto its one foot
    assert list(machine.contact_points()) == [1]
    assert _count(renderer.render(), "red") > 5
