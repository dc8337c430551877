"""One line of news: the countdown to the next GA event and what just happened.

Every event the session noticed (a GA event, a catch, the object reaching the
goal, a prepared situation), also between two pictures at high speed, is
announced here, the newest first, highlighted for :data:`FRESH` cycles. App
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


def event_text(session: Session, notice: str, styles, speed: int = 1) -> Text:
    """The line: GA countdown, then the notice or the latest events."""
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
    for event in reversed(session.events):
        fresh = cycle - event.cycle < max(FRESH, 2 * speed)
        text.append("  ")
        text.append(f"c{event.cycle} {event.text}",
                    style=styles[KIND_STYLE[event.kind]] if fresh else styles["muted"])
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
        self.text = event_text(session, self.notice, palette(self), speed)
        self.refresh()

    def render(self) -> Text:
        self.text.no_wrap = True
        self.text.overflow = "ellipsis"
        return self.text
