"""The auction (apportionment of credit, section II).

"All classifiers in matching pool are competed with each other. The bid of
this classifier is calculated and the classifier with the highest bid is
selected as the winning classifier."

Paper's bid: ``bid = C_bid · strength``. Optional, after Goldberg's SCS:
a specificity-weighted bid ``C_bid · (b1 + b2·σ) · strength`` and Gaussian
noise on the *effective* bid used to pick the winner (the winner still pays
its noiseless bid). All functions work on the last axis, so the same code
serves one run (shape (N,)) and a batch of runs (shape (B, N)).
"""

from __future__ import annotations

import numpy as np


def bid_coefficient(specificity: np.ndarray, c_bid: float, b1: float, b2: float) -> np.ndarray:
    """``C_bid · (b1 + b2·σ)`` per classifier; it only changes when σ does."""
    return c_bid * (b1 + b2 * specificity)


def bids(coefficient: np.ndarray, strength: np.ndarray) -> np.ndarray:
    """``bid = C_bid · (b1 + b2·σ) · strength`` (the paper's: b1 = 1, b2 = 0)."""
    return coefficient * strength


def effective_bids(bid: np.ndarray, noise: np.ndarray | None, sigma: float | None
                   ) -> np.ndarray:
    """``ebid = bid + N(0, σ_noise)``; ``noise`` holds standard normal draws, or (``sigma``
    None) the noise term σ_noise·z itself, already scaled (a single run scales a block of
    draws at once: :meth:`~dhlcs_edu.engine.randomness.BlockStream.next_scaled`)."""
    if noise is None or sigma == 0:
        return bid
    if sigma is None:
        return noise + bid  # = bid + σ_noise·z (addition commutes exactly)
    ebid = sigma * noise
    ebid += bid  # = bid + sigma·noise (one array fewer; addition commutes exactly)
    return ebid


def select_winner(ebid: np.ndarray, admitted: np.ndarray, u: float,
                  pool: np.ndarray | None = None) -> int:
    """Index of the highest effective bid in the pool, or -1 for an empty pool.

    Ties are broken by the seeded uniform ``u`` in [0, 1): of the k tied
    classifiers (in store order) the ``floor(u·k)``-th wins. ``pool`` may give
    the indices of ``admitted`` when they are already known.
    """
    if pool is None:
        pool = admitted.nonzero()[0]
    if len(pool) == 0:
        return -1
    pool_bids = ebid[pool]
    first = pool_bids.argmax()  # the first highest bid, as max() and index() find it
    listed = pool_bids.tolist()  # a pool is small: plain lists beat numpy here
    best = listed[first]
    k = listed.count(best)
    if k == 1:
        return pool.item(first)
    tied = [i for i, b in zip(pool.tolist(), listed, strict=True) if b == best]
    return tied[int(u * k)]


_ROW_STARTS: dict[tuple[int, int], np.ndarray] = {}
"""``arange(0, B·N, N)`` by shape (B, N): where each row of a flat (B, N) array starts."""


def _row_starts(b: int, n: int) -> np.ndarray:
    starts = _ROW_STARTS.get((b, n))
    if starts is None:
        starts = _ROW_STARTS[(b, n)] = np.arange(0, b * n, n)
    return starts


def select_winners(ebid: np.ndarray, admitted: np.ndarray, u: np.ndarray) -> np.ndarray:
    """:func:`select_winner` for a batch (B, N); -1 where a pool is empty. Of k tied
    highest bids (in store order) the ``floor(u·k)``-th wins, as in a single run."""
    b, n = ebid.shape
    admitted = np.asarray(admitted, dtype=bool)
    masked = np.where(admitted, ebid, -np.inf)  # a fresh (B, N) array: -inf outside the pool
    winner = masked.argmax(axis=1)  # the first highest bid
    starts = _row_starts(b, n)
    flat, at = masked.reshape(-1), winner + starts
    best = flat.take(at)
    flat[at] = -np.inf  # without the first highest bid, is another one as high? (a tie)
    tie = flat.take(masked.argmax(axis=1) + starts) == best  # an empty pool's row too
    empty = best == -np.inf
    if empty.any():
        winner[empty] = -1
        tie &= ~empty
    if tie.any():  # the floor(u·k)-th of a pool's k tied rules wins: the first
        ties = tie.nonzero()[0]  # whose running count exceeds floor(u·k)
        tied = admitted[ties] & (ebid[ties] == best[ties, None])
        k = tied.sum(axis=1)
        nth = (u[ties] * k).astype(np.int64)
        winner[ties] = (tied.cumsum(axis=1) > nth[:, None]).argmax(axis=1)
    return winner
