"""creep_env: exact stability margins, an LP oracle and Gymnasium environments for
quadruped (and n-legged) creeping gaits, after McGhee & Frank (1968).

The model (``gait``, ``margins``, ``batch``, ``oracle``, ...) needs numpy and scipy
only: importing it does not import Gymnasium. ``import creep_env`` still registers the
environments (``creep_env.envs`` registers them when imported): at once if Gymnasium is already
imported, otherwise right after Gymnasium's own import finishes (see
``_register_after_gymnasium``), so ``import creep_env; gym.make(ENV_ID)`` works either
way.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import Any

from creep_env.gait import EVENT_TOL, GaitError, GaitFormula, gait_name
from creep_env.margins import (
    interference,
    margin_trace,
    min_longitudinal_margin,
    min_static_margin,
)

__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """``creep_env.score`` (``creep_env.scores.score``), imported on first use."""
    if name == "score":
        from creep_env.scores import score

        return score
    raise AttributeError(f"module 'creep_env' has no attribute {name!r}")


__all__ = [
    "EVENT_TOL",
    "GaitError",
    "GaitFormula",
    "__version__",
    "gait_name",
    "interference",
    "margin_trace",
    "min_longitudinal_margin",
    "min_static_margin",
    "score",
]


def _register() -> None:
    """Import ``creep_env.envs``, which registers the ids when it runs (if it is being
    imported right now, it registers at its end)."""
    importlib.import_module("creep_env.envs")


class _RegisterAfterGymnasium(importlib.abc.MetaPathFinder):
    """Finds nothing itself: when ``gymnasium`` is first imported it removes itself,
    lets the other finders find it, and registers the environments once Gymnasium's
    module has run."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname != "gymnasium":
            return None
        if self in sys.meta_path:
            sys.meta_path.remove(self)
        spec = importlib.util.find_spec(fullname)
        loader = spec.loader if spec is not None else None
        if loader is None or not hasattr(loader, "exec_module"):
            return spec
        run = loader.exec_module

        def exec_module(module: ModuleType) -> None:
            run(module)
            _register()

        loader.exec_module = exec_module  # type: ignore[method-assign]
        return spec


if "gymnasium" in sys.modules:
    _register()
elif not any(isinstance(f, _RegisterAfterGymnasium) for f in sys.meta_path):
    sys.meta_path.insert(0, _RegisterAfterGymnasium())
