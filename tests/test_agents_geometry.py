"""A body passed through a config (``env.geometry``), and PPO's bounded-mean policy
(``ppo.bounded_mean``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from train_configs import tiny_yaml

from agents.config import ConfigError, config_from_dict, config_to_dict
from creep_env.cli import main
from creep_env.geometry import LegGeometry

TIGHT = {"hip_x": [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], "reach": 0.5}
"""results/hexapod/geometry_tight.json (same-side workspaces overlap by half a stride)."""


def test_a_config_passes_a_geometry_and_keeps_it() -> None:
    cfg = config_from_dict({"env": {"n_legs": 6, "geometry": TIGHT}})
    geo = cfg.env_kwargs()["geometry"]
    assert geo == LegGeometry(TIGHT["hip_x"], 0.5)
    again = config_from_dict(yaml.safe_load(yaml.safe_dump(config_to_dict(cfg))))
    assert again.env_kwargs()["geometry"] == geo
    assert "geometry" not in config_from_dict({}).env_kwargs()


@pytest.mark.parametrize(
    ("geometry", "message"),
    [
        ({"hip_x": [0.5, 0.5, 0, 0, -0.5, -0.5]}, "missing key"),
        ({"hip_x": [1.0, 1.0, -1.0, -1.0], "reach": 1.0}, "4 legs but n_legs = 6"),
        ({"hip_x": [0.5, 0.5, 0, 0, -0.5, -0.5], "reach": 0.4}, "shorter than the stroke"),
        ({"hip_x": [0, 0, 0.5, 0.5, -0.5, -0.5], "reach": 0.5}, "reaches ahead"),
        ({"hip_x": [0.5, 0.5, 0, 0, -0.5, -0.5], "reach": 0.5, "size": 1}, "unknown key"),
        (3, "expected dict"),
    ],
)
def test_bad_geometries_are_one_line_errors_naming_the_key(geometry: object, message: str) -> None:
    with pytest.raises(ConfigError, match=message) as err:
        config_from_dict({"env": {"n_legs": 6, "geometry": geometry}}, "x.yaml")
    assert "key 'env.geometry'" in str(err.value) and "\n" not in str(err.value)


def test_geometry_in_env_kwargs_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"env\.geometry"):
        config_from_dict({"env": {"kwargs": {"geometry": "tight"}}}, "x.yaml")


def test_bounded_mean_needs_the_plain_gaussian() -> None:
    with pytest.raises(ConfigError, match=r"ppo\.bounded_mean"):
        config_from_dict({"ppo": {"bounded_mean": True, "use_sde": True}})


@pytest.mark.slow  # ~9 s of training: with the slow tests (make test)
def test_training_on_the_tight_body_is_judged_against_its_oracle(tmp_path: Path) -> None:
    cfg = tmp_path / "tight.yaml"
    cfg.write_text(
        tiny_yaml(
            {
                "env.beta": 0.9,
                "env.n_legs": 6,
                "env.geometry": TIGHT,
                "env.kwargs": {"key_actions": "free"},
                "ppo.bounded_mean": True,
            }
        ),
        encoding="utf-8",
    )
    run = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    ev = json.loads((run / "evaluation.json").read_text(encoding="utf-8"))
    (p,) = ev["points"]
    assert p["best_sequences"] == ["143625", "152634", "154326", "162345"]
    assert p["optimum"] == pytest.approx(0.2)
    assert ev["config"]["env"]["geometry"] == TIGHT

    from stable_baselines3 import PPO

    from agents.policies import BoundedMeanPolicy

    model = PPO.load(str(run / "model.zip"), device="cpu")
    assert isinstance(model.policy, BoundedMeanPolicy)
    act, _ = model.predict([[0.9]], deterministic=True)
    assert abs(act).max() <= 1.0
