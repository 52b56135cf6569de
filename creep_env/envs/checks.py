"""Argument checks every environment of the package shares: actions are numbers (issue
24: a string or object-dtype action is refused with one clear error, in every env and
vector env) and the native vector envs' ``autoreset_mode``."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode
from numpy.typing import NDArray

__all__ = ["NUMERIC_KINDS", "autoreset_arg", "numeric_actions", "refuse_non_numeric"]

NUMERIC_KINDS = "fiub"
"""``dtype.kind`` of the arrays an action may be: float, signed and unsigned int, bool."""


def refuse_non_numeric(action: Any) -> None:
    """Raise ``ValueError`` unless ``action`` is an array of a numeric dtype or a sequence
    of real numbers (strings, bytes, objects and complex numbers are refused: numpy or
    ``float()`` would otherwise read ``"0.5"`` as a number)."""
    if isinstance(action, np.ndarray):
        if action.dtype.kind not in NUMERIC_KINDS:
            raise ValueError(f"actions must be numbers, got dtype {action.dtype}")
        return
    try:
        entries = list(action)
    except TypeError:
        return  # a scalar: the shape check of the caller reports it
    for v in entries:
        if isinstance(v, np.ndarray | list | tuple):
            refuse_non_numeric(v)
        elif not isinstance(v, numbers.Real | np.bool_):
            raise ValueError(f"actions must be numbers, got {type(v).__name__} {v!r}")


def numeric_actions(actions: Any, shape: tuple[int, ...]) -> NDArray[Any]:
    """``actions`` as an array of numbers of ``shape`` (not copied); a one-line
    ``ValueError`` for a dtype that is not numeric or another shape."""
    act = np.asarray(actions)
    if act.dtype.kind not in NUMERIC_KINDS:
        raise ValueError(f"actions must be numbers, got dtype {act.dtype}")
    if act.shape != shape:
        raise ValueError(f"actions must have shape {shape}, got {act.shape}")
    return act


def autoreset_arg(value: Any, why_not_disabled: str) -> AutoresetMode:
    """``value`` as ``AutoresetMode.SAME_STEP`` or ``NEXT_STEP`` (or their values
    ``"SameStep"``, ``"NextStep"``); else a one-line ``ValueError`` (the native vector
    envs' ``autoreset_mode=`` argument)."""
    modes = (AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP)
    try:
        mode = AutoresetMode(value)
    except ValueError:
        mode = None
    if mode not in modes:
        raise ValueError(
            f"autoreset_mode = {value!r}; choose AutoresetMode.SAME_STEP or "
            f"AutoresetMode.NEXT_STEP ({why_not_disabled})"
        )
    return modes[modes.index(mode)]
