"""Eq. (1) and the moving window, each on its own 0/1 axis, with the random floor.

The library's own ``Sparkline`` rescales to the data's maximum; a proportion
needs a fixed scale, or 0.02 and 0.9 would look the same. The top half shows
eq. (1), correct moves since the start; the bottom half the share correct
among the last ``window`` moves, which shows what is happening now (and a
collapse eq. (1) would hide). A dashed line ``┈`` in both marks the floor: the
share a uniformly random output gets right, computed from the trainer's
tolerance (:func:`dhlcs_tui.session.random_policy_floor`). One sample per
column; the plot spans the whole run, cycle 0 at the left, now at the right.
"""

from __future__ import annotations

from collections.abc import Sequence

from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip
from textual.widget import Widget

from ..palette import palette
from ..session import History

BARS = " ▁▂▃▄▅▆▇█"
"""Eighths of a cell, for bar heights."""
SERIES = ("eq.(1)", "last50")
SERIES_STYLES = ("eq1", "window")
LABEL_WIDTH = 9
"""Six characters of label, a space, the axis mark (1 or 0) and the axis line."""
FLOOR_MARK = "┈"
PREVIOUS_MARK = "•"
"""The previous approach's curve (after ``a``), on the same cycle axis."""
BOLD = Style(bold=True)


def column_heights(values: Sequence[float], rows: int) -> list[int]:
    """Each value in 0..1 as a bar height in eighths of a cell, out of ``rows`` cells."""
    return [round(min(1.0, max(0.0, v)) * rows * 8) for v in values]


def bar_row(heights: Sequence[int], row_from_top: int, rows: int) -> str:
    """One text row of a bar chart of ``rows`` rows."""
    floor = (rows - 1 - row_from_top) * 8
    return "".join(BARS[min(8, max(0, h - floor))] for h in heights)


def floor_row(floor: float, rows: int) -> int:
    """The row (from the top) that holds the level ``floor`` of a ``rows``-row chart."""
    return rows - 1 - min(rows - 1, int(floor * rows))


def split_rows(height: int) -> tuple[int, int]:
    """Rows for eq. (1) and for the window: every row is used (the window gets the odd one)."""
    top = max(1, height // 2)
    return top, max(1, height - top)


class PerformancePlot(Widget):
    """Two bar charts on a 0..1 scale: eq.(1) since the start, and the recent window."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.history: History | None = None
        self.samples: list[tuple[float, float]] = []
        """What is drawn: one sample per column of bars."""
        self.cycles = 0
        self.window = 50
        self.floor = 0.0
        self._heights: dict[tuple[int, int], list[int]] = {}
        self.previous: tuple[str, History] | None = None
        self.before: list[tuple[float, float] | None] = []
        """The previous approach's values under each column (None: it had not got there)."""

    def show(self, history: History, window: int, floor: float = 0.0,
             previous: tuple[str, History] | None = None) -> None:
        """Plot the run so far, resampled to the width; ``previous``: the approach
        before the last switch and its curve, drawn as dots on the same cycle axis."""
        self.history, self.window, self.floor = history, window, floor
        self.previous = previous
        self._titles()
        self._resample()

    def _titles(self) -> None:
        """The longest title that fits the box (a hidden box: the app's half width)."""
        width = (self.size.width or self.app.size.width // 2) - 4
        floor = f"{FLOOR_MARK} random floor {self.floor:.2f}"
        prev = f" · {PREVIOUS_MARK} {self.previous[0]}" if self.previous else ""
        for title in (f"Performance · {floor}{prev}" + (" before" if prev else ""),
                      f"Performance · {floor}{prev}",
                      f"Perf · {floor}{prev}", f"{floor}{prev}"):
            if len(title) <= width:
                break
        self.border_title = title
        if self.history is not None:
            self.border_subtitle = f"cycles 0..{self.history.steps}"

    def on_resize(self) -> None:
        """A new width needs a new resampling (e.g. back from "too small") and titles."""
        self._titles()
        self._resample()

    def _resample(self) -> None:
        if self.history is None:
            return
        self.samples = self.history.resample(max(1, self.size.width - LABEL_WIDTH))
        self.cycles = self.history.steps
        self._heights.clear()
        self.before = self._previous_samples()
        self.refresh()

    def _previous_samples(self) -> list[tuple[float, float] | None]:
        """The previous approach's samples at the cycles of this run's columns."""
        if not self.previous or not self.samples or self.history is None:
            return []
        steps, n = self.history.steps, len(self.samples)
        return [self.previous[1].at(round(steps * (j + 1) / n)) for j in range(n)]

    def heights(self, series: int, rows: int) -> list[int]:
        """Bar heights of one series (computed once per resampling, not once per row)."""
        key = (series, rows)
        if key not in self._heights:
            self._heights[key] = column_heights([s[series] for s in self.samples], rows)
        return self._heights[key]

    def label(self, series: int, row: int, rows: int) -> str:
        """The left margin: name, current value, and the axis marks 1 (top) and 0 (bottom)."""
        now = f"{self.samples[-1][series]:.3f}" if self.samples else "-"
        name = SERIES[series] if series == 0 else f"last{self.window}"[:6]
        words = {0: name, 1: now}.get(row, "") if rows > 2 else (name if row == 0 else now)
        if rows == 1:
            words = f"{name[:3]}{now[1:]}"
        mark = "1" if row == 0 else "0" if row == rows - 1 else " "
        axis = "┤" if mark != " " else "│"
        return f"{words:<6}"[:6] + " " + mark + axis

    def render_line(self, y: int) -> Strip:
        """Row ``y``: eq. (1) fills the top rows, the window the rest."""
        top, bottom = split_rows(self.size.height)
        series, row = (0, y) if y < top else (1, y - top)
        rows = top if series == 0 else bottom
        width = self.size.width
        base = self.visual_style.rich_style  # every segment needs a style (NO_COLOR)
        if row >= rows:
            return Strip.blank(width, base)
        styles = palette(self)
        bars = bar_row(self.heights(series, rows), row, rows)
        style = styles[SERIES_STYLES[series]]
        on_bar = Style(color=style.color, reverse=True)  # the bar's colour behind a mark
        prev_rows = [None if v is None else floor_row(v[series], rows) for v in self.before]
        segments = [Segment(self.label(series, row, rows), BOLD)]
        floor_here = row == floor_row(self.floor, rows)
        for j, char in enumerate(bars):
            if j < len(prev_rows) and prev_rows[j] == row:  # the previous approach's dot
                segments.append(Segment(PREVIOUS_MARK, styles["floor"] + Style(bold=False)
                                        if char == " " else on_bar))
            elif floor_here:  # the floor is drawn over the bars too
                segments.append(Segment(FLOOR_MARK, styles["floor"] if char == " " else
                                        on_bar + Style(bold=True)))
            else:
                segments.append(Segment(char, style))
        return Strip(segments).apply_style(base).extend_cell_length(width, base).crop(0, width)


def _runs(text: str) -> list[tuple[bool, str]]:
    """``text`` cut into runs of blanks and non-blanks."""
    out: list[tuple[bool, str]] = []
    for char in text:
        blank = char == " "
        if out and out[-1][0] == blank:
            out[-1] = (blank, out[-1][1] + char)
        else:
            out.append((blank, char))
    return out
