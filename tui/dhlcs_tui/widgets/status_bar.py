"""One line of state: playing or paused, cycle, episode, pool approach, seed, speed, fps.

"pool approach", not "approach": the paper's approaches A-E decide who enters
the matching pool, and "approaching" is also one of the robot's behaviours.

Most important first, so a narrow terminal cuts from the end: the frame rate,
then the speed. The seed comes before them; with the longest approach name
and seven-digit cycle and five-digit episode numbers everything up to the
seed still fits 80 columns.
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
    text.append(f"pool approach {session.approach}", style="bold")
    text.append(f"  seed {session.seed}  speed {speed}  {fps} fps")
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
