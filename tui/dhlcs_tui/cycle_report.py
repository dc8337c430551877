"""One LCS's last cycle as rows a student can read: credit assignment on screen.

:func:`cycle_report` draws the engine's step records of the cycle, as the
controller's :class:`~dhlcs_edu.environments.robot.records.StepRecord` holds them
in each LCS's :class:`~dhlcs_edu.engine.trace.Trace` under the steps' names
(:mod:`dhlcs_edu.engine.cycle`: Match, Admission with the approach's threshold,
Auction with every bid and effective bid, Taxation per rule, Clearinghouse,
Reinforcement, and the GA's births), plus what the session kept from before the
cycle (strengths, σ, texts), and returns a frozen :class:`CycleReport`. Nothing is
recomputed from the engine's formulas except each rule's strength after the cycle
for a rule the GA then replaced (before − tax − paid + received + reward, the order
the engine applies them). Plain Python: no Textual here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine import cycle
from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.engine.cycle import STEPS

from .session import Session

NUMBERED = tuple(step for step in STEPS if step != "cover")
"""The engine's steps as its docs number them 1-9 (covering is step 3b)."""
PHASES = tuple(step for step in NUMBERED if step != "effector")
"""The phases the cycle view steps through: the engine's steps (:data:`STEPS`) in its
order, less covering (shown within admission when it ran) and the effectors (the
robot's move, shown in the world panel)."""
PHASE_STEPS = tuple(str(NUMBERED.index(step) + 1) for step in PHASES)
"""The engine's step number of each phase; the view numbers its phases 1-8 and names
the engine's step beside."""
PHASE_RECORDS = tuple(getattr(cycle, name.capitalize()).__name__ for name in PHASES)
"""The engine's record of each phase's step (dhlcs_edu.engine.cycle: the step's name)."""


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
    """The covering record (None: covering off or not needed)."""


def rule_sigma(text: str) -> float:
    """σ of a rule written ``c1;c2:action``: non-# positions of the condition / its length."""
    condition = text.split(":")[0].replace(";", "")
    return (len(condition) - condition.count("#")) / len(condition)


def cycle_report(session: Session, name: str) -> CycleReport | None:
    """The report of LCS ``name``'s last recorded cycle (None before the first step)."""
    record = session.record
    before = session.before.get(name)
    if record is None or before is None:
        return None
    cs = session.controller.systems[name]
    trace = record.traces[name]
    params = cs.params
    matched_mask, admitted_mask = trace.match.matched, trace.admission.admitted
    auction, taxes = trace.auction, trace.taxation.amounts
    winner = auction.winner
    payee, payment = paid_to(trace.clearinghouse)
    reward_change = float(trace.reinforcement.change)
    births = tuple(trace.ga)
    replaced = {b.replaced for b in births}
    cover = trace.cover if trace.cover is not None and trace.cover.replaced >= 0 else None
    indices = [int(i) for i in np.flatnonzero(matched_mask)]
    if payee >= 0 and not matched_mask[payee]:
        indices.append(payee)
    rows = []
    for i in indices:
        admitted = bool(admitted_mask[i])
        paid = payment if i == winner else 0.0
        received = payment if i == payee else 0.0
        reward = reward_change if i == winner else 0.0
        tax = float(taxes[i])
        gone = i in replaced
        text = before.texts[i] if before.texts is not None else cs.rule_text(i)
        start = float(before.strength[i])
        covered = cover is not None and cover.replaced == i
        sigma = float(before.specificity[i])
        if covered:  # the rule that matched is the new one: its text, strength and σ
            text, start = cover.rule, float(cover.strength)
            sigma = rule_sigma(text)
        after_cycle = start - tax - paid + received + reward
        rows.append(Row(
            index=i, rule=text, sigma=sigma, matched=bool(matched_mask[i]),
            admitted=admitted, bid=float(auction.bids[i]) if admitted else None,
            effective_bid=float(auction.effective_bids[i]) if admitted else None, tax=tax,
            paid=paid, received=received, reward=reward, before=start,
            after=after_cycle if gone else float(cs.store.strength[i]),
            winner=i == winner, replaced=gone, covered=covered))
    rows.sort(key=lambda r: (not r.winner, not r.admitted, not r.matched,
                             -(r.effective_bid or 0.0), -r.sigma, r.index))
    life = np.asarray(taxes)[~np.asarray(matched_mask)]
    return CycleReport(
        name=name, cycle=trace.cycle, messages=trace.messages, approach=params.approach,
        threshold=float(trace.admission.threshold),
        inclusive=APPROACHES[params.approach].inclusive, n_rules=cs.store.n,
        rows=tuple(rows), winner=winner, payee=payee, payment=payment,
        reward=reward_change, correct=trace.correct, action=trace.action,
        life_taxed=int(np.count_nonzero(life)), life_tax_total=float(life.sum()),
        births=births, tax_scheme=params.tax_scheme, cover=cover)


def paid_to(clearing: cycle.Clearinghouse) -> tuple[int, float]:
    """The bucket brigade's payee and the amount paid (-1, 0.0: nobody was paid)."""
    if clearing.payer < 0:
        return -1, 0.0
    return clearing.payee, float(clearing.amount)
