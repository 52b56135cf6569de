"""The data of a sweep shared by ``agents.sweep`` and its backends (``agents.sweep_ray``):
one run's spec, its result and the sweep's error type (no executor logic here, so a
backend can import them without importing ``agents.sweep``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from agents.config import RL_ALGOS, ConfigError, load_config
from creep_env.extras import needs_extra

__all__ = ["RunResult", "RunSpec", "SweepError"]


class SweepError(ConfigError):
    """A sweep file is not valid."""


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: everything ``run_one`` needs, picklable."""

    config: str
    """Path of the experiment config (YAML)."""
    overrides: tuple[tuple[str, Any], ...]
    """Dotted-key overrides, applied in order (grid values and ``set``)."""
    seed: int
    """Seed of the run (overrides the config's)."""
    run_dir: str
    """Run folder."""
    label: str = ""
    """Grid label of the run (``beta=0.8``), for logs."""

    def override_dict(self) -> dict[str, Any]:
        """Overrides including the seed."""
        return {**dict(self.overrides), "seed": self.seed}

    def argv(self, run_dir: str | None = None) -> list[str]:
        """The ``creep`` command that runs this spec alone (into ``run_dir`` if given)."""
        from agents.config import ExperimentConfig

        cfg: ExperimentConfig = load_config(self.config, self.override_dict())
        cmd = "train" if cfg.algo in RL_ALGOS else "baseline"
        out = ["creep", cmd]
        if cmd == "baseline":
            out.append(cfg.algo)
        out += ["--config", self.config, "--seed", str(self.seed), "--out", run_dir or self.run_dir]
        for k, v in self.overrides:
            out += ["--set", f"{k}={_yaml_scalar(v)}"]
        return out


def _yaml_scalar(v: Any) -> str:
    with needs_extra("train", "sweeps"):
        import yaml

    text: str = yaml.safe_dump(v, default_flow_style=True).strip()
    return text.removesuffix("\n...").strip()


@dataclass(frozen=True)
class RunResult:
    """What ``run_one`` reports back."""

    run_dir: str
    status: str
    """'done' (ran now), 'skipped' (finished before) or 'failed'."""
    success: bool | None
    wall_time: float
    error: str = ""
