"""The record of one whole cycle: :class:`Trace`, built from the step records of
:mod:`~dhlcs_edu.engine.cycle` by :func:`build_trace`.

Notebooks and the TUI draw a Trace; nothing needs to reach into a running
classifier system to show what a cycle did.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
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


@dataclass
class Trace:
    """Everything one cycle did; plain data for notebooks and the TUI.

    ``cycle`` counts cycles from 1 (this was the cycle-th). ``matched`` and
    ``admitted`` are rule indices; ``bids`` are the bids of the admitted rules in
    the same order (``all_bids`` and ``all_effective_bids`` hold every rule's);
    ``threshold`` is the approach's threshold on σ; ``taxes`` (and ``tax_rates``)
    have one entry per rule. ``winner_rule`` and ``winner_strength`` are taken at
    the end of the cycle but before a GA event, which may replace the winner (then
    ``ga`` says so). ``cover`` says what covering did (None: it was not needed or
    is off). The record keeps the cycle's masks and derives the index lists on
    first use, so recording every cycle stays cheap.
    """

    cycle: int
    message: int
    condition_lengths: tuple[int, ...]
    matched_mask: np.ndarray
    admitted_mask: np.ndarray
    all_bids: np.ndarray
    winner: int
    winner_rule: str | None
    winner_strength: float | None
    action: str | None
    taxes: np.ndarray
    payments: tuple[Payment, ...]
    reward: float
    correct: bool | None
    ga: tuple[Birth, ...] = field(default=())
    cover: Cover | None = None
    threshold: float = float("inf")
    all_effective_bids: np.ndarray | None = None
    tax_rates: np.ndarray | None = None

    @cached_property
    def messages(self) -> tuple[str, ...]:
        """The message list, one bit string per condition."""
        return decode_message(self.message, self.condition_lengths)

    @cached_property
    def matched(self) -> np.ndarray:
        return np.flatnonzero(self.matched_mask)

    @cached_property
    def admitted(self) -> np.ndarray:
        return np.flatnonzero(self.admitted_mask)

    @cached_property
    def bids(self) -> np.ndarray:
        return self.all_bids[self.admitted]

    def to_dict(self) -> dict:
        """A JSON-able dict."""
        return {
            "cycle": self.cycle, "messages": list(self.messages),
            "matched": self.matched.tolist(), "admitted": self.admitted.tolist(),
            "threshold": self.threshold if np.isfinite(self.threshold) else str(self.threshold),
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
    action = effector.action
    return Trace(
        detectors.cycle + 1, detectors.message, lengths, match.matched, admission.admitted,
        auction.bids, auction.winner, winner_rule, reinforcement.strength,
        bits_to_str(action, action_length) if action is not None else None,
        taxation.amounts, payments(clearinghouse, reinforcement), float(reinforcement.change),
        reinforcement.correct, births, cover, admission.threshold, auction.effective_bids,
        taxation.rates)
