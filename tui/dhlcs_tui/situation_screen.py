"""The `p` menu: restart the world in a prepared situation, keeping the rule stores."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Static

from dhlcs_edu.environments.robot.world.situations import SITUATIONS

NAMES = tuple(SITUATIONS)


def menu_text() -> str:
    lines = ["[b]Prepared situations[/b]: the world restarts in it; the rules stay.", ""]
    for key, situation in enumerate(SITUATIONS.values(), start=1):
        lines.append(f"[b]{key}[/b]  {situation.title} [i]({situation.behaviour})[/i]")
    lines += ["", "escape: back"]
    return "\n".join(lines)


class SituationScreen(ModalScreen[str | None]):
    """A small menu; dismisses with the chosen situation's name (None: none)."""

    BINDINGS = [
        *(Binding(str(k), f"choose({k - 1})", show=False) for k in range(1, len(NAMES) + 1)),
        Binding("escape,p", "dismiss_none", "Back"),
        Binding("q", "app.quit", "Quit"),
    ]

    def compose(self) -> ComposeResult:
        with Vertical(id="situation-box"):
            yield Static(menu_text(), id="situation-text")

    def action_choose(self, index: int) -> None:
        self.dismiss(NAMES[index])

    def action_dismiss_none(self) -> None:
        self.dismiss(None)
