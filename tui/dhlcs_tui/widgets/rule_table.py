"""The rules of one classifier system, strongest first.

One row per rule: rank, index, condition -> action, strength, σ (its
specificity), and flags: ``#`` for a default rule (it has a '#'), ``m`` when
it matched the last message, ``a`` when the current approach admitted it to
the matching pool, ``▶`` for the rule that fired and ``+`` for a rule the GA
created at the end of the cycle (it replaced an older rule, perhaps the one
that fired; then no row is marked ▶). The rows are drawn with the Line API and
built only when they come into view. Colour repeats the flags: fired (yellow
bar), admitted (green), matched only (yellow), newborn (magenta), other (dim).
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
    "born": Style(color="bright_magenta", italic=True),
    "other": Style(dim=True),
}
MARKS = {"fired": "▶", "born": "+"}


def row_text(rank: int, index: int, rule: str, strength: float, sigma: float,
             default: bool, matched: bool, admitted: bool, mark: str = " ") -> str:
    """One rule as a fixed-width row; ``mark`` is ▶ (fired), + (newborn) or blank."""
    flags = ("#" if default else "-") + ("m" if matched else "-") + ("a" if admitted else "-")
    return (f"{rank:>3} {index:>3} {flags} {mark} "
            f"{rule.replace(':', ' → '):<21} {strength:>8.2f} {sigma:>4.2f}")


def ga_replaced_winner(session: Session, name: str) -> int:
    """The index of the rule that fired if the GA replaced it this cycle, else -1."""
    record = session.record
    if record is None:
        return -1
    trace = record.traces[name]
    if trace.winner >= 0 and trace.winner in {birth.replaced for birth in trace.ga}:
        return trace.winner
    return -1


class RuleRows:
    """The rows of one LCS after one step, from its store view (rank 0 is the strongest).

    The view (:meth:`ClassifierSystem.view`) is a list of plain records; the
    row texts are formatted only when they come into view.
    """

    def __init__(self, session: Session, name: str) -> None:
        self.view = session.controller.systems[name].view()
        strength = np.array([row.strength for row in self.view])
        self.order = np.argsort(-strength, kind="stable")
        self._cache: dict[int, tuple[str, str]] = {}

    def __len__(self) -> int:
        return len(self.order)

    def __getitem__(self, rank: int) -> tuple[str, str]:
        """(row text, style key) of the ``rank``-th strongest rule (0-based)."""
        if rank not in self._cache:
            row = self.view[int(self.order[rank])]
            kind = ("fired" if row.fired else "born" if row.born else
                    "admitted" if row.admitted else "matched" if row.matched else "other")
            text = row_text(rank + 1, row.index, row.rule, row.strength, row.specificity,
                            row.has_hash, row.matched, row.admitted, MARKS.get(kind, " "))
            self._cache[rank] = (text, kind)
        return self._cache[rank]


def rule_rows(session: Session, name: str) -> list[tuple[str, str]]:
    """Every rule of LCS ``name`` as (row text, style key), sorted by strength."""
    rows = RuleRows(session, name)
    return [rows[rank] for rank in range(len(rows))]


def summary(session: Session, name: str) -> Text:
    """The title line: how many rules and defaults, matched and admitted.

    The box's title names the LCS already, so the line is short enough for the
    52 columns the box gets at 80 x 24.
    """
    cs = session.controller.systems[name]
    trace = session.record.traces[name] if session.record is not None else None
    matched = 0 if trace is None else len(trace.matched)
    admitted = 0 if trace is None else len(trace.admitted)
    replaced = ga_replaced_winner(session, name)
    text = Text(f"{cs.store.n} rules", style="bold")
    if replaced < 0:
        text.append(f" ({int(cs.store.has_hash.sum())} with #)")
    text.append(f" · matched {matched} · pool {admitted}")
    if replaced >= 0:
        text.append(f" · GA replaced ▶{replaced}", style="bold")
    return text


class RuleTable(ScrollView):
    """A scrollable, strength-sorted table of the selected LCS's rules."""

    can_focus = False

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.rows: RuleRows | list[tuple[str, str]] = []

    def show(self, session: Session, name: str) -> None:
        """New rows for LCS ``name`` after a step (each is built when first drawn)."""
        self.rows = RuleRows(session, name)
        width = len(self.rows[0][0]) if len(self.rows) else 0  # fixed-width rows
        self.virtual_size = Size(width, len(self.rows))
        self.refresh()

    def render_line(self, y: int) -> Strip:
        """Visible row ``y``, shifted by the scroll position."""
        scroll_x, scroll_y = self.scroll_offset
        row = y + scroll_y
        width = self.size.width
        base = self.visual_style.rich_style  # every segment needs a style (NO_COLOR)
        if row >= len(self.rows):
            return Strip.blank(width, base)
        text, kind = self.rows[row]
        strip = Strip([Segment(text, STYLES[kind])], len(text))
        return strip.crop(scroll_x, scroll_x + width).extend_cell_length(width, base)
