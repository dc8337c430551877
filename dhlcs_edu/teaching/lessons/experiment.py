"""Lesson of notebook 10: finished runs of the paper's experiment, one variant
against the baseline.

Nothing is re-run: the view reads the ``(n_seeds, steps)`` correctness arrays of
:func:`dhlcs_edu.experiments.paired.run_variants` and shows one variant against the
baseline on the same seeds: both learning curves and the paired difference of the
chosen measure with its 95% CI (:func:`~dhlcs_edu.experiments.paired.paired_difference`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from dhlcs_edu.experiments.paired import measure, paired_difference
from dhlcs_edu.teaching.lessons import table_html
from dhlcs_edu.teaching.plots_robot import learning_curves


def correctness_flags(runs: Mapping[str, Mapping[str, np.ndarray]] | Mapping[str, np.ndarray],
                      baseline: str) -> dict[str, np.ndarray]:
    """Variant -> its ``(n_seeds, steps)`` correctness flags, from what
    :func:`~dhlcs_edu.experiments.paired.run_variants` returned (its ``"final"`` flags)
    or from the flags themselves; ValueError when ``baseline`` was not run."""
    flags = {v: (r["final"] if isinstance(r, Mapping) else np.asarray(r))
             for v, r in runs.items()}
    if baseline not in flags:
        raise ValueError(f"baseline = {baseline!r} was not run (runs: {', '.join(flags)})")
    return flags


def render_comparison(runs: Mapping[str, np.ndarray], baseline: str, seeds, variant: str,
                      how: str, last: int, window: int) -> tuple[str, object]:
    """The view of :func:`~dhlcs_edu.teaching.widgets.experiment.comparison_explorer`."""
    a, b = runs[variant], runs[baseline]
    last = max(1, min(last, a.shape[1]))
    va, vb = measure(a, how, last), measure(b, how, last)
    diff = paired_difference(va, vb)
    what = f"the last {last} steps" if how == "last" else "eq. (1) at the end"
    if variant == baseline:
        verdict = "the baseline against itself: the difference is 0 on every seed"
    elif np.array_equal(a, b):
        verdict = f"{variant}'s runs are identical to the baseline's, move for move"
    elif diff.excludes_zero:
        verdict = (f"{variant} is {'better' if diff.mean > 0 else 'worse'} than the baseline "
                   "on these seeds (the interval excludes 0)")
    else:
        verdict = "these seeds cannot tell the two apart (the interval contains 0)"
    rows = [[s, f"{x:.3f}", f"{y:.3f}", f"{x - y:+.3f}"]
            for s, x, y in zip(seeds, va, vb, strict=True)]
    fig = learning_curves({variant: a, baseline: b} if variant != baseline else {variant: a},
                          window, title=f"{variant} against {baseline}")
    return (f"<p><b>{variant} − {baseline}</b>, {what}: {diff}.<br>{verdict}.</p>"
            + table_html(["seed", variant, baseline, "difference"], rows), fig)
