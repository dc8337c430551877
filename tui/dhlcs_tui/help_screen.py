"""The `?` screen: one sentence per panel, the approaches, and every key."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

from dhlcs_edu.engine.approaches import APPROACHES

from .words import approach_line

APPROACH_TEXT = "\n".join(f"  {approach_line(name)}" for name in APPROACHES)

HELP_TEXT = f"""\
[b]dhlcs-tui[/b]: five learning classifier systems in three levels drive a robot \
(Baneamoon & Abdul Salam).

[b]World[/b]: the arena seen from above: # wall, % obstacle, the robot @ with its heading \
arrow (→ ↗ ↑ ↖ ← ↙ ↓ ↘, one per heading; on small screens only the arrow shows), o the moving object to chase (drawn ○ while the robot cannot see it), \
G the goal, L the lair; while the emergency is heard the World title and the top wall say \
EMERGENCY and dots ring the hearing circle around the goal (the title follows the \
state the trainer judged the last move by, as the Hierarchy does; the top wall shows the \
state after the move). The robot sees the object only within its sight range and with \
no obstacle between (when it does not, the Hierarchy says why). Below: episodes, catches and \
losses (lost: the object reached the goal first, a failure for the robot).

[b]Hierarchy[/b]: the LCSs by level, top first. The top line is the robot's move, ✓ when \
it is the trainer's correct move (by default its own heading, exactly; with \
heading_tolerance = 1 a heading 45° off counts too), marked exact or n octants off; then the behaviour the trainer puts in \
control and why: escaping (emergency heard) beats avoiding (obstacle too close) beats \
chasing (object in sight) or approaching (head for the goal). Each LCS shows its input \
bits (in words for the selected one), its output, what a coordinator passed up, its \
matching pool (admitted/matched) and the rule that fired (condition → action, its \
strength S before the cycle, its bid C_bid × S, and → S after the cycle, before any GA \
event; †GA when the genetic algorithm then replaced it).

[b]Rules[/b]: every rule of the selected LCS with σ (specificity) and flags dmp: \
d a default rule (has a # don't-care), m matched, p admitted to the matching pool by the \
approach, ▶ fired, + born in this cycle's GA event. ↑ ↓ PgUp PgDn Home End move the \
cursor, f jumps to the fired rule, o sorts by strength / σ / id, m shows all / matched / \
pool rules.

[b]Cycle view[/b] (c): the selected LCS's last cycle: message in words, matched rules, the \
approach's threshold and who it admitted, every pool member's bid, the winner, each \
rule's tax, the bucket-brigade payment (the rule being paid is pinned on top), the \
reward (R × grade), strength before → after, the GA's parents and offspring. The cycle \
has run; . replays it from phase 1, phase by phase (past the last phase: one more \
step), , goes back, x adds the exact strengths (numbers are rounded so each row adds \
up), escape or c closes.

[b]Performance[/b]: top, eq. (1): correct moves / all moves since the start; bottom: the \
share correct among the last 50 moves (what happens now); both on a 0..1 axis over the \
whole run, with ┈ the random-policy floor (computed: a random 4-bit output is right with \
probability ½ · 1/8 judged exactly, ½ · 3/8 at tolerance 1); after a, dots • trace the previous approach's \
curve on the same cycle axis.

[b]Events[/b]: the countdown to the next GA event, and each GA event (rules replaced), \
catch and loss as it happens, also between pictures at high speed.

[b]Status[/b]: playing or paused, cycle, episode, pool approach, seed, speed (steps per \
tick), frame rate ("set": the --fps setting; "measured": ticks per second while playing).

[b]Matching-pool approaches[/b] (a cycles them; Mean#: over rules with #, n rules, X 1.25):
{APPROACH_TEXT}

[b]Keys[/b]: space play/pause · n or → one step · + / - speed · 1-5 select an LCS · \
c cycle view · . , phases · x exact numbers · p prepared situations (restart the world \
and pause, keep the rules and caught/lost) · a next approach (restarts, same seed) · r reset · t light theme for projectors · \
s save an SVG screenshot (in out/screenshots/) · ? this help (pauses) · q or ctrl+c quit.

Press escape or ? to close, q to quit."""


class HelpScreen(ModalScreen[None]):
    """A modal page explaining each panel in a sentence."""

    BINDINGS = [
        Binding("escape,question_mark", "dismiss", "Close help"),
        Binding("q", "app.quit", "Quit"),
        Binding("up", "scroll(-1)", show=False),
        Binding("down", "scroll(1)", show=False),
        Binding("pageup", "scroll(-10)", show=False),
        Binding("pagedown", "scroll(10)", show=False),
    ]

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help-box") as box:
            box.border_title = "Help · ↑ ↓ scroll · escape or ? closes · q quits"
            yield Static(HELP_TEXT, id="help-text")

    def action_scroll(self, rows: int) -> None:
        box = self.query_one("#help-box")
        box.scroll_to(y=box.scroll_y + rows, animate=False)
