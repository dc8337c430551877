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
                tax_bid: float, tax_life: float, out: np.ndarray | None = None,
                work: np.ndarray | None = None) -> np.ndarray:
    """Tax_bid on the pool minus the winner, Tax_life on the non-matching.
    ``winner_mask`` None: before the winner is known (no one exempt yet). ``out`` and
    ``work``: float arrays of the same shape for the rates and as scratch (a batch's
    buffers), or None.

    The rate is Tax_bid·[taxed] + Tax_life·[not matched], with taxed = pool, matched and
    not the winner: the two groups are disjoint and each rate lies in [0, 1], so every
    entry is exactly Tax_bid, Tax_life or 0."""
    taxed = np.logical_and(admitted, matched)
    if winner_mask is not None:
        taxed &= ~winner_mask
    rates = np.multiply(taxed, tax_bid, out)
    rates += np.multiply(np.logical_not(matched, taxed), tax_life, work)
    return rates


def goldberg_rates(matched: np.ndarray, tax_bid: float, tax_life: float,
                   out: np.ndarray | None = None) -> np.ndarray:
    """Tax_life on everyone, plus Tax_bid on every matching classifier: Tax_bid·[matched]
    + Tax_life, exactly Tax_life + Tax_bid or Tax_life (into ``out`` if given)."""
    rates = np.multiply(matched, tax_bid, out)
    rates += tax_life
    return rates


def exempt_winner(rates: np.ndarray, winner: int) -> np.ndarray:
    """The paper's rates with the winner exempt (a copy; -1: no winner, no change)."""
    if winner < 0:
        return rates
    rates = rates.copy()
    rates[winner] = 0.0
    return rates


def exempt_winners(rates: np.ndarray, rows: np.ndarray, winners: np.ndarray,
                   out: np.ndarray | None = None) -> np.ndarray:
    """:func:`exempt_winner` for a batch (B, N): run ``rows[j]``'s winner ``winners[j]``.
    A copy, or into ``out`` (which may be ``rates`` itself: exempt in place)."""
    if out is None:
        out = rates.copy()
    elif out is not rates:
        np.copyto(out, rates)
    out[rows, winners] = 0.0
    return out


def collect(strength: np.ndarray, rates: np.ndarray, out: np.ndarray | None = None
            ) -> np.ndarray:
    """Subtract ``rate · strength`` from each strength in place; return the taxes (into
    ``out`` if given)."""
    taxes = rates * strength if out is None else np.multiply(rates, strength, out)
    strength -= taxes
    return taxes
