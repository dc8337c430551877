"""Plot helpers for the robot notebooks (08-10): the world, learning curves, approaches.

Plain data in (a :class:`~dhlcs_edu.environments.robot.world.Snapshot`, per-step
correctness arrays of shape ``(n_seeds, steps)``), a matplotlib
:class:`~matplotlib.figure.Figure` out. Nothing here runs the controller; matplotlib
is imported on first use (as in :mod:`dhlcs_edu.teaching.plots`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from dhlcs_edu.engine.performance import moving_window, proportion_correct
from dhlcs_edu.environments.robot.world import Snapshot
from dhlcs_edu.environments.robot.world.geometry import HEADING_VECTORS
from dhlcs_edu.teaching.plots import PALETTE, new_figure

MAX_POINTS = 2000
"""Points per drawn curve; longer runs are drawn every k-th step (the curves are
computed on every step first, so nothing is averaged away)."""


def draw_world(snapshot: Snapshot, arrows: Mapping[str, int] | None = None,
               title: str = "") -> object:
    """The arena from above: obstacles, goal (with the emergency's hearing circle),
    lair, moving object and robot. ``arrows`` maps a label to a heading octant drawn
    from the robot (e.g. ``{"correct move": 3, "your move": 2}``)."""
    from matplotlib.patches import Circle, FancyArrow, Polygon

    width, height = snapshot.arena
    fig, ax = new_figure(6.4, 6.4 * height / width + 0.5)
    ax.add_patch(Polygon([(0, 0), (width, 0), (width, height), (0, height)], fill=False,
                         lw=2, color="#24292f"))
    for poly in snapshot.obstacles:
        ax.add_patch(Polygon(poly, color="#8c959f"))
    gx, gy, gr = snapshot.goal
    ax.add_patch(Circle((gx, gy), snapshot.emergency_distance, fill=snapshot.emergency,
                        alpha=0.15 if snapshot.emergency else 0.6, ls="--",
                        color=PALETTE[1], lw=1))
    ax.add_patch(Circle((gx, gy), gr, color="#1b7c83", alpha=0.8))
    ax.annotate("goal", (gx, gy + gr + 1), ha="center", fontsize=8)
    lx, ly, lr = snapshot.lair
    ax.add_patch(Circle((lx, ly), lr, color=PALETTE[4], alpha=0.8))
    ax.annotate("lair", (lx, ly - lr - 3), ha="center", fontsize=8)
    ox, oy, orad = snapshot.object
    ax.add_patch(Circle((ox, oy), orad, color=PALETTE[3]))
    ax.annotate("object" + ("" if snapshot.object_visible else " (out of sight)"),
                (ox, oy + orad + 1), ha="center", fontsize=8)
    rx, ry, heading, rr = snapshot.robot
    ax.add_patch(Circle((rx, ry), rr, color=PALETTE[0]))
    ax.plot([rx, rx + rr * math.cos(heading)], [ry, ry + rr * math.sin(heading)],
            color="white", lw=2)
    for k, (label, octant) in enumerate((arrows or {}).items()):
        ux, uy = HEADING_VECTORS[octant % 8]
        length = 10 - 2.5 * k
        ax.add_patch(FancyArrow(rx, ry, ux * length, uy * length, width=0.6,
                                head_width=2.2, color=PALETTE[(2, 1, 5)[k % 3]], alpha=0.85,
                                label=label, length_includes_head=True))
    if arrows:
        ax.legend(fontsize=8, loc="lower right")
    ax.set_xlim(-1, width + 1)
    ax.set_ylim(-1, height + 1)
    ax.set_aspect("equal")
    ax.set_xticks([0, width / 2, width])
    ax.set_yticks([0, height / 2, height])
    banner = "  EMERGENCY!" if snapshot.emergency else ""
    ax.set_title((title or f"cycle {snapshot.cycle}, catches {snapshot.catches}") + banner,
                 fontsize=10)
    return fig


def _mean_band(curves: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from dhlcs_edu.experiments.statistics import band

    lo, hi = band(curves)
    return curves.mean(axis=0), lo, hi


def learning_curves(correct: Mapping[str, np.ndarray], window: int = 500,
                    references: Mapping[str, np.ndarray] | None = None,
                    title: str = "") -> object:
    """Left: eq. (1) since the start; right: the proportion correct over the last
    ``window`` moves. One line per entry of ``correct`` (``(n_seeds, steps)`` flags):
    the mean over seeds with its 95% band. ``references`` (same shape, e.g. the
    random policy and the perfect robot) are drawn dashed."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 3.6), dpi=100, layout="constrained")
    left, right = fig.subplots(1, 2, sharey=True)
    entries = [(k, v, "-") for k, v in correct.items()]
    entries += [(k, v, "--") for k, v in (references or {}).items()]
    for k, (label, flags, style) in enumerate(entries):
        flags = np.atleast_2d(np.asarray(flags))
        every = max(1, flags.shape[1] // MAX_POINTS)  # a long run: draw every k-th step
        x = np.arange(1, flags.shape[1] + 1)[every - 1::every]
        colour = PALETTE[k % len(PALETTE)]
        for ax, curves in ((left, np.stack([proportion_correct(f) for f in flags])),
                           (right, np.stack([moving_window(f, window) for f in flags]))):
            mean, lo, hi = _mean_band(curves[:, every - 1::every])
            ax.plot(x, mean, style, color=colour, lw=1.4, label=label)
            ax.fill_between(x, lo, hi, color=colour, alpha=0.12, lw=0)
    n = np.atleast_2d(np.asarray(next(iter(correct.values())))).shape[0]
    left.set_title("eq. (1): correct moves / moves since the start", fontsize=10)
    right.set_title(f"windowed: correct moves in the last {window}", fontsize=10)
    for ax in (left, right):
        ax.set_xlabel("step")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    left.set_ylabel(f"performance (mean of {n} seeds, 95% band)")
    right.legend(fontsize=8, loc="lower right")
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def approach_panels(correct: Mapping[str, np.ndarray], baseline: str = "baseline",
                    window: int = 500) -> object:
    """The paper's Figs. 4-8 side by side: one panel per approach, its eq. (1) curve
    (mean and 95% band over seeds) with the baseline's in grey, and the windowed curve
    thin. ``correct`` maps an approach to ``(n_seeds, steps)`` flags."""
    from matplotlib.figure import Figure

    names = [n for n in correct if n != baseline]
    columns = min(3, max(1, len(names)))
    rows = math.ceil(len(names) / columns) or 1
    fig = Figure(figsize=(3.4 * columns, 2.6 * rows + 0.4), dpi=100, layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, columns, sharex=True, sharey=True)).ravel()
    base = correct.get(baseline)
    for ax, name in zip(axes, names, strict=False):
        for flags, colour, label in ((base, "#8c959f", baseline), (correct[name], PALETTE[0],
                                                                     name)):
            if flags is None:
                continue
            flags = np.atleast_2d(flags)
            x = np.arange(1, flags.shape[1] + 1)
            mean, lo, hi = _mean_band(np.stack([proportion_correct(f) for f in flags]))
            ax.plot(x, mean, color=colour, lw=1.4, label=f"{label}, eq. (1)")
            ax.fill_between(x, lo, hi, color=colour, alpha=0.15, lw=0)
            win = np.stack([moving_window(f, window) for f in flags]).mean(axis=0)
            ax.plot(x, win, color=colour, lw=0.6, alpha=0.7)
        ax.set_title(name, fontsize=10)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    for ax in axes[len(names):]:
        ax.set_visible(False)
    fig.supxlabel("step")
    fig.supylabel("performance")
    return fig


def saved_curves(curves: Mapping[str, object], title: str = "") -> object:
    """The curves of a finished ``dhlcs run`` (:func:`dhlcs_edu.experiments.results.read_curves`):
    eq. (1) left, the windowed curve right, mean over seeds with a 95% band;
    references (random, perfect, lookup, octant-off, wrong) dashed."""
    from matplotlib.figure import Figure

    references = ("random", "perfect", "lookup", "octant-off", "wrong")
    fig = Figure(figsize=(10, 3.8), dpi=100, layout="constrained")
    left, right = fig.subplots(1, 2, sharey=True)
    colours = list(PALETTE) + ["#0a3069", "#953800", "#116329", "#6e7781"]
    seen: dict[str, object] = {}
    for k, (name, c) in enumerate(curves.items()):
        twin = next((n for n, o in seen.items() if np.array_equal(o.performance,
                                                                 c.performance)), None)
        seen[name] = c
        label = name if twin is None else f"{name} (identical to {twin})"
        style = "--" if name in references else ("-." if name.endswith("-intended") else "-")
        style = (0, (1, 2)) if twin is not None else style
        for ax, values in ((left, c.performance), (right, c.windowed)):
            mean, lo, hi = _mean_band(values)
            ax.plot(c.cycles, mean, style, color=colours[k % len(colours)], lw=1.2, label=label)
            ax.fill_between(c.cycles, lo, hi, color=colours[k % len(colours)], alpha=0.1, lw=0)
    left.set_title("eq. (1) since the start", fontsize=10)
    right.set_title("windowed performance", fontsize=10)
    for ax in (left, right):
        ax.set_xlabel("step")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    right.legend(fontsize=7, ncol=2, loc="lower right")
    if title:
        fig.suptitle(title, fontsize=11)
    return fig
