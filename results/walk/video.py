"""A video of a walking policy through Gymnasium's ``RecordVideo``, and a strip of frames.

``python results/walk/video.py RUN [--out DIR]``: the deterministic policy of
``RUN/model.zip`` (``creep train --config configs/ppo_walk*.yaml``) from the centre start,
one episode, recorded as ``DIR/<run>-episode-0.mp4`` (``results/walk/make.sh`` writes
them to ``results/walk/video/``, tens of KB each) and six frames of it as
``results/walk/frames_<run>.png``. ``RUN`` may also be ``eq78``: the scripted Eq. 78
crawl at its longest stroke (``--beta``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from gymnasium.wrappers import RecordVideo

from agents.config import load_config
from creep_env.envs.walk import CreepingGaitWalkEnv, GaitController
from creep_env.paper import eq78_gait

HERE = Path(__file__).resolve().parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run")
    parser.add_argument("--out", default="runs/walk/videos")
    parser.add_argument("--beta", type=float, default=0.95)
    args = parser.parse_args()
    if args.run == "eq78":
        name, kw = f"eq78_beta{args.beta}", {"beta": args.beta}
        base = CreepingGaitWalkEnv(render_mode="rgb_array", **kw)
        period = base.task.optimum_period
        assert period is not None
        ctl = GaitController(eq78_gait(1 - base.task.swing / period), base.task, period)
        options: dict | None = ctl.start()
        act = None
    else:
        from stable_baselines3 import PPO

        run = Path(args.run)
        name = run.name
        cfg = load_config(run / "config.yaml")
        kw = {k: v for k, v in cfg.env_kwargs().items() if k != "start"}
        base = CreepingGaitWalkEnv(render_mode="rgb_array", **kw)
        model = PPO.load(run / "model.zip", device="cpu")
        options = {
            "positions": [
                0.5 * (lo + hi) for lo, hi in zip(base.task.lo, base.task.hi, strict=True)
            ]
        }
        act = model
    env = RecordVideo(base, args.out, name_prefix=name, episode_trigger=lambda e: e == 0)
    obs, _ = env.reset(options=options)
    frames, done, total = [], False, 0.0
    while not done:
        if act is None:
            obs, r, done, _, info = env.unwrapped.step_exact(*ctl.act(env.unwrapped))
            frame = env.unwrapped.render()
            env.recorded_frames.append(frame)
        else:
            obs, r, done, _, info = env.step(act.predict(obs, deterministic=True)[0])
            frame = env.render() if not env.recorded_frames else env.recorded_frames[-1]
        total += float(r)
        frames.append(frame)
    env.close()
    pick = np.linspace(len(frames) // 2, len(frames) - 1, 6).astype(int)
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    for ax, k in zip(axes.flat, pick, strict=True):
        ax.imshow(frames[k])
        ax.axis("off")
    fig.suptitle(f"{name}: return {total:+.4f}, last cycle {info['sequence']}")
    fig.tight_layout()
    fig.savefig(HERE / f"frames_{name}.png", dpi=70)
    print(f"{name}: return {total:+.4f}, {len(frames)} steps, video in {args.out}")


if __name__ == "__main__":
    main()
