"""Lesson of notebook 02: the auction, bids, bid noise, win probabilities.

The bids and the winner come from :mod:`dhlcs_edu.engine.auction`; the win
probabilities are the engine's own auction repeated over seeded noise draws
(``select_winners`` on a batch), so they show what the engine would do.
"""

from __future__ import annotations

import math

import numpy as np

from dhlcs_edu.engine import auction
from dhlcs_edu.engine.rules import parse_rule
from dhlcs_edu.teaching.lessons import error_html, table_html
from dhlcs_edu.teaching.plots import bars

DRAWS = 4000
"""Noise draws per win-probability estimate: a standard error of at most 0.008."""


def rule_bids(specificity, strength, c_bid: float, b1: float = 1.0, b2: float = 0.0
              ) -> np.ndarray:
    """``C_bid · (b1 + b2·σ) · S`` per rule (the engine's two functions in a row)."""
    coef = auction.bid_coefficient(np.asarray(specificity, dtype=float), c_bid, b1, b2)
    return auction.bids(coef, np.asarray(strength, dtype=float))


def win_probabilities(bids, noise: float, draws: int = DRAWS, seed: int = 0) -> np.ndarray:
    """How often each rule wins the engine's auction when every effective bid gets
    Gaussian noise N(0, noise) (``auction.effective_bids``); ties split by a seeded
    uniform as in the engine. With ``noise = 0`` the highest bid always wins (ties
    are shared)."""
    bids = np.asarray(bids, dtype=float)
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((draws, len(bids))) if noise > 0 else None
    ebid = auction.effective_bids(np.broadcast_to(bids, (draws, len(bids))), z, noise)
    admitted = np.ones((draws, len(bids)), dtype=bool)
    winners = auction.select_winners(np.array(ebid, dtype=float), admitted, rng.random(draws))
    return np.bincount(winners, minlength=len(bids)) / draws


def two_rule_win_probability(bid_a: float, bid_b: float, noise: float) -> float:
    """P(rule a outbids rule b) when both bids get independent N(0, noise) noise:
    Φ((bid_a − bid_b) / (noise·√2)), because the difference of the two noises has
    standard deviation noise·√2. With no noise: 1, 0 or ½ (a tie)."""
    if noise == 0:
        return 1.0 if bid_a > bid_b else 0.0 if bid_a < bid_b else 0.5
    return 0.5 * (1 + math.erf((bid_a - bid_b) / (noise * math.sqrt(2)) / math.sqrt(2)))


def render_auction(rules_text: str, strengths_text: str, c_bid: float, b1: float, b2: float,
                   noise: float) -> tuple[str, object] | str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.auction.auction_explorer`:
    bids, win probabilities, a bar chart."""
    texts = rules_text.split()
    try:
        rules = [parse_rule(t) for t in texts]
    except ValueError as err:
        return error_html(str(err))
    try:
        strength = [float(s) for s in strengths_text.replace(",", " ").split()]
    except ValueError:
        return error_html(f"strengths {strengths_text!r}: give numbers separated by spaces")
    if len(strength) != len(rules):
        return error_html(f"{len(rules)} rules but {len(strength)} strengths: give one "
                          "strength per rule")
    if not rules:
        return error_html("give at least one rule")
    if any(s < 0 for s in strength):
        return error_html("a strength must be >= 0")
    warning = ""
    if c_bid * (b1 + b2) > 1:
        warning = error_html(f"C_bid·(b1 + b2) = {c_bid * (b1 + b2):.3g} > 1: a bid could "
                             "exceed the strength; the engine refuses such parameters")
    sigma = [r.specificity for r in rules]
    b = rule_bids(sigma, strength, c_bid, b1, b2)
    p = win_probabilities(b, noise)
    rows = [[str(r), f"{s:g}", f"{g:.2f}", f"{x:.3f}", f"{q:.3f}"]
            for r, s, g, x, q in zip(rules, strength, sigma, b, p, strict=True)]
    best = int(np.argmax(p))
    fig = bars([str(r) for r in rules], p.tolist(), title="who wins the auction",
               ylabel="win probability", highlight=best, ylim=(0, 1.1))
    formula = (f"bid = C_bid·(b1 + b2·σ)·S = {c_bid:g}·({b1:g} + {b2:g}·σ)·S; "
               f"noise on the effective bid: N(0, {noise:g})")
    return (warning + f"<p>{formula}</p>"
            + table_html(["rule", "strength S", "σ", "bid", "P(win)"], rows, highlight=best)
            + f"<p>P(win) from {DRAWS} seeded noise draws through the engine's auction.</p>",
            fig)
