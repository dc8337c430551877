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
per classifier; :func:`collect` takes the tax and returns the amounts.
"""

from __future__ import annotations

import numpy as np

SCHEMES = ("paper", "goldberg")


def paper_rates(matched: np.ndarray, admitted: np.ndarray, winner_mask: np.ndarray,
                tax_bid: float, tax_life: float) -> np.ndarray:
    """Tax_bid on the pool minus the winner, Tax_life on the non-matching."""
    pool_rate = np.where(admitted & ~winner_mask, tax_bid, 0.0)
    return np.where(matched, pool_rate, tax_life)


def goldberg_rates(matched: np.ndarray, tax_bid: float, tax_life: float) -> np.ndarray:
    """Tax_life on everyone, plus Tax_bid on every matching classifier."""
    return np.where(matched, tax_life + tax_bid, tax_life)


def collect(strength: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Subtract ``rate · strength`` from each strength in place; return the taxes."""
    taxes = rates * strength
    strength -= taxes
    return taxes
