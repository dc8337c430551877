"""Exercises of notebooks/10_paper_experiment.ipynb: the approaches as printed, a
threshold, a paired confidence interval, and why comparisons are paired."""

from __future__ import annotations

import math

import numpy as np

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.experiments.paired import paired_difference
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    FunctionExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.exercises.nb07 import C_THRESHOLD_MISTAKES

VARIANT_103 = [0.951, 0.934, 0.968, 0.912, 0.957]
BASELINE_103 = [0.944, 0.921, 0.962, 0.915, 0.941]
"""Exercise 10.3: last-1,000-step performance of a variant and the baseline on seeds 0-4."""


def _paired_103() -> list[float]:
    d = paired_difference(VARIANT_103, BASELINE_103)
    return [d.mean, d.low, d.high]


def _interval_103(half_width) -> list[float]:
    """[mean, low, high] of the per-seed differences with a given half-width rule."""
    d = np.array(VARIANT_103) - np.array(BASELINE_103)
    half = half_width(d)
    return [float(d.mean()), float(d.mean() - half), float(d.mean() + half)]


def _unpaired_103() -> list[float]:
    """The mistake of ignoring the pairing: Welch's interval for two independent means."""
    from scipy import stats

    a, b = np.array(VARIANT_103), np.array(BASELINE_103)
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    half = stats.t.ppf(0.975, df) * (va + vb) ** 0.5
    diff = float(a.mean() - b.mean())
    return [diff, diff - half, diff + half]


def _t(d) -> float:
    from scipy import stats

    return float(stats.t.ppf(0.975, len(d) - 1))


_PAIRED_MISTAKES = [
    (lambda e: _interval_103(lambda d: 1.96 * d.std(ddof=1) / len(d) ** 0.5),
     "that is the normal (z = 1.96) interval; with five seeds use Student's t with 4 "
     "degrees of freedom"),
    (lambda e: _interval_103(lambda d: _t(d) * d.std(ddof=0) / len(d) ** 0.5),
     "that uses the population sd (ddof=0); the interval needs the sample sd (n - 1)"),
    (lambda e: _interval_103(lambda d: _t(d) * d.std(ddof=1)),
     "that is the spread of the differences, not of their mean: divide the sd by √n"),
    (lambda e: _unpaired_103(),
     "that is the unpaired interval of two independent means; subtract per seed first"),
]


def _threshold_cases() -> list[tuple]:
    rng = np.random.default_rng(10)
    cases = [(np.array([0.0, 0.25, 0.5, 1.0]), np.array([True, True, True, False]), 1.25),
             (np.array([0.5, 0.5, 0.75]), np.array([True, True, True]), 1.25),
             (np.array([0.0, 1.0, 1.0, 0.5]), np.array([True, False, False, True]), 2.0),
             (np.array([1.0, 1.0]), np.array([False, False]), 1.25)]  # no '#' rule: NaN
    for _ in range(4):
        spec = np.round(rng.random(12) * 8) / 8
        has_hash = spec < 1
        has_hash[0] = True
        spec[0] = min(spec[0], 0.875)
        cases.append((spec, has_hash, float(rng.choice([1.0, 1.25, 1.5]))))
    return cases


def _same_number(got, want) -> bool:
    """Equal numbers, or both NaN (a store without '#' rules has no Mean_#), as in 07.2."""
    try:
        got, want = float(got), float(want)
    except (TypeError, ValueError):
        return False
    if math.isnan(want) or math.isnan(got):
        return math.isnan(want) and math.isnan(got)
    return math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)


EXERCISES = [
    ChoiceExercise(
        id="10.1", title="predict: approach E as printed against the baseline",
        var="prediction",
        starter='prediction = ...  # "identical", "better" or "worse"',
        options=("identical", "better", "worse"), answer="identical",
        feedback={"better": "compute E's printed threshold: what is (M + S) / (M + S)?",
                  "worse": "compute E's printed threshold: which rules have σ above it?"},
        hints=["Write E's printed condition: σ ≤ (Mean(σ) + STDEV(σ)) / (Mean(σ) + STDEV(σ)).",
               "A number divided by itself is 1, and every σ is at most 1."],
        solution_code='prediction = "identical"',
        wrong_answers=['prediction = "better"', 'prediction = "worse"'],
        explanation="As printed, E's threshold is (M + S)/(M + S) = 1 and σ ≤ 1 always holds: "
                    "E admits every matching rule, exactly like the baseline. On the same "
                    "seeds its runs are bit-for-bit the baseline's; the paper's finding that E "
                    "is 'more efficient' cannot come from the formula as printed."),
    FunctionExercise(
        id="10.2", title="implement approach C's threshold", var="c_threshold",
        starter=("def c_threshold(specificity, has_hash, x):\n"
                 "    \"\"\"Step 2 of approach C: the threshold that a matching rule's σ must be\n"
                 "    below. specificity: σ of every rule (array), has_hash: which rules hold a\n"
                 "    '#' (bool array), x: X (1.25 in the paper).\"\"\"\n"
                 "    ..."),
        reference=lambda spec, has_hash, x: APPROACHES["C"].threshold(spec, has_hash, x),
        cases=_threshold_cases, equal=_same_number,
        mistakes=C_THRESHOLD_MISTAKES,
        hints=["Approach C: 'If mclassifier & (σ < (Mean(σ) * X))' with A's mean: over the "
               "rules with '#'.",
               "specificity[has_hash] keeps the σ of the rules with a '#'; if no rule has "
               "one, there is no mean: return float('nan'), as the library (and 07.2) do.",
               "chosen = specificity[has_hash]; return float(chosen.mean()) * x if "
               "len(chosen) else float('nan')"],
        solution_code=("def c_threshold(specificity, has_hash, x):\n"
                       "    chosen = specificity[has_hash]\n"
                       "    return float(chosen.mean()) * x if len(chosen) else float('nan')"),
        wrong_answers=["def c_threshold(specificity, has_hash, x):\n"
                       "    return float(specificity.mean() * x)",
                       "def c_threshold(specificity, has_hash, x):\n"
                       "    return float(specificity[has_hash].mean())",
                       "def c_threshold(specificity, has_hash, x):\n"
                       "    return float(specificity[has_hash].mean() / len(specificity))",
                       "def c_threshold(specificity, has_hash, x):\n"
                       "    specificity[has_hash].mean() * x"],
        explanation="C computes A's statistic, the mean σ of the rules with a '#', and admits "
                    "a matching rule when σ < Mean_#(σ) · X. With X = 1.25 that admits rules "
                    "up to 25% more specific than the average '#'-rule."),
    ValueExercise(
        id="10.3", title="a paired 95% confidence interval", var="paired",
        starter="paired = [..., ..., ...]  # [mean difference, CI low, CI high]",
        expected=_paired_103, decimals=3, mistakes=_PAIRED_MISTAKES,
        hints=["Subtract per seed: d_i = variant_i − baseline_i (five numbers).",
               "The interval is mean(d) ± t · sd(d)/√n with the sample sd (n − 1) and t the "
               "97.5% quantile of Student's t with n − 1 = 4 degrees of freedom.",
               "t = scipy.stats.t.ppf(0.975, 4) ≈ 2.776; np.std(d, ddof=1)."],
        solution_code=("import numpy as np\n"
                       "from scipy import stats\n"
                       "from dhlcs_edu.teaching.exercises.nb10 import BASELINE_103, VARIANT_103\n"
                       "d = np.array(VARIANT_103) - np.array(BASELINE_103)\n"
                       "half = stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / len(d) ** 0.5\n"
                       "paired = [d.mean(), d.mean() - half, d.mean() + half]"),
        wrong_answers=[
            "from dhlcs_edu.teaching.exercises.nb10 import BASELINE_103, VARIANT_103\n"
            "import numpy as np\nd = np.array(VARIANT_103) - np.array(BASELINE_103)\n"
            "half = 1.96 * d.std(ddof=1) / len(d) ** 0.5\n"
            "paired = [d.mean(), d.mean() - half, d.mean() + half]",
            "from dhlcs_edu.teaching.exercises.nb10 import BASELINE_103, VARIANT_103\n"
            "import numpy as np\nfrom scipy import stats\n"
            "d = np.array(VARIANT_103) - np.array(BASELINE_103)\n"
            "half = stats.t.ppf(0.975, 4) * d.std() / len(d) ** 0.5\n"
            "paired = [d.mean(), d.mean() - half, d.mean() + half]",
            "paired = [0.0, -1.0, 1.0]"],
        explanation="d = (0.007, 0.013, 0.006, −0.003, 0.016): mean 0.0078, sample sd 0.0073, "
                    "half-width 2.776 · 0.0073/√5 ≈ 0.0091, so about [−0.001, +0.017]. The "
                    "interval contains 0: five seeds cannot tell this variant from the "
                    "baseline, although it was ahead on four of them."),
    ExplainExercise(
        id="10.4", title="why compare on the same seeds?", var="answer",
        starter=explain_starter("answer", "a few sentences"),
        statements=[
            ("We use the same seeds so that the program runs faster.", False,
             "The runs take just as long; the same seeds make the comparison fair and the "
             "interval narrow."),
            ("With the same seeds the luck of the seed does not cancel, it adds up.", False,
             "The per-seed difference subtracts what the seed does to both runs alike, so "
             "the shared luck cancels."),
            ("Two runs with the same seed meet the same object starts and begin from the "
             "same random rules.", True,
             "The seed fixes every random stream the runs share."),
            ("With the same seeds both variants give identical results, so any difference "
             "is due to the variant alone.", False,
             "The runs part ways as soon as the variants decide differently; pairing "
             "removes the seed's share of the spread, not all randomness."),
            ("The per-seed differences vary much less than the runs themselves, so their "
             "interval is narrower than one built from two independent means.", True,
             "Compare the spreads printed above."),
        ],
        rubric=["same seed: both variants get the same object starts and initial rules",
                "take the difference per seed, then its mean and interval",
                "the shared luck cancels: the differences spread less, so the interval is "
                "narrower than for two independent means"],
        points=[(("same seed", "same seeds", "same world", "same start", "same initial",
                  "identical start", "same object"),
                 "what do two runs with the same seed have in common?"),
                (("differ", "difference", "subtract", "pair"),
                 "what do you compute per seed before averaging?"),
                (("variance", "spread", "noise", "luck", "narrow", "cancel", "vary"),
                 "what does pairing remove, and what happens to the interval?")],
        min_words=20,
        hints=["Two runs with one seed share the world's object starts and every LCS's "
               "initial rules.",
               "Some seeds are easy for every variant, some hard. What happens to that "
               "seed-to-seed spread when you subtract per seed?"],
        solution_code=explain_source("answer", ["C", "E"], (
            "With the same seed both variants get the same world starts and the same "
            "initial rules, so we take the difference per seed; the luck of the seed "
            "cancels, the spread of the differences is much smaller than that of the runs, "
            "and the interval is narrow.")),
        wrong_answers=[
            explain_source("answer", ["B", "C"], "The luck of the seed does not cancel, it "
                           "adds up."),
            explain_source("answer", ["C", "D", "E"], "Same seeds, same results."),
            'answer = "because it is faster"'],
        explanation="With the same seed both variants meet the same object starts and begin "
                    "from the same random rules, so how hard the seed is affects both alike. "
                    "Taking the difference per seed cancels that shared luck: the differences "
                    "vary far less than the runs themselves, and the paired interval is much "
                    "narrower than comparing two independent means. It is also the honest "
                    "question: on the same problem, does the variant do better?"),
]
