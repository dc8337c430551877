"""Eq. (1) and the moving window as two live sparklines on a fixed 0..1 scale.

The library's own ``Sparkline`` rescales to the data's maximum; a proportion
needs a fixed scale, or 0.02 and 0.9 would look the same. One sample per
column; the plot spans the whole run, cycle 0 at the left, now at the right.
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
        self.samples: list[tuple[float, float]] = []
        self.cycles = 0
        self.window = 50

    def show(self, history: History, window: int) -> None:
        """Plot the run so far, resampled to the width."""
        self.samples = history.resample(max(1, self.size.width - LABEL_WIDTH))
        self.cycles = history.steps
        self.window = window
        self.refresh()

    def _rows_per_series(self) -> int:
        return max(1, self.size.height // 2)

    def render_line(self, y: int) -> Strip:
        """Row ``y``: series 0 fills the top half, series 1 the bottom half."""
        rows = self._rows_per_series()
        series, row = divmod(y, rows)
        width = self.size.width
        if series > 1:
            return Strip.blank(width)
        name, style = SERIES[series]
        values = [sample[series] for sample in self.samples]
        label = " " * LABEL_WIDTH
        if row == 0:
            now = f"{values[-1]:.3f}" if values else "-"
            title = name if series == 0 else f"last {self.window}"
            label = f"{title:<8}{now:>5} "
        elif row == rows - 1 and series == 1:
            label = f"0..{self.cycles}"
        label = label[:LABEL_WIDTH].ljust(LABEL_WIDTH)
        bars = bar_row(column_heights(values, rows), row, rows)
        segments = [Segment(label, Style(bold=True)), Segment(bars, style)]
        return Strip(segments).extend_cell_length(width).crop(0, width)
