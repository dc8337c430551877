"""Exercises of notebooks/07_five_approaches.ipynb: the approaches' thresholds as
printed, what A and E admit, and the intended readings."""

from __future__ import annotations

import math

import numpy as np

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.engine.store import store_from_rules
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    FunctionExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)

STORE_RULES = ["####:0", "1###:1", "10##:0", "1#0#:1", "0#11:0", "1011:1", "0000:0", "#1#1:1"]
"""The notebook's eight-rule store."""


def small_store():
    return store_from_rules(STORE_RULES, 50.0)


def _same_number(got, want) -> bool:
    try:
        got = float(got)
    except (TypeError, ValueError):
        return False
    if math.isnan(want) or math.isnan(got):
        return math.isnan(want) and math.isnan(got)
    return math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)


C_THRESHOLD_MISTAKES = [
    (lambda spec, has_hash, x: float(np.mean(spec)) * x,
     "that is the mean over every rule (B's statistic); C takes A's, the mean over "
     "the rules with a '#' only (specificity[has_hash])"),
    (lambda spec, has_hash, x: float(np.mean(spec[has_hash])) if has_hash.any()
     else float("nan"),
     "that is the mean alone: C's step 4 multiplies it by X"),
    (lambda spec, has_hash, x: float(np.sum(spec[has_hash]) / len(spec)) * x,
     "that divides the '#'-rules' total by the number of all rules: take the mean "
     "over the '#'-rules themselves"),
    (lambda spec, has_hash, x: float(np.mean(spec[has_hash])) / len(spec)
     if has_hash.any() else float("nan"),
     "that is approach A's threshold (the mean divided by nclassifier); C's step 4 "
     "multiplies the mean by X instead"),
]
"""Typical wrong versions of approach C's threshold (exercises 07.2 and 10.2) and what
each gets wrong."""


def _threshold_cases() -> list[tuple]:
    rng = np.random.default_rng(7)
    cases = []
    for rules in (STORE_RULES, ["0101:1", "1#01:0", "##00:1"], ["1111:0", "0000:1"],
                  ["####:0", "####:1"], ["1#:0"]):
        s = store_from_rules(rules, 50.0)
        cases.append((s.specificity, s.has_hash, 1.25))
    for _ in range(12):
        n, length = int(rng.integers(2, 9)), int(rng.integers(2, 7))
        symbols = rng.integers(0, 3, size=(n, length))
        rules = ["".join("01#"[c] for c in row) + ":0" for row in symbols]
        s = store_from_rules(rules, 50.0)
        cases.append((s.specificity, s.has_hash, float(rng.choice([1.0, 1.25, 1.5]))))
    return cases


EXERCISES = [
    ValueExercise(
        id="07.1", title="approach A's threshold over a store", var="threshold_a",
        starter="threshold_a = ...  # A's threshold Mean_#(σ) / nclassifier over the 8 rules",
        expected=lambda: APPROACHES["A"].threshold_over(small_store()), digits=2,
        mistakes=[(lambda e: APPROACHES["B"].threshold_over(small_store()),
                   "that mean is over all eight rules; A's step 2 averages only the rules "
                   "with '#'"),
                  (lambda e: APPROACHES["A-intended"].threshold_over(small_store()),
                   "that is the mean alone; the printed condition also divides by "
                   "nclassifier"),
                  (lambda e: e * 8 / 6, "nclassifier is the number of *all* classifiers, "
                   "not of those with '#'")],
        hints=["σ of each rule: count the non-# positions and divide by 4.",
               "Average σ over the six rules that contain a '#', then divide by "
               "nclassifier, the number of all rules (8).",
               "The six σ values are 0, 0.25, 0.5, 0.5, 0.75 and 0.5."],
        solution_code="threshold_a = (0 + 0.25 + 0.5 + 0.5 + 0.75 + 0.5) / 6 / 8",
        wrong_answers=["threshold_a = (0 + 0.25 + 0.5 + 0.5 + 0.75 + 1 + 1 + 0.5) / 8 / 8",
                       "threshold_a = (0 + 0.25 + 0.5 + 0.5 + 0.75 + 0.5) / 6",
                       "threshold_a = (0 + 0.25 + 0.5 + 0.5 + 0.75 + 0.5) / 6 / 6"],
        explanation="Mean_#(σ) = 2.5/6 ≈ 0.417 over the six '#'-rules; divided by n = 8 "
                    "it is ≈ 0.052, below the smallest positive σ (0.25): only ####:0 "
                    "can pass."),
    FunctionExercise(
        id="07.2", title="implement approach C's threshold", var="threshold_c",
        starter=("def threshold_c(specificity, has_hash, x):\n"
                 "    \"\"\"C's step 2: Mean(σ) over the rules with '#', times X.\n"
                 "    specificity: array of σ; has_hash: boolean array; x: X.\"\"\"\n"
                 "    ...  # your code here"),
        reference=lambda spec, has_hash, x: APPROACHES["C"].threshold(spec, has_hash, x),
        cases=_threshold_cases, equal=_same_number,
        mistakes=C_THRESHOLD_MISTAKES,
        hints=["specificity[has_hash] keeps the σ of the rules with '#'.",
               "Average them and multiply by x. If no rule has a '#', there is nothing to "
               "average: return float('nan') (the library does, and then nothing passes).",
               "chosen = specificity[has_hash]; return chosen.mean() * x if len(chosen) "
               "else float('nan')"],
        solution_code=("def threshold_c(specificity, has_hash, x):\n"
                       "    chosen = specificity[has_hash]\n"
                       "    return float(chosen.mean()) * x if len(chosen) else float('nan')"),
        wrong_answers=[
            "def threshold_c(specificity, has_hash, x):\n    return specificity.mean() * x",
            "def threshold_c(specificity, has_hash, x):\n"
            "    return specificity[has_hash].mean()",
            "def threshold_c(specificity, has_hash, x):\n"
            "    return specificity[has_hash].sum() / len(specificity) * x",
        ],
        explanation="C's step 2 is A's (the mean over the '#'-rules); its step 4 multiplies "
                    "by X = 1.25 instead of dividing by nclassifier."),
    ChoiceExercise(
        id="07.3", title="what can approach A ever admit?", var="a_admits",
        starter='a_admits = ...  # "all-#", "below average", "every matching" or "none"',
        options=("all-#", "below average", "every matching", "none"), answer="all-#",
        feedback={"below average": "that would be σ < Mean(σ); A's printed condition "
                  "divides the mean by nclassifier = 164. How large is that?",
                  "every matching": "is σ < Mean(σ)/164 true for a rule with one "
                  "specified bit out of 8 (σ = 0.125)?",
                  "none": "is there a σ that is smaller than a small positive number?"},
        hints=["The threshold is Mean_#(σ)/164, about 0.003.",
               "The smallest positive σ of an 8-bit condition is 1/8."],
        solution_code='a_admits = "all-#"',
        wrong_answers=['a_admits = "below average"', 'a_admits = "every matching"',
                       'a_admits = "none"'],
        explanation="Mean_#(σ)/164 ≈ 0.003 lies between 0 and 1/L, so only rules with "
                    "σ = 0 (all '#') pass; with none in the store, nothing is admitted."),
    ValueExercise(
        id="07.4", title="an 8-bit store without an all-# rule", var="p_no_general",
        starter="p_no_general = ...  # P(164 random 8-bit rules contain no all-# rule)",
        expected=lambda: (1 - 0.5 ** 8) ** 164, digits=2,
        mistakes=[(lambda e: 1 - e, "that is the chance that there *is* at least one "
                   "all-# rule"),
                  (lambda e: 1 - 0.5 ** 8, "that is one rule; all 164 must fail to be "
                   "all-#"),
                  (lambda e: 1 - 164 * 0.5 ** 8, "that is the first-order approximation; "
                   "the rules are independent, so multiply")],
        hints=["A random condition position is '#' with probability p_hash = 0.5.",
               "One 8-bit rule is all-# with probability 0.5⁸ = 1/256.",
               "Each of the 164 rules must miss: (1 − 1/256)^164."],
        solution_code="p_no_general = (1 - 0.5 ** 8) ** 164",
        wrong_answers=["p_no_general = 1 - (1 - 0.5 ** 8) ** 164",
                       "p_no_general = 1 - 0.5 ** 8", "p_no_general = 1 - 164 / 256"],
        explanation="(255/256)^164 ≈ 0.53: under A or B, about half of the robot's 8-bit "
                    "coordinators start with an empty matching pool on every message."),
    ChoiceExercise(
        id="07.5", title="predict: which printed approach is the baseline?", var="same_as_baseline",
        starter='same_as_baseline = ...  # "A", "B", "C", "D" or "E"',
        options=("A", "B", "C", "D", "E"), answer="E",
        feedback={"A": "A admits almost nothing; the baseline admits every matching rule.",
                  "B": "B divides by nclassifier as A does.",
                  "C": "with X = 1.25, do fully specific rules (σ = 1) pass C?",
                  "D": "with X = 1.25 and Mean(σ) ≈ 0.5, does D admit σ = 1?"},
        hints=["Write each threshold for a store with Mean(σ) = 0.5 and STDEV(σ) = 0.2.",
               "Simplify E's fraction."],
        solution_code='same_as_baseline = "E"',
        wrong_answers=['same_as_baseline = "C"', 'same_as_baseline = "D"',
                       'same_as_baseline = "A"'],
        explanation="E's threshold (M + S)/(M + S) is 1, and σ ≤ 1 always holds: every "
                    "matching rule enters the pool, exactly as in the basic cycle."),
    ExplainExercise(
        id="07.6", title="reading the paper critically", var="answer",
        starter=explain_starter("answer", "three or four sentences"),
        statements=[
            ("As printed, E admits only the rules more specific than average.", False,
             "E's fraction (Mean + STDEV)/(Mean + STDEV) is 1 and σ ≤ 1 always holds, so E "
             "admits every matching rule."),
            ("As printed, A lets every matching rule through, like the baseline.", False,
             "That is E; A's threshold is so small that only all-'#' rules pass."),
            ("As printed, A's threshold Mean_#(σ)/nclassifier is tiny (about 0.003 for 164 "
             "rules), so only all-'#' rules can pass it.", True,
             "It is below the smallest positive σ, 1/L."),
            ("The kit quietly uses the intended readings in place of the printed "
             "formulas.", False,
             "The kit implements each formula as printed and offers its guesses under "
             "their own names ('A-intended', 'E-intended')."),
            ("The filters keep the more specific rules, so they help exceptions outbid "
             "their defaults.", False,
             "Every filter keeps the *less* specific rules: it removes exceptions from the "
             "auction."),
            ("As printed, E gives exactly the runs of the baseline, so the paper's finding "
             "that E is best is a finding about no filter at all.", True,
             "Exercise 07.5 showed it."),
        ],
        rubric=["A as printed: a threshold of about 0.003, so only all-'#' rules pass "
                "(none in a store without one)",
                "E as printed: the fraction is 1, every matching rule passes: E is the "
                "baseline",
                "the intended readings (σ < Mean(σ), σ ≤ Mean(σ) + STDEV(σ)) are guesses",
                "the kit implements the printed formulas and offers the readings under "
                "separate names"],
        points=[(("164", "nclassifier", "tiny", "0.003", "small", "divid"),
                 "why is A's threshold so small, and which rules pass it?"),
                (("= 1", "equals 1", "is 1", "one", "cancel", "baseline", "everything",
                  "every"), "what does E's fraction simplify to, and what does it admit?"),
                (("intended", "reading", "typo", "typeset", "slip", "mean + stdev",
                  "meant", "mean plus"), "what might the authors have meant, and how does "
                 "the kit keep that apart from what is printed?")],
        min_words=20,
        hints=["Compute A's and E's thresholds for Mean(σ) = 0.5, STDEV(σ) = 0.2, n = 164.",
               "The kit implements each formula as printed and offers 'A-intended' and "
               "'E-intended' under their own names."],
        solution_code=explain_source("answer", ["C", "F"], (
            "As printed, A divides the mean specificity by nclassifier = 164, so its "
            "threshold is about 0.003 and only all-# rules pass. E's fraction (Mean + "
            "STDEV)/(Mean + STDEV) is 1, so every matching rule passes and E is the "
            "baseline. The intended readings are probably σ < Mean(σ) for A and σ ≤ "
            "Mean(σ) + STDEV(σ) for E, a typesetting slip; the kit keeps them as separate "
            "approaches.")),
        wrong_answers=[
            explain_source("answer", ["A", "B"], "A and E swapped: A admits everything and "
                           "E only the specific rules."),
            explain_source("answer", ["C", "D", "F"], "The kit fixes the paper."),
            'answer = "E is the best approach"'],
        explanation="Read literally, A's threshold Mean_#(σ)/nclassifier is about 0.003 for "
                    "164 rules, below the smallest positive σ (1/L), so only all-'#' rules "
                    "can enter the pool, and none at all in a store without one. E's "
                    "(Mean + STDEV)/(Mean + STDEV) is 1 and σ ≤ 1 always holds, so E is the "
                    "basic cycle, which makes the paper's finding that E is best a finding "
                    "about no filter at all (VAR is computed and never used). The likely "
                    "intended readings, σ < Mean(σ) and σ ≤ Mean(σ) + STDEV(σ), are "
                    "guesses; the kit implements the printed formulas and offers its "
                    "readings beside them as 'A-intended', 'B-intended', 'E-intended'. "
                    "Note also the direction: every filter keeps the *less* specific rules, "
                    "which removes exceptions from the auction rather than helping them "
                    "outbid their defaults (notebook 06)."),
]
