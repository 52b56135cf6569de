"""The numpy array types of the numerical modules (one place for the aliases)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoolArray", "FloatArray", "GaitArrays", "IntArray"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]
GaitArrays = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
"""``(beta, gamma, delta, phi)``, each ``(B, n)``."""
