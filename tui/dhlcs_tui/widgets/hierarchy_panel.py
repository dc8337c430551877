"""The five classifier systems as their three levels, top (the action) down.

The top says what the robot did, whether that was the correct move, which
behaviour the trainer put in control and why (its priority: escaping, then
avoiding, then chasing or approaching), and how far off a heading may be.
Each LCS shows its input message (in words for the selected one), its output,
for a selector coordinator the input it passed up, the size of its matching
pool and the rule that just fired (condition -> action, strength, bid).
Between the levels a flow line names the lower outputs the level above reads.
The strength is the winner's at the end of its cycle, before a GA event; if
the GA then replaced the rule, ``†GA`` says so.

Every line has a priority; when the box is too short the least important
lines are left out (never the LCSs themselves), and narrow boxes get short
labels, so no line needs cutting.
"""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from dhlcs_edu.environments.robot.records import StepRecord

from ..palette import palette
from ..session import Session
from ..words import (
    APPROACH_FORMULA,
    COMPASS,
    describe_features,
    describe_output,
)
from .cycle_view import group_at

FIRED = "bold reverse yellow"
SELECTED = "bold reverse"
NARROW_BELOW = 56
"""Panels narrower than this many cells get the short labels."""
MUST, WHY, SELECTED_POOL, POOL, PASSED, DRIVE, WORDS, FLOW, EXTRA = range(9)
"""Line priorities, most important first; a short box drops lines from the last."""

__all__ = ["COMPASS", "HierarchyPanel", "describe_output", "hierarchy_lines"]


def verdict(ok: bool | None, styles) -> Text:
    """A tick or a cross that also reads without colour."""
    if ok is None:
        return Text("")
    return Text(" ✓", style=styles["good"]) if ok else Text(" ✗", style=styles["bad"])


def node_lines(session: Session, index: int, selected: bool, narrow: bool,
               styles) -> list[tuple[int, Text]]:
    """Lines for LCS ``index``: what it read and wrote, and its pool and winner."""
    node = session.controller.wiring.nodes[index]
    record = session.record
    head = Text(f"L{node.level} ")
    head.append(f"[{index + 1}] {node.name}", style=SELECTED if selected else "bold")
    if record is None:
        return [(MUST, head), (POOL, Text("     (not stepped yet)", style=styles["muted"]))]
    out = record.outputs[node.name]
    head.append_text(verdict(record.node_correct[node.name], styles))
    inputs = "·".join(record.inputs[node.name])
    head.append(f" {inputs}→{out or '----'} " if narrow else f" in {inputs} → {out or '----'} ")
    empty = "none" if narrow else "empty pool"
    head.append(describe_output(out) if out is not None else empty, style="italic")
    lines = [(MUST, head)]
    if node.name in record.chosen:  # a selector coordinator
        wanted = record.right_choice.get(node.name)
        passed = Text("     passed up: " if not narrow else "    up: ")
        passed.append(record.chosen[node.name] or "nothing", style="bold")
        if wanted is not None:
            passed.append(trainer_choice_words(session, node.name, wanted, narrow),
                          style=styles["muted"])
        lines.append((PASSED, passed))
    elif selected and node.inputs[0].startswith("env:"):
        group = group_at(session.controller.encoding, int(node.inputs[0].split(":")[1]))
        if group:
            words = describe_features(group, record.inputs[node.name][0])
            lines.append((WORDS, Text(f"     = {words}", style="italic")))
    lines.append((SELECTED_POOL if selected else POOL,
                  pool_line(record, node.name, narrow, strength_before(session, node.name))))
    return lines


def strength_before(session: Session, name: str) -> float | None:
    """The winner's strength at the start of the cycle, the S its bid was computed
    from (a rule written by covering in this cycle starts at the cover's strength)."""
    record, before = session.record, session.before.get(name)
    if record is None or before is None:
        return None
    trace = record.traces[name]
    winner = trace.winner
    if winner < 0:
        return None
    cover = trace.cover
    if cover is not None and cover.replaced == winner:
        return float(cover.strength)
    return float(before.strength[winner])


def trainer_choice_words(session: Session, name: str, wanted: str, narrow: bool) -> str:
    """What the trainer wanted this selector to pass up, and why when its choice does
    not drive the robot (a higher coordinator passes another input up)."""
    control = session.record.behaviour  # the trainer's behaviour in control
    nodes = {n.name: n for n in session.controller.wiring.nodes}
    below = [spec for spec in nodes[name].inputs if not spec.startswith("env:")]
    drives = not control or wanted == control or control in below or any(
        control in nodes[spec].inputs for spec in below if spec in nodes)
    if narrow:
        return f" (want {wanted})" if drives else f" (want {wanted}; {control} on)"
    if drives:
        return f" (trainer: {wanted})"
    return f" (trainer: {wanted}; {control} outranks)"


def strength_text(value: float) -> str:
    """A strength or bid in at most six characters: two decimals below 100, one below
    1000, none above."""
    if abs(value) < 100:
        return f"{value:.2f}"
    return f"{value:.1f}" if abs(value) < 1000 else f"{value:.0f}"


def pool_line(record: StepRecord, name: str, narrow: bool = False,
              before: float | None = None) -> Text:
    """Matching pool size (admitted/matched) and the winning rule with its bid and
    strength: S before the cycle, the bid C_bid·S computed from it, S after the cycle.

    Narrow: ``  2/18 ▶ ####;####→1001 S50.00 b22.50→27.49``; wide:
    ``  2/18  ▶ ####;####→1001 S 50.00 bid 22.50 → S 27.49``.
    """
    trace = record.traces[name]
    pool = f"{len(trace.admitted):>3}/{len(trace.matched):<3}"
    line = Text(f" {pool} ")
    if trace.winner < 0:
        line.append("no winner", style="dim")
        return line
    bid = trace.all_bids[trace.winner]
    replaced = trace.winner in {birth.replaced for birth in trace.ga}
    rule = trace.winner_rule.replace(":", "→")
    line.append(f"▶ {rule}", style=FIRED + (" strike" if replaced else ""))
    start = "" if before is None else strength_text(before)
    after = strength_text(trace.winner_strength)
    line.append(f" S{start} b{strength_text(bid)}→{after}" if narrow else
                f" S {start} bid {strength_text(bid)} → S {after}")
    if replaced:  # the GA replaced the rule at the end of the cycle
        line.append("†GA" if narrow else " †GA", style="bold")
    return line


def flow_line(session: Session, level: int, styles) -> Text | None:
    """What the nodes of ``level`` read from the level below (None: only sensors)."""
    record = session.record
    feeds = [spec for node in session.controller.wiring.nodes if node.level == level
             for spec in node.inputs if not spec.startswith("env:")]
    if not feeds:
        return None
    line = Text()
    line.append("   ▲ ", style=styles["flow"])
    line.append("  ".join(f"{spec} ⇒ {(record.outputs[spec] if record else None) or '----'}"
                          for spec in feeds))
    return line


REASONS = {
    "escaping": ("the emergency is heard (priority 1: escaping)", "emergency heard: escape"),
    "avoiding": ("an obstacle is too close (priority 2: avoiding)", "obstacle too close: avoid"),
    "chasing": ("object in sight, no danger (priority 3: chasing)", "object in sight: chase"),
    "approaching": ("object out of sight, no danger (3)", "unseen: approach goal"),
}
"""Why the trainer put each behaviour in control (wide, narrow): its priority order."""


def reason_of(record: StepRecord, narrow: bool = False) -> str:
    """Why that behaviour is in control, short enough for the panel."""
    wide_text, narrow_text = REASONS.get(record.activity, (record.behaviour,) * 2)
    return narrow_text if narrow else wide_text


def action_lines(session: Session, narrow: bool, styles) -> list[tuple[int, Text]]:
    """What the robot does and whether it was right; who is in control and why."""
    record = session.record
    line = Text()
    line.append("ACTION ", style="bold")
    if record is None:
        return [(MUST, line.append("(press n to step)", style=styles["muted"]))]
    if record.action is None:
        line.append("none")
    else:
        heading, move = record.action
        line.append(f"{COMPASS[heading]} {'move' if move else 'stay'}", style="bold")
    line.append_text(verdict(record.correct, styles))
    off = octants_off(record)
    wanted = COMPASS[record.correct_heading]
    tolerance = session.controller.tolerance
    ok = f"±{tolerance}" if tolerance else " exact"
    if narrow:
        line.append(f" want {wanted}{ok} {record.activity.upper()}")
    else:
        line.append(f"  trainer: {record.activity.upper()} → {wanted} move ({ok.strip()})")
    why = Text("  why: ", style=styles["muted"])
    sight = sight_words(session, record, narrow) if record.activity == "approaching" else ""
    why.append(sight or reason_of(record, narrow), style=styles["muted"])
    control = record.in_control
    lines = [(MUST, line), (WHY, why)]
    if off:
        heading = Text("  heading: " if narrow else "  its heading: ", style=styles["muted"])
        heading.append(off, style="bold")
        if not narrow:
            heading.append(f" (the trainer's: {wanted})", style=styles["muted"])
        lines.insert(1, (WHY, heading))
    if control is not None or record.chosen:
        drove = Text("   drove the robot: " if not narrow else "  drove the robot: ")
        drove.append(control or "nothing", style="bold")
        lines.append((WHY, drove))
    return lines


def sight_words(session: Session, record: StepRecord, narrow: bool) -> str:
    """Why the object is out of sight: too far (its distance against the sight range)
    or an obstacle on the line of sight. Empty when it is in sight."""
    percept = record.percept
    if percept.object_visible:
        return ""
    sight = session.controller.world.layout.sight_range
    if percept.object_distance > sight:
        far = percept.object_distance
        return (f"unseen ({far:.0f} > sight {sight:.0f}): approach" if narrow else
                f"out of sight: object {far:.0f} away, sight range {sight:.0f} (3)")
    return "unseen (view blocked): approach" if narrow else \
        "out of sight: an obstacle blocks the view (3)"


def octants_off(record: StepRecord) -> str:
    """The move's heading against the trainer's: "exact", "1 octant off", "n octants off"
    (the controller's ``heading_error``; empty when the robot did not move)."""
    error = record.heading_error
    if record.action is None or error < 0:
        return ""
    if error == 0:
        return "exact"
    return "1 octant off" if error == 1 else f"{error} octants off"


def hierarchy_lines(session: Session, selected: int, compact: bool = False,
                    narrow: bool = False, styles=None) -> list[tuple[int, Text]]:
    """The whole panel, top level first, with a flow line under each level, as
    (priority, line) pairs. ``compact`` leaves out the lines that repeat what the
    LCS lines say (the top output and the sensor message); ``narrow`` uses the
    short labels."""
    styles = styles or palette(None)
    nodes = session.controller.wiring.nodes
    lines = action_lines(session, narrow, styles)
    top = nodes[-1].name
    top_bits = (session.record.outputs[top] if session.record else None) or "----"
    if not compact:
        lines.append((EXTRA, Text.assemble(("   ▲ ", styles["flow"]), f"{top} ⇒ {top_bits}")))
    for level in sorted({node.level for node in nodes}, reverse=True):
        for index, node in enumerate(nodes):
            if node.level == level:
                lines.extend(node_lines(session, index, index == selected, narrow, styles))
        flow = flow_line(session, level, styles)
        if flow is not None:
            lines.append((FLOW, flow))
    message = session.record.message if session.record else "-" * session.controller.message_bits
    chunks = "·".join(message[i:i + 4] for i in range(0, len(message), 4))
    if not compact:
        lines.append((EXTRA, Text.assemble(("   ▲ ", styles["flow"]),
                                           f"sensors: message {chunks}")))
    formula = APPROACH_FORMULA.get(session.approach, "")
    label = "pool" if narrow and len(session.approach) > 2 else "pool approach"
    lines.append((FLOW, Text(f"{label} {session.approach}: {formula}",
                             style=styles["muted"])))
    return lines


def fit(lines: list[tuple[int, Text]], height: int) -> list[Text]:
    """The most important lines that fit in ``height`` rows, in their order: lines
    are dropped one at a time, the least important (and lowest on screen) first."""
    lines = list(lines)
    while len(lines) > height:
        worst = max(p for p, _ in lines)
        if worst == MUST:
            break
        last = max(i for i, (p, _) in enumerate(lines) if p == worst)
        del lines[last]
    return [text for _, text in lines]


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
        self.refresh()  # the box's height bounds the lines: no new layout needed

    def lines(self) -> list[Text]:
        compact = self.app.size.height < self.COMPACT_BELOW
        narrow = self.size.width < NARROW_BELOW
        height = self.parent.content_size.height if self.parent is not None else 99
        return fit(hierarchy_lines(self.session, self.selected, compact, narrow,
                                   palette(self)), max(1, height))

    def render(self) -> Text:
        text = Text("\n").join(self.lines())
        text.no_wrap = True
        text.overflow = "ellipsis"
        return text
