"""One line of news: the countdown to the next GA event and what just happened.

Every event the session noticed (a GA event, a catch, the object reaching the
goal, a prepared situation), also between two pictures at high speed, is
announced here, highlighted for :data:`FRESH` cycles: the newest of each kind,
GA events first; what does not fit the line whole is left out, never cut. App
notices (a saved screenshot, a new approach) take the same line instead of a
toast, so nothing stacks over the panels.
"""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from ..palette import palette
from ..session import Session

FRESH = 40
"""Cycles an event stays highlighted."""
KIND_STYLE = {"ga": "ga", "caught": "caught", "goal": "lost", "situation": "event"}


ORDER = {"ga": 0, "situation": 1, "caught": 2, "goal": 3}
"""Which fresh events come first when several compete for the line."""


def by_importance(events, cycle: int, speed: int) -> list:
    """The fresh events, the newest of each kind, GA events first; then the newest old one."""
    fresh_for = max(FRESH, 2 * speed)
    newest: dict[str, object] = {}
    for event in reversed(events):
        if cycle - event.cycle < fresh_for:
            newest.setdefault(event.kind, event)
    out = sorted(newest.values(), key=lambda e: ORDER.get(e.kind, 9))
    stale = [e for e in reversed(events) if cycle - e.cycle >= fresh_for]
    return out + stale[:1]


def event_text(session: Session, notice: str, styles, speed: int = 1,
               width: int = 999) -> Text:
    """The line: GA countdown, then the notice or the latest events. Events that do
    not fit ``width`` whole are left out rather than cut."""
    text = Text()
    ga_in = session.ga_in
    snap = session.snapshot
    text.append(f"caught {snap.catches} lost {snap.goals_reached}", style="bold")
    text.append(" · ")
    text.append("GA off" if ga_in is None else f"next GA in {ga_in}", style="bold")
    cycle = session.cycle
    if notice:
        text.append("  ")
        text.append(notice, style=styles["event"])
    for n, event in enumerate(by_importance(session.events, cycle, speed)):
        fresh = cycle - event.cycle < max(FRESH, 2 * speed)
        part = f"c{event.cycle} {event.text}"
        if text.cell_len + 2 + len(part) > width and event.short:
            part = f"c{event.cycle} {event.short}"
        if text.cell_len + 2 + len(part) > width and (n or notice):  # the newest always
            break
        text.append("  ")
        text.append(part, style=styles[KIND_STYLE[event.kind]] if fresh else styles["muted"])
        if not fresh:
            break
    return text


class EventLine(Widget):
    """The news line above the status bar."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.text = Text("")
        self.notice = ""
        self._cycle = -1

    def show(self, session: Session, speed: int = 1) -> None:
        if session.cycle != self._cycle and self._cycle >= 0:
            self.notice = ""  # a notice lasts until the next step
        self._cycle = session.cycle
        self.text = event_text(session, self.notice, palette(self), speed,
                               self.size.width or self.app.size.width)
        self.refresh()

    def render(self) -> Text:
        self.text.no_wrap = True
        self.text.overflow = "ellipsis"
        return self.text
