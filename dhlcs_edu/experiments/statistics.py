"""Confidence intervals over seeds: Student t, as the paper's comparisons need them.

A seed is one independent run; the mean over the seeds and its t interval (or, per
cycle, its band) say how far the luck of the seeds could move the mean.
:func:`mean_ci` serves the summaries and the paired differences
(:mod:`dhlcs_edu.experiments.paired`), :func:`band` the learning curves.
"""

from __future__ import annotations

from numbers import Real

import numpy as np

from dhlcs_edu.errors import ParameterError

CONFIDENCE = 0.95
"""The confidence of every interval and band the kit reports."""


def mean_ci(values: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Student-t confidence interval of the mean (the interval is the mean itself
    for a single value or zero spread)."""
    values = np.asarray(values, dtype=float)
    _check(confidence, values.shape, "values")
    m = float(values.mean())
    if len(values) < 2 or values.std() == 0:
        return m, m
    half = _t_quantile(confidence, len(values) - 1) * _sem(values)
    return m - float(half), m + float(half)


def band(curves: np.ndarray, confidence: float = CONFIDENCE) -> tuple[np.ndarray, np.ndarray]:
    """Per-cycle t confidence band of the mean over seeds (rows)."""
    curves = np.asarray(curves)
    _check(confidence, curves.shape[:1], "curves")
    m = curves.mean(axis=0)
    if len(curves) < 2:
        return m, m
    half = _t_quantile(confidence, len(curves) - 1) * _sem(curves)
    return m - half, m + half


def _check(confidence, shape: tuple[int, ...], name: str) -> None:
    """An interval needs a confidence in (0, 1) and at least one value."""
    if not isinstance(confidence, Real) or isinstance(confidence, bool) or not (
            0 < confidence < 1):
        raise ParameterError("confidence", confidence, "a probability in (0, 1), e.g. 0.95")
    if not shape or shape[0] == 0:
        raise ParameterError(f"{name} (shape)", shape, "at least one value (one per seed)")


def _t_quantile(confidence: float, df: int) -> float:
    """Student t's two-sided quantile, ``scipy.stats.t.ppf((1 + c) / 2, df)``, from
    ``scipy.special`` (the same function underneath; importing scipy.stats costs
    seconds in every notebook kernel)."""
    from scipy.special import stdtrit

    return float(stdtrit(df, (1 + confidence) / 2))


def _sem(values: np.ndarray) -> np.ndarray:
    """The standard error of the mean over axis 0 (``scipy.stats.sem``: ddof = 1)."""
    return values.std(axis=0, ddof=1) / np.sqrt(len(values))
