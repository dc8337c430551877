"""Lesson of notebook 03: Tax_bid and Tax_life, strength over time.

:func:`strength_history` runs the engine's own cycle on a three-rule store in
which each rule plays one role (it always wins, it matches and loses, it never
matches), so each curve shows one tax at work.
"""

from __future__ import annotations

import numpy as np

from dhlcs_edu.engine import taxes
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.teaching.lessons import error_html, table_html
from dhlcs_edu.teaching.plots import lines

ROLES = {"winner": "1:1", "matching loser": "#:0", "never matches": "0:0"}
"""The three rules and what they do when the message is always 1 (the winner is right)."""
START = (50.0, 40.0, 50.0)
"""Initial strengths: the loser starts weaker, so the winner is clear from cycle 1."""
MAX_CYCLES = 5000


def strength_history(scheme: str = "paper", tax_bid: float = 0.01, tax_life: float = 0.001,
                     cycles: int = 500, reward: float = 22.5, c_bid: float = 0.45
                     ) -> dict[str, np.ndarray]:
    """Strength of each role after 0, 1, ..., ``cycles`` cycles of the engine.

    The message is always ``1`` and the move is correct when the action is 1. The
    bucket brigade is off (notebook 04 adds it) and so is the GA.
    """
    if not isinstance(cycles, int) or not 1 <= cycles <= MAX_CYCLES:
        raise ValueError(f"cycles = {cycles!r}: must be an integer in 1..{MAX_CYCLES}")
    params = Params(tax_scheme=scheme, tax_bid=tax_bid, tax_life=tax_life, reward=reward,
                    c_bid=c_bid, bucket_brigade=False, ga_period=0)
    cs = ClassifierSystem(params, rules=list(ROLES.values()), seed=0)
    cs.store.strength[:] = START
    cs.record = False
    history = np.empty((cycles + 1, len(ROLES)))
    history[0] = cs.store.strength
    for t in range(1, cycles + 1):
        cs.step("1", judge=lambda action: action == 1)
        history[t] = cs.store.strength
    return {role: history[:, k].copy() for k, role in enumerate(ROLES)}


def steady_state(scheme: str, tax_bid: float, tax_life: float, reward: float = 22.5,
                 c_bid: float = 0.45) -> float:
    """The strength S* at which a rule that always wins and is always right stays put:
    S = S − taxes − C_bid·S + R, i.e. R / C_bid (paper: the winner pays no tax) or
    R / (C_bid + Tax_bid + Tax_life) (Goldberg: it pays both)."""
    rate = float(taxes.goldberg_rates(np.array([True]), tax_bid, tax_life)[0]) \
        if scheme == "goldberg" else 0.0
    return reward / (c_bid + rate)


def cycles_until_below(curve: np.ndarray, level: float) -> int | None:
    """The first cycle after which ``curve`` is below ``level`` (None: never)."""
    below = np.flatnonzero(np.asarray(curve) < level)
    return int(below[0]) if len(below) else None


def render_taxes(scheme: str, tax_bid: float, tax_life: float, cycles: int,
                 reward: float) -> tuple[str, object] | str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.taxes.tax_explorer`."""
    try:
        history = strength_history(scheme, tax_bid, tax_life, cycles, reward)
    except ValueError as err:
        return error_html(str(err).splitlines()[0])
    star = steady_state(scheme, tax_bid, tax_life, reward)
    rows = []
    for role, curve in history.items():
        half = cycles_until_below(curve, curve[0] / 2)
        rows.append([role, ROLES[role], f"{curve[0]:g}", f"{curve[-1]:.3f}",
                     "not yet" if half is None else str(half)])
    fig = lines({f"{role} ({ROLES[role]})": c for role, c in history.items()},
                title=f"{scheme} scheme: Tax_bid {tax_bid:g}, Tax_life {tax_life:g}",
                hlines={f"steady state of the winner, {star:.2f}": star})
    fig.axes[0].set_ylim(bottom=0)
    return (table_html(["role", "rule", "start", f"after {cycles}", "cycles to halve"], rows)
            + f"<p>message always 1; the winner is always right and gets R = {reward:g}; "
              f"steady state of the winner S* = {star:.3f}</p>", fig)
