"""The record of one whole cycle: :class:`Trace`, built from the step records of
:mod:`~dhlcs_edu.engine.cycle` by :func:`build_trace`.

Notebooks and the TUI draw a Trace; nothing needs to reach into a running
classifier system to show what a cycle did.
"""

from __future__ import annotations

from operator import attrgetter
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine import cycle as steps
from dhlcs_edu.engine.covering import Cover
from dhlcs_edu.engine.ga import Birth
from dhlcs_edu.engine.rules import bits_to_str, decode_message


class Payment(NamedTuple):
    """Strength moved by the clearinghouse or the reinforcement program."""

    payer: int  # -1: the environment
    payee: int  # -1: out of the system
    amount: float
    kind: str  # "bid", "reward" or "punishment"


def _reads(path: str) -> property:
    """A property of :class:`Trace` that reads ``path`` ("step.field") from the cycle's
    step records: the one shape of most of its on-demand facts, said once."""
    return property(attrgetter(path), doc=f"``{path}`` of this cycle's step records.")


class Trace(NamedTuple):
    """Everything one cycle did; plain data for notebooks and the TUI.

    A trace holds the cycle's step records under the steps' names (``trace.auction``
    is the :class:`~dhlcs_edu.engine.cycle.Auction`, ``trace.cover`` the
    :class:`~dhlcs_edu.engine.covering.Cover` or None, ``trace.ga`` the GA's births),
    and reads the usual facts from them on demand, so recording every cycle costs one
    tuple: ``cycle`` counts cycles from 1 (this was the cycle-th); ``matched`` and
    ``admitted`` are rule indices (``matched_mask`` and ``admitted_mask`` the masks);
    ``bids`` are the bids of the admitted rules in the same order (``all_bids`` and
    ``all_effective_bids`` hold every rule's); ``threshold`` is the approach's
    threshold on σ; ``taxes`` (and ``tax_rates``) have one entry per rule.
    ``winner_rule`` and ``winner_strength`` are taken at the end of the cycle but
    before a GA event, which may replace the winner (then ``ga`` says so).
    """

    detectors: steps.Detectors
    condition_lengths: tuple[int, ...]
    action_length: int
    match: steps.Match
    admission: steps.Admission
    cover: Cover | None
    auction: steps.Auction
    taxation: steps.Taxation
    clearinghouse: steps.Clearinghouse
    effector: steps.Effector
    reinforcement: steps.Reinforcement
    ga: tuple[Birth, ...]
    winner_rule: str | None

    # the facts read straight from one step record: (property, "step.field")
    message = _reads("detectors.message")
    matched_mask = _reads("match.matched")
    admitted_mask = _reads("admission.admitted")
    threshold = _reads("admission.threshold")
    all_bids = _reads("auction.bids")
    all_effective_bids = _reads("auction.effective_bids")
    winner = _reads("auction.winner")
    taxes = _reads("taxation.amounts")
    tax_rates = _reads("taxation.rates")
    winner_strength = _reads("reinforcement.strength")
    correct = _reads("reinforcement.correct")

    # the facts computed from them
    @property
    def cycle(self) -> int:
        return self.detectors.cycle + 1

    @property
    def messages(self) -> tuple[str, ...]:
        """The message list, one bit string per condition."""
        return decode_message(self.detectors.message, self.condition_lengths)

    @property
    def matched(self) -> np.ndarray:
        return np.flatnonzero(self.match.matched)

    @property
    def admitted(self) -> np.ndarray:
        return np.flatnonzero(self.admission.admitted)

    @property
    def bids(self) -> np.ndarray:
        return self.auction.bids[self.admitted]

    @property
    def action(self) -> str | None:
        action = self.effector.action
        return bits_to_str(action, self.action_length) if action is not None else None

    @property
    def payments(self) -> tuple[Payment, ...]:
        return payments(self.clearinghouse, self.reinforcement)

    @property
    def reward(self) -> float:
        return float(self.reinforcement.change)

    def to_dict(self) -> dict:
        """A JSON-able dict."""
        threshold = self.threshold
        return {
            "cycle": self.cycle, "messages": list(self.messages),
            "matched": self.matched.tolist(), "admitted": self.admitted.tolist(),
            "threshold": threshold if np.isfinite(threshold) else str(threshold),
            "bids": self.bids.tolist(), "winner": self.winner, "winner_rule": self.winner_rule,
            "winner_strength": self.winner_strength,
            "action": self.action, "taxes": self.taxes.tolist(),
            "payments": [p._asdict() for p in self.payments], "reward": self.reward,
            "correct": self.correct, "ga": [vars(b) for b in self.ga],
            "cover": self.cover._asdict() if self.cover is not None else None,
        }


def payments(clearing: steps.Clearinghouse, reinforcement: steps.Reinforcement
             ) -> tuple[Payment, ...]:
    """The clearinghouse's payment and the reinforcement as :class:`Payment` records."""
    if clearing.payer < 0:
        return ()
    out = [Payment(clearing.payer, clearing.payee, clearing.amount, "bid")]
    if reinforcement.change:
        kind = "reward" if reinforcement.change > 0 else "punishment"
        out.append(Payment(-1, clearing.payer, reinforcement.change, kind))
    return tuple(out)


def build_trace(detectors: steps.Detectors, lengths: tuple[int, ...], action_length: int,
                match: steps.Match, admission: steps.Admission, cover: Cover | None,
                auction: steps.Auction, taxation: steps.Taxation,
                clearinghouse: steps.Clearinghouse, effector: steps.Effector,
                reinforcement: steps.Reinforcement,
                births: tuple[Birth, ...], winner_rule: str | None) -> Trace:
    """The :class:`Trace` of one cycle from its step records."""
    return tuple.__new__(Trace, (detectors, lengths, action_length, match, admission, cover,
                                 auction, taxation, clearinghouse, effector, reinforcement,
                                 births, winner_rule))
