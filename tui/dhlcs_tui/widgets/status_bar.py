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
from ..words import APPROACH_FORMULA


def fps_words(fps: int, measured: float | None) -> str:
    """The frame rate: measured while playing, else the setting, and said which."""
    if measured is None:
        return f"{fps} fps set"
    return f"{measured:.0f} fps measured (set {fps})"


def status_text(session: Session, playing: bool, speed: int, fps: int,
                measured: float | None = None, width: int = 999) -> Text:
    """The status line, readable without colour. When ``width`` is too small the
    least important parts are left out whole, never cut: the frame rate, then the
    speed, then the approach's formula."""
    snap = session.snapshot
    formula = f": {APPROACH_FORMULA[session.approach]}" \
        if session.approach in APPROACH_FORMULA else ""
    extras = [f"  speed {speed}", f"  {fps_words(fps, measured)}"]
    for keep_formula, keep in ((True, 2), (True, 1), (True, 0), (False, 0)):
        text = Text()
        text.append("▶ PLAYING" if playing else "⏸ PAUSED", style="bold reverse")
        text.append(f"  cycle {session.cycle}  episode {snap.episode}  ")
        text.append(f"pool approach {session.approach}", style="bold")
        if keep_formula:
            text.append(formula)
        text.append(f"  seed {session.seed}")
        for part in extras[:keep]:
            text.append(part)
        if text.cell_len <= width:
            break
    return text


class StatusBar(Widget):
    """The status line above the footer."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.text = Text("")

    def show(self, session: Session, playing: bool, speed: int, fps: int,
             measured: float | None = None) -> None:
        self.text = status_text(session, playing, speed, fps, measured,
                                self.size.width or self.app.size.width)
        self.refresh()

    def render(self) -> Text:
        self.text.no_wrap = True
        self.text.overflow = "ellipsis"
        return self.text
