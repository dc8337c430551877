"""The `?` screen: one sentence per panel, and every key."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

HELP_TEXT = """\
[b]dhlcs-tui[/b]: five learning classifier systems in three levels drive a robot \
(Baneamoon & Abdul Salam).

[b]World[/b]: the arena seen from above: # wall, % obstacle, @ the robot with its heading \
(> ^ < v / \\), o the moving object to chase, G the goal, L the lair; while the emergency \
is heard a red banner says EMERGENCY and dots ring the hearing circle around the goal.

[b]Hierarchy[/b]: the LCSs by level, top first; each shows its input bits, its output, its \
matching pool (admitted/matched rules) and the rule that fired (condition → action, \
strength S before any GA event, bid b; †GA when the genetic algorithm then replaced it), \
and the ▲ lines show which outputs feed the level above.

[b]Rules[/b]: every rule of the selected LCS, strongest first, with σ (specificity) and \
flags: # a default rule, m matched, a admitted to the pool by the approach, ▶ fired, \
+ born in this cycle's GA event.

[b]Performance[/b]: eq. (1), correct moves / all moves since the start, and the share of \
correct moves among the last 50, on a 0..1 scale over the whole run (cycle 0 at the left).

[b]Status[/b]: playing or paused, cycle, episode, approach, seed, speed (steps per tick).

[b]Keys[/b]: space play/pause · n or → one step · + / - speed · 1-5 select an LCS · \
a next approach (restarts, same seed) · r reset · s save an SVG screenshot (in out/screenshots/) · \
? this help · q quit.

Press escape or ? to close."""


class HelpScreen(ModalScreen[None]):
    """A modal page explaining each panel in a sentence."""

    BINDINGS = [
        Binding("escape,question_mark,q", "dismiss", "Close help"),
    ]

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help-box"):
            yield Static(HELP_TEXT, id="help-text")
