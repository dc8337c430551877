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


def bids(coefficient: np.ndarray, strength: np.ndarray, out: np.ndarray | None = None
         ) -> np.ndarray:
    """``bid = C_bid · (b1 + b2·σ) · strength`` (the paper's: b1 = 1, b2 = 0); into
    ``out`` if given (a batch's buffer)."""
    return coefficient * strength if out is None else np.multiply(coefficient, strength, out)


def effective_bids(bid: np.ndarray, noise: np.ndarray | None, sigma: float | None,
                   out: np.ndarray | None = None) -> np.ndarray:
    """``ebid = bid + N(0, σ_noise)``; ``noise`` holds standard normal draws, or (``sigma``
    None) the noise term σ_noise·z itself, already scaled (a single run scales a block of
    draws at once: :meth:`~dhlcs_edu.engine.randomness.BlockStream.next_scaled`). Into
    ``out`` if given (a batch's buffer); without noise the bids themselves."""
    if noise is None or sigma == 0:
        return bid
    if sigma is None:
        # = bid + σ_noise·z (addition commutes exactly)
        return noise + bid if out is None else np.add(noise, bid, out)
    ebid = np.multiply(sigma, noise, out)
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
        if len(_ROW_STARTS) >= 64:  # a few shapes recur (a batch's levels): keep those
            _ROW_STARTS.clear()
        starts = _ROW_STARTS[(b, n)] = np.arange(0, b * n, n)
    return starts


def _flat(array: np.ndarray) -> np.ndarray:
    """A C-contiguous (B, N) array as a flat view of its entries; refused, never copied."""
    flat = array.view()
    flat.shape = (-1,)  # AttributeError rather than a silent copy
    return flat


def select_winners(ebid: np.ndarray, admitted: np.ndarray, u: np.ndarray,
                   work: np.ndarray | None = None) -> np.ndarray:
    """:func:`select_winner` for a batch (B, N); -1 where a pool is empty. Of k tied
    highest bids (in store order) the ``floor(u·k)``-th wins, as in a single run.
    ``work``: a (B, N) float array to use as scratch (a batch's buffer), or None."""
    if work is not None and not (work.flags.c_contiguous and work.shape == np.shape(ebid)):
        raise ValueError(f"work: a scratch array of shape {work.shape} (C-contiguous: "
                         f"{work.flags.c_contiguous}); allowed: a C-contiguous float array "
                         f"of the bids' shape {np.shape(ebid)}")
    ebid, admitted = np.asarray(ebid, dtype=np.float64), np.asarray(admitted, dtype=bool)
    b, n = ebid.shape
    # The pool's bids, and ±0 (or NaN) outside it: where a pool's highest bid is above 0,
    # it is the highest entry of its row, and every entry as high is in the pool.
    masked = np.multiply(ebid, admitted, work)
    flat, starts = _flat(masked), _row_starts(b, n)
    winner = masked.argmax(axis=1)  # the first highest
    best = flat.take(winner + starts)
    above = best > 0
    unsure = np.count_nonzero(above) < b
    if unsure:  # an empty pool, or none of its bids above 0: -inf outside the pool there
        rows = (~above).nonzero()[0]
        masked[rows] = np.where(admitted[rows], ebid[rows], -np.inf)
        winner[rows] = masked[rows].argmax(axis=1)
        best[rows] = flat.take(winner[rows] + starts[rows])
    at = winner + starts
    flat[at] = -np.inf  # without the first highest, is another entry as high? (a tie)
    tie = flat.take(masked.argmax(axis=1) + starts) == best
    if unsure:
        empty = best == -np.inf  # no pool
        winner[empty] = -1
        tie &= ~empty
    if np.count_nonzero(tie):  # of a pool's k tied highest bids the floor(u·k)-th wins,
        flat[at] = best  # the first whose running count exceeds floor(u·k)
        ties = tie.nonzero()[0]
        tied = masked[ties] == best[ties, None]  # only pool members can equal it
        k = tied.sum(axis=1)
        nth = (u[ties] * k).astype(np.int64)
        winner[ties] = (tied.cumsum(axis=1) > nth[:, None]).argmax(axis=1)
    return winner
