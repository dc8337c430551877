"""The rules of one classifier system, strongest first.

One row per rule: rank, index, condition -> action, strength, σ (its
specificity), and flags: ``#`` for a default rule (it has a '#'), ``m`` when
it matched the last message, ``a`` when the current approach admitted it to
the matching pool, and ``▶`` for the rule that fired. The rows are drawn with
the Line API, so only the visible ones cost anything. Colour repeats the
flags: fired (yellow bar), admitted (green), matched only (yellow), other (dim).
"""

from __future__ import annotations

import numpy as np
from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual.geometry import Size
from textual.scroll_view import ScrollView
from textual.strip import Strip

from ..session import Session

HEADER = f"{'#':>3} {'id':>3} {'dma':<3}   {'condition → action':<21} {'strength':>8} {'σ':>4}"
"""Column titles, aligned with :func:`row_text`."""
STYLES = {
    "fired": Style(color="black", bgcolor="yellow", bold=True),
    "admitted": Style(color="bright_green"),
    "matched": Style(color="yellow"),
    "other": Style(dim=True),
}


def row_text(rank: int, index: int, rule: str, strength: float, sigma: float,
             default: bool, matched: bool, admitted: bool, fired: bool) -> str:
    """One rule as a fixed-width row."""
    flags = ("#" if default else "-") + ("m" if matched else "-") + ("a" if admitted else "-")
    return (f"{rank:>3} {index:>3} {flags} {'▶' if fired else ' '} "
            f"{rule.replace(':', ' → '):<21} {strength:>8.2f} {sigma:>4.2f}")


def rule_rows(session: Session, name: str) -> list[tuple[str, str]]:
    """Every rule of LCS ``name`` as (row text, style key), sorted by strength."""
    cs = session.controller.systems[name]
    store = cs.store
    matched = cs.matched if cs.matched is not None else np.zeros(store.n, dtype=bool)
    admitted = cs.admitted if cs.admitted is not None else np.zeros(store.n, dtype=bool)
    rows = []
    for rank, i in enumerate(np.argsort(-store.strength, kind="stable"), start=1):
        fired = session.record is not None and i == cs.winner
        kind = ("fired" if fired else "admitted" if admitted[i] else
                "matched" if matched[i] else "other")
        rows.append((row_text(rank, int(i), cs.rule_text(int(i)), float(store.strength[i]),
                              float(store.specificity[i]), bool(store.has_hash[i]),
                              bool(matched[i]), bool(admitted[i]), fired), kind))
    return rows


def summary(session: Session, name: str) -> Text:
    """The title line: which LCS, how many defaults, matched and admitted."""
    cs = session.controller.systems[name]
    matched = 0 if cs.matched is None else int(cs.matched.sum())
    admitted = 0 if cs.admitted is None else int(cs.admitted.sum())
    return Text.assemble((name, "bold"), f": {cs.store.n} rules ({int(cs.store.has_hash.sum())}"
                         f" with #) · matched {matched} · pool {admitted}")


class RuleTable(ScrollView):
    """A scrollable, strength-sorted table of the selected LCS's rules."""

    can_focus = False

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.rows: list[tuple[str, str]] = []

    def show(self, session: Session, name: str) -> None:
        """Rebuild the rows for LCS ``name`` after a step."""
        self.rows = rule_rows(session, name)
        width = max((len(text) for text, _ in self.rows), default=0)
        self.virtual_size = Size(width, len(self.rows))
        self.refresh()

    def render_line(self, y: int) -> Strip:
        """Visible row ``y``, shifted by the scroll position."""
        scroll_x, scroll_y = self.scroll_offset
        row = y + scroll_y
        width = self.size.width
        if row >= len(self.rows):
            return Strip.blank(width)
        text, kind = self.rows[row]
        strip = Strip([Segment(text, STYLES[kind])], len(text))
        return strip.crop(scroll_x, scroll_x + width).extend_cell_length(width)
