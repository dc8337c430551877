"""Exercises of notebooks/02_auction.ipynb: bids, specificity-weighted bids, noise."""

from __future__ import annotations

from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.lessons.auction import rule_bids, two_rule_win_probability


def _tie_strength() -> float:
    """The default's strength at which its bid equals the exception's (σ = 1, S = 50)."""
    exception = rule_bids([1.0], [50.0], 0.45, 0.25, 0.75)[0]
    per_unit = rule_bids([0.0], [1.0], 0.45, 0.25, 0.75)[0]
    return exception / per_unit


EXERCISES = [
    ValueExercise(
        id="02.1", title="the paper's bid", var="bid",
        starter="bid = ...  # the bid of a rule of strength 40, with C_bid = 0.45",
        expected=lambda: float(rule_bids([0.5], [40.0], 0.45)[0]),
        mistakes=[(lambda e: 40.0, "that is the strength; the bid is a fraction of it"),
                  (lambda e: 0.45, "that is C_bid alone; multiply by the strength"),
                  (lambda e: 40 / 0.45, "you divided by C_bid; the bid is a product")],
        hints=["The paper's bid is C_bid · S.", "0.45 × 40."],
        solution_code="bid = 0.45 * 40",
        wrong_answers=["bid = 40", "bid = 40 / 0.45", "bid = [18]"],
        explanation="bid = C_bid · S = 0.45 · 40."),
    ValueExercise(
        id="02.3", title="specificity-weighted bids", var="bids",
        starter="bids = [..., ...]  # [exception's bid, default's bid]",
        expected=lambda: rule_bids([1.0, 0.0], [50.0, 50.0], 0.45, 0.25, 0.75).tolist(),
        hints=["bid = C_bid · (b1 + b2·σ) · S with C_bid = 0.45, b1 = 0.25, b2 = 0.75.",
               "The exception 00;00 has σ = 1, the default ##;## has σ = 0.",
               "Exception: 0.45 · (0.25 + 0.75) · 50; default: 0.45 · 0.25 · 50."],
        solution_code="bids = [0.45 * (0.25 + 0.75 * 1) * 50, 0.45 * (0.25 + 0.75 * 0) * 50]",
        wrong_answers=["bids = [22.5, 22.5]", "bids = [0.45 * 50]",
                       "bids = [0.45 * 0.25 * 50, 0.45 * 50]", "bids = 22.5"],
        explanation="σ = 1 gives the factor b1 + b2 = 1, σ = 0 only b1 = 0.25."),
    ValueExercise(
        id="02.4", title="how strong must the default be to tie?", var="tie_strength",
        starter="tie_strength = ...  # the default's strength that ties the exception",
        expected=_tie_strength,
        mistakes=[(lambda e: 50.0, "at equal strength the exception bids more: the default "
                   "needs more strength"),
                  (lambda e: 50 * 0.75 / 0.25, "the exception's factor is b1 + b2·σ with "
                   "σ = 1, not b2 alone"),
                  (lambda e: 50 * 0.25, "the default must be *stronger* than the exception, "
                   "not weaker"),
                  (lambda e: 50 / 0.75, "the default's factor is b1, not b2")],
        hints=["Set the two bids equal: C_bid·(b1 + b2·1)·50 = C_bid·(b1 + b2·0)·S.",
               "C_bid cancels: S = 50·(b1 + b2)/b1."],
        solution_code="tie_strength = 50 * (0.25 + 0.75) / 0.25",
        wrong_answers=["tie_strength = 50", "tie_strength = 50 * 0.75 / 0.25",
                       "tie_strength = 'four times'"],
        explanation="C_bid cancels; the default needs (b1 + b2)/b1 = 4 times the strength."),
    ChoiceExercise(
        id="02.2", title="predict: plain bids at equal strength", var="prediction",
        starter='prediction = ...  # "exception", "default" or "coin flip"',
        options=("exception", "default", "coin flip"), answer="coin flip",
        feedback={"exception": "with the paper's bid C_bid·S, does σ enter the bid at all?",
                  "default": "with the paper's bid C_bid·S, is either rule's bid larger?"},
        hints=["Write both bids with the paper's formula, C_bid·S.",
               "Equal bids: the engine breaks the tie with a seeded random number."],
        solution_code='prediction = "coin flip"',
        wrong_answers=['prediction = "exception"', 'prediction = "default"',
                       'prediction = "the rule with more #"'],
        explanation="C_bid·S ignores σ: equal strengths give equal bids, a tie, broken at "
                    "random. Half the time the default wins on 00;00 and answers 11."),
    ValueExercise(
        id="02.5", title="a win probability with bid noise", var="p_win",
        starter="p_win = ...  # P(the rule bidding 22.5 beats the one bidding 18), noise 3",
        expected=lambda: two_rule_win_probability(22.5, 18.0, 3.0), digits=2,
        mistakes=[(lambda e: two_rule_win_probability(22.5, 18.0, 3.0 / 2 ** 0.5),
                   "both effective bids are noisy: the spread of their difference is "
                   "larger than one noise's"),
                  (lambda e: 1.0, "that would be without noise; with noise the lower bid "
                   "sometimes wins"),
                  (lambda e: 22.5 / (22.5 + 18), "the auction is not a roulette wheel "
                   "on the bids: the highest effective bid wins")],
        hints=["The higher bid wins when bid_a + noise_a > bid_b + noise_b.",
               "noise_b − noise_a is normal with standard deviation 3·√2.",
               "P = Φ(4.5 / (3·√2)); Φ is the standard normal CDF "
               "(scipy.stats.norm.cdf, or 0.5·(1 + erf(x/√2)))."],
        solution_code=("import math\n"
                       "p_win = 0.5 * (1 + math.erf(4.5 / (3 * math.sqrt(2)) / math.sqrt(2)))"),
        wrong_answers=["p_win = 1.0", "p_win = 22.5 / (22.5 + 18)",
                       "import math\np_win = 0.5 * (1 + math.erf(4.5 / 3 / math.sqrt(2)))"],
        explanation="The difference of two independent N(0, 3) noises is N(0, 3√2), so "
                    "P = Φ(4.5 / 4.243) ≈ 0.86: the stronger bid still loses one time in seven."),
    ExplainExercise(
        id="02.6", title="what C_bid does and does not do", var="c_bid_role",
        starter=explain_starter("c_bid_role"),
        statements=[
            ("A larger C_bid gives the most specific rule a larger advantage in the "
             "auction.", False,
             "C_bid scales every bid alike; the advantage of specificity comes from "
             "b1 + b2·σ, and the ratio of two bids does not depend on C_bid."),
            ("C_bid sets how much strength the winner pays each time it wins.", True,
             "The winner pays its bid, C_bid·(b1 + b2·σ)·S, in the clearinghouse."),
            ("C_bid is the fraction of its strength that every rule in the store pays each "
             "cycle.", False,
             "That is a tax (notebook 03); C_bid enters only the bids, and only the winner "
             "pays its bid."),
            ("C_bid multiplies every bid by the same factor, so with no noise it never "
             "changes which rule bids highest.", True,
             "A common factor cancels in every comparison of two bids."),
        ],
        rubric=["C_bid is a common factor of all bids: it cancels, so with no noise the "
                "order and the winner stay",
                "it sets the price the winner pays (its bid), and so how fast strengths move",
                "with bid noise, it also sets the bids' size relative to the noise"],
        points=[(("every", "all", "same factor", "scale", "multipl", "proportion", "cancel"),
                 "what does C_bid do to all the bids at once, and can that change their "
                 "order?"),
                (("pay", "paid", "cost", "lose", "loses", "strength"),
                 "what happens to the winner's bid after the auction?")],
        hints=["Move the C_bid slider with no noise: does the winner change?",
               "The winner pays its bid in the clearinghouse (notebook 04)."],
        solution_code=explain_source("c_bid_role", ["B", "D"], (
            "C_bid multiplies every bid by the same factor, so it never changes their order "
            "or the winner. It sets how much the winner pays out of its strength, and so "
            "how fast strengths move.")),
        wrong_answers=[
            explain_source("c_bid_role", ["A", "D"], "It makes the specific rules win."),
            explain_source("c_bid_role", ["B", "C"], "Every rule pays C_bid."),
            'c_bid_role = "it is 0.45"'],
        explanation="C_bid scales every bid by the same factor, so without noise it never "
                    "changes which rule wins (it cancels in every comparison). What it "
                    "changes is the price: the winner pays C_bid·(b1 + b2·σ)·S in the "
                    "clearinghouse, so C_bid sets how much strength changes hands each cycle, "
                    "how fast strengths move towards their steady state (notebook 03), and, "
                    "with bid noise, how large the noise is relative to the bids."),
]
