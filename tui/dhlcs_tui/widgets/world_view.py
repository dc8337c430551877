"""The world, drawn by the library's ASCII renderer through one Line-API widget.

Each new snapshot is rendered with :func:`dhlcs_edu.environments.robot.world.render_ascii` at the
widget's size; only the rows whose text changed are repainted. Colour is added
per glyph, but every thing already has its own character, so the picture
reads the same without colour (``NO_COLOR``). On a small screen the robot's
body is smaller than a cell and only its heading arrow shows; the legend says so.
"""

from __future__ import annotations

import math
from functools import lru_cache
from itertools import groupby

from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual.geometry import Region
from textual.strip import Strip
from textual.widget import Widget

from dhlcs_edu.environments.robot.world import Snapshot, render_ascii
from dhlcs_edu.environments.robot.world.geometry import octant_from_degrees
from dhlcs_edu.environments.robot.world.render import MIN_HEIGHT, MIN_WIDTH, ROBOT_ARROWS

from ..palette import DARK, LIGHT, palette

HEADING_ARROWS = ("→", "↗", "↑", "↖", "←", "↙", "↓", "↘")
"""The robot's centre per heading octant 0..7 on screen: one arrow per heading (the
library's ASCII picture uses ``/`` and ``\\`` for two headings each)."""
LEGEND_ITEMS = (("#", "wall"), ("%", "obstacle"), ("@→", "robot"),
                ("o", "object"), ("G", "goal"), ("L", "lair"))
"""Glyph -> meaning for the key under the world (the full one, with the dots of the
hearing circle, is in the help)."""
UNSEEN_OBJECT = "○"
"""The object while the robot cannot see it (beyond the sight range, or behind an obstacle)."""
LEGEND_TEXT = "  ".join(f"{glyph} {words}" for glyph, words in LEGEND_ITEMS)


def legend_text(widget=None, width: int = 0, unseen: bool = False) -> Text:
    """The key, each glyph in the colour it has in the world; with ``width``, the items
    are packed into lines of that width, so a glyph never parts from its word.
    ``unseen``: the object is out of sight, drawn and explained as ○."""
    styles = palette(widget) if widget is not None else DARK
    text = Text()
    used = 0
    items = [(UNSEEN_OBJECT, "unseen") if unseen and glyph == "o" else (glyph, words)
             for glyph, words in LEGEND_ITEMS]
    for n, (glyph, words) in enumerate(items):
        size = len(glyph) + 1 + len(words)
        if n and width and used + 2 + size > width:
            text.append("\n")
            used = 0
        elif n:
            text.append("  ")
            used += 2
        text.append(glyph, style=styles.get("o" if glyph == UNSEEN_OBJECT else glyph[0]))
        text.append(f" {words}")
        used += size
    return text


def with_heading_arrow(lines: list[str], snapshot: Snapshot) -> list[str]:
    """The library's picture with the robot's ASCII heading glyph replaced by the
    arrow of its octant (the only such glyph in the picture)."""
    octant = octant_from_degrees(math.degrees(snapshot.robot[2]))
    ascii_glyph = ROBOT_ARROWS[octant]
    for y, line in enumerate(lines):
        x = line.find(ascii_glyph, 1, len(line) - 1)
        if x > 0:
            return [*lines[:y], line[:x] + HEADING_ARROWS[octant] + line[x + 1:], *lines[y + 1:]]
    return lines


def unseen_object(lines: list[str], snapshot: Snapshot) -> list[str]:
    """The object drawn hollow while it is out of the robot's sight."""
    if snapshot.object_visible:
        return lines
    return [lines[0], *(line.replace("o", UNSEEN_OBJECT) for line in lines[1:])]


def glyph_style(glyph: str, top_row: bool, styles: dict[str, Style]) -> Style:
    """The style of one character; in the top wall letters belong to the banner."""
    if top_row and glyph != "#":
        return styles["banner"]
    if glyph in ROBOT_ARROWS or glyph in HEADING_ARROWS:
        return styles["@"]
    if glyph == UNSEEN_OBJECT:
        return styles["o"]
    return styles.get(glyph, Style()) if glyph != " " else Style()


@lru_cache(maxsize=8192)
def line_strip(text: str, top_row: bool = False, dark: bool = True,
               base: Style | None = None) -> Strip:
    """One rendered row as a Strip, one segment per run of same-styled glyphs, over
    ``base`` (the widget's own style: the theme's background)."""
    styles = DARK if dark else LIGHT
    segments = [Segment("".join(run), style) for style, run in
                groupby(text, key=lambda glyph: glyph_style(glyph, top_row, styles))]
    strip = Strip(segments, len(text))
    return strip.apply_style(base) if base is not None else strip


class WorldView(Widget):
    """The arena in ASCII; call :meth:`show` with each new snapshot."""

    def __init__(self, *, id: str | None = None, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes)
        self.snapshot: Snapshot | None = None
        self.lines: list[str] = []
        self.dirty_rows: list[int] = []
        """The rows repainted by the last :meth:`show` (for tests and curiosity)."""
        self.dark = True

    def restyle(self) -> None:
        """The theme changed: repaint everything in its colours."""
        self.dark = palette(self) is DARK
        self.refresh()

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
        return unseen_object(with_heading_arrow(render_ascii(self.snapshot, width, height),
                                                self.snapshot), self.snapshot)

    def on_resize(self) -> None:
        """Re-render everything at the new size."""
        if self.snapshot is not None:
            self.show(self.snapshot)

    def render_line(self, y: int) -> Strip:
        """Row ``y`` of the current picture (blank past it)."""
        base = self.visual_style.rich_style  # the theme's background under every glyph
        if y >= len(self.lines):  # a styled blank: NO_COLOR's filter needs a style
            return Strip.blank(self.size.width, base)
        return line_strip(self.lines[y], y == 0, self.dark, base)
