"""Rough ground for the walking machine: forbidden intervals (holes) on each foot track.

The ground of ``creep_env/CreepingGaitTerrain-v0`` (``docs/terrain.md``). The machine
of ``docs/walk.md`` walks straight ahead at unit speed, so a foot placed at body
position ``x`` at time ``t`` stands on the ground at world position ``X = x + t`` (the
walking env's foot anchor). Every foot of one side moves along the same line
``y = delta`` (Eq. 23), its *track*: track 0 is the left one (odd legs), track 1 the
right one (even legs). A ``Terrain`` lists, per track, disjoint open intervals of world
``X`` that cannot bear weight. A foot lands in a hole when it lands strictly inside
one, by more than ``EVENT_TOL`` (a foot on the rim stands).

``generate_terrain`` draws a terrain from a seed with the documented construction rule
(``docs/terrain.md``, "Construction rule"): holes only where no foot can land during
the warm-up, and never on the footholds of a hidden reference crawl whose margin is
positive, so a crossing with a positive margin exists by construction.

Pure NumPy: no Gymnasium, no solver.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.gait import EVENT_TOL
from creep_env.geometry import LegGeometry

__all__ = [
    "DENSITY_RANGE",
    "HOLE_LENGTH_RANGE",
    "N_TRACKS",
    "REFERENCE_CLEARANCE",
    "REFERENCE_STRIDE_FRACTION",
    "Terrain",
    "TerrainError",
    "TerrainLayout",
    "check_terrain_settings",
    "forbidden_fractions",
    "generate_terrain",
    "longest_stride",
    "reference_crawl_footholds",
    "track_of",
]

N_TRACKS = 2
"""Foot tracks: 0 left (odd legs), 1 right (even legs)."""
DENSITY_RANGE = (0.0, 0.5)
"""Allowed ``density`` (forbidden fraction of each track's holed stretch)."""
HOLE_LENGTH_RANGE = (0.01, 2.0)
"""Allowed hole lengths (``hole_min``, ``hole_max``), in the env's length units."""
REFERENCE_CLEARANCE = 0.05
"""No hole comes closer than this to a foothold of the reference crawl."""
REFERENCE_STRIDE_FRACTION = (0.7, 0.95)
"""The reference crawl's stride is uniform in this fraction of the longest one."""
_MAX_TRIES = 4000
"""Hole placements tried per track before the generator gives up on the density."""
_COORD_LIMIT = 1e6


class TerrainError(ValueError):
    """A terrain (or a terrain setting) is not valid: one line saying what and where."""


def track_of(leg: int) -> int:
    """The track (0 left, 1 right) of leg number ``leg`` (1-based; odd legs are left)."""
    return 0 if leg % 2 else 1


@dataclass(frozen=True)
class Terrain:
    """Holes per track: ``holes[k]`` is a sorted tuple of disjoint open intervals
    ``(a, b)``, ``a < b``, of world x on track k. JSON: ``{"left": [[a, b], ...],
    "right": [[a, b], ...]}`` (``to_dict`` / ``from_dict``)."""

    holes: tuple[tuple[tuple[float, float], ...], ...]

    def __post_init__(self) -> None:
        if len(self.holes) != N_TRACKS:
            raise TerrainError(f"a terrain has {N_TRACKS} tracks, got {len(self.holes)}")
        for k, track in enumerate(self.holes):
            name = ("left", "right")[k]
            prev = -math.inf
            for j, (a, b) in enumerate(track):
                if not a < b:
                    raise TerrainError(f"{name}[{j}] = [{a}, {b}]: a hole needs start < end")
                if a < prev:
                    raise TerrainError(
                        f"{name}[{j}] = [{a}, {b}] overlaps or precedes the hole before it "
                        "(holes must be sorted and disjoint)"
                    )
                prev = b

    @classmethod
    def flat(cls) -> Terrain:
        """Ground without holes."""
        return cls(((), ()))

    def to_dict(self) -> dict[str, list[list[float]]]:
        """The JSON form: ``{"left": [[a, b], ...], "right": [...]}``."""
        return {
            name: [[a, b] for a, b in track]
            for name, track in zip(("left", "right"), self.holes, strict=True)
        }

    @classmethod
    def from_dict(cls, data: Any) -> Terrain:
        """A terrain from its JSON form (or a ``Terrain``), every entry checked."""
        if isinstance(data, Terrain):
            return data
        if not isinstance(data, Mapping):
            raise TerrainError(
                f'a terrain is a mapping {{"left": [[a, b], ...], "right": [...]}}, got '
                f"{type(data).__name__}"
            )
        extra = sorted(set(data) - {"left", "right"})
        if extra:
            raise TerrainError(f"unknown terrain key(s) {extra}; use 'left' and 'right'")
        tracks = []
        for name in ("left", "right"):
            raw = data.get(name, [])
            if not isinstance(raw, Sequence) or isinstance(raw, str):
                raise TerrainError(f"terrain '{name}' must be a list of [start, end] pairs")
            track = []
            for j, pair in enumerate(raw):
                if not isinstance(pair, Sequence) or isinstance(pair, str) or len(pair) != 2:
                    raise TerrainError(f"{name}[{j}] = {pair!r} is not a [start, end] pair")
                a, b = (_coordinate(f"{name}[{j}]", v) for v in pair)
                track.append((a, b))
            tracks.append(tuple(track))
        return cls(tuple(tracks))

    def in_hole(self, track: int, x: float) -> bool:
        """Whether world position ``x`` on ``track`` lies inside a hole by more than
        ``EVENT_TOL`` (a foot there falls)."""
        return any(a + EVENT_TOL < x < b - EVENT_TOL for a, b in self.holes[track])

    def free_intervals(self, track: int, lo: float, hi: float) -> list[tuple[float, float]]:
        """The closed stretches of ``[lo, hi]`` on ``track`` that bear weight."""
        out, start = [], lo
        for a, b in self.holes[track]:
            if b <= start or a >= hi:
                continue
            if a > start:
                out.append((start, a))
            start = max(start, b)
        if start <= hi:
            out.append((start, hi))
        return out

    def forbidden_length(self, track: int, lo: float, hi: float) -> float:
        """Length of ``[lo, hi]`` on ``track`` covered by holes."""
        return sum(max(0.0, min(b, hi) - max(a, lo)) for a, b in self.holes[track])

    def arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(starts, ends)``, shape ``(N_TRACKS, H)``, padded with empty holes at +inf."""
        width = max(1, max(len(t) for t in self.holes))
        starts = np.full((N_TRACKS, width), np.inf)
        ends = np.full((N_TRACKS, width), np.inf)
        for k, track in enumerate(self.holes):
            for j, (a, b) in enumerate(track):
                starts[k, j], ends[k, j] = a, b
        return starts, ends


def _coordinate(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise TerrainError(f"{where}: {value!r} is not a number")
    v = float(value)
    if not (math.isfinite(v) and abs(v) <= _COORD_LIMIT):
        raise TerrainError(f"{where}: {v} must be finite and at most {_COORD_LIMIT:g} in size")
    return v


def forbidden_fractions(
    starts: NDArray[np.float64], ends: NDArray[np.float64], edges: NDArray[np.float64]
) -> NDArray[np.float64]:
    """For cells ``[edges[c], edges[c + 1]]`` (one row of edges per track row of
    ``starts`` / ``ends``), the fraction of each cell covered by holes: shape
    ``(rows, cells)``."""
    lo, hi = edges[:, :-1, None], edges[:, 1:, None]
    cover = np.clip(np.minimum(hi, ends[:, None, :]) - np.maximum(lo, starts[:, None, :]), 0, None)
    out: NDArray[np.float64] = np.minimum(cover.sum(axis=2) / (hi[..., 0] - lo[..., 0]), 1.0)
    return out


@dataclass(frozen=True)
class TerrainLayout:
    """Where a generated terrain may have holes, from the walking settings.

    ``holed = [start, end]``: ``start = warmup + max hi`` (no foot placed before the
    window's start can reach it: a foot lands at most ``hi`` ahead of the COG, which is
    at ``t``), ``end = warmup + window + max hi`` (no foot lands beyond it before the
    episode ends)."""

    start: float
    end: float

    @classmethod
    def of(cls, geometry: LegGeometry, warmup: float, window: float) -> TerrainLayout:
        """The layout of the walking settings."""
        top = max(geometry.workspace(leg)[1] for leg in range(1, geometry.n_legs + 1))
        return cls(warmup + top, warmup + window + top)


def reference_crawl_footholds(
    stride: float, offset: float, swing: float, geometry: LegGeometry, until: float
) -> list[list[float]]:
    """World footholds per track of the reference crawl: the Eq. 38 crawl of period
    ``stride`` (stroke ``stride - swing``, each stroke centred in its leg's workspace),
    leg 1 touching down at ``offset + k stride``; footholds up to ``until``.

    Quadrupeds: touchdowns of legs 1, 2, 3, 4 at phases ``0, 1/2, b, b - 1/2`` of the
    period (Eq. 38, ``b = 1 - swing / stride``), each foot placed at the front end of its
    stroke."""
    stroke = stride - swing
    b = stroke / stride
    phases = (0.0, 0.5, b, b - 0.5)
    out: list[list[float]] = [[], []]
    for leg in range(1, 5):
        lo, hi = geometry.workspace(leg)
        land = 0.5 * (lo + hi) + 0.5 * stroke
        first = offset + phases[leg - 1] * stride
        k0 = math.floor((-8.0 - first) / stride)
        k = k0
        while first + k * stride + land <= until:
            out[track_of(leg)].append(first + k * stride + land)
            k += 1
    return [sorted(t) for t in out]


def generate_terrain(
    rng: np.random.Generator,
    *,
    density: float,
    hole_min: float,
    hole_max: float,
    beta: float,
    geometry: LegGeometry,
    warmup: float,
    window: float,
) -> Terrain:
    """A terrain drawn from ``rng`` by the construction rule of ``docs/terrain.md``.

    1. The holed stretch is ``TerrainLayout.of(geometry, warmup, window)``; before it the
       ground is flat (the warm-up's landings cannot reach a hole).
    2. A reference crawl (quadrupeds; ``reference_crawl_footholds``) with stride uniform
       in ``REFERENCE_STRIDE_FRACTION`` of the longest one (``(1 - beta) +`` the shortest
       workspace) and a uniform phase offset; holes keep ``REFERENCE_CLEARANCE`` from
       its footholds. Its margin ``stride/4 - (1 - beta)`` is positive for the allowed
       settings (``check_terrain_settings``), so the window can be crossed.
    3. Per track, holes of length uniform in ``[hole_min, hole_max]`` at uniform
       positions in the stretch are accepted when they keep at least
       ``REFERENCE_CLEARANCE`` from the footholds and from the other holes, until the
       holes cover ``density`` of the stretch; the last one is cut to hit it exactly
       (at most ``_MAX_TRIES`` tries per track: a denser request gives less).
    """
    layout = TerrainLayout.of(geometry, warmup, window)
    length = layout.end - layout.start
    if density <= 0.0 or length <= 0.0:
        return Terrain.flat()
    swing = 1.0 - beta
    stride = longest_stride(beta, geometry) * float(rng.uniform(*REFERENCE_STRIDE_FRACTION))
    offset = float(rng.uniform(0.0, stride))
    keep: list[list[float]] = [[], []]
    if geometry.n_legs == 4:
        keep = reference_crawl_footholds(stride, offset, swing, geometry, layout.end + 1.0)
    c = REFERENCE_CLEARANCE
    tracks = []
    for k in range(N_TRACKS):
        target = density * length
        holes: list[tuple[float, float]] = []
        covered = 0.0
        for _ in range(_MAX_TRIES):
            if covered >= target - 1e-12:
                break
            size = min(float(rng.uniform(hole_min, hole_max)), target - covered)
            a = float(rng.uniform(layout.start, layout.end - size))
            b = a + size
            if any(a - c < p < b + c for p in keep[k]):
                continue
            if any(a - c < hb and ha < b + c for ha, hb in holes):
                continue
            holes.append((a, b))
            covered += size
        tracks.append(tuple(sorted(holes)))
    return Terrain(tuple(tracks))


def longest_stride(beta: float, geometry: LegGeometry) -> float:
    """The longest period of a walk whose strokes fit every workspace: ``(1 - beta) +``
    the shortest workspace (``3 - beta`` by default)."""
    spans = [hi - lo for lo, hi in (geometry.workspace(g) for g in range(1, geometry.n_legs + 1))]
    return (1.0 - beta) + min(spans)


def check_terrain_settings(
    density: Any, hole_min: Any, hole_max: Any, beta: float, geometry: LegGeometry
) -> tuple[float, float, float]:
    """``(density, hole_min, hole_max)`` checked (a one-line ``TerrainError`` naming the
    setting); with holes, ``beta`` must leave the reference crawl a positive margin."""
    values = []
    for name, v in (("density", density), ("hole_min", hole_min), ("hole_max", hole_max)):
        if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
            raise TerrainError(f"{name} must be a number, got {v!r}")
        values.append(float(v))
    d, h0, h1 = values
    if not DENSITY_RANGE[0] <= d <= DENSITY_RANGE[1]:
        raise TerrainError(f"density = {d} must be in [{DENSITY_RANGE[0]}, {DENSITY_RANGE[1]}]")
    lo, hi = HOLE_LENGTH_RANGE
    if not lo <= h0 <= h1 <= hi:
        raise TerrainError(f"hole lengths need {lo} <= hole_min ({h0}) <= hole_max ({h1}) <= {hi}")
    shortest = REFERENCE_STRIDE_FRACTION[0] * longest_stride(beta, geometry)
    if d > 0.0 and not shortest / 4.0 > 1.0 - beta:
        raise TerrainError(
            f"beta = {beta}: the reference crawl (stride >= {shortest:.3g}) has no positive "
            "margin, so holes cannot be placed with a guaranteed crossing; raise beta"
        )
    return d, h0, h1
