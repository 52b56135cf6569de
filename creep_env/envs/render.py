"""Drawing a gait like the paper's Fig. 1 and Fig. 3 (matplotlib Agg; imported only to render).

One frame has three parts:

* top: the support pattern of every support phase in the ground frame, the feet of the
  phase as dots (numbered), the pattern as a polygon, and the centre of gravity's path
  during the phase as a red arrow along the x axis (Fig. 1, Fig. 3);
* bottom left: the gait diagram, a stance bar per leg over one cycle;
* bottom right: the longitudinal stability margin over the cycle (exact, piecewise
  linear), with its minimum and the optimum at this duty factor.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from creep_env.extras import needs_extra
from creep_env.gait import GaitFormula
from creep_env.margins import margin_trace, support_phases

with needs_extra("plot", "rendering (render_mode='rgb_array')"):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyArrowPatch, Polygon

__all__ = ["ansi_summary", "render_blank", "render_gait"]

_LEG_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                "#7f7f7f", "#bcbd22", "#17becf")  # fmt: skip


def _to_array(fig: Figure) -> NDArray[np.uint8]:
    canvas = FigureCanvasAgg(fig)
    canvas.draw()  # type: ignore[no-untyped-call]
    rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[no-untyped-call]
    out: NDArray[np.uint8] = np.ascontiguousarray(rgba[:, :, :3], dtype=np.uint8)
    return out


def render_blank(beta: float) -> NDArray[np.uint8]:
    """A frame before any gait was taken."""
    fig = Figure(figsize=(12, 7), dpi=80)
    fig.text(0.5, 0.5, f"beta = {beta:.4f}: no gait yet", ha="center", va="center", size=18)
    return _to_array(fig)


def _fmt(x: Any) -> str:
    return "n/a" if x is None else f"{x:+.4f}"


def _support_panels(fig: Figure, gait: GaitFormula, area: Any) -> None:
    phases = support_phases(gait)
    n = gait.n_legs
    cols = min(len(phases), 8)
    rows = math.ceil(len(phases) / cols)
    sub = area.subgridspec(rows, cols, wspace=0.05, hspace=0.25)
    # ground position of a supporting foot: x_i(t) + t, constant while it is down
    xs_all: list[float] = []
    for ph in phases:
        mid = 0.5 * (ph.t_start + ph.t_end)
        xs_all += [x + mid for x in ph.x_mid] + [ph.t_start, ph.t_end]
    lo, hi = min(xs_all) - 0.15, max(xs_all) + 0.15
    ymax = max(abs(d) for d in gait.delta) * 1.6
    for k, ph in enumerate(phases):
        ax = fig.add_subplot(sub[k // cols, k % cols])
        mid = 0.5 * (ph.t_start + ph.t_end)
        pts = [(x + mid, gait.delta[leg - 1]) for leg, x in zip(ph.legs, ph.x_mid, strict=True)]
        if len(pts) >= 3:
            centre = np.mean(np.array(pts), axis=0)
            order = sorted(pts, key=lambda p: math.atan2(p[1] - centre[1], p[0] - centre[0]))
            ax.add_patch(Polygon(order, closed=True, fc="#dde8f5", ec="#3b6ea5", lw=1.2))
        elif len(pts) == 2:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color="#3b6ea5", lw=1.2)
        for leg, (x, y) in zip(ph.legs, pts, strict=True):
            ax.plot(x, y, "o", ms=7, color=_LEG_COLOURS[(leg - 1) % len(_LEG_COLOURS)])
            ax.annotate(str(leg), (x, y), xytext=(4, 4 if y > 0 else -11),
                        textcoords="offset points", size=8)  # fmt: skip
        up = [leg for leg in range(1, n + 1) if leg not in ph.legs]
        tip = (max(ph.t_end, ph.t_start + 1e-3), 0.0)
        arrow = FancyArrowPatch(
            (ph.t_start, 0.0), tip, arrowstyle="-|>", mutation_scale=8, color="red", lw=1.5
        )
        ax.add_patch(arrow)
        ax.axhline(0.0, color="0.7", lw=0.5, zorder=0)
        ax.set_xlim(lo, hi)
        ax.set_ylim(-ymax, ymax)
        ax.set_xticks([])
        ax.set_yticks([])
        lifted = ",".join(map(str, up)) if up else "none"
        ax.set_title(f"t = {ph.t_start:.3f}..{ph.t_end:.3f}\nlifted: {lifted}", size=7.5, pad=2)


def _gait_diagram(ax: Any, gait: GaitFormula) -> None:
    n = gait.n_legs
    for i in range(n):
        leg = i + 1
        start, beta = gait.phi[i], gait.beta[i]
        segs = [(start, min(beta, 1.0 - start))]
        if start + beta > 1.0:
            segs.append((0.0, start + beta - 1.0))
        ax.broken_barh(segs, (n - leg - 0.35, 0.7), color=_LEG_COLOURS[i % len(_LEG_COLOURS)])
    for ev in gait.events():
        ax.axvline(ev.time, color="0.85", lw=0.6, zorder=0)
    ax.set_yticks([n - leg for leg in range(1, n + 1)])
    names = {1: "left front", 2: "right front", 3: "left hind", 4: "right hind"}
    ax.set_yticklabels(
        [f"leg {leg}" + (f"\n{names[leg]}" if n == 4 else "") for leg in range(1, n + 1)],
        size=8,
    )
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("time t (cycles)")
    ax.set_title("gait diagram (bars: foot on the ground)", size=10)


def _margin_plot(ax: Any, gait: GaitFormula, info: dict[str, Any]) -> None:
    trace = margin_trace(gait)
    floor_shown = -0.5
    ts: list[float] = []
    ms: list[float] = []
    bad: list[tuple[float, float]] = []
    for p in trace.phases:
        if not (math.isfinite(p.rear_start) and math.isfinite(p.front_end)):
            bad.append((p.t_start, p.t_end))
            ts += [p.t_start, p.t_end]
            ms += [math.nan, math.nan]
            continue
        # front(t) = front_end + (t_end - t), rear(t) = rear_start + (t - t_start)
        kink = 0.5 * (p.front_end + p.t_end - p.rear_start + p.t_start)
        grid = [p.t_start] + ([kink] if p.t_start < kink < p.t_end else []) + [p.t_end]
        for t in grid:
            ts.append(t)
            ms.append(min(p.front_end + (p.t_end - t), p.rear_start + (t - p.t_start)))
    ax.plot(ts, ms, color="#3b6ea5", lw=1.8, label="longitudinal margin s(t)")
    for a, b in bad:
        ax.axvspan(a, b, color="#f4c7c3", lw=0)
    if bad:
        ax.plot([], [], color="#f4c7c3", lw=6, label="pattern off the axis (-inf)")
    m = info.get("margin_longitudinal")
    if m is not None:
        ax.axhline(m, color="#3b6ea5", ls=":", lw=1, label=f"minimum {m:+.4f}")
    opt = info.get("optimum")
    if opt is not None:
        ax.axhline(opt, color="green", ls="--", lw=1, label=f"optimum {opt:+.4f}")
    ax.axhline(0.0, color="black", lw=0.6)
    finite = [v for v in ms if math.isfinite(v)]
    lo = min([*finite, floor_shown if bad else 0.0, (opt or 0.0)]) - 0.05
    hi = max([*finite, (opt or 0.0), 0.05]) + 0.05
    ax.set_ylim(lo, hi)
    ax.set_xlim(0.0 if not ts else min(0.0, ts[0]), max(1.0, ts[-1] if ts else 1.0))
    ax.set_xlabel("time t (cycles)")
    ax.set_ylabel("strides")
    ax.set_title("stability margin over the cycle", size=10)
    ax.legend(loc="best", fontsize=8, framealpha=0.85)


def render_gait(gait: GaitFormula, info: dict[str, Any], reward: float) -> NDArray[np.uint8]:
    """RGB frame (uint8 ``(H, W, 3)``) of one gait with its info (see the module)."""
    fig = Figure(figsize=(12, 7), dpi=80)
    grid = fig.add_gridspec(
        2, 2, height_ratios=(1.0, 1.25), width_ratios=(1, 1.2), hspace=0.35, wspace=0.22,
        left=0.06, right=0.98, top=0.84, bottom=0.08,
    )  # fmt: skip
    _support_panels(fig, gait, grid[0, :])
    _gait_diagram(fig.add_subplot(grid[1, 0]), gait)
    _margin_plot(fig.add_subplot(grid[1, 1]), gait, info)
    name = info.get("gait_name", gait.name)
    seq = info.get("sequence", gait.sequence)
    title = f"sequence {seq}" + (f" ({name})" if name != seq else "")
    fig.suptitle(
        f"{title}, beta = {gait.beta[0]:.4f}: min longitudinal margin "
        f"{_fmt(info.get('margin_longitudinal'))}, static {_fmt(info.get('margin_static'))}, "
        f"reward {reward:+.4f}, optimum {_fmt(info.get('optimum'))}"
        + ("  [floored]" if info.get("floored") else ""),
        size=11,
        y=0.985,
    )
    fig.text(0.5, 0.925, "support patterns by phase (ground frame; red: centre of gravity's "
             "path during the phase)", ha="center", size=9, color="0.3")  # fmt: skip
    return _to_array(fig)


def ansi_summary(gait: GaitFormula, info: dict[str, Any], reward: float) -> str:
    """Text summary of one gait: sequence, flags, margins, phases and the formula."""
    lines = [
        f"sequence {info['sequence']} ({info['gait_name']}), {gait.n_legs} legs, "
        f"beta = {gait.beta[0]:.6f}",
        f"reward {reward:+.6f}  margin longitudinal {_fmt(info['margin_longitudinal'])}  "
        f"static {_fmt(info['margin_static'])}  optimum {_fmt(info['optimum'])}  "
        f"regret {_fmt(info['regret'])}" + ("  [floored]" if info["floored"] else ""),
        f"creeping {info['creeping']}  singular {info['singular']}  "
        f"interference {info['interference']}",
        "leg   phi      gamma    delta",
    ]
    for i in range(gait.n_legs):
        lines.append(f"{i + 1:>3}  {gait.phi[i]:.5f}  {gait.gamma[i]:+.5f}  {gait.delta[i]:+.4f}")
    return "\n".join(lines) + "\n"
