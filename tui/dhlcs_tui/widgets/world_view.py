"""The world, drawn by the library's ASCII renderer through one Line-API widget.

Each new snapshot is rendered with :func:`dhlcs_edu.environments.robot.world.render_ascii` at the
widget's size; only the rows whose text changed are repainted. Colour is added
per glyph, but every thing already has its own character, so the picture
reads the same without colour (``NO_COLOR``).
"""

from __future__ import annotations

from functools import lru_cache
from itertools import groupby

from rich.segment import Segment
from rich.style import Style
from textual.geometry import Region
from textual.strip import Strip
from textual.widget import Widget

from dhlcs_edu.environments.robot.world import Snapshot, render_ascii
from dhlcs_edu.environments.robot.world.render import MIN_HEIGHT, MIN_WIDTH, ROBOT_ARROWS

_ROBOT = Style(color="bright_white", bgcolor="blue", bold=True)
GLYPH_STYLES: dict[str, Style] = {
    "#": Style(color="grey50"),
    "%": Style(color="yellow"),
    "G": Style(color="bright_green", bold=True),
    "L": Style(color="magenta", bold=True),
    "o": Style(color="bright_cyan", bold=True),
    "@": _ROBOT,
    ".": Style(color="bright_red", bold=True),
    **{arrow: _ROBOT for arrow in ROBOT_ARROWS},
}
"""Glyph -> colour; anything else (blank floor) is unstyled."""
BANNER_STYLE = Style(color="bright_white", bgcolor="red", bold=True)
"""Letters and '!' written into the top wall: the emergency banner."""
LEGEND_TEXT = "#:wall %:obstacle @:robot o:object G:goal L:lair .:hearing"
"""A one-line key for the glyphs, shown under the world (the full one is ``LEGEND``).
58 cells: one line in the world box at 120 columns (the heading arrows are in the help)."""


def glyph_style(glyph: str, top_row: bool) -> Style:
    """The style of one character; in the top wall letters belong to the banner."""
    if top_row and glyph != "#":
        return BANNER_STYLE
    return GLYPH_STYLES.get(glyph, Style())


@lru_cache(maxsize=4096)
def line_strip(text: str, top_row: bool = False) -> Strip:
    """One rendered row as a Strip, one segment per run of same-styled glyphs."""
    segments = [Segment("".join(run), style) for style, run in
                groupby(text, key=lambda glyph: glyph_style(glyph, top_row))]
    return Strip(segments, len(text))


class WorldView(Widget):
    """The arena in ASCII; call :meth:`show` with each new snapshot."""

    def __init__(self, *, id: str | None = None, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes)
        self.snapshot: Snapshot | None = None
        self.lines: list[str] = []
        self.dirty_rows: list[int] = []
        """The rows repainted by the last :meth:`show` (for tests and curiosity)."""

    def show(self, snapshot: Snapshot) -> None:
        """Render ``snapshot`` and repaint only the rows that changed."""
        self.snapshot = snapshot
        new = self._render_lines()
        if len(new) != len(self.lines) or (new and len(new[0]) != len(self.lines[0])):
            self.lines, self.dirty_rows = new, list(range(len(new)))
            self.refresh()
            return
        self.dirty_rows = [y for y, (a, b) in enumerate(zip(self.lines, new, strict=True))
                           if a != b]
        self.lines = new
        for y in self.dirty_rows:
            self.refresh(Region(0, y, self.size.width, 1))

    def _render_lines(self) -> list[str]:
        """The library's picture at the widget's size ([] when too small to draw)."""
        width, height = self.size
        if self.snapshot is None or width < MIN_WIDTH or height < MIN_HEIGHT:
            return []
        return render_ascii(self.snapshot, width, height)

    def on_resize(self) -> None:
        """Re-render everything at the new size."""
        if self.snapshot is not None:
            self.show(self.snapshot)

    def render_line(self, y: int) -> Strip:
        """Row ``y`` of the current picture (blank past it)."""
        if y >= len(self.lines):  # a styled blank: NO_COLOR's filter needs a style
            return Strip.blank(self.size.width, self.visual_style.rich_style)
        return line_strip(self.lines[y], y == 0)
