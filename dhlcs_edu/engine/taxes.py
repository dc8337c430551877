"""Taxation (apportionment of credit, section II).

Two schemes, selected by ``tax_scheme``:

``"paper"``
    "a fixed rate Tax_bid is applied to all classifiers in matching pool
    except the winner classifier while Tax_life, is also fixed rate applied
    to all don't match classifiers." A classifier that matched but was not
    admitted by the approach is in neither group and pays nothing.
``"goldberg"``
    Goldberg's SCS: "life tax from everyone & bidtax from actives": Tax_life
    on every classifier plus Tax_bid on every classifier that matched, the
    winner included.

Rates are fractions of the current strength. The functions return the rate
per classifier; :func:`collect` takes the tax and returns the amounts. Under the
paper's scheme the winner, known only after the auction, is then exempted from
Tax_bid (:func:`exempt_winner`, or :func:`exempt_winners` for a batch of runs).
"""

from __future__ import annotations

import numpy as np

SCHEMES = ("paper", "goldberg")


def paper_rates(matched: np.ndarray, admitted: np.ndarray, winner_mask: np.ndarray | None,
                tax_bid: float, tax_life: float) -> np.ndarray:
    """Tax_bid on the pool minus the winner, Tax_life on the non-matching.
    ``winner_mask`` None: before the winner is known (no one exempt yet)."""
    taxed = admitted if winner_mask is None else admitted & ~winner_mask
    return np.where(matched, np.where(taxed, tax_bid, 0.0), tax_life)


def goldberg_rates(matched: np.ndarray, tax_bid: float, tax_life: float) -> np.ndarray:
    """Tax_life on everyone, plus Tax_bid on every matching classifier."""
    return np.where(matched, tax_life + tax_bid, tax_life)


def exempt_winner(rates: np.ndarray, winner: int) -> np.ndarray:
    """The paper's rates with the winner exempt (a copy; -1: no winner, no change)."""
    if winner < 0:
        return rates
    rates = rates.copy()
    rates[winner] = 0.0
    return rates


def exempt_winners(rates: np.ndarray, rows: np.ndarray, winners: np.ndarray) -> np.ndarray:
    """:func:`exempt_winner` for a batch (B, N): run ``rows[j]``'s winner ``winners[j]``."""
    rates = rates.copy()
    rates[rows, winners] = 0.0
    return rates


def collect(strength: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Subtract ``rate · strength`` from each strength in place; return the taxes."""
    taxes = rates * strength
    strength -= taxes
    return taxes
