"""The paper's experiment (section VII, Figs. 4–8), under its former single name.

The experiment lives in four modules: :mod:`~dhlcs_edu.experiments.jobs` (the jobs,
the pool, progress and interrupts, :func:`compare`),
:mod:`~dhlcs_edu.experiments.comparison` (the :class:`Comparison` record and its
summary), :mod:`~dhlcs_edu.experiments.statistics` (the t intervals) and
:mod:`~dhlcs_edu.experiments.reports` (the CSV, PNG and Markdown writers). This module
re-exports their names, so ``from dhlcs_edu.experiments.compare import compare,
mean_ci`` in a notebook, a script or the course notes keeps working; the kit itself
imports from the modules above.
"""

from dhlcs_edu.experiments.comparison import METRICS, Comparison, longest_still
from dhlcs_edu.experiments.jobs import (
    PROGRESS_EVERY,
    batch_job,
    compare,
    plan_jobs,
    reference_job,
)
from dhlcs_edu.experiments.reports import (
    CSV_STRIDE,
    LEGEND,
    SUMMARY_KEYS,
    identical_to,
    judged_text,
    summary_markdown,
    write_csv,
    write_lcs_png,
    write_outputs,
    write_png,
    write_seeds_csv,
)
from dhlcs_edu.experiments.statistics import CONFIDENCE, band, mean_ci

__all__ = ["CONFIDENCE", "CSV_STRIDE", "LEGEND", "METRICS", "PROGRESS_EVERY", "SUMMARY_KEYS",
           "Comparison", "band", "batch_job", "compare", "identical_to", "judged_text",
           "longest_still", "mean_ci", "plan_jobs", "reference_job", "summary_markdown",
           "write_csv", "write_lcs_png", "write_outputs", "write_png", "write_seeds_csv"]
