"""One LCS's last cycle as rows a student can read: credit assignment on screen.

:func:`cycle_report` reads the cycle's :class:`~dhlcs_edu.engine.classifier_system.Trace`
(matched, admitted, bids, taxes, payments, reward, GA births) plus what the
session kept from before the cycle (strengths, σ, texts, effective bids), and
returns a frozen :class:`CycleReport`. Nothing is recomputed from the engine's
formulas except the approach's threshold (step 2, from the σ before the
cycle; the steppable engine's ``Admission`` record is read instead when there is one)
and each rule's strength after the cycle for a rule the GA then
replaced (before − tax − paid + received + reward, the order the engine applies
them). Plain Python: no Textual here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine.approaches import APPROACHES

from .session import Session

PHASES = ("message", "match", "admit", "auction", "taxes", "clearinghouse", "reinforce", "GA")
"""The phases the cycle view steps through, in the engine's order (steps 1-10)."""
PHASE_STEPS = ("1", "3", "2+4", "5", "6", "7", "9", "10")
"""The step numbers of classifier_system.py each phase shows."""


@dataclass(frozen=True)
class Row:
    """One rule that took part: it matched, or it received the bucket-brigade payment."""

    index: int
    rule: str
    sigma: float
    matched: bool
    admitted: bool
    bid: float | None
    effective_bid: float | None
    tax: float
    paid: float
    received: float
    reward: float
    before: float
    after: float
    winner: bool
    replaced: bool
    """The GA replaced this rule at the end of the cycle (``after`` is the value before)."""
    covered: bool = False
    """Covering wrote this rule in this cycle (``before`` is its starting strength)."""


@dataclass(frozen=True)
class CycleReport:
    """Everything the cycle view shows for one LCS and one cycle."""

    name: str
    cycle: int
    messages: tuple[str, ...]
    approach: str
    threshold: float
    inclusive: bool
    n_rules: int
    rows: tuple[Row, ...]
    winner: int
    payee: int
    payment: float
    reward: float
    correct: bool | None
    action: str | None
    life_taxed: int
    life_tax_total: float
    births: tuple
    tax_scheme: str
    cover: object = None
    """The trace's covering record (None: covering off or not needed)."""


def cycle_report(session: Session, name: str) -> CycleReport | None:
    """The report of LCS ``name``'s last recorded cycle (None before the first step)."""
    record = session.record
    before = session.before.get(name)
    if record is None or before is None:
        return None
    cs = session.controller.systems[name]
    trace = record.traces[name]
    params = cs.params
    approach = APPROACHES[params.approach]
    admission = getattr(cs, "admission", None)  # the steppable engine's own record
    threshold = (float(admission.threshold) if admission is not None else
                 float(approach.threshold(before.specificity, before.has_hash, params.x)))
    replaced = {b.replaced for b in trace.ga}
    bids = trace.all_bids
    ebids = session.effective_bids.get(name, bids)
    payee, payment = -1, 0.0
    for p in trace.payments:
        if p.kind == "bid":
            payee, payment = p.payee, p.amount
    winner = trace.winner
    cover = getattr(trace, "cover", None)
    if cover is not None and cover.replaced < 0:
        cover = None
    indices = list(trace.matched)
    if payee >= 0 and payee not in trace.matched_mask.nonzero()[0]:
        indices.append(payee)
    rows = []
    for i in indices:
        i = int(i)
        matched, admitted = bool(trace.matched_mask[i]), bool(trace.admitted_mask[i])
        paid = payment if i == winner else 0.0
        received = payment if i == payee else 0.0
        reward = trace.reward if i == winner else 0.0
        tax = float(trace.taxes[i])
        gone = i in replaced
        text = before.texts[i] if before.texts is not None else cs.rule_text(i)
        start = float(before.strength[i])
        covered = cover is not None and cover.replaced == i
        if covered:  # the rule that matched is the new one
            text, start = cover.rule, float(cover.strength)
        after_cycle = start - tax - paid + received + reward
        rows.append(Row(
            index=i, rule=text, sigma=float(before.specificity[i]), matched=matched,
            admitted=admitted, bid=float(bids[i]) if admitted else None,
            effective_bid=float(ebids[i]) if admitted else None, tax=tax, paid=paid,
            received=received, reward=reward, before=start,
            after=after_cycle if gone else float(cs.store.strength[i]),
            winner=i == winner, replaced=gone, covered=covered))
    rows.sort(key=lambda r: (not r.winner, not r.admitted, not r.matched,
                             -(r.effective_bid or 0.0), -r.sigma, r.index))
    unmatched = ~trace.matched_mask
    life = trace.taxes[unmatched]
    return CycleReport(
        name=name, cycle=trace.cycle, messages=trace.messages, approach=params.approach,
        threshold=threshold, inclusive=approach.inclusive, n_rules=cs.store.n,
        rows=tuple(rows), winner=winner, payee=payee, payment=payment,
        reward=float(trace.reward), correct=trace.correct, action=trace.action,
        life_taxed=int(np.count_nonzero(life)), life_tax_total=float(life.sum()),
        births=trace.ga, tax_scheme=params.tax_scheme, cover=cover)
