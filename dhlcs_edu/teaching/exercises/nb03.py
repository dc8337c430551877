"""Exercises of notebooks/03_taxes.ipynb: Tax_bid, Tax_life, two schemes, steady state."""

from __future__ import annotations

import numpy as np

from dhlcs_edu.engine import taxes
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    FunctionExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.lessons.taxes import cycles_until_below, strength_history


def _one_cycle_tax() -> float:
    """Paper's scheme: the tax of a matching non-winner of strength 40."""
    rates = taxes.paper_rates(np.array([True, True]), np.array([True, True]),
                              np.array([True, False]), 0.01, 0.001)
    return float(rates[1] * 40)


def _paper_taxes_reference(strength, matched, admitted, winner, tax_bid, tax_life):
    matched, admitted = np.asarray(matched, bool), np.asarray(admitted, bool)
    winner_mask = np.zeros(len(matched), bool)
    if winner >= 0:
        winner_mask[winner] = True
    return taxes.paper_rates(matched, admitted, winner_mask, tax_bid, tax_life) * \
        np.asarray(strength, float)


def _tax_cases() -> list[tuple]:
    rng = np.random.default_rng(3)
    cases = [([50.0, 40.0, 30.0], [True, True, False], [True, True, False], 0, 0.1, 0.01),
             ([50.0, 40.0, 30.0], [True, True, True], [True, False, True], 2, 0.1, 0.01),
             ([10.0, 20.0], [False, False], [False, False], -1, 0.05, 0.02)]
    for _ in range(10):
        n = int(rng.integers(2, 7))
        matched = rng.random(n) < 0.6
        admitted = matched & (rng.random(n) < 0.7)
        pool = np.flatnonzero(admitted)
        winner = int(rng.choice(pool)) if len(pool) else -1
        cases.append((rng.uniform(1, 80, n).round(2).tolist(), matched.tolist(),
                      admitted.tolist(), winner, 0.01 * int(rng.integers(1, 10)), 0.001))
    return cases


def _same_taxes(got, want) -> bool:
    try:
        got = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return False
    return got.shape == want.shape and bool(np.allclose(got, want))


EXERCISES = [
    ValueExercise(
        id="03.1", title="one cycle's tax", var="tax",
        starter="tax = ...  # the tax a matching non-winner of strength 40 pays, paper's scheme",
        expected=_one_cycle_tax,
        mistakes=[(lambda e: 40 * 0.011, "that is Goldberg's scheme (both taxes); the paper "
                   "charges a matching rule only one of them"),
                  (lambda e: 40 * 0.001, "Tax_life falls on rules that do *not* match"),
                  (lambda e: 0.0, "only the winner is exempt; this rule is in the pool")],
        hints=["The paper: Tax_bid on the matching pool except the winner; Tax_life on the "
               "rules that don't match.", "This rule is in the pool and did not win."],
        solution_code="tax = 0.01 * 40",
        wrong_answers=["tax = 0.011 * 40", "tax = 0.001 * 40", "tax = 0"],
        explanation="It is in the matching pool and is not the winner: Tax_bid · S = 0.01 · 40."),
    ChoiceExercise(
        id="03.2", title="predict: matched but not admitted", var="pays",
        starter='pays = ...  # "Tax_bid", "Tax_life", "both" or "nothing"',
        options=("Tax_bid", "Tax_life", "both", "nothing"), answer="nothing",
        feedback={"Tax_bid": "Tax_bid falls on the matching *pool*; is this rule in it?",
                  "Tax_life": "Tax_life falls on the rules that don't match; did it match?",
                  "both": "read the paper's two groups again: is the rule in either?"},
        hints=["An approach (A-E) can keep a matching rule out of the matching pool.",
               "List the two groups the paper taxes, and check whether the rule is in each."],
        solution_code='pays = "nothing"',
        wrong_answers=['pays = "Tax_bid"', 'pays = "Tax_life"', 'pays = "some"'],
        explanation="Tax_bid hits the pool (minus the winner), Tax_life the non-matching "
                    "rules; a rule that matched but was filtered out is in neither group."),
    FunctionExercise(
        id="03.3", title="implement the paper's taxes", var="paper_taxes",
        starter=("def paper_taxes(strength, matched, admitted, winner, tax_bid, tax_life):\n"
                 "    \"\"\"The tax of every rule under the paper's scheme (a list).\"\"\"\n"
                 "    ...  # your code here"),
        reference=_paper_taxes_reference, cases=_tax_cases, equal=_same_taxes,
        hints=["Loop over the rules: for rule i decide its rate, then rate · strength[i].",
               "Rate: Tax_bid if admitted and not the winner; Tax_life if not matched; "
               "else 0.",
               "if not matched[i]: rate = tax_life\nelif admitted[i] and i != winner: "
               "rate = tax_bid\nelse: rate = 0"],
        solution_code=(
            "def paper_taxes(strength, matched, admitted, winner, tax_bid, tax_life):\n"
            "    out = []\n"
            "    for i, s in enumerate(strength):\n"
            "        if not matched[i]:\n"
            "            rate = tax_life\n"
            "        elif admitted[i] and i != winner:\n"
            "            rate = tax_bid\n"
            "        else:\n"
            "            rate = 0.0\n"
            "        out.append(rate * s)\n"
            "    return out"),
        wrong_answers=[
            # Goldberg's scheme instead of the paper's
            "def paper_taxes(strength, matched, admitted, winner, tax_bid, tax_life):\n"
            "    return [(tax_life + (tax_bid if m else 0)) * s\n"
            "            for s, m in zip(strength, matched)]",
            # taxes the winner too
            "def paper_taxes(strength, matched, admitted, winner, tax_bid, tax_life):\n"
            "    return [(tax_bid if a else (0 if m else tax_life)) * s\n"
            "            for s, m, a in zip(strength, matched, admitted)]",
            # returns rates, not amounts
            "def paper_taxes(strength, matched, admitted, winner, tax_bid, tax_life):\n"
            "    return [tax_life if not m else (tax_bid if a and i != winner else 0)\n"
            "            for i, (m, a) in enumerate(zip(matched, admitted))]",
            "def paper_taxes(strength, matched, admitted, winner, tax_bid, tax_life):\n"
            "    return tax_bid * strength",
        ],
        explanation="Three groups: not matched → Tax_life; in the pool but not the winner → "
                    "Tax_bid; the winner and the matched-but-not-admitted → nothing. The "
                    "engine's taxes.paper_rates does the same with two numpy where()s."),
    ValueExercise(
        id="03.4", title="the steady state under Goldberg's scheme", var="s_star",
        starter="s_star = ...  # the strength where an always-right winner stays put",
        expected=lambda: float(strength_history("goldberg", 0.01, 0.001, 400)["winner"][-1]),
        mistakes=[(lambda e: 22.5 / 0.45, "that is the paper's scheme, where the winner pays "
                   "no tax; under Goldberg's it pays both"),
                  (lambda e: 22.5 / (0.45 + 0.01), "Goldberg's winner pays Tax_life too"),
                  (lambda e: 50.0, "that is the starting strength; the taxes move it")],
        hints=["At the steady state one cycle changes nothing: S = S − (Tax_bid + Tax_life)·S "
               "− C_bid·S + R.", "Solve for S: S* = R / (C_bid + Tax_bid + Tax_life)."],
        solution_code="s_star = 22.5 / (0.45 + 0.01 + 0.001)",
        wrong_answers=["s_star = 22.5 / 0.45", "s_star = 22.5 / (0.45 + 0.01)",
                       "s_star = 0.45 * 50"],
        explanation="Every cycle it loses (C_bid + Tax_bid + Tax_life)·S and gains R, so it "
                    "settles where the two are equal: 22.5 / 0.461."),
    ValueExercise(
        id="03.5", title="when does an unused rule lose half its strength?", var="cycles",
        starter="cycles = ...  # the first cycle after which 50 has fallen below 25",
        expected=lambda: cycles_until_below(
            strength_history("paper", 0.01, 0.001, 800)["never matches"], 25.0),
        integer=True,
        mistakes=[(lambda e: 25 / (50 * 0.001), "you took away a fixed amount every cycle; "
                   "the tax is a fraction of the *current* strength"),
                  (lambda e: e - 1, "off by one: after that many cycles it is still just "
                   "above 25")],
        hints=["After t cycles: S_t = 50 · (1 − Tax_life)^t.",
               "Solve 50 · 0.999^t < 25: t > ln(0.5) / ln(0.999); take the next whole number."],
        solution_code="import math\ncycles = math.ceil(math.log(0.5) / math.log(0.999))",
        wrong_answers=["cycles = 500", "cycles = 692", "cycles = 693.1"],
        explanation="A fixed *fraction* per cycle is exponential decay: the half-life is "
                    "ln 2 / −ln(1 − 0.001) ≈ 692.8, so after cycle 693."),
    ExplainExercise(
        id="03.6", title="why a small Tax_life", var="why_small",
        starter=explain_starter("why_small"),
        statements=[
            ("Tax_life should be large so that exceptions, which are seldom useful, die "
             "quickly.", False,
             "The exceptions are what corrects the default where it is wrong; a large "
             "Tax_life drains them between their rare messages and the GA then replaces "
             "them, so the hierarchy loses them."),
            ("Tax_life is paid only by the rules that bid and lose the auction.", False,
             "Those pay Tax_bid; under the paper's scheme Tax_life is paid by the rules that "
             "do not match the message."),
            ("An exception matches only a few messages, so in most cycles it does not match "
             "and pays Tax_life.", True,
             "Between its messages Tax_life is the only thing that touches it."),
            ("With a small Tax_life, rules that never match are never removed.", False,
             "A small Tax_life still wears them down, slowly (0.001: strength halves in "
             "about 700 cycles)."),
            ("A large Tax_life would drain the exceptions until the GA replaces them as "
             "weak rules.", True,
             "The GA deletes weak rules, and a drained exception looks weak."),
        ],
        rubric=["exceptions are specific and match rarely, so they are idle most cycles",
                "idle rules pay Tax_life every cycle: a large one drains the exceptions and "
                "the GA replaces them",
                "a small one still clears out rules that never match, slowly"],
        points=[(("rare", "exception", "seldom", "rarely", "specific", "few messages"),
                 "which useful rules match only now and then?"),
                (("lose", "decay", "weak", "die", "replace", "ga", "disappear", "drain"),
                 "what happens, over many cycles, to a rule that keeps paying Tax_life?")],
        hints=["In a default hierarchy, how often does an exception's message come?",
               "Between two of its messages, only Tax_life touches an exception."],
        solution_code=explain_source("why_small", ["C", "E"], (
            "Exceptions are specific: they match rarely, and between their messages they "
            "pay Tax_life every cycle. A large Tax_life would drain them until the GA "
            "replaces them, and the hierarchy would lose its exceptions.")),
        wrong_answers=[
            explain_source("why_small", ["A", "C", "E"], "Tax_life should be large so that "
                           "exceptions die quickly."),
            explain_source("why_small", ["B", "E"], "Losers pay it."),
            'why_small = "so the numbers stay nice"'],
        explanation="Tax_life is what an idle rule pays. Exceptions are idle most of the "
                    "time (they match rarely), so a large Tax_life would drain them between "
                    "their messages; the GA would then replace them as weak rules, and the "
                    "default hierarchy would lose its exceptions. A small one still clears "
                    "out rules that never match (the kit's 0.001: a half-life of about 700 "
                    "cycles)."),
]
