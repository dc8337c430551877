"""The rules of one classifier system: sortable, filterable, with a cursor.

One row per rule: its place in the table, its id, flags, condition -> action,
strength and σ (its specificity). Flags (column ``dmp``): ``d`` a default rule
(its condition has a don't-care '#'), ``m`` it matched the last message, ``p``
the approach admitted it to the matching pool; then ``▶`` for the rule that
fired and ``+`` for a rule the GA created at the end of the cycle (it replaced
an older rule, perhaps the one that fired; then no row is marked ▶). Sort by
strength, σ or id (``o``), show all, matched or pool rules only (``m``), move
with the arrow keys and jump to the fired rule (``f``). The rows are drawn with
the Line API and built only when they come into view. Colour repeats the
flags: fired (yellow bar), pool (green), matched only (yellow), newborn
(magenta), other (dim); the cursor row is reversed.
"""

from __future__ import annotations

import numpy as np
from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual.geometry import Size
from textual.scroll_view import ScrollView
from textual.strip import Strip

from dhlcs_edu.engine.store import RuleRow

from ..palette import DARK, palette
from ..session import Session

HEADER = f"{'no':>3} {'id':>3} {'dmp':<3}   {'condition → action':<21} {'strength':>8} {'σ':>4}"
"""Column titles, aligned with :func:`row_text`."""
FLAG_KEY = "d default(#) m matched p pool ▶ fired + GA-new"
"""What the flags mean (the rules box's subtitle)."""
STYLES = DARK
MARKS = {"fired": "▶", "born": "+"}
SORTS = ("strength", "σ", "id")
FILTERS = ("all", "matched", "pool")
CURSOR = Style(reverse=True)


def row_text(rank: int, index: int, rule: str, strength: float, sigma: float,
             default: bool, matched: bool, admitted: bool, mark: str = " ") -> str:
    """One rule as a fixed-width row; ``mark`` is ▶ (fired), + (newborn) or blank."""
    flags = ("d" if default else "-") + ("m" if matched else "-") + ("p" if admitted else "-")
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


Row = RuleRow
"""One rule as the table needs it: the engine's own store view row."""


def store_rows(session: Session, name: str) -> list[RuleRow]:
    """Every rule of LCS ``name`` as a plain row, in store order: the engine's
    :meth:`~dhlcs_edu.engine.classifier_system.ClassifierSystem.view` (a rule the GA wrote
    at the end of the cycle, a newborn, neither matched nor bid)."""
    return session.controller.systems[name].view()


class RuleRows:
    """The rows of one LCS after one step, in ``sort`` order and kept by ``only``."""

    def __init__(self, session: Session, name: str, sort: str = "strength",
                 only: str = "all") -> None:
        self.view = store_rows(session, name)
        n = len(self.view)
        strength = np.array([row.strength for row in self.view])
        if sort == "σ":
            sigma = np.array([row.specificity for row in self.view])
            order = np.lexsort((np.arange(n), -strength, -sigma))
        elif sort == "id":
            order = np.arange(n)
        else:
            order = np.argsort(-strength, kind="stable")
        if only != "all":
            keep = np.array([row.matched if only == "matched" else row.admitted
                             for row in self.view], dtype=bool)
            order = order[keep[order]]
        self.order = order
        self.position = {int(i): p for p, i in enumerate(order)}
        self.fired = next((row.index for row in self.view if row.fired), -1)
        self._cache: dict[int, tuple[str, str]] = {}

    def __len__(self) -> int:
        return len(self.order)

    def __getitem__(self, rank: int) -> tuple[str, str]:
        """(row text, style key) of the ``rank``-th row (0-based)."""
        if rank not in self._cache:
            row = self.view[int(self.order[rank])]
            kind = ("fired" if row.fired else "born" if row.born else
                    "admitted" if row.admitted else "matched" if row.matched else "other")
            text = row_text(rank + 1, row.index, row.rule, row.strength, row.specificity,
                            row.has_hash, row.matched, row.admitted, MARKS.get(kind, " "))
            self._cache[rank] = (text, kind)
        return self._cache[rank]


def rule_rows(session: Session, name: str, sort: str = "strength",
              only: str = "all") -> list[tuple[str, str]]:
    """Every row of LCS ``name`` as (row text, style key)."""
    rows = RuleRows(session, name, sort, only)
    return [rows[rank] for rank in range(len(rows))]


def summary(session: Session, name: str, table: RuleTable | None = None,
            width: int | None = None) -> Text:
    """The title line: rules and defaults, matched and pool, and the table's state.

    The box's title names the LCS already, so the line is short enough for the
    52 columns the box gets at 80 x 24.
    """
    cs = session.controller.systems[name]
    trace = session.record.traces[name] if session.record is not None else None
    matched = 0 if trace is None else len(trace.matched)
    admitted = 0 if trace is None else len(trace.admitted)
    replaced = ga_replaced_winner(session, name)
    table_state = ""
    if table is not None:
        if table.sort != SORTS[0]:
            table_state += f" · by {table.sort}"
        if table.only != "all":
            table_state += f" · {table.only} only"
    default = f" · default {int(cs.store.has_hash.sum())}"
    counts = f" · matched {matched} · pool {admitted}"
    if not width:
        width = table.size.width if table is not None and table.size.width else 999
    if len(f"{cs.store.n} rules{default}{counts}{table_state}") > width:
        default = ""  # the flag d says it per rule; the table's state must show whole
    if len(f"{cs.store.n} rules{counts}{table_state}") > width:
        counts = f" · m {matched} · p {admitted}"  # the flags' letters, as in the table
    text = Text(f"{cs.store.n} rules", style="bold")
    if replaced < 0:  # the words of the flags d, m, p: at 80 x 24 the box shows no key
        text.append(default)
    text.append(counts)
    if replaced >= 0:
        text.append(f" · GA replaced ▶{replaced}", style="bold")
    text.append(table_state, style="bold")
    return text


class RuleTable(ScrollView):
    """A scrollable table of the selected LCS's rules with a keyboard cursor."""

    can_focus = False

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.rows: RuleRows | list[tuple[str, str]] = []
        self.sort = SORTS[0]
        self.only = FILTERS[0]
        self.cursor_rule: int | None = None
        """The id of the rule under the cursor (it follows the rule as rows re-sort)."""
        self.styles_ = DARK

    @property
    def cursor(self) -> int | None:
        """The cursor's row (0-based) in the current table, None if there is none."""
        if self.cursor_rule is None or not isinstance(self.rows, RuleRows):
            return None
        return self.rows.position.get(self.cursor_rule)

    def restyle(self) -> None:
        self.styles_ = palette(self)
        self.refresh()

    def show(self, session: Session, name: str) -> None:
        """New rows for LCS ``name`` after a step (each is built when first drawn)."""
        self.rows = RuleRows(session, name, self.sort, self.only)
        width = len(self.rows[0][0]) if len(self.rows) else len(HEADER)
        self.virtual_size = Size(width, len(self.rows))
        self.refresh()

    def home(self) -> None:
        """Back to the top, no cursor (a new run or another LCS)."""
        self.cursor_rule = None
        self.scroll_to(y=0, animate=False, immediate=True)

    def move_cursor(self, rows: int) -> None:
        """Move the cursor ``rows`` rows (clamped) and keep it in view."""
        if not isinstance(self.rows, RuleRows) or not len(self.rows):
            return
        now = self.cursor
        if now is None:
            now = int(self.scroll_offset.y) - (1 if rows > 0 else 0)
        target = max(0, min(len(self.rows) - 1, now + rows))
        self.cursor_rule = int(self.rows.order[target])
        self.reveal(target)

    def jump_to_fired(self) -> bool:
        """Put the cursor on the rule that fired; False if none did (or it is filtered out)."""
        if not isinstance(self.rows, RuleRows) or self.rows.fired < 0:
            return False
        position = self.rows.position.get(self.rows.fired)
        if position is None:
            return False
        self.cursor_rule = self.rows.fired
        self.reveal(position)
        return True

    def reveal(self, row: int) -> None:
        """Scroll just enough to show ``row``."""
        top, height = int(self.scroll_offset.y), max(1, self.size.height)
        if row < top:
            top = row
        elif row >= top + height:
            top = row - height + 1
        self.scroll_to(y=top, animate=False, immediate=True)
        self.refresh()

    def next_sort(self) -> None:
        self.sort = SORTS[(SORTS.index(self.sort) + 1) % len(SORTS)]

    def next_filter(self) -> None:
        self.only = FILTERS[(FILTERS.index(self.only) + 1) % len(FILTERS)]
        self.scroll_to(y=0, animate=False, immediate=True)

    def render_line(self, y: int) -> Strip:
        """Visible row ``y``, shifted by the scroll position."""
        scroll_x, scroll_y = self.scroll_offset
        row = y + scroll_y
        width = self.size.width
        base = self.visual_style.rich_style  # every segment needs a style (NO_COLOR)
        if row >= len(self.rows):
            return Strip.blank(width, base)
        text, kind = self.rows[row]
        style = self.styles_[kind]
        if row == self.cursor:
            style = style + CURSOR
        strip = Strip([Segment(text, base + style)], len(text))
        return strip.crop(scroll_x, scroll_x + width).extend_cell_length(width, base)
