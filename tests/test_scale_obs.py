"""``ppo.scale_obs``: a contextual policy sees beta mapped from ``env.beta_range`` onto
[-1, 1] by its features extractor (``agents.policies.ScaledObs``), saved with the model."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("torch")

from train_configs import tiny_yaml

from agents.config import ConfigError, config_from_dict
from creep_env.cli import main


def test_scaled_obs_maps_the_range_onto_the_unit_interval() -> None:
    import gymnasium as gym
    import numpy as np
    import torch

    from agents.policies import ScaledObs

    space = gym.spaces.Box(0.0, 1.0, (1,), dtype=np.float32)
    f = ScaledObs(space, 0.76, 0.98)
    out = f(torch.tensor([[0.76], [0.87], [0.98]]))
    assert out[:, 0].tolist() == pytest.approx([-1.0, 0.0, 1.0], abs=1e-6)
    assert list(f.parameters()) == []
    with pytest.raises(ValueError, match="low < high"):
        ScaledObs(space, 0.9, 0.9)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"ppo": {"scale_obs": True}}, "env.beta_range"),  # fixed beta: nothing to scale
        (
            {
                "algo": "td3",
                "env": {"beta": None, "beta_range": [0.8, 0.9]},
                "ppo": {"scale_obs": True},
            },
            "algo: ppo and a2c",
        ),
    ],
)
def test_scale_obs_needs_a_contextual_on_policy_run(data: dict, message: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ConfigError, match=r"ppo\.scale_obs.*" + message):
        config_from_dict(data, "x.yaml")


@pytest.mark.train
def test_a_scaled_run_is_loaded_and_evaluated_on_the_raw_beta(tmp_path: Path) -> None:
    import numpy as np
    import torch
    from stable_baselines3 import PPO

    from agents.policies import ScaledObs

    cfg = tmp_path / "tiny.yaml"
    changes = {"env.beta": None, "env.beta_range": [0.8, 0.9], "ppo.scale_obs": True}
    cfg.write_text(tiny_yaml(changes), encoding="utf-8")
    run = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    model = PPO.load(str(run / "model.zip"), device="cpu")  # as `creep evaluate` loads it
    assert isinstance(model.policy.features_extractor, ScaledObs)
    obs = np.array([[0.8], [0.9]], dtype=np.float32)
    act, _ = model.predict(obs, deterministic=True)
    # the same nets fed the scaled beta by hand give the same mean
    with torch.no_grad():
        latent = model.policy.mlp_extractor.forward_actor(torch.tensor([[-1.0], [1.0]]))
        mean = model.policy.action_net(latent).numpy()
    assert act == pytest.approx(np.clip(mean, -1.0, 1.0), abs=1e-6)
    ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    assert len(ev["points"]) == 12 and ev["config"]["ppo"]["scale_obs"] is True
