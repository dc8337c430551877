"""One line of state: playing or paused, cycle, episode, approach, speed, seed.

Most important first, so an 80-column terminal cuts only the frame rate.
"""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from ..session import Session


def status_text(session: Session, playing: bool, speed: int, fps: int) -> Text:
    """The status line, readable without colour."""
    snap = session.snapshot
    text = Text()
    text.append("▶ PLAYING" if playing else "⏸ PAUSED", style="bold reverse")
    text.append(f"  cycle {session.cycle}  episode {snap.episode}  ")
    text.append(f"approach {session.approach}", style="bold")
    text.append(f"  speed {speed}/tick  seed {session.seed}  {fps} fps")
    return text


class StatusBar(Widget):
    """The status line above the footer."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.text = Text("")

    def show(self, session: Session, playing: bool, speed: int, fps: int) -> None:
        self.text = status_text(session, playing, speed, fps)
        self.refresh()

    def render(self) -> Text:
        self.text.no_wrap = True
        self.text.overflow = "ellipsis"
        return self.text
