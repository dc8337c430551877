"""Lesson of notebook 04: one execution cycle, step by step.

:func:`cycle_records` calls the engine's steps one by one
(:class:`~dhlcs_edu.engine.classifier_system.ClassifierSystem`'s
``detectors`` ... ``advance``, each returning a frozen record of
:mod:`dhlcs_edu.engine.cycle`) and keeps each record with the strengths right
after it, so a view can show the cycle phase by phase as a pure lookup.
"""

from __future__ import annotations

import html
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.cycle import STEPS as ENGINE_STEPS
from dhlcs_edu.engine.params import Params
from dhlcs_edu.teaching.lessons import error_html, table_html

STEPS = tuple(step for step in ENGINE_STEPS if step != "cover")
"""The engine's steps in the paper's order (covering, step 3b, is off here)."""
EXPLAIN = {
    "detectors": "the detector message goes on the message list",
    "match": "every condition is compared with the message",
    "admission": "the approach decides which matching rules enter the matching pool",
    "auction": "every pool member bids C_bid·(b1 + b2·σ)·S; the highest bid wins",
    "taxation": "Tax_bid and Tax_life are taken from the strengths",
    "clearinghouse": "the winner pays its bid (to the previous winner under the "
                     "bucket brigade, else out of the system)",
    "effector": "the winner's action goes to the effectors",
    "reinforcement": "the environment rewards a correct move (or punishes a wrong one)",
    "advance": "the cycle is counted; the winner becomes the next cycle's previous winner; "
               "the GA runs when due",
}
WORKED_RULES = ("1#:1", "##:0", "0#:1")
WORKED_STRENGTHS = (50.0, 40.0, 50.0)
"""The worked cycle of course_notes/01_classifier_system.md, section 1.3."""


class Phase(NamedTuple):
    """One step of the cycle: its name, the engine's record, the strengths after it."""

    step: str
    record: tuple
    strength: np.ndarray


def cycle_records(rules=WORKED_RULES, strengths=WORKED_STRENGTHS, message: str = "10",
                  correct_action: int | None = 1, params: Params | None = None,
                  previous_winner: int | None = None) -> list[Phase]:
    """Run one cycle of a fresh system step by step; a move is correct when the action
    equals ``correct_action``. ``previous_winner`` (a rule index) runs one cycle first in
    which that rule wins, so that the bucket brigade has someone to pay."""
    params = params or Params(ga_period=0, tax_bid=0.1, tax_life=0.01)
    cs = ClassifierSystem(params, rules=list(rules), seed=0)
    if len(strengths) != cs.store.n:
        raise ValueError(f"strengths: {len(strengths)} values for {cs.store.n} rules")
    if previous_winner is not None:
        cs.store.strength[:] = 0.0
        cs.store.strength[previous_winner] = 1.0
        cs.step(cs.store.rule(previous_winner).condition.replace("#", "0"))
    cs.store.strength[:] = strengths
    phases = []
    for step in STEPS:
        if step == "detectors":
            record = cs.detectors(message)
        elif step == "reinforcement":
            action = cs.last.effector.action
            record = cs.reinforcement(action is not None and action == correct_action)
        else:
            record = getattr(cs, step)()
        phases.append(Phase(step, record, cs.store.strength.copy()))
    return phases


def _short(value, name: str = "", bits: int = 0) -> str:
    if name == "message" and bits and isinstance(value, int):
        return f"{value:0{bits}b} (the integer {value})"
    if isinstance(value, np.ndarray):
        if value.dtype == bool:
            return "[" + " ".join("T" if v else "." for v in value) + "]"
        return "[" + " ".join(f"{v:g}" for v in np.round(value, 4)) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    return repr(value)


def record_html(record: tuple, message_bits: int = 0, pool: np.ndarray | None = None) -> str:
    """A step record as a small field/value table (``message`` fields as bit strings
    of ``message_bits`` bits). ``pool``: the matching pool's mask; the auction's bids of
    rules outside it are shown as "·" (the engine computes every rule's bid, but only the
    pool bids)."""
    rows = []
    for name in record._fields:
        value = getattr(record, name)
        if pool is not None and name in ("bids", "effective_bids"):
            shown = "[" + " ".join(f"{v:g}" if inside else "·" for v, inside in
                                   zip(np.round(value, 4), pool, strict=True)) + "]"
            rows.append([name, shown + " (· = not in the matching pool: no bid)"])
        else:
            rows.append([name, _short(value, name, message_bits)])
    return f"<p><code>{type(record).__name__}</code></p>" + table_html(["field", "value"], rows)


def _pool(phases: list[Phase]) -> np.ndarray | None:
    """The matching pool's mask of the cycle (from its ``admit`` phase)."""
    for p in phases:
        if p.step == "admission":
            return np.asarray(p.record.admitted, dtype=bool)
    return None


def stepper_phases(rules, strengths, message: str, correct_action: int | None,
                   scheme: str, bucket_brigade: bool) -> list[Phase]:
    """The cycle the stepper shows: :func:`cycle_records` with Tax_bid 0.1 and Tax_life
    0.01 (large, so that each tax is visible in one cycle) under ``scheme``; with the
    bucket brigade, rule 1 is the previous winner (someone to pay)."""
    params = Params(ga_period=0, tax_bid=0.1, tax_life=0.01, tax_scheme=scheme,
                    bucket_brigade=bucket_brigade)
    return cycle_records(rules, strengths, message, correct_action, params,
                         previous_winner=1 if bucket_brigade else None)


def render_phase(phases: list[Phase], phase: int, rules) -> str:
    """The view of the cycle stepper (:func:`~dhlcs_edu.teaching.widgets.cycle.cycle_stepper`)
    at ``phase`` (0-based)."""
    if not 0 <= phase < len(phases):
        return error_html(f"phase = {phase}: must lie in 0..{len(phases) - 1}")
    current = phases[phase]
    before = phases[phase - 1].strength if phase else None
    rows = []
    for i, rule in enumerate(rules):
        change = "" if before is None else f"{current.strength[i] - before[i]:+g}"
        rows.append([i, rule, f"{current.strength[i]:g}", change if change != "+0" else ""])
    return (f"<h4>step {phase + 1} of {len(phases)}: {current.step}()</h4>"
            f"<p>{html.escape(EXPLAIN[current.step])}</p>"
            + record_html(current.record, len(rules[0].split(":")[0].replace(";", "")),
                          _pool(phases) if current.step == "auction" else None)
            + "<p>strengths after this step:</p>"
            + table_html(["rule", "text", "strength", "change"], rows))
