"""The clearinghouse and the reinforcement step (section II).

"The rewards and penalties is used to decrease the strength of current winner
by amount of its bid value and to increase its strength by reward value."
With the bucket brigade on, the winner's payment goes to the previous
cycle's winner (Holland; Goldberg's SCS ``clearinghouse``).

Each step has two forms over the same arithmetic: one run (``strength`` of shape
(N,), one winner) and a batch of runs (shape (B, N); ``rows`` are the runs that have
a winner and ``winners`` their winners, as :class:`~dhlcs_edu.engine.cycle.Winners`
holds them).
"""

from __future__ import annotations

import numpy as np


def clear(strength: np.ndarray, winner: int, payment: float, previous_winner: int,
          bucket_brigade: bool) -> int:
    """The winner pays ``payment`` (its bid); returns who received it (-1: nobody).

    With the bucket brigade on and a previous winner, the payment goes to it;
    otherwise it leaves the system.
    """
    payment = float(payment)  # as numpy subtracts it from a float64 entry
    strength[winner] = strength.item(winner) - payment  # one item read, one store
    if bucket_brigade and previous_winner >= 0:
        strength[previous_winner] = strength.item(previous_winner) + payment
        return previous_winner
    return -1


def _entries(strength: np.ndarray) -> np.ndarray:
    """A (B, N) strength array as a flat view of its B·N entries (one index per entry is
    faster than two); an array that has no such view is refused, never copied."""
    flat = strength.view()
    flat.shape = (-1,)  # AttributeError rather than a silent copy
    return flat


def clear_batch(strength: np.ndarray, rows: np.ndarray, winners: np.ndarray,
                payments: np.ndarray, previous_winner: np.ndarray,
                bucket_brigade: bool) -> np.ndarray:
    """:func:`clear` for the runs ``rows`` of a batch at once: run ``rows[j]``'s winner
    ``winners[j]`` pays ``payments[j]``; ``previous_winner`` holds every run's previous
    winner (B,). Returns who received each payment (-1: nobody)."""
    flat, n = _entries(strength), strength.shape[1]
    paid = rows * n + winners
    flat[paid] -= payments
    if not bucket_brigade:
        return np.full(len(rows), -1)
    payees = previous_winner[rows]
    has = payees >= 0
    flat[rows[has] * n + payees[has]] += payments[has]
    return payees


def reinforce(strength: np.ndarray, winner: int, correct: bool, reward: float,
              punishment: float) -> float:
    """The environment's reward goes to the current winner (step 8).

    A wrong move costs ``punishment`` (0 by default: reward only). Strength
    is a non-negative quantity, so a punishment larger than the winner's
    strength takes it to 0, not below. Returns the change applied.
    """
    if correct:
        strength[winner] = strength.item(winner) + float(reward)  # float: as numpy adds it
        return reward
    if punishment == 0:
        return 0.0
    before = strength.item(winner)
    change = -min(punishment, before)
    strength[winner] = before + change
    return change


def reinforce_batch(strength: np.ndarray, rows: np.ndarray, winners: np.ndarray,
                    correct: np.ndarray, reward, punishment: float) -> np.ndarray:
    """:func:`reinforce` for the runs ``rows`` of a batch at once: ``correct`` (B,) is
    every run's verdict, ``reward`` one value or one per winning run. Returns the
    changes applied, one per winning run."""
    flat, paid = _entries(strength), rows * strength.shape[1] + winners
    right = correct[rows]
    change = np.where(right, reward, 0.0)
    if punishment:
        wrong = ~right
        change[wrong] = -np.minimum(punishment, flat[paid[wrong]])
    flat[paid] += change
    return change
