"""Eq. (1) and the moving window as two live sparklines on a fixed 0..1 scale.

The library's own ``Sparkline`` rescales to the data's maximum; a proportion
needs a fixed scale, or 0.02 and 0.9 would look the same. One sample per
column; the plot spans the whole run, cycle 0 at the left, now at the right.
The widget keeps the run's :class:`~dhlcs_tui.session.History`, so it can
resample for a new width by itself when it is resized.
"""

from __future__ import annotations

from collections.abc import Sequence

from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip
from textual.widget import Widget

from ..session import History

BARS = " ▁▂▃▄▅▆▇█"
"""Eighths of a cell, for bar heights."""
SERIES = (
    ("eq.(1)", Style(color="bright_cyan")),
    ("window", Style(color="bright_green")),
)
LABEL_WIDTH = 14
BOLD = Style(bold=True)


def column_heights(values: Sequence[float], rows: int) -> list[int]:
    """Each value in 0..1 as a bar height in eighths of a cell, out of ``rows`` cells."""
    return [round(min(1.0, max(0.0, v)) * rows * 8) for v in values]


def bar_row(heights: Sequence[int], row_from_top: int, rows: int) -> str:
    """One text row of a bar chart of ``rows`` rows."""
    floor = (rows - 1 - row_from_top) * 8
    return "".join(BARS[min(8, max(0, h - floor))] for h in heights)


class PerformancePlot(Widget):
    """Two stacked sparklines: eq.(1) since the start, and the last-50-moves window."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.history: History | None = None
        self.samples: list[tuple[float, float]] = []
        """What is drawn: one sample per column of bars."""
        self.cycles = 0
        self.window = 50
        self._heights: dict[tuple[int, int], list[int]] = {}

    def show(self, history: History, window: int) -> None:
        """Plot the run so far, resampled to the width."""
        self.history, self.window = history, window
        self._resample()

    def on_resize(self) -> None:
        """A new width needs a new resampling (e.g. back from "too small")."""
        self._resample()

    def _resample(self) -> None:
        if self.history is None:
            return
        self.samples = self.history.resample(max(1, self.size.width - LABEL_WIDTH))
        self.cycles = self.history.steps
        self._heights.clear()
        self.refresh()

    def heights(self, series: int, rows: int) -> list[int]:
        """Bar heights of one series (computed once per resampling, not once per row)."""
        key = (series, rows)
        if key not in self._heights:
            self._heights[key] = column_heights([s[series] for s in self.samples], rows)
        return self._heights[key]

    def _rows_per_series(self) -> int:
        return max(1, self.size.height // 2)

    def render_line(self, y: int) -> Strip:
        """Row ``y``: series 0 fills the top half, series 1 the bottom half."""
        rows = self._rows_per_series()
        series, row = divmod(y, rows)
        width = self.size.width
        base = self.visual_style.rich_style  # every segment needs a style (NO_COLOR)
        if series > 1:
            return Strip.blank(width, base)
        name, style = SERIES[series]
        label = " " * LABEL_WIDTH
        if row == 0:
            now = f"{self.samples[-1][series]:.3f}" if self.samples else "-"
            title = name if series == 0 else f"last {self.window}"
            label = f"{title:<8}{now:>5} "
        elif row == rows - 1 and series == 1:
            label = f"0..{self.cycles}"
        label = label[:LABEL_WIDTH].ljust(LABEL_WIDTH)
        bars = bar_row(self.heights(series, rows), row, rows)
        segments = [Segment(label, BOLD), Segment(bars, style)]
        return Strip(segments).extend_cell_length(width, base).crop(0, width)
