"""Optional dependencies: which extra of ``pyproject.toml`` provides which module, and
the one error a missing one gives.

Every import of an optional module (MuJoCo, matplotlib, torch, stable-baselines3, ...)
goes through ``needs_extra``::

    with needs_extra("physics", "creep_env/CreepingGaitMujoco-v0"):
        import mujoco

so a user without the extra gets ``MissingExtra`` ("... needs the [physics] extra (mujoco
is missing): pip install 'creep_env[physics]'"), which the ``creep`` CLI prints as one
line with exit status 2. ``MissingExtra`` is both an ``ImportError`` and Gymnasium's
``DependencyNotInstalled``, as Gymnasium's own MuJoCo envs raise. ``require`` checks
that modules are installed ahead of the work (the CLI's commands, before they create
anything).
"""

from __future__ import annotations

import importlib.util
from collections.abc import Iterator
from contextlib import contextmanager

from gymnasium.error import DependencyNotInstalled

__all__ = ["EXTRA_MODULES", "MissingExtra", "needs_extra", "require"]

EXTRA_MODULES: dict[str, frozenset[str]] = {
    "plot": frozenset({"matplotlib"}),
    "physics": frozenset({"mujoco", "imageio", "imageio_ffmpeg", "matplotlib", "PIL"}),
    "train": frozenset(
        {"torch", "stable_baselines3", "cma", "yaml", "tqdm", "tensorboard", "matplotlib"}
    ),
    "ray": frozenset({"ray"}),
    "zoo": frozenset({"rl_zoo3", "requests"}),
    "video": frozenset({"moviepy"}),
}
"""The top-level modules each extra installs (``[project.optional-dependencies]``)."""


class MissingExtra(DependencyNotInstalled, ImportError):
    """An optional dependency is not installed; the message names the extra to install."""

    def __init__(self, what: str, extra: str, module: str) -> None:
        super().__init__(
            f"{what} needs the [{extra}] extra ({module} is missing): "
            f"pip install 'creep_env[{extra}]'"
        )
        self.extra, self.module = extra, module


def _extra_of(module: str, preferred: str) -> str | None:
    """The extra that provides top-level ``module``: ``preferred`` if it does, else the
    first that does, else None (not an optional module: a genuine bug)."""
    if module in EXTRA_MODULES[preferred]:
        return preferred
    return next((e for e, mods in EXTRA_MODULES.items() if module in mods), None)


@contextmanager
def needs_extra(extra: str, what: str) -> Iterator[None]:
    """Turn a ``ModuleNotFoundError`` of an optional module raised inside the block into
    ``MissingExtra`` naming ``extra`` (or the extra that provides the module); ``what``
    names the feature ("rendering", "creep probe"). Other import errors pass through."""
    if extra not in EXTRA_MODULES:
        raise ValueError(f"unknown extra {extra!r}; known: {', '.join(EXTRA_MODULES)}")
    try:
        yield
    except ModuleNotFoundError as exc:
        root = (exc.name or "").split(".")[0]
        found = _extra_of(root, extra)
        if found is None:
            raise
        raise MissingExtra(what, found, root) from exc


def require(extra: str, what: str, *modules: str) -> None:
    """``MissingExtra`` for the first of the top-level ``modules`` (default: every module
    of ``extra``) that is not installed. Found, not imported: a check ahead of the work
    costs no torch import."""
    if extra not in EXTRA_MODULES:
        raise ValueError(f"unknown extra {extra!r}; known: {', '.join(EXTRA_MODULES)}")
    for name in modules or sorted(EXTRA_MODULES[extra]):
        if importlib.util.find_spec(name) is None:
            raise MissingExtra(what, _extra_of(name, extra) or extra, name)
