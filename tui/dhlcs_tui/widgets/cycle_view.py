"""The cycle view (key ``c``): one LCS's last cycle, credit assignment on screen.

The message, the matched rules, the approach's threshold and whom it admitted,
every pool member's bid (and effective bid when there is bid noise), the
winner, the tax on each rule, the bucket-brigade payment, the reward and each
rule's strength before → after. The cycle has already run when it is shown;
the view replays it phase by phase (``.`` next phase, ``,`` back), each phase
adding the columns and the sentence of one step of the execution cycle.
"""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from dhlcs_edu.environments.robot.sensors import FEATURES

from ..cycle_report import (
    PHASE_RECORDS,
    PHASE_STEPS,
    PHASES,
    CycleReport,
    Row,
    cycle_report,
    rule_sigma,
)
from ..palette import palette
from ..session import Session
from ..words import APPROACH_FORMULA, APPROACH_MEANING, describe_features, describe_output

ALL = len(PHASES) - 1


def _num(value: float | None, width: int = 6, signed: bool = False) -> str:
    if value is None:
        return " " * (width - 1) + "·"
    return f"{value:+{width}.2f}" if signed else f"{value:{width}.2f}"


def _cents(value: float) -> int:
    return round(value * 100)


def shown_numbers(row: Row) -> tuple[float, float, float, float, float]:
    """Tax, bucket, reward, S before and S after, rounded to cents so that the row
    adds up as shown: before − tax + bucket + reward = after.

    Each step's running strength is rounded and a column shows the difference of
    two rounded running values, so a column can differ from its own rounding by
    one cent (the ``x`` key shows full precision)."""
    before = _cents(row.before)
    taxed = _cents(row.before - row.tax)
    cleared = _cents(row.before - row.tax - row.paid + row.received)
    after = _cents(row.after)
    return ((before - taxed) / 100, (cleared - taxed) / 100, (after - cleared) / 100,
            before / 100, after / 100)


def header_line(noise: bool, rule_width: int, exact: bool = False) -> str:
    """Column titles (shown from the first phase; the numbers fill in as phases pass)."""
    ebid = f"{'ebid':>7}" if noise else ""
    full = f"  {'exact S before → after':<21}" if exact else ""
    return (f"  {'id':>3} {'rule':<{rule_width}}{'σ':>5} {'pool':<4}{'bid':>6}{ebid}"
            f"{'tax':>6}{'bucket':>7}{'reward':>7} {'S before → after':>15}{full}")


def row_line(row: Row, phase: int, noise: bool, rule_width: int, exact: bool = False) -> str:
    """One rule's row with the columns revealed so far."""
    show = {name: phase >= PHASES.index(name) for name in PHASES}
    tax_v, bucket_v, reward_v, before_v, after_v = shown_numbers(row)
    mark = "▶" if row.winner and show["auction"] else " "
    pool = ("yes" if row.admitted else "no") if show["admission"] else "·"
    if not row.matched:
        pool = "—"
    bid = _num(row.bid if show["auction"] else None, 6)
    ebid = (" " + _num(row.effective_bid if show["auction"] else None)) if noise else ""
    tax = _num(tax_v if show["taxation"] else None, 6)
    bucket = _num(bucket_v if show["clearinghouse"] else None, 7, signed=True)
    reward = _num(reward_v if show["reinforcement"] else None, 7, signed=True)
    after = f"{after_v:6.2f}" if show["reinforcement"] else "     ·"
    gone = "†GA" if row.replaced and show["advance"] else ""
    rule = row.rule.replace(":", "→")
    full = ""
    if exact:
        full = f"  {row.before:.6f} → " + (f"{row.after:.6f}" if show["reinforcement"] else "·")
    return (f"{mark} {row.index:>3} {rule:<{rule_width}}{row.sigma:5.2f} {pool:<4}"
            f"{bid}{ebid}{tax}{bucket}{reward} {before_v:6.2f} → {after}{gone}{full}")


def ordered(rows, phase: int) -> list[Row]:
    """The table's order at ``phase``: nothing is told before its phase. From the
    clearinghouse on, the rule being paid (bucket brigade) is pinned at the top,
    then the winner (from the auction on), the pool (from admission on), by bid."""
    show = {name: phase >= PHASES.index(name) for name in PHASES}
    return sorted(rows, key=lambda r: (
        not (show["clearinghouse"] and r.received > 0),
        not (show["auction"] and r.winner),
        not (show["admission"] and r.admitted),
        not r.matched,
        -(r.effective_bid or 0.0) if show["auction"] else 0.0,
        r.index))


def threshold_text(report: CycleReport) -> str:
    sign = "≤" if report.inclusive else "<"
    formula = APPROACH_FORMULA.get(report.approach, report.approach)
    if report.threshold == float("inf"):
        return f"{formula} (no threshold)"
    return f"{formula}; now σ {sign} {report.threshold:.3f}"


def hint_text(phase: int, replaying: bool) -> str:
    """What the phase keys do from here."""
    if phase == ALL and not replaying:
        return "  . replay from phase 1 · n step · x exact · Esc close"
    if phase == ALL:
        return "  , back · . next cycle · x exact · Esc close"
    return "  , back · . next phase · x exact · Esc close"


def cycle_lines(session: Session, index: int, phase: int, styles, exact: bool = False,
                replaying: bool = False) -> list[Text]:
    """The whole view for LCS ``index`` up to ``phase`` (0..7)."""
    name = session.node_names[index]
    head = Text()
    report = cycle_report(session, name)
    if report is None:
        return [Text("(no cycle yet: press n to step, or . to step into phase 1)",
                     style=styles["muted"])]
    noise = session.controller.params.bid_noise > 0
    head.append(f"cycle {report.cycle} · phase {phase + 1}/{len(PHASES)}: {PHASES[phase]} "
                f"(engine step {PHASE_STEPS[phase]}, {PHASE_RECORDS[phase]})", style="bold")
    lines = [head, Text(hint_text(phase, replaying), style=styles["muted"])]
    node = session.controller.wiring.nodes[index]
    lines.append(Text(f"1 detectors     {' '.join(report.messages)} = "
                      f"{message_words(session, node, report.messages)}"))
    if phase >= 1:
        matched = sum(r.matched for r in report.rows)
        lines.append(Text(f"2 match         {matched} of {report.n_rules} rules match the message "
                          "(0/1 equal, # either)"))
    if phase >= 2:
        admitted = sum(r.admitted for r in report.rows)
        matched = sum(r.matched for r in report.rows)
        meaning = APPROACH_MEANING.get(report.approach, "")
        lines.append(Text(f"3 admission     approach {report.approach}: {threshold_text(report)}"))
        lines.append(Text(f"                {admitted} of the {matched} matched enter the pool"))
        lines.append(Text(f"                ({meaning})", style=styles["muted"]))
        if report.cover is not None:
            cover = report.cover
            lines.append(Text(f"3b cover    empty pool: covering wrote {cover.rule} over rule "
                              f"{cover.replaced} (S {cover.strength:.2f}, "
                              f"σ {rule_sigma(cover.rule):.2f})"))
    lines.extend(phase_sentences(session, report, phase, styles))
    width = max([9] + [len(r.rule) for r in report.rows]) + 1
    lines.append(Text(header_line(noise, width, exact), style="bold"))
    for row in ordered(report.rows, phase):
        kind = ("payee" if row.received and phase >= 5 else
                "fired" if row.winner and phase >= 3 else
                "admitted" if row.admitted and phase >= 2 else
                "matched" if row.matched else "other")
        lines.append(Text(row_line(row, phase, noise, width, exact), style=styles[kind]))
    if not report.rows:
        lines.append(Text("  (no rule matched)", style=styles["muted"]))
    elif phase >= 4:
        lines.append(Text("  rounded so that before − tax + bucket + reward = after as shown",
                          style=styles["muted"]))
        lines.append(Text("  (x: the exact strengths)", style=styles["muted"]))
    return lines


def message_words(session: Session, node, messages: tuple[str, ...]) -> str:
    """The input bits in words: detector features, or the lower LCSs' outputs."""
    encoding = session.controller.encoding
    words = []
    for spec, bits in zip(node.inputs, messages, strict=True):
        if spec.startswith("env:"):
            group = group_at(encoding, int(spec.split(":")[1]))
            words.append(describe_features(group, bits) if group else bits)
        else:
            words.append(f"{spec}: {describe_output(bits)}")
    return "; ".join(words)


def group_at(encoding, start: int) -> tuple[str, ...] | None:
    """The detector features of the slice starting at bit ``start``."""
    offset = 0
    for group in encoding:
        if offset == start:
            return tuple(group)
        offset += sum(FEATURES[name][0] for name in group)
    return None


def action_words(session: Session, report: CycleReport) -> str:
    """A basic LCS's action is a move; a selector coordinator's action picks an input."""
    chosen = session.record.chosen  # selector coordinators: the input each passed up
    if report.action is not None and report.name in chosen:
        return f"selector: passes up {chosen[report.name]}"
    return describe_output(report.action)


def reward_words(session: Session, report: CycleReport) -> str:
    """The reward spelled out: R × grade (the grade says how close the heading was)."""
    params = session.controller.params
    if not params.reward or report.reward <= 0 or len(session.controller.reward_grades) == 1:
        return f"R = +{report.reward:.2f}"
    grade = report.reward / params.reward
    return f"R·grade = {params.reward:g} × {grade:g} = +{report.reward:.2f}"


def grade_line(session: Session, report: CycleReport) -> str:
    """Why that grade: the heading's octants off, and the grades for each."""
    grades = session.controller.reward_grades
    grade = report.reward / session.controller.params.reward
    k = next((k for k, g in enumerate(grades) if abs(g - grade) < 1e-9), None)
    why = ("" if k is None else "exact heading" if k == 0 else
           f"heading {k} octant{'s' if k > 1 else ''} off")
    table = ", ".join(f"{g:g} {'exact' if n == 0 else f'{n} off'}" for n, g in enumerate(grades))
    return f"                {why} (grades: {table})" if why else f"                grades: {table}"


def ga_lines(report: CycleReport, styles, session: Session | None = None) -> list[Text]:
    """The GA's parents and offspring, one line per offspring (the first few)."""
    replaced = len({b.replaced for b in report.births})
    out = [Text(f"8 advance       {len(report.births)} offspring replaced {replaced} rules (†GA)",
                style=styles["ga"]),
           Text("                parents drawn by strength; cut: the crossover site",
                style=styles["muted"])]
    shown = report.births[:6]
    for birth in shown:
        p1, p2 = birth.parents
        child = ""
        if session is not None:  # the store holds the offspring now
            child = " " + session.controller.systems[report.name].rule_text(
                birth.replaced).replace(":", "→")
        how = f" (cut {birth.site})" if birth.site else " (no cut)"
        out.append(Text(f"                parents {p1}×{p2} →{child} over {birth.replaced}, "
                        f"S {birth.strength:.1f}{how}", style=styles["ga"]))
    if len(report.births) > len(shown):
        out.append(Text(f"                ... and {len(report.births) - len(shown)} more",
                        style=styles["muted"]))
    return out


def phase_sentences(session: Session, report: CycleReport, phase: int, styles) -> list[Text]:
    """One sentence per phase reached, under the table; numbered as the phases are."""
    out = []
    winner = report.winner
    params = session.controller.params
    if phase >= 3:
        if winner < 0:
            out.append(Text("4 auction       empty pool: no bid, no winner, no action"))
        else:
            row = next(r for r in report.rows if r.winner)
            tied = sum(r.admitted and r.effective_bid == row.effective_bid for r in report.rows)
            tie = f", drawn among {tied} equal bids" if tied > 1 else ""
            shown_before = shown_numbers(row)[3]  # S as the table shows it
            out.append(Text(f"4 auction       bid = C_bid·S = {params.c_bid}·{shown_before:.2f} = "
                            f"{row.bid:.2f}; the highest bid wins"))
            out.append(Text(f"                winner ▶{winner}{tie}"))
            out.append(Text("                (S: the strength before the cycle)",
                            style=styles["muted"]))
            out.append(Text(f"                its action {report.action}: "
                            f"{action_words(session, report)}"))
            if not params.bid_noise:
                out.append(Text("                (no bid noise: the effective bid is the bid)",
                                style=styles["muted"]))
    if phase >= 4:
        pool_tax = sum(r.tax for r in report.rows if r.admitted)
        left_out = sum(r.matched and not r.admitted for r in report.rows)
        if report.tax_scheme == "paper":
            out.append(Text(f"5 taxation      Tax_bid {params.tax_bid}·S on the pool but the "
                            f"winner: {pool_tax:.2f} in all"))
            out.append(Text(f"                Tax_life {params.tax_life}·S on the "
                            f"{report.life_taxed} unmatched rules: "
                            f"{report.life_tax_total:.2f} in all"))
            if left_out:
                out.append(Text(f"                {left_out} matched but not admitted: no tax",
                                style=styles["muted"]))
        else:
            out.append(Text(f"5 taxation      Goldberg: Tax_life {params.tax_life}·S on all, "
                            f"Tax_bid {params.tax_bid}·S on the matched"))
    if phase >= 5 and winner >= 0:
        if report.payee >= 0:
            to = f"to ▶{report.payee}, the last winner"
        elif params.bucket_brigade:
            to = "no previous winner: it leaves the system"
        else:
            to = "bucket brigade off: it leaves the system"
        out.append(Text(f"6 clearinghouse ▶{winner} pays its bid {report.payment:.2f}"))
        out.append(Text(f"                {to}"))
        if report.payee >= 0:
            out.append(Text(f"                (bucket brigade: ▶{report.payee} is pinned at the "
                            "top of the table)", style=styles["muted"]))
    if phase >= 6:
        if report.correct is None:
            pass
        elif report.correct:
            out.append(Text.assemble("7 reinforcement ", ("✓ right", styles["good"]),
                                     f": ▶{winner} gets {reward_words(session, report)}"
                                     if winner >= 0 else ": no winner to reward"))
            if winner >= 0 and len(session.controller.reward_grades) > 1 and \
                    session.controller.params.reward:
                out.append(Text(grade_line(session, report), style=styles["muted"]))
        else:
            out.append(Text.assemble("7 reinforcement ", ("✗ wrong", styles["bad"]),
                                     f": {report.reward:+.2f} (punishment "
                                     f"{params.punishment})"))
    if phase >= 7:
        if report.births:
            out.extend(ga_lines(report, styles, session))
        else:
            ga_in = session.ga_in
            out.append(Text("8 advance       no GA event this cycle" +
                            (f" (next in {ga_in} cycles)" if ga_in else " (GA off)")))
    return out


class CycleView(Widget):
    """The cycle view's text; it lives in a scrollable box."""

    def __init__(self, session: Session, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.session = session
        self.index = 0
        self.phase = ALL
        self.exact = False
        """Show the strengths before and after at full precision (key ``x``)."""
        self.replaying = False
        self._lines: list[Text] | None = None
        self._count = -1
        self._width: int | None = None

    def show(self, session: Session, index: int, phase: int, replaying: bool = False) -> None:
        """Redraw; a new layout only when the number of lines changes."""
        self.session, self.index, self.phase = session, index, phase
        self.replaying = replaying
        self._lines = cycle_lines(session, index, phase, palette(self), self.exact, replaying)
        # the exact column makes rows wider than 80 columns: the box scrolls sideways
        width = max(line.cell_len for line in self._lines) + 1 if self.exact else None
        if width != self._width:
            self._width = width
            self.styles.width = width if width is not None else "100%"
        self.refresh(layout=len(self._lines) != self._count)
        self._count = len(self._lines)

    def lines(self) -> list[Text]:
        if self._lines is None:
            self._lines = cycle_lines(self.session, self.index, self.phase, palette(self),
                                      self.exact, self.replaying)
        return self._lines

    def render(self) -> Text:
        text = Text("\n").join(self.lines())
        text.no_wrap = True
        text.overflow = "ellipsis"
        return text
