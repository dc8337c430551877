"""The `?` screen: one sentence per panel, and every key."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

HELP_TEXT = """\
[b]dhlcs-tui[/b] — five learning classifier systems drive a robot (Baneamoon & Abdul Salam).

[b]World[/b]  the arena seen from above: # wall, % obstacle, @ robot with its heading
(> ^ < v / \\), o the moving object to chase, G the goal, L the lair; while the
emergency is heard the top wall says EMERGENCY and dots ring the hearing circle.
[b]Hierarchy[/b]  the five LCSs by level, top first: each shows its input bits, its output,
the matching pool as admitted/matched rule counts, and the rule that fired
(condition → action, strength S, bid); ▲ lines show which outputs feed the level above.
[b]Rules[/b]  every rule of the selected LCS, strongest first, with σ (specificity) and
flags: # a default rule, m matched, a admitted to the pool by the approach, ▶ fired.
[b]Performance[/b]  eq. (1), correct moves / all moves since the start, and the share of
correct moves in the last 50, both on a 0..1 scale, newest at the right.
[b]Status[/b]  playing or paused, cycle, episode, approach, speed (steps per tick), seed.

[b]Keys[/b]  space play/pause · n or → one step · + / - speed · 1-5 select an LCS ·
a next approach (restarts, same seed) · r reset · s save an SVG screenshot ·
? this help · q quit

Press escape or ? to close."""


class HelpScreen(ModalScreen[None]):
    """A modal page explaining each panel in a sentence."""

    BINDINGS = [
        Binding("escape,question_mark,q", "dismiss", "Close help"),
    ]

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help-box"):
            yield Static(HELP_TEXT, id="help-text")
