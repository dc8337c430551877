"""The five classifier systems as their three levels, top (the action) down.

Each LCS shows its input message, its output, the size of its matching pool
and the rule that just fired (condition -> action, strength, bid). Between
the levels a flow line names the lower outputs the level above reads, so the
path from the sensors to the robot's action can be followed upwards. The
strength is the winner's at the end of its cycle, before a GA event; if the
GA then replaced the rule, ``†GA`` says so. Narrow panels (80 columns) get
shorter labels, so no line needs cutting.
"""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from dhlcs_edu.environments.robot.hierarchy import StepRecord

from ..session import Session

COMPASS = ("E", "NE", "N", "NW", "W", "SW", "S", "SE")
"""Heading octants 0..7 as compass points (0 = east, counter-clockwise)."""
FIRED = "bold reverse yellow"
SELECTED = "bold reverse"


def describe_output(bits: str | None) -> str:
    """A 4-bit output as words: heading octant and the active/move bit."""
    if bits is None:
        return "none (empty pool)"
    heading, active = COMPASS[int(bits[:3], 2)], bits[3] == "1"
    return f"{heading} {'move' if active else 'idle'}"


def verdict(ok: bool | None) -> Text:
    """A tick or a cross that also reads without colour."""
    if ok is None:
        return Text("")
    return Text(" ✓", style="bold green") if ok else Text(" ✗", style="bold red")


NARROW_BELOW = 56
"""Panels narrower than this many cells get the short labels."""


def node_lines(session: Session, index: int, selected: bool, narrow: bool = False
               ) -> list[Text]:
    """Two lines for LCS ``index``: what it read and wrote, and its pool and winner."""
    node = session.controller.wiring.nodes[index]
    record = session.record
    head = Text(f"L{node.level} ")
    head.append(f"[{index + 1}] {node.name}", style=SELECTED if selected else "bold")
    if record is None:
        return [head, Text("     (not stepped yet)", style="dim")]
    out = record.outputs[node.name]
    head.append_text(verdict(record.node_correct[node.name]))
    inputs = "·".join(record.inputs[node.name])
    head.append(f" {inputs}→{out or '----'} " if narrow else
                f" in {inputs} → {out or '----'} ")
    head.append(describe_output(out), style="italic")
    return [head, pool_line(record, node.name, narrow)]


def pool_line(record: StepRecord, name: str, narrow: bool = False) -> Text:
    """Matching pool size (admitted/matched) and the winning rule with its strength and bid.

    Narrow: ``  2/18 ▶ ####;####→1001 S7.3 b7.30``; wide: the same with the
    words ``pool`` and ``bid`` and spaces around the arrow.
    """
    trace = record.traces[name]
    pool = f"{len(trace.admitted):>3}/{len(trace.matched):<3}"
    line = Text(f"  {pool} " if narrow else f"   pool {pool} ")
    if trace.winner < 0:
        line.append("no winner", style="dim")
        return line
    bid = trace.all_bids[trace.winner]
    replaced = trace.winner in {birth.replaced for birth in trace.ga}
    rule = trace.winner_rule.replace(":", "→" if narrow else " → ")
    line.append(f"▶ {rule}", style=FIRED + (" strike" if replaced else ""))
    line.append(f" S{trace.winner_strength:.1f} b{bid:.2f}" if narrow else
                f" S {trace.winner_strength:.1f} bid {bid:.2f}")
    if replaced:  # the GA replaced the rule at the end of the cycle
        line.append("†GA" if narrow else " †GA", style="bold")
    return line


def flow_line(session: Session, level: int) -> Text | None:
    """What the nodes of ``level`` read from the level below (None: only sensors)."""
    record = session.record
    feeds = [spec for node in session.controller.wiring.nodes if node.level == level
             for spec in node.inputs if not spec.startswith("env:")]
    if not feeds:
        return None
    line = Text()
    line.append("   ▲ ", style="bold cyan")
    line.append("  ".join(f"{spec} ⇒ {(record.outputs[spec] if record else None) or '----'}"
                          for spec in feeds))
    return line


def action_line(session: Session) -> Text:
    """The top: what the robot does, and whether it was the correct move."""
    record = session.record
    line = Text()
    line.append("ACTION ", style="bold")
    if record is None:
        return line.append("(press n to step)", style="dim")
    if record.action is None:
        line.append("none: the top LCS had an empty pool")
    else:
        heading, move = record.action
        line.append(f"→ {COMPASS[heading]} {'move' if move else 'stay'}", style="bold")
    line.append_text(verdict(record.correct))
    wanted = COMPASS[record.correct_move >> 1]
    line.append(f"  (trainer: {record.behaviour} → {wanted})", style="dim")
    return line


def hierarchy_lines(session: Session, selected: int, compact: bool = False,
                    narrow: bool = False) -> list[Text]:
    """The whole panel, top level first, with a flow line under each level.

    ``compact`` leaves out the two lines that repeat what the LCS lines say
    (the top output and the sensor message), for short terminals; ``narrow``
    uses the short labels, for narrow ones.
    """
    nodes = session.controller.wiring.nodes
    lines = [action_line(session)]
    top = nodes[-1].name
    top_bits = (session.record.outputs[top] if session.record else None) or "----"
    if not compact:
        lines.append(Text.assemble(("   ▲ ", "bold cyan"), f"{top} ⇒ {top_bits}"))
    for level in sorted({node.level for node in nodes}, reverse=True):
        for index, node in enumerate(nodes):
            if node.level == level:
                lines.extend(node_lines(session, index, index == selected, narrow))
        flow = flow_line(session, level)
        if flow is not None:
            lines.append(flow)
    message = session.record.message if session.record else "-" * session.controller.message_bits
    chunks = "·".join(message[i:i + 4] for i in range(0, len(message), 4))
    if not compact:
        lines.append(Text.assemble(("   ▲ ", "bold cyan"), f"sensors: message {chunks}"))
    return lines


class HierarchyPanel(Widget):
    """The controller's LCSs by level; set :attr:`selected` and call :meth:`show`."""

    COMPACT_BELOW = 32
    """Terminal heights below this get the compact panel (fewer lines)."""

    def __init__(self, session: Session, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.session = session
        self.selected = 0

    def show(self, session: Session, selected: int) -> None:
        """Redraw for the session's latest step."""
        self.session, self.selected = session, selected
        self.refresh()  # same number of lines every step: no new layout needed

    def render(self) -> Text:
        compact = self.app.size.height < self.COMPACT_BELOW
        narrow = self.size.width < NARROW_BELOW
        return Text("\n").join(hierarchy_lines(self.session, self.selected, compact, narrow))
