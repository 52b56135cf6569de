"""The trainer's extension seam: one module per home-made training technique.

An extension is built from the run's config, and takes part in a run at four fixed
points, in this order (``agents.train``):

1. ``adjust(spec)``: change the SB3 algorithm class, policy class or keywords
   (``ModelSpec``) before the model is built;
2. ``configure(model)``: attach what the saved model does not carry (a schedule on the
   run's clock), after the model is built *or* loaded from a checkpoint;
3. ``callbacks()``: its SB3 callbacks, run before the curve and checkpoint callbacks
   (so a checkpoint sees the extension's state after this rollout boundary's changes);
4. ``state_dict()`` / ``load_state_dict()``: what it must keep across a checkpoint
   for a resumed run to continue exactly as the uninterrupted one.

The modules: ``exploration`` (the log std learned, then annealed, and the step size
that follows it), ``time_discount`` (the semi-Markov discount), ``value_lr`` (the
value net's own step size) and ``bounded_mean`` (a tanh-bounded Gaussian mean).
``python -m agents.extensions --markdown`` prints their option table (docs/agents.md).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

if TYPE_CHECKING:
    from agents.config import ExperimentConfig

__all__ = [
    "Clock",
    "ClockedSchedule",
    "Extension",
    "ModelSpec",
    "build_extensions",
    "option_table",
]


@dataclass
class Clock:
    """The one clock of a run's schedules: env steps ``steps`` against the schedules'
    ``horizon`` (the config's ``total_steps``; a run may stop before it)."""

    horizon: int
    steps: int = 0

    def remaining(self) -> float:
        """SB3's "progress remaining", ``1 - steps / horizon``, in SB3's own arithmetic."""
        return 1.0 - float(self.steps) / float(self.horizon)


@dataclass
class ClockedSchedule:
    """An SB3 schedule that reads the run's ``Clock`` instead of SB3's own progress
    (which counts towards the ``total_timesteps`` of one ``learn`` call, not the
    horizon): ``fn(clock.remaining())``, whatever SB3 passes."""

    fn: Callable[[float], float]
    clock: Clock

    def __call__(self, _sb3_progress: float) -> float:
        return float(self.fn(self.clock.remaining()))


@dataclass
class ModelSpec:
    """What builds the model: ``algorithm(policy, env, **kwargs)``."""

    algorithm: Any
    policy: Any
    kwargs: dict[str, Any] = field(default_factory=dict)


class Extension:
    """Base class: every hook does nothing (see the module docstring)."""

    name: ClassVar[str] = ""
    """Key of its state in a checkpoint."""
    options: ClassVar[tuple[str, ...]] = ()
    """The config keys it reads (``section.key``), for the option table."""

    def adjust(self, spec: ModelSpec) -> None:
        """Change the model's class, policy or SB3 keywords before it is built."""

    def configure(self, model: Any) -> None:
        """Attach what a built or loaded model needs (schedules on the run's clock)."""

    def callbacks(self) -> list[Any]:
        """SB3 callbacks of this extension."""
        return []

    def state_dict(self) -> dict[str, Any]:
        """What a checkpoint keeps for an exact resume."""
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore ``state_dict()``."""


def build_extensions(cfg: ExperimentConfig, clock: Clock) -> list[Extension]:
    """The extensions ``cfg`` turns on, in hook order (the bounded mean chooses the
    policy before the value-net step size splits its optimizer)."""
    from agents.extensions import bounded_mean, exploration, time_discount, value_lr

    makers: list[Callable[[ExperimentConfig, Clock], Extension | None]] = [
        exploration.from_config,
        time_discount.from_config,
        bounded_mean.from_config,
        value_lr.from_config,
    ]
    return [ext for make in makers if (ext := make(cfg, clock)) is not None]


def option_table() -> str:
    """The Markdown table of every extension's options (docs/agents.md embeds it)."""
    from agents.config import OWN_KEYS, PPOConfig
    from agents.extensions import bounded_mean, exploration, time_discount, value_lr

    docs = {f.name: f for f in dataclasses.fields(PPOConfig)}
    lines = ["| option | extension | algo | default | meaning |", "|---|---|---|---|---|"]
    for module in (exploration, time_discount, value_lr, bounded_mean):
        ext = module.EXTENSION
        for key in ext.options:
            f = docs[key.split(".", 1)[1]]
            default = "null" if f.default is None else str(f.default).lower()
            doc = " ".join(str(f.metadata["doc"]).split()).replace("|", "\\|")
            algos = ", ".join(OWN_KEYS[key])
            lines.append(
                f"| `{key}` | `agents.extensions.{ext.name}` | {algos} | `{default}` | {doc} |"
            )
    return "\n".join(lines) + "\n"
