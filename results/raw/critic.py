"""The value baseline of a contextual raw run against the reward spread of its action
noise, from one checkpoint (results/raw/rounds/01-the-raw-encoding.md, "The raw encoding").

    .venv/bin/python results/raw/critic.py RUN_DIR STEP

With ``gamma: 0`` the advantage of a sample is ``r(a) - V(beta)``. For 512 contexts
drawn as in training, at the checkpoint's mean action ``mu(beta)`` and its scheduled
std: the *noise signal* is the spread of ``r(a) - r(mu)`` over samples ``a ~ N(mu,
std)`` (what the policy learns from), the *critic misfit* ``V(beta) - r(mu)`` (its
beta-independent part drops out of a normalised advantage; its trend over beta does
not). Printed per fifth of the beta range: the misfit's mean and the noise signal's
spread.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import PPO

from agents.config import load_config
from agents.extensions.exploration import scheduled_log_std
from agents.train import make_vec_env

N = 512


def main(run: Path, step: int) -> None:
    cfg = load_config(run / "config.yaml")
    venv = make_vec_env(cfg, N)
    model = PPO.load(run / "checkpoints" / f"step_{step}.zip", device="cpu")
    log_std = scheduled_log_std(cfg, step)
    std = float(np.exp(log_std if log_std is not None else model.policy.log_std.mean().item()))

    def reward(action: np.ndarray) -> np.ndarray:
        venv.seed(1)  # the same contexts every time
        venv.reset()
        return np.asarray(venv.step(action)[1], dtype=float)

    venv.seed(1)
    obs = venv.reset()
    with torch.no_grad():
        t = torch.as_tensor(obs)
        mu = model.policy.get_distribution(t).distribution.mean.numpy()
        v = model.policy.predict_values(t).numpy()[:, 0]
    r_mu = reward(mu)
    noise = reward(mu + std * np.random.default_rng(0).standard_normal(mu.shape)) - r_mu
    misfit = v - r_mu
    beta = obs[:, 0]
    print(f"{run} step {step}: std {std:.2e}, mean reward at mu {r_mu.mean():+.4f}")
    print("| beta from | critic misfit: mean | noise signal: sd |")
    print("|---|---|---|")
    edges = np.linspace(beta.min(), beta.max(), 6)
    for lo, hi in itertools.pairwise(edges):
        m = (beta >= lo) & (beta <= hi)
        print(f"| {lo:.3f} | {misfit[m].mean():+.2e} | {noise[m].std():.2e} |")
    trend = np.polyfit(beta, misfit, 1)[0] * (beta.max() - beta.min())
    print(f"misfit trend over the range: {trend:+.2e}; noise signal sd: {noise.std():.2e}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]))
