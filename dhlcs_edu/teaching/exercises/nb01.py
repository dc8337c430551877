"""Exercises of notebooks/01_matching.ipynb: messages, ternary conditions, matching, σ."""

from __future__ import annotations

import random

from dhlcs_edu.engine.rules import parse_rule
from dhlcs_edu.teaching.exercises.core import (
    ExplainExercise,
    FunctionExercise,
    RuleExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.lessons.matching import condition_matches


def _n_matching(condition: str) -> int:
    n = len(condition)
    return sum(condition_matches(condition, format(m, f"0{n}b")) for m in range(2 ** n))


def _matching_cases() -> list[tuple[str, str]]:
    cases = [("1#0", "100"), ("1#0", "110"), ("1#0", "101"), ("###", "010"), ("000", "000"),
             ("000", "001"), ("#1", "01"), ("#1", "10"), ("0", "1"), ("#", "0")]
    rng = random.Random(1)
    for _ in range(40):
        n = rng.randint(1, 8)
        cases.append(("".join(rng.choice("01#") for _ in range(n)),
                      "".join(rng.choice("01") for _ in range(n))))
    return cases


EXERCISES = [
    ValueExercise(
        id="01.4", title="the specificity of a condition", var="sigma",
        starter="sigma = ...  # σ of the condition 1#0#11, a number between 0 and 1",
        expected=lambda: parse_rule("1#0#11:0").specificity, digits=2,
        mistakes=[(lambda e: 1 - e, "that is the fraction of '#' positions; σ counts the "
                   "other ones"),
                  (lambda e: e * 6, "that is a count of positions (Goldberg's integer "
                   "specificity); the paper's σ divides by the length"),
                  (lambda e: (1 - e) * 6, "that is the number of '#' symbols; σ is a "
                   "fraction of the length")],
        hints=["σ = (number of non-# positions) / (length of the condition).",
               "The condition has 6 positions; count those that are 0 or 1.",
               "Four of the six positions are specified."],
        solution_code="sigma = 4 / 6",
        wrong_answers=["sigma = 2 / 6", "sigma = 4", "sigma = '4/6'"],
        explanation="1#0#11 has four specified positions (1, 0, 1, 1) out of six."),
    ValueExercise(
        id="01.1", title="how many messages a condition matches", var="n_messages",
        starter="n_messages = ...  # how many 6-bit messages does 1##0#1 match?",
        expected=lambda: _n_matching("1##0#1"), integer=True,
        mistakes=[(lambda e: 3, "that is the number of '#' symbols; each '#' doubles the "
                   "count"),
                  (lambda e: 2 ** 6, "that is every 6-bit message; the specified positions "
                   "must agree"),
                  (lambda e: 6, "that is the length of the condition")],
        hints=["Each '#' position can be 0 or 1; each specified position has one choice.",
               "Count the '#' symbols, k; the answer is 2 to the power k."],
        solution_code="n_messages = 2 ** 3",
        wrong_answers=["n_messages = 3", "n_messages = 64", "n_messages = 6.5"],
        explanation="Three '#' positions, each free: 2·2·2 = 8 messages."),
    RuleExercise(
        id="01.2", title="write a condition", var="condition",
        starter="condition = ...  # a 4-symbol condition, e.g. '1#0#'",
        target=lambda m: "match" if m[0] == "1" and m[3] == "0" else None,
        condition_lengths=(4,), condition_only=True,
        hints=["The first and the last position are fixed; the middle two do not matter.",
               "A position that does not matter is '#'."],
        solution_code="condition = '1##0'",
        wrong_answers=["condition = '1###'", "condition = '1#00'", "condition = '1##0#'",
                       "condition = '1xx0'", "condition = 1100"],
        explanation="1##0 fixes bit 0 to 1 and bit 3 to 0 and leaves bits 1 and 2 free."),
    FunctionExercise(
        id="01.3", title="implement matching", var="matches",
        starter=("def matches(condition, message):\n"
                 "    \"\"\"True when the ternary condition matches the bit string.\"\"\"\n"
                 "    ...  # your code here"),
        reference=condition_matches, cases=_matching_cases,
        hints=["Compare position by position: zip(condition, message).",
               "A position is fine when the condition has '#' there, or the same bit.",
               "return all(c == '#' or c == m for c, m in zip(condition, message))"],
        solution_code=("def matches(condition, message):\n"
                       "    return all(c == '#' or c == m for c, m in zip(condition, message))"),
        wrong_answers=[
            "def matches(condition, message):\n    return condition == message",
            "def matches(condition, message):\n"
            "    return any(c == '#' or c == m for c, m in zip(condition, message))",
            "def matches(condition, message):\n    return 'yes'",
            "def matches(condition, message):\n    return condition[5] == message[5]",
        ],
        explanation="Every position must agree, and '#' agrees with both bits."),
    RuleExercise(
        id="01.5", title="a two-rule default hierarchy", var="rule_set",
        starter="rule_set = [...]  # at most 2 rules like '00;00:00'",
        target=lambda m: "00" if m == "0110" else "11",
        condition_lengths=(2, 2), max_rules=2, params={"bid_b1": 0.25, "bid_b2": 0.75},
        hints=["Fig. 2's quasi-homomorphic set is the model: one default, one exception.",
               "The default covers all 16 pairs with action 11; the exception covers only "
               "the pair where the answer is 00.",
               "The exception is 01;10:00."],
        solution_code="rule_set = ['01;10:00', '##;##:11']",
        wrong_answers=["rule_set = ['##;##:11']", "rule_set = ['01;10:00']",
                       "rule_set = ['01;10:00', '01;10:11', '##;##:11']",
                       "rule_set = ['0110:00', '####:11']"],
        explanation="The default ##;##:11 answers every pair; the exception 01;10:00 is "
                    "more specific, so with specificity-weighted bids it outbids the "
                    "default on its one pair."),
    ExplainExercise(
        id="01.6", title="why two rules can do the work of four", var="answer",
        starter=explain_starter("answer"),
        statements=[
            ("On 00;00 the general rule wins because it has the larger bid there.", False,
             "On 00;00 the default's 11 is wrong, so the exception must win there, and it "
             "does because its bid grows with its specificity (σ = 1 against 0)."),
            ("The general rule ##;##→11 matches all sixteen pairs and gives the right "
             "answer on fifteen of them.", True,
             "With σ = 0 it matches everything; only on 00;00 is 11 wrong."),
            ("The two rules never match the same pair, so they never compete.", False,
             "Both match 00;00: look at which messages each condition matches."),
            ("On 00;00 both rules match, and the set answers correctly only if the exception "
             "00;00→00 wins the auction there.", True,
             "This overlap, settled in the exception's favour, is what makes a default "
             "hierarchy."),
            ("It works because the bid ignores specificity, so both rules have the same "
             "chance on 00;00.", False,
             "Equal chances would make 00;00 a coin toss; the exception must outbid the "
             "default, so the bid has to grow with σ (notebook 02)."),
        ],
        rubric=["one general rule (all '#', σ = 0) covers all 16 pairs and is right on 15",
                "on 00;00 both rules match and the exception 00;00→00 must win the auction",
                "it wins because its bid grows with specificity"],
        points=[(("#", "general", "don't care", "default", "sixteen", "16", "all"),
                 "what lets a single rule cover many messages?"),
                (("exception", "specific", "outbid", "win", "priority", "00;00"),
                 "on the pair 00;00 both rules match: which one has to act, and why?")],
        hints=["Look at σ of the two rules of the quasi-homomorphic set: which messages "
               "does each match?",
               "Think about what happens on 00;00, where both rules match: which answer is "
               "right there, and which rule bids more?"],
        solution_code=explain_source("answer", ["B", "D"], (
            "The general rule ##;##:11 uses don't-care symbols, so it matches all sixteen "
            "pairs and answers 11, which is right on fifteen of them. The specific exception "
            "00;00:00 must win the auction on the one pair where the default is wrong, and "
            "it does because its bid grows with its specificity.")),
        wrong_answers=[
            explain_source("answer", ["A", "B"], "The general rule always wins on 00;00 "
                           "because it has the larger bid there."),
            explain_source("answer", ["B", "C"], "The rules do not overlap."),
            'answer = "because it is smaller"'],
        explanation="The default ##;##→11 is fully general (σ = 0) and covers all 16 pairs; "
                    "it is right on 15 of them. The exception 00;00→00 (σ = 1) covers the "
                    "one pair where the default is wrong, and it must win the auction there: "
                    "an exception works only if it outbids its default, which is why the "
                    "bid should grow with specificity (notebook 02)."),
]


