"""Top view of the walking machine (``CreepingGaitWalk-v0``, ``render_mode="rgb_array"``).

Like the paper's Fig. 3, in the body frame: each leg's workspace as a band, the feet
(filled: supporting, hollow: swinging, with a line to the landing spot), the support
pattern (convex hull of the supporting feet), the COG at the origin with the pattern's
cross-section on the x axis and the current margin; below it, the gait diagram of the
episode so far (stance bars per leg over time). Imported only to render (matplotlib).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.extras import needs_extra
from creep_env.margins import convex_hull, longitudinal_margin

with needs_extra("plot", "rendering (render_mode='rgb_array')"):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon, Rectangle

__all__ = ["render_walk"]

_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")


def render_walk(env: Any) -> NDArray[np.uint8]:
    """One RGB frame of a ``CreepingGaitWalkEnv``'s current state (uint8 ``(H, W, 3)``)."""
    fig = Figure(figsize=(7.2, 5.4), dpi=80)
    top = fig.add_axes((0.08, 0.42, 0.88, 0.52))
    bottom = fig.add_axes((0.08, 0.08, 0.88, 0.26))
    supporting = _draw_legs(top, env)
    _draw_support(top, env, supporting)
    _draw_gait_diagram(bottom, env)
    return _to_rgb(fig)


def _draw_legs(top: Any, env: Any) -> list[tuple[float, float]]:
    """Draw each leg's workspace band and foot (filled: down, hollow: swinging to its landing
    spot, with the swing's progress); return the supporting feet in the body frame."""
    task, t = env.task, env.t
    hw = task.geometry.half_width
    supporting: list[tuple[float, float]] = []
    for i in range(task.n_legs):
        y = task.delta[i]
        c = _COLOURS[i % len(_COLOURS)]
        top.add_patch(
            Rectangle((task.lo[i], y - 0.06 * hw), task.span[i], 0.12 * hw, color=c, alpha=0.15)
        )
        if env.down[i]:
            x = env.p[i] - t
            supporting.append((x, y))
            top.plot([x], [y], "o", color=c, ms=11)
        else:
            frac = min(1.0, (t - env.lift_t[i]) / task.swing)
            land = env.target[i]  # where the swinging foot will land
            top.plot([land], [y], "x", color=c, ms=9)
            top.plot([land], [y], "o", mfc="none", mec=c, ms=11)
            top.text(land, y + 0.25 * hw, f"{frac:.0%}", ha="center", size=8, color=c)
        top.text(task.lo[i], y + 0.12 * hw, str(i + 1), size=9, color=c)
    return supporting


def _draw_support(top: Any, env: Any, supporting: list[tuple[float, float]]) -> None:
    """Draw the support pattern, the COG with the pattern's cross-section on the x axis, and
    the title with the current margin, the minimum so far and the optimum (as in Fig. 3)."""
    task, t = env.task, env.t
    hw = task.geometry.half_width
    hull = convex_hull(supporting)
    if len(hull) >= 3:
        top.add_patch(Polygon(hull, closed=True, fc="#cccccc", ec="k", alpha=0.5))
    elif len(hull) == 2:
        top.plot([p[0] for p in hull], [p[1] for p in hull], "k-")
    m = longitudinal_margin(supporting)
    top.axhline(0.0, color="k", lw=0.5)
    top.plot([0.0], [0.0], "o", color="red", ms=8)
    if np.isfinite(m):
        top.plot([-m, m], [0.0, 0.0], color="red", lw=3, alpha=0.6)
    score = env.score_so_far()
    opt = task.optimum
    top.set_title(
        f"t = {t:.3f}   margin now {m:+.4f}   min so far "
        f"{'n/a' if score is None else f'{score:+.4f}'}   optimum "
        f"{'n/a' if opt is None else f'{opt:+.4f}'}",
        size=10,
    )
    bound = task.margin_bound + 0.2
    top.set_xlim(-bound, bound)
    top.set_ylim(-2.2 * hw, 2.2 * hw)
    top.set_xlabel("x (body frame, forward)")
    top.set_yticks([])


def _stance_intervals(env: Any) -> list[tuple[int, float, float]]:
    """The episode's stance intervals ``(leg, start, end)`` from its lift/place events; a leg
    still down is open up to now (every leg starts the episode down at time 0)."""
    start: dict[int, float] = {i: 0.0 for i in range(1, env.task.n_legs + 1)}
    stance: list[tuple[int, float, float]] = []
    for time, leg, kind, _ in env.events:
        if kind == 0:
            stance.append((leg, start.get(leg, 0.0), time))
            start.pop(leg, None)
        else:
            start[leg] = time
    for leg, s in start.items():
        if env.down[leg - 1]:
            stance.append((leg, s, env.t))
    return stance


def _draw_gait_diagram(bottom: Any, env: Any) -> None:
    """Draw the gait diagram of the episode so far: stance bars per leg over time, the
    current time and the warm-up (grey)."""
    task, n = env.task, env.task.n_legs
    for leg, s, e in _stance_intervals(env):
        bottom.barh(leg, e - s, left=s, color=_COLOURS[(leg - 1) % len(_COLOURS)], height=0.6)
    bottom.axvline(env.t, color="k", lw=0.8)
    bottom.axvspan(0.0, task.warmup, color="#eeeeee", zorder=0)
    bottom.set_xlim(0.0, task.horizon)
    bottom.set_ylim(n + 0.6, 0.4)
    bottom.set_yticks(range(1, n + 1))
    bottom.set_ylabel("leg")
    bottom.set_xlabel("time (grey: warm-up)")


def _to_rgb(fig: Figure) -> NDArray[np.uint8]:
    """Draw ``fig`` with the Agg backend and return its pixels as uint8 RGB (alpha dropped)."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()  # type: ignore[no-untyped-call]
    rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[no-untyped-call]
    out: NDArray[np.uint8] = np.ascontiguousarray(rgba[:, :, :3], dtype=np.uint8)
    return out
