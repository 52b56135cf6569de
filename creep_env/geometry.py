"""Leg geometry: where each foot may be, in strides (lambda = 1).

The paper's quadruped problem needs no geometry beyond the interference
constraint (Eq. 50-51). For n >= 6 legs the dimensionless max-min margin is
unbounded (a longer body always helps), so a body must be fixed: each foot has a
workspace ``[hip_x - reach, hip_x + reach]`` along the body, in which it must stay
while on the ground, and a lateral offset ``half_width`` (Eq. 23: left feet at
``+half_width``, right feet at ``-half_width``).

The default geometry puts the hips of consecutive pairs two strides apart with a
reach of one stride, so neighbouring workspaces touch but do not overlap (no
interference by construction). For the quadruped this is front ``[0, 2]``, hind
``[-2, 0]``, which contains Eq. 38's optimum for ``beta/2 <= a <= 2 - beta/2``,
Eq. 78's gait, and the Table I optimum of every one of the six sequences, for
every beta in (3/4, 1). (One-stride workspaces are too short for the optima of
1342 and 1243 above beta = 5/6: the oracle then gives
``min(3/2 beta - 5/4, 3/4 beta - 5/8)``.)
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from creep_env.gait import COORD_LIMIT, EVENT_TOL, GaitError, check_leg_count, check_numbers

__all__ = ["EQ38_FIT_TOL", "LegGeometry", "eq38_crawl_fits", "regular_min_clearance"]


@dataclass(frozen=True, slots=True, init=False)
class LegGeometry:
    """Foot workspaces of an n-legged machine, strides.

    Args:
        hip_x: centre of each foot's workspace along the body, one per leg (3 to
            ``MAX_LEGS`` legs).
        reach: half-length of each workspace (a number for all legs, or one per leg).
        half_width: lateral distance |delta| of every foot from the centre line.

    Every value must be a real number (not a string or a bool) of absolute value at
    most ``COORD_LIMIT`` strides.
    """

    hip_x: tuple[float, ...]
    reach: tuple[float, ...]
    half_width: float

    def __init__(
        self, hip_x: Sequence[float], reach: float | Sequence[float], half_width: float = 0.25
    ) -> None:
        hips = check_numbers("hip_x", hip_x, limit=COORD_LIMIT)
        n = check_leg_count(len(hips), "a geometry")
        one = isinstance(reach, numbers.Real) and not isinstance(reach, bool)
        reaches = check_numbers("reach", [reach] * n if one else reach, limit=COORD_LIMIT)
        if len(reaches) != n:
            raise GaitError(f"reach has {len(reaches)} entries, expected {n}")
        (hw,) = check_numbers("half_width", [half_width], limit=COORD_LIMIT)
        if any(r <= 0.0 for r in reaches):
            raise GaitError("every reach must be > 0")
        if not hw > 0.0:
            raise GaitError(f"half_width = {hw} must be > 0")
        object.__setattr__(self, "hip_x", hips)
        object.__setattr__(self, "reach", reaches)
        object.__setattr__(self, "half_width", hw)

    @classmethod
    def default(cls, n_legs: int, half_width: float = 0.25) -> LegGeometry:
        """Pairs of hips two strides apart, centred on the COG, reach one stride."""
        if isinstance(n_legs, bool) or not isinstance(n_legs, int) or n_legs < 4 or n_legs % 2:
            raise GaitError(f"the default geometry needs an even n_legs >= 4, got {n_legs!r}")
        check_leg_count(n_legs, "the default geometry")
        pairs = n_legs // 2
        hips = [float(pairs - 1 - 2 * k) for k in range(pairs) for _ in range(2)]
        return cls(hips, 1.0, half_width)

    @property
    def n_legs(self) -> int:
        """Number of legs."""
        return len(self.hip_x)

    def workspace(self, leg: int) -> tuple[float, float]:
        """``(lo, hi)``: the x range leg number ``leg``'s foot may occupy on the ground."""
        i = leg - 1
        return self.hip_x[i] - self.reach[i], self.hip_x[i] + self.reach[i]

    def same_side_overlap(self) -> tuple[int, int] | None:
        """The first same-side pair of legs ``(front, hind)`` whose workspaces overlap
        along x (the hind one reaches ahead of the front one's rear end), or None.

        Where none overlap, no gait whose feet stay in their workspaces can interfere
        (Eq. 50-51); where some do, interference depends on the gait
        (``regular_min_clearance``)."""
        n = self.n_legs
        for leg in range(1, n - 1):
            if self.workspace(leg + 2)[1] > self.workspace(leg)[0]:
                return leg, leg + 2
        return None

    def delta(self) -> tuple[float, ...]:
        """Lateral foot positions (Eq. 23): +half_width left (odd), -half_width right."""
        return tuple(
            self.half_width if leg % 2 else -self.half_width for leg in range(1, self.n_legs + 1)
        )

    def scaled(self, factor: float) -> LegGeometry:
        """The same body measured in a stride ``1 / factor`` times as long."""
        return LegGeometry(
            [h * factor for h in self.hip_x],
            [r * factor for r in self.reach],
            self.half_width * factor,
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain dict: ``hip_x``, ``reach`` (lists), ``half_width``."""
        return {"hip_x": list(self.hip_x), "reach": list(self.reach), "half_width": self.half_width}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> LegGeometry:
        """Inverse of ``to_dict``."""
        if not isinstance(data, Mapping):
            raise GaitError(f"a geometry must be a JSON object, got {type(data).__name__}")
        unknown = sorted(map(str, set(data) - {"hip_x", "reach", "half_width"}))
        if unknown:
            raise GaitError(f"geometry has unknown key(s) {', '.join(unknown)}")
        missing = [k for k in ("hip_x", "reach") if k not in data]
        if missing:
            raise GaitError(f"geometry is missing key(s) {', '.join(missing)}")
        return cls(data["hip_x"], data["reach"], data.get("half_width", 0.25))


EQ38_FIT_TOL = 1e-12
"""Slack of ``eq38_crawl_fits`` (strides): the Eq. 38 crawl of the default geometry
fills its workspaces exactly, so rounding must not refuse it."""


def eq38_crawl_fits(geometry: LegGeometry, stroke: float) -> bool:
    """Whether an Eq. 38 crawl with strokes of length ``stroke`` fits the quadruped's
    workspaces with symmetric feet: front strokes ``[A - stroke/2, A + stroke/2]``, hind
    ``[-A - stroke/2, -A + stroke/2]`` for some ``A >= stroke/2`` (Eq. 53, no
    interference). False for other than four legs.

    The gait-design task asks it with ``stroke = beta`` (then Table I's ``beta - 3/4`` is
    the geometry's optimum, Thm. 7); the walking task with its longest stroke."""
    if geometry.n_legs != 4:
        return False
    lo_f = max(geometry.workspace(1)[0], geometry.workspace(2)[0])
    hi_f = min(geometry.workspace(1)[1], geometry.workspace(2)[1])
    lo_h = max(geometry.workspace(3)[0], geometry.workspace(4)[0])
    hi_h = min(geometry.workspace(3)[1], geometry.workspace(4)[1])
    a_min = max(stroke / 2, lo_f + stroke / 2, stroke / 2 - hi_h)
    a_max = min(hi_f - stroke / 2, -lo_h - stroke / 2)
    return a_min <= a_max + EQ38_FIT_TOL


def regular_min_clearance(beta: ArrayLike, gamma: ArrayLike, phi: ArrayLike) -> NDArray[np.float64]:
    """Smallest ``x_front - x_hind`` of two same-side feet on the ground at once (Eq.
    50-51), over the cycle, of regular gaits given as arrays ``(B,)`` or ``(B, n)`` of
    duty factors and ``(B, n)`` placements and phases; ``inf`` where no such pair is ever
    down together. Negative: a hind foot is ahead of the foot in front of it.

    Closed form (a regular gait's feet all move back at one stride per cycle): for legs
    ``i`` ahead of ``j`` on one side and ``e = (phi_j - phi_i) mod 1``, the clearance is
    ``gamma_i - gamma_j - e`` while ``j`` is down during ``i``'s stance (``e <= beta``),
    and ``gamma_i - gamma_j + 1 - e`` while ``i`` touches down during ``j``'s (``e >= 1 -
    beta``); events within ``EVENT_TOL`` count as simultaneous, as in
    ``creep_env.margins.interference`` (which it equals on regular gaits, tested).
    """
    g = np.asarray(gamma, dtype=np.float64)
    p = np.asarray(phi, dtype=np.float64)
    b = np.asarray(beta, dtype=np.float64)
    b = b[:, 0] if b.ndim == 2 else np.broadcast_to(b, g.shape[:1])
    n = g.shape[1]
    out = np.full(g.shape[0], np.inf)
    for i in range(n):
        for j in range(i + 2, n, 2):
            e = p[:, j] - p[:, i]
            e = e - np.floor(e)
            gap = g[:, i] - g[:, j]
            first = np.where(e <= b + EVENT_TOL, gap - e, np.inf)
            second = np.where(e >= 1.0 - b - EVENT_TOL, gap + 1.0 - e, np.inf)
            np.minimum(out, np.minimum(first, second), out=out)
    return out
