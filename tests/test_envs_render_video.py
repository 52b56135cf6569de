"""Videos of the one-step tasks show the gait (issue 23.3): ``render()`` shows the last
gait played until the next step, so a recorder that renders after the automatic reset
(rl_zoo3's ``record_video``, SB3's ``VecVideoRecorder``) or at the next episode's start
(Gymnasium's ``RecordVideo``) never records the "no gait yet" placeholder once a gait
was played."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

from creep_env.envs import ENV_ID, HEXAPOD_ENV_ID
from creep_env.envs.render import render_blank

ROOT = Path(__file__).resolve().parents[1]
BLANK_STD = 20.0
"""A placeholder frame is nearly white (pixel std ~10); a drawn gait's is ~60."""


def test_render_keeps_the_last_gait_until_the_next_step() -> None:
    env = gym.make(ENV_ID, render_mode="rgb_array")
    env.reset(seed=0)
    blank = env.render()
    np.testing.assert_array_equal(blank, render_blank(0.9))
    env.step(env.action_space.sample())
    first = env.render()
    assert not np.array_equal(first, blank)
    env.reset()
    np.testing.assert_array_equal(env.render(), first)  # still the last gait
    env.reset(seed=1)
    np.testing.assert_array_equal(env.render(), first)
    frame = env.render()
    frame[:] = 0  # the frame returned is a copy
    np.testing.assert_array_equal(env.render(), first)
    env.step(-env.action_space.sample())
    assert not np.array_equal(env.render(), first)


def test_ansi_render_keeps_the_last_gait() -> None:
    env = gym.make(ENV_ID, render_mode="ansi")
    env.reset(seed=0)
    assert "no gait yet" in env.render()
    env.step(np.zeros(11, dtype=np.float32))
    text = env.render()
    env.reset()
    assert env.render() == text and "no gait yet" not in text


class _FrameLog(gym.wrappers.RecordVideo):
    """``RecordVideo`` that also keeps every video's frames (in memory, exact)."""

    videos: list[list[np.ndarray]]

    def start_recording(self, video_name: str) -> None:
        super().start_recording(video_name)
        if not hasattr(self, "videos"):
            self.videos = []

    def stop_recording(self) -> None:
        self.videos.append([f.copy() for f in self.recorded_frames])
        super().stop_recording()


def _record(tmp_path: Path, env_id: str, episodes: int, **trigger: Any) -> list[list[Any]]:
    env = _FrameLog(gym.make(env_id, render_mode="rgb_array"), str(tmp_path / "videos"), **trigger)
    env.reset(seed=0)
    for _ in range(episodes):
        env.step(env.action_space.sample())
        env.reset()
    env.close()
    assert list((tmp_path / "videos").glob("*.mp4"))
    return env.videos


def test_record_video_every_episode_shows_the_gaits(tmp_path: Path) -> None:
    pytest.importorskip("moviepy")
    videos = _record(tmp_path, ENV_ID, 3, episode_trigger=lambda k: True)
    assert len(videos) == 4  # the last reset opens a fourth (closed by close())
    frames = [f for v in videos for f in v]
    assert frames[0].std() < BLANK_STD  # before the first step: the placeholder
    assert all(f.std() > BLANK_STD for f in frames[1:]), [f.std() for f in frames]
    # a video opens on the gait before it (the reset frame) and ends on its own
    np.testing.assert_array_equal(videos[1][0], videos[0][-1])


@pytest.mark.slow
@pytest.mark.parametrize(
    "trigger",
    [
        {"episode_trigger": lambda k: k % 2 == 1},
        {"step_trigger": lambda s: s % 2 == 0, "video_length": 3},
    ],
    ids=["odd-episodes", "steps"],
)
def test_record_video_with_any_trigger_shows_the_gaits(
    tmp_path: Path, trigger: dict[str, Any]
) -> None:
    pytest.importorskip("moviepy")
    videos = _record(tmp_path, HEXAPOD_ENV_ID, 4, **trigger)
    frames = [f for v in videos for f in v]
    assert videos and frames
    assert all(f.std() > BLANK_STD for f in frames), [f.std() for f in frames]


@pytest.mark.slow  # ~60 s: trains 64 steps with rl_zoo3, then records with it
def test_rl_zoo3_record_video_shows_the_gait(tmp_path: Path) -> None:
    """rl_zoo3's own ``record_video`` of a (tiny) PPO on CreepingGait-v0 in its folder
    layout, finding the id through rl_zoo3's ``custom_envs`` import hook (a one-line
    ``custom_envs.py`` in the working directory): every frame after the first (the
    reset before any step) shows a gait."""
    pytest.importorskip("rl_zoo3")
    pytest.importorskip("moviepy")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
    zoo = [sys.executable, "-m"]
    train = ["rl_zoo3.train", "--algo", "ppo", "--env", ENV_ID, "--gym-packages",
             "creep_env", "--conf-file", str(ROOT / "configs" / "zoo" / "ppo.yml"),
             "--seed", "0", "-n", "64", "-f", "logs", "--eval-freq", "-1",
             "--num-threads", "1"]  # fmt: skip
    subprocess.run([*zoo, *train], cwd=tmp_path, env=env, check=True, capture_output=True)
    record = ["rl_zoo3.record_video", "--algo", "ppo", "--env", ENV_ID, "-f", "logs",
              "--exp-id", "1", "-n", "6", "-o", "videos"]  # fmt: skip
    # without the hook rl_zoo3 looks the id up before anything imports creep_env
    missing = subprocess.run([*zoo, *record], cwd=tmp_path, env=env, capture_output=True)
    assert missing.returncode != 0 and b"KeyError" in missing.stderr
    (tmp_path / "custom_envs.py").write_text("import creep_env  # noqa: F401\n")
    subprocess.run([*zoo, *record], cwd=tmp_path, env=env, check=True, capture_output=True)
    (video,) = (tmp_path / "videos").glob("*.mp4")
    # decoded in a child process: moviepy's ffmpeg reader leaves pipes to the collector
    decode = (
        "import json, sys; from moviepy import VideoFileClip; "
        "print(json.dumps([float(f.std()) for f in VideoFileClip(sys.argv[1]).iter_frames()]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", decode, str(video)], check=True, capture_output=True, text=True
    )
    stds = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(stds) >= 6 and stds[0] < BLANK_STD
    assert all(s > BLANK_STD for s in stds[1:]), stds
