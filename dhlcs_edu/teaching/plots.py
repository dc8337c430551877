"""Plot helpers (matplotlib, object-oriented API: no pyplot state).

Each helper takes plain data (arrays, engine records) and returns a
:class:`~matplotlib.figure.Figure`; notebooks display it, widgets draw it to a
PNG with :func:`figure_png`. Nothing here runs the engine.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PALETTE = ("#0969da", "#cf222e", "#1a7f37", "#8250df", "#bf8700", "#57606a")


def new_figure(width: float = 6.0, height: float = 3.2) -> tuple[Figure, object]:
    """A figure with one axes, sized for a notebook (matplotlib is imported on first
    use, so a notebook without plots does not pay for it)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    return fig, fig.add_subplot()


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (for ``widgets.Image``)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


class PNG:
    """A figure drawn once to PNG; a notebook displays it (``_repr_png_``) without
    pyplot or a matplotlib backend being set up in the kernel."""

    def __init__(self, fig: Figure):
        self.data = figure_png(fig)

    def _repr_png_(self) -> bytes:
        return self.data

    def __repr__(self) -> str:
        return f"<PNG figure, {len(self.data)} bytes>"


def show(fig: Figure) -> PNG:
    """Display a figure in a notebook: end a cell with ``show(fig)``."""
    return PNG(fig)


def bars(labels: Sequence[str], values: Sequence[float], title: str = "", ylabel: str = "",
         highlight: int | None = None, ylim: tuple[float, float] | None = None) -> Figure:
    """A bar chart; ``highlight`` colours one bar (e.g. the winner)."""
    fig, ax = new_figure()
    colours = [PALETTE[1] if i == highlight else PALETTE[0] for i in range(len(values))]
    ax.bar(range(len(values)), values, color=colours)
    ax.set_xticks(range(len(values)), labels, fontfamily="monospace")
    for i, v in enumerate(values):
        ax.annotate(f"{v:.3g}", (i, v), ha="center", va="bottom", fontsize=9)
    ax.set_title(title)
    ax.set_ylabel(ylabel)
    if ylim:
        ax.set_ylim(*ylim)
    return fig


def lines(series: dict[str, np.ndarray], title: str = "", xlabel: str = "cycle",
          ylabel: str = "strength", hlines: dict[str, float] | None = None,
          x: np.ndarray | None = None) -> Figure:
    """Several curves over cycles; ``hlines`` draws labelled dashed levels."""
    fig, ax = new_figure()
    for k, (name, ys) in enumerate(series.items()):
        xs = np.arange(len(ys)) if x is None else x
        ax.plot(xs, ys, label=name, color=PALETTE[k % len(PALETTE)])
    for k, (name, level) in enumerate((hlines or {}).items()):
        ax.axhline(level, ls="--", lw=1, color=PALETTE[-1 - k % len(PALETTE)], label=name)
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    return fig
