"""Exercises of notebooks/06_default_hierarchies.ipynb: Fig. 2's two sets, a default
hierarchy for the 6-multiplexer, its steady strengths, plain against weighted bids."""

from __future__ import annotations

from dhlcs_edu.environments.multiplexer import correct_output
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    RuleExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.lessons.matching import FIG2_HOMOMORPHIC, coverage
from dhlcs_edu.teaching.lessons.taxes import steady_state
from dhlcs_edu.teaching.sweeps import shipped_experiment


def _unanswered() -> int:
    return sum(cell == "-" for row in coverage(FIG2_HOMOMORPHIC) for cell in row)


def exception_steady_state() -> float:
    """S* of an exception with σ = 0.5 that wins every time it matches, under the
    weighted-bid config (Goldberg's taxes): R / (C_bid·(b1 + b2·σ) + Tax_bid + Tax_life)."""
    p = shipped_experiment("goldberg_default_hierarchy").params
    return steady_state("goldberg", p.tax_bid, p.tax_life, p.reward,
                        c_bid=p.c_bid * (p.bid_b1 + p.bid_b2 * 0.5))


EXERCISES = [
    ValueExercise(
        id="06.1", title="what the homomorphic set leaves out", var="n_unanswered",
        starter="n_unanswered = ...  # pairs of 2-bit messages the four-rule set does not answer",
        expected=_unanswered, integer=True,
        mistakes=[(lambda e: 4, "that is how many pairs the set *does* answer"),
                  (lambda e: 16, "that is every pair; the four rules answer some"),
                  (lambda e: 15, "that is how many pairs the default ##;##:11 answers "
                   "correctly in the hierarchical set")],
        hints=["Each of the four rules is fully specific: it matches exactly one pair.",
               "There are 4 × 4 = 16 pairs of 2-bit messages."],
        solution_code="n_unanswered = 16 - 4",
        wrong_answers=["n_unanswered = 4", "n_unanswered = 16", "n_unanswered = '12'"],
        explanation="Each homomorphic rule covers one pair (the diagonal 00;00, 01;01, 10;10, "
                    "11;11); the other 12 pairs match no rule."),
    RuleExercise(
        id="06.2", title="a default hierarchy for the 6-multiplexer", var="hierarchy",
        starter="hierarchy = [...]  # at most 5 rules like '###000:0'",
        target=lambda bits: str(int(correct_output(int(bits, 2), 2))),
        condition_lengths=(6,), max_rules=5, params={"bid_b1": 0.25, "bid_b2": 0.75},
        hints=["Eight rules answer the multiplexer perfectly, two per address (s4s5): one "
               "for output 0, one for output 1. You may use only five.",
               "Let one fully general rule answer the same output everywhere, and four "
               "exceptions, one per address, answer the other output where it is right.",
               "The address 00 reads s3: '###000:0' answers 0 when s3 = 0. Write the "
               "exceptions for the addresses 01, 10 and 11 and add '######:1'."],
        solution_code="hierarchy = ['###000:0', '##0#01:0', '#0##10:0', '0###11:0', '######:1']",
        wrong_answers=["hierarchy = ['######:1']",
                       "hierarchy = ['###000:0', '##0#01:0', '#0##10:0', '0###11:0', "
                       "'######:0']",
                       "hierarchy = ['###000:0', '###100:1', '##0#01:0', '##1#01:1', "
                       "'#0##10:0', '#1##10:1']",
                       "hierarchy = ['###000:0', '##0#10:0', '#0##01:0', '0###11:0', "
                       "'######:1']"],
        explanation="Goldberg's lessthan.dta: four exceptions (σ = 0.5), one per address, "
                    "answer 0 where the addressed bit is 0; the default ######:1 (σ = 0) "
                    "answers the rest. Weighted bids let each exception outbid the default "
                    "on its own 8 signals."),
    ValueExercise(
        id="06.3", title="an exception's steady strength", var="s_star",
        starter="s_star = ...  # the strength where an exception's inflow equals its outflow",
        expected=exception_steady_state,
        mistakes=[(lambda e: 1 / 0.0625, "the exception also pays Tax_bid on every match "
                   "(Goldberg's taxes hit the winner too)"),
                  (lambda e: 1 / (0.1 + 0.01), "the bid is C_bid·(b1 + b2·σ)·S, not C_bid·S"),
                  (lambda e: 1 / (0.1 * 0.75 * 0.5 + 0.01), "the bid factor is b1 + b2·σ: "
                   "you left out b1")],
        hints=["Each time it matches, the exception wins: it pays Tax_bid·S and its bid "
               "C_bid·(b1 + b2·σ)·S, and receives the reward R = 1.",
               "C_bid = 0.1, b1 = 0.25, b2 = 0.75, σ = 3/6, Tax_bid = 0.01, Tax_life = 0.",
               "Solve (0.1·(0.25 + 0.75·0.5) + 0.01)·S = 1."],
        solution_code="s_star = 1 / (0.1 * (0.25 + 0.75 * 0.5) + 0.01)",
        wrong_answers=["s_star = 1 / 0.0625", "s_star = 1 / (0.1 + 0.01)", "s_star = 10"],
        explanation="Outflow per match (0.0625 + 0.01)·S = inflow 1 gives S* = 1/0.0725 ≈ "
                    "13.79; the weighted run prints three exceptions at 13.7931."),
    ChoiceExercise(
        id="06.4", title="predict: the hierarchy with plain bids", var="prediction",
        starter='prediction = ...  # "as good", "worse but far above chance" or "chance"',
        options=("as good", "worse but far above chance", "chance"),
        answer="worse but far above chance",
        feedback={"as good": "with C_bid·S, does an exception bid more than the default at "
                  "similar strength? What decides who wins on an exception's signals?",
                  "chance": "the exceptions are still in the store and still bid: how "
                  "often does the default have to beat them for the system to be at 0.5?"},
        hints=["With plain bids the winner is the stronger rule (plus noise), whatever σ.",
               "On an exception's 8 signals the default is always wrong. The four "
               "exceptions cover half of the 64 signals: how often would the default have "
               "to win there for eq. (1) to fall to 0.5?"],
        solution_code='prediction = "worse but far above chance"',
        wrong_answers=['prediction = "as good"', 'prediction = "chance"'],
        explanation="The exceptions still win most of their signals, because they end a "
                    "little stronger than the default; but the noise lets the default win "
                    "some of them, so eq. (1) stays near 0.94, not 0.998."),
    ExplainExercise(
        id="06.5", title="why plain bids waste a default hierarchy", var="answer",
        starter=explain_starter("answer"),
        statements=[
            ("Plain bids make every rule bid the same amount.", False,
             "The bid is still C_bid·S, so a stronger rule bids more."),
            ("With plain bids the exceptions are too specific to match the messages they "
             "should answer.", False,
             "They match their signals exactly as before; they lose the auction there "
             "because the bid no longer rewards specificity."),
            ("With plain bids C_bid·S the bid ignores σ, so only strength (plus the bid "
             "noise) decides the auction.", True,
             "The factor b1 + b2·σ is what plain bids drop."),
            ("The default wins those signals because it is right more often there.", False,
             "On an exception's signals the default is always wrong; it wins because its "
             "bid is about as large."),
            ("The exceptions end only a little stronger than the default, so the bid noise "
             "lets the default win on the exceptions' signals part of the time.", True,
             "Compare the strengths at the end of a plain-bid run."),
        ],
        rubric=["plain bids ignore σ: only strength (plus noise) decides the auction",
                "the exceptions and the default end with similar strengths, so the noise "
                "lets the default win on the exceptions' signals",
                "there the default is always wrong: it wins most of the wrong moves (the "
                "table above)"],
        points=[(("strength", "strong"), "with plain bids, what alone decides who "
                 "wins the auction?"),
                (("noise", "close", "similar", "equal", "tie"), "how far apart are the "
                 "strengths of the default and of an exception, and what tips the balance?"),
                (("default", "general", "######"), "which rule wins the wrong moves?")],
        hints=["Count the winners of the wrong moves in the table above.",
               "Compare the strengths of the exceptions and the default at the end of a "
               "plain-bid run."],
        solution_code=explain_source("answer", ["C", "E"], (
            "With plain bids the bid is C_bid times strength, so only strength decides. The "
            "exceptions and the default end with similar strengths, and the bid noise then "
            "lets the default ######:1 win on the exceptions' signals, where it is always "
            "wrong.")),
        wrong_answers=[
            explain_source("answer", ["B", "E"], "The exceptions are too specific."),
            explain_source("answer", ["A", "C", "E"], "All bids are equal."),
            'answer = "because the bids are plain"'],
        explanation="Plain bids C_bid·S ignore σ, so on an exception's signals the winner "
                    "is whichever rule is stronger, plus noise. The exceptions end only a "
                    "little stronger than the default (about 9.0 against 8.3), so the noise "
                    "lets the default win part of the time, and on those signals it is "
                    "always wrong: 284 of seed 0's 290 wrong moves were won by ######:1. "
                    "Weighted bids give an exception a 2.5-fold bid advantage at equal "
                    "strength, which the noise cannot undo."),
]
