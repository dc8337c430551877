"""The clearinghouse and the reinforcement step (section II).

"The rewards and penalties is used to decrease the strength of current winner
by amount of its bid value and to increase its strength by reward value."
With the bucket brigade on, the winner's payment goes to the previous
cycle's winner (Holland; Goldberg's SCS ``clearinghouse``).
"""

from __future__ import annotations

import numpy as np


def clear(strength: np.ndarray, winner: int, payment: float, previous_winner: int,
          bucket_brigade: bool) -> int:
    """The winner pays ``payment`` (its bid); returns who received it (-1: nobody).

    With the bucket brigade on and a previous winner, the payment goes to it;
    otherwise it leaves the system.
    """
    strength[winner] -= payment
    if bucket_brigade and previous_winner >= 0:
        strength[previous_winner] += payment
        return previous_winner
    return -1


def reinforce(strength: np.ndarray, winner: int, correct: bool, reward: float,
              punishment: float) -> float:
    """The environment's reward goes to the current winner (step 9).

    A wrong move costs ``punishment`` (0 by default: reward only). Strength
    is a non-negative quantity, so a punishment larger than the winner's
    strength takes it to 0, not below. Returns the change applied.
    """
    if correct:
        strength[winner] += reward
        return reward
    if punishment == 0:
        return 0.0
    change = -min(punishment, float(strength[winner]))
    strength[winner] += change
    return change
