"""Plots of seed sweeps (:class:`~dhlcs_edu.experiments.sweep.Sweep`): the mean
curve over seeds with its 95% band, eq. (1) beside the moving window.
matplotlib is imported on first use (as in :mod:`dhlcs_edu.teaching.plots`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dhlcs_edu.teaching.plots import PALETTE

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def sweep_curves(sweeps: dict, title: str = "", references: dict[str, float] | None = None,
                 window: int | None = None, ylim: tuple[float, float] = (0.0, 1.02)) -> Figure:
    """Two panels sharing the cycle axis: left eq. (1) since the start, right the
    moving window; one colour per sweep, the mean over seeds with a 95% band.
    ``references`` draws labelled dashed levels (e.g. a random policy's 0.5);
    ``window`` is the moving window's length (default: the experiment's). A sweep
    identical move for move to an earlier one is drawn dotted and labelled so, instead
    of hiding under it."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.5, 3.4), dpi=100, layout="constrained")
    left, right = fig.subplots(1, 2, sharey=True)
    seen: dict[str, object] = {}
    for k, (name, s) in enumerate(sweeps.items()):
        colour = PALETTE[k % len(PALETTE)]
        x = np.arange(1, s.correct.shape[1] + 1)
        same = next((n for n, t in seen.items() if t.correct.shape == s.correct.shape
                     and np.array_equal(t.correct, s.correct)), None)
        seen[name] = s
        label = f"{name} ({len(s.seeds)} seeds)" if same is None else \
            f"{name} (identical to {same})"
        for ax, windowed in ((left, False), (right, True)):
            mean, lo, hi = s.band(windowed=windowed, window=window)
            ax.plot(x, mean, color=colour, lw=1.4, label=label,
                    ls="-" if same is None else (0, (2, 3)))
            if same is None:
                ax.fill_between(x, lo, hi, color=colour, alpha=0.18, lw=0)
    for k, (name, level) in enumerate((references or {}).items()):
        for ax in (left, right):
            ax.axhline(level, ls="--", lw=1, color=PALETTE[(k + 4) % len(PALETTE)],
                       label=name if ax is left else None)
    window = window or next(iter(sweeps.values())).experiment.window
    left.set_ylim(*ylim)
    left.set_title("eq. (1): correct / moves since the start")
    right.set_title(f"the last {window} moves")
    for ax in (left, right):
        ax.set_xlabel("cycle")
        ax.grid(alpha=0.3)
    left.set_ylabel("proportion correct")
    left.legend(fontsize=8, loc="lower right")
    if title:
        fig.suptitle(title)
    return fig
