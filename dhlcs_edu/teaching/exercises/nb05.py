"""Exercises of notebooks/05_genetic_algorithm.ipynb: roulette selection, crossover,
ternary mutation, replacement and crowding."""

from __future__ import annotations

import random

import numpy as np

from dhlcs_edu.engine import ga
from dhlcs_edu.engine.params import Params
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    FunctionExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.lessons.ga import selection_probabilities

_CODES = {"0": 0, "1": 1, "#": 2}


def _spins(p_select: float, n: int) -> int:
    """Roulette spins in one GA event: two per mate pair (``ga.run_ga``)."""
    return 2 * (int(round(p_select * n)) // 2)


def _expected_draws() -> float:
    strength = [10.0] * 20  # 20 rules, ΣS = 200, rule 0: S = 10
    return _spins(0.5, 20) * float(selection_probabilities(strength)[0])


def crossover_text(parent1: str, parent2: str, site: int) -> tuple[str, str]:
    """``ga.crossover`` on genome strings such as ``'1#0#11:0'`` (the ':' is kept in
    place; ``site`` counts symbols of the genome, condition then action)."""
    def codes(text):
        return np.array([_CODES[c] for c in text.replace(":", "")])

    n_cond = parent1.index(":")
    a, b = ga.crossover(codes(parent1), codes(parent2), site)
    return ga.genome_text(a, n_cond), ga.genome_text(b, n_cond)


def _crossover_cases() -> list[tuple[str, str, int]]:
    cases = [("###000:0", "1#1#1#:1", 3), ("###000:0", "1#1#1#:1", 0),
             ("000:0", "111:1", 1), ("000:0", "111:1", 3), ("01#:1", "#10:0", 2),
             ("01#:10", "#10:01", 4), ("1#0#:0110", "0#1#:1001", 6)]
    rng = random.Random(5)

    def genome(n: int, k: int) -> str:
        return ("".join(rng.choice("01#") for _ in range(n)) + ":"
                + "".join(rng.choice("01") for _ in range(k)))

    for _ in range(30):
        n, k = rng.randint(2, 8), rng.randint(1, 3)
        cases.append((genome(n, k), genome(n, k), rng.randint(0, n + k - 1)))
    return cases


EXERCISES = [
    ValueExercise(
        id="05.1", title="expected parent draws in one GA event", var="expected_draws",
        starter="expected_draws = ...  # how often is rule 0 expected to be drawn as a parent?",
        expected=_expected_draws,
        mistakes=[(lambda e: e / 2, "that counts one spin per mate pair; each pair needs two "
                   "parents, so two spins"),
                  (lambda e: 10 / 200, "that is the chance of one spin; the event spins "
                   "the wheel several times"),
                  (lambda e: e * 2, "p_select · N is the number of parents (spins), not "
                   "the number of pairs")],
        hints=["One spin draws rule i with probability S_i / ΣS.",
               "The event forms round(p_select · N) // 2 mate pairs, and each pair takes two "
               "spins.",
               "10 spins × 10/200."],
        solution_code="expected_draws = 2 * (round(0.5 * 20) // 2) * 10 / 200",
        wrong_answers=["expected_draws = 10 / 200", "expected_draws = 5 * 10 / 200",
                       "expected_draws = [0.5]"],
        explanation="p_select = 0.5 on 20 rules gives 5 pairs = 10 spins; each draws rule 0 "
                    "with probability 10/200 = 0.05, so 10 × 0.05 = 0.5 draws on average."),
    FunctionExercise(
        id="05.2", title="implement single-point crossover", var="cross",
        starter=("def cross(parent1, parent2, site):\n"
                 "    \"\"\"Swap everything from position `site` on (site 0: copies).\n"
                 "    Genomes look like '1#0#11:0'; the ':' stays where it is.\"\"\"\n"
                 "    ...  # your code here: return child1, child2"),
        reference=crossover_text, cases=_crossover_cases,
        equal=lambda got, want: isinstance(got, tuple | list) and tuple(got) == tuple(want),
        hints=["Remove the ':' first (and remember where it was), cut both strings at `site`, "
               "swap the tails, put the ':' back.",
               "Without the ':', child1 = p1[:site] + p2[site:] and child2 = p2[:site] + "
               "p1[site:]. Site 0 swaps everything, which gives copies in swapped order: the "
               "engine treats 0 as 'no crossover'.",
               "g1, g2 = p1.replace(':', ''), p2.replace(':', ''); if site == 0 return the "
               "parents; n = p1.index(':'); rebuild each child as c[:n] + ':' + c[n:]."],
        solution_code=("def cross(parent1, parent2, site):\n"
                       "    if site == 0:\n"
                       "        return parent1, parent2\n"
                       "    n = parent1.index(':')\n"
                       "    g1, g2 = parent1.replace(':', ''), parent2.replace(':', '')\n"
                       "    c1, c2 = g1[:site] + g2[site:], g2[:site] + g1[site:]\n"
                       "    return c1[:n] + ':' + c1[n:], c2[:n] + ':' + c2[n:]"),
        wrong_answers=[
            "def cross(parent1, parent2, site):\n"
            "    return parent1[:site] + parent2[site:], parent2[:site] + parent1[site:]",
            "def cross(parent1, parent2, site):\n    return parent2, parent1",
            "def cross(parent1, parent2, site):\n"
            "    n = parent1.index(':')\n"
            "    g1, g2 = parent1.replace(':', ''), parent2.replace(':', '')\n"
            "    c1, c2 = g1[:site] + g2[site:], g2[:site] + g1[site:]\n"
            "    return c1[:n] + ':' + c1[n:], c2[:n] + ':' + c2[n:]",
        ],
        explanation="Single-point crossover keeps the head of each parent and swaps the "
                    "tails. The action is part of the genome, so a cut inside the condition "
                    "also hands over the other parent's action."),
    ValueExercise(
        id="05.3", title="the chance a child escapes mutation", var="p_unchanged",
        starter="p_unchanged = ...  # P(no position of a 12-symbol genome mutates)",
        expected=lambda: (1 - Params().p_mutation) ** 12, digits=2,
        mistakes=[(lambda e: 1 - 12 * Params().p_mutation, "that is the first-order "
                   "approximation 1 − 12p; the positions mutate independently, so multiply"),
                  (lambda e: 1 - Params().p_mutation, "that is one position; the genome "
                   "has twelve"),
                  (lambda e: (1 - Params().p_mutation) ** 8, "the four action bits mutate "
                   "too"),
                  (lambda e: 1 - e, "that is the chance that at least one position "
                   "mutates")],
        hints=["Each of the 12 positions (8 condition symbols, 4 action bits) mutates "
               "independently with probability p_mutation = 0.008.",
               "P(a position stays) = 1 − 0.008; all twelve must stay."],
        solution_code="p_unchanged = (1 - 0.008) ** 12",
        wrong_answers=["p_unchanged = 1 - 12 * 0.008", "p_unchanged = 0.992",
                       "p_unchanged = 1 - 0.992 ** 12"],
        explanation="(1 − 0.008)^12 ≈ 0.908: about one child in eleven carries a mutation."),
    ChoiceExercise(
        id="05.4", title="predict: which replacement keeps more different rules?",
        var="prediction",
        starter='prediction = ...  # "crowding", "weakest" or "the same"',
        options=("crowding", "weakest", "the same"), answer="crowding",
        feedback={"weakest": "replacing the weakest rule: where do the weakest rules come "
                  "from once the GA has run a few times, and what do their replacements "
                  "copy?",
                  "the same": "one scheme replaces a weak rule that *resembles* the child, "
                  "the other any weak rule: does that change how copies pile up?"},
        hints=["Children are mostly copies of strong parents.",
               "Crowding puts a child where a similar weak rule was: a copy replaces a "
               "near-copy, not a rule of a different niche."],
        solution_code='prediction = "crowding"',
        wrong_answers=['prediction = "weakest"', 'prediction = "the same"'],
        explanation="Crowding replaces a weak rule similar to the child, so a niche's "
                    "children replace members of their own niche; replacing the weakest "
                    "lets the strongest rules' copies overwrite rules of any niche."),
    ExplainExercise(
        id="05.5", title="why the GA needs crowding for a default hierarchy", var="answer",
        starter=explain_starter("answer"),
        statements=[
            ("Crowding replaces the strongest rule that resembles the child.", False,
             "Crowding takes the weakest of a few small random groups and, of those, the "
             "one most similar to the child."),
            ("Replacing the weakest rule is safe because a weak rule is always a useless "
             "one.", False,
             "An exception is weak because it fires seldom, not because it is wrong; "
             "'replace the weakest' deletes it whenever it is at the bottom."),
            ("Crowding makes the GA create more exceptions.", False,
             "Crowding decides which rule a child replaces, not which children are made; "
             "it protects the exceptions that exist."),
            ("An exception fires on few messages, so it is paid seldom and its strength can "
             "be low although it is right.", True,
             "Low strength here says 'rare', not 'wrong'."),
            ("Crowding replaces a weak rule similar to the child, so a child of the general "
             "default mostly replaces another general rule.", True,
             "Each niche competes with itself, and a specific exception, unlike those "
             "children, is seldom the victim."),
        ],
        rubric=["an exception fires seldom, so it can be weak although it is right",
                "'replace the weakest' would delete such an exception",
                "crowding replaces a weak rule *similar to the child*, so the default's "
                "children replace general rules and the exceptions survive"],
        points=[(("similar", "resembl", "niche", "like the child", "same kind"),
                 "which member does crowding choose to replace, compared with the child?"),
                (("exception", "rare", "specific", "few messages", "seldom"),
                 "which rules of a default hierarchy are weak because they fire seldom?")],
        hints=["An exception matches few messages, so it wins, is paid and grows seldom; "
               "its strength can be low although it is right.",
               "Compare: replace the weakest rule, or a weak rule that resembles the child."],
        solution_code=explain_source("answer", ["D", "E"], (
            "Crowding replaces a weak rule that is similar to the child, so a child of the "
            "default competes with its own niche. An exception fires rarely and may be "
            "weak, but it is unlike the children of the strong default, so it is seldom "
            "the victim; replacing the weakest would delete it.")),
        wrong_answers=[
            explain_source("answer", ["A", "D"], "Crowding replaces the strongest similar "
                           "rule."),
            explain_source("answer", ["B", "E"], "Weak rules are useless."),
            'answer = "crowding is better"'],
        explanation="A default hierarchy needs rules of different niches to coexist: a "
                    "strong default and weak-looking exceptions that fire only on a few "
                    "messages. Replacing the weakest rule would delete such an exception "
                    "whenever it is at the bottom. Crowding replaces a weak rule that "
                    "resembles the child, so children of the default (mostly '#') replace "
                    "other general rules, and a specific exception, unlike them, survives."),
]
