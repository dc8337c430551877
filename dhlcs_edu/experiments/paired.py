"""Paired comparisons for students: two variants on the same seeds, in this process.

:mod:`dhlcs_edu.experiments.jobs` runs the paper's whole experiment on a
process pool. This module is its small, in-process companion for notebooks: it
runs a few (variant, seed) jobs one after another, so an approach you
registered in your session (:func:`dhlcs_edu.engine.approaches.register`) is
used as it is, and it reports what a comparison needs: the per-seed measure of
each variant and the **paired** difference with its 95% confidence interval
(Student t over the seeds; the same seed gives both variants the same world
starts and the same initial rules, so the difference cancels the luck of the
seed).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Integral

import numpy as np

from dhlcs_edu.engine.performance import moving_window
from dhlcs_edu.environments.robot.references import REFERENCES
from dhlcs_edu.environments.robot.wiring import WIRINGS
from dhlcs_edu.errors import ParameterError, check_choice, check_int, suggestion
from dhlcs_edu.experiments.robot import DEFAULT_BATCH, RobotExperiment
from dhlcs_edu.experiments.statistics import CONFIDENCE, mean_ci

MEASURES = ("last", "final")
"""``"last"``: correct moves over the last ``last`` steps (what the robot does now);
``"final"``: eq. (1) at the last step (the paper's measure, since the start)."""


@dataclass(frozen=True)
class PairedDifference:
    """``a − b`` per seed, its mean and the t confidence interval of the mean."""

    mean: float
    low: float
    high: float
    differences: tuple[float, ...]
    confidence: float = CONFIDENCE

    @property
    def n(self) -> int:
        return len(self.differences)

    @property
    def excludes_zero(self) -> bool:
        """Is 0 outside the interval (a difference the seeds can tell from none)?"""
        return self.low > 0 or self.high < 0

    def __str__(self) -> str:
        return (f"{self.mean:+.4f}, {self.confidence:.0%} CI [{self.low:+.4f}, "
                f"{self.high:+.4f}] over {self.n} seeds")


def paired_difference(a: Sequence[float], b: Sequence[float],
                      confidence: float = CONFIDENCE) -> PairedDifference:
    """The paired difference ``a − b`` of two measures taken on the same seeds."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1 or len(a) == 0:
        raise ParameterError("a, b (shapes)", (a.shape, b.shape),
                             "a and b must be two equally long, non-empty lists of "
                             "per-seed values, in the same seed order")
    diff = a - b
    low, high = mean_ci(diff, confidence)
    return PairedDifference(float(diff.mean()), low, high, tuple(diff.tolist()), confidence)


def run_variants(variants: Sequence[str], seeds: Sequence[int], steps: int,
                 experiment: RobotExperiment | None = None, wiring: str | None = None,
                 progress: bool = False) -> dict[str, dict[str, np.ndarray]]:
    """Run every (variant, seed) in this process; ``out[variant][key]`` is an
    ``(n_seeds, steps)`` array of :meth:`Controller.run`'s per-step results
    (``"final"``: the move was correct, one array per LCS, ...). ``experiment``
    gives everything else (default: the shipped robot defaults). A variant's seeds
    run in lockstep (:func:`~dhlcs_edu.experiments.jobs.batch_job`, the paper
    experiment's job): the results of one run per seed, faster."""
    from dhlcs_edu.experiments.jobs import batch_job

    exp = _experiment(experiment, wiring, seeds, steps)
    return _run_jobs(variants, seeds, lambda v, group: batch_job(
        exp, exp.wiring, ((v, v),), group), "runs", progress)


def run_references(policies: Sequence[str], seeds: Sequence[int], steps: int,
                   experiment: RobotExperiment | None = None, wiring: str | None = None,
                   progress: bool = False) -> dict[str, dict[str, np.ndarray]]:
    """The reference policies (``"random"``: the floor, ``"perfect"``: the ceiling,
    ``"octant-off"``: always 45° off, ``"wrong"``: always 90° off) on the same layout
    and seeds as :func:`run_variants`; ``out[policy][key]`` is an ``(n_seeds, steps)``
    array. ``experiment`` and ``wiring`` as for :func:`run_variants`: give both the same
    ``wiring`` (the "lookup" policy imitates that controller). Each seed's policies run
    as one :func:`~dhlcs_edu.experiments.jobs.reference_job`, the paper experiment's."""
    from dhlcs_edu.experiments.jobs import reference_job

    exp = _experiment(experiment, wiring, seeds, steps)
    for policy in policies:
        check_choice("reference", policy, REFERENCES)
    policies = tuple(policies)
    bar = _bar(progress, len(policies) * len(seeds), "references")
    results: dict[str, list[dict[str, np.ndarray]]] = {p: [] for p in policies}
    for seed in seeds:
        for policy, _, arrays in reference_job(exp, policies, seed):
            results[policy].append(arrays)
        if bar is not None:
            bar.update(len(policies))
    return _stacked(results, bar)


def _experiment(experiment: RobotExperiment | None, wiring: str | None,
                seeds: Sequence[int], steps: int) -> RobotExperiment:
    """``experiment`` (default: the shipped robot defaults) with ``steps`` and with
    ``wiring`` in place of its own wirings, once ``seeds``, ``steps`` and ``wiring`` are
    checked."""
    _check_seeds(seeds)
    check_int("steps", steps, 1)
    exp = dataclasses.replace(experiment or RobotExperiment(), steps=steps)
    if wiring is None:
        return exp
    check_choice("wiring", wiring, list(WIRINGS))
    return dataclasses.replace(exp, wiring=wiring, wirings=(wiring,))


def _check_seeds(seeds: Sequence[int]) -> list[int]:
    """``seeds`` as a list, if it is a non-empty list of integers >= 0."""
    seeds = list(seeds)
    if not seeds or not all(isinstance(s, Integral) and not isinstance(s, bool) and s >= 0
                            for s in seeds):
        raise ParameterError("seeds", seeds, "a non-empty list of integers >= 0")
    return seeds


def _run_jobs(names: Sequence[str], seeds: Sequence[int], run, desc: str,
              progress: bool) -> dict[str, dict[str, np.ndarray]]:
    """``run(name, seeds)`` (a list of ``(name, seed, per-step arrays)``, one per seed)
    for every name, in groups of :data:`~dhlcs_edu.experiments.robot.DEFAULT_BATCH`
    seeds, with an optional progress bar; the per-step arrays of each name stacked over
    the seeds."""
    bar = _bar(progress, len(names) * len(seeds), desc)
    seeds = list(seeds)
    results: dict[str, list[dict[str, np.ndarray]]] = {n: [] for n in names}
    for name in names:
        for start in range(0, len(seeds), DEFAULT_BATCH):
            group = seeds[start:start + DEFAULT_BATCH]
            results[name].extend(arrays for _, _, arrays in run(name, group))
            if bar is not None:
                bar.update(len(group))
    return _stacked(results, bar)


def _bar(progress: bool, total: int, desc: str):
    """A progress bar of ``total`` runs, or None."""
    if not progress:
        return None
    from tqdm.auto import tqdm
    return tqdm(total=total, desc=desc, unit="run")


def _stacked(results: dict[str, list[dict[str, np.ndarray]]],
             bar) -> dict[str, dict[str, np.ndarray]]:
    """Each name's per-step arrays stacked over its seeds (the bar closed)."""
    if bar is not None:
        bar.close()
    return {n: {key: np.stack([r[key] for r in runs]) for key in runs[0]}
            for n, runs in results.items()}


def measure(correct: np.ndarray, how: str = "last", last: int = 1000) -> np.ndarray:
    """One value per seed from ``(n_seeds, steps)`` correctness flags (see :data:`MEASURES`)."""
    _check_measure(how, last)
    correct = np.asarray(correct, dtype=float)
    return correct[:, -last:].mean(axis=1) if how == "last" else correct.mean(axis=1)


def _check_measure(how: str, last: int) -> None:
    if how not in MEASURES:
        raise ParameterError("how", how, "the measure: one of " + ", ".join(MEASURES)
                             + suggestion(str(how), MEASURES))
    if not isinstance(last, Integral) or isinstance(last, bool) or last < 1:
        raise ParameterError("last", last, "a number of steps >= 1 (the window at the end "
                             "of each run that the \"last\" measure averages)")


def windowed(correct: np.ndarray, window: int) -> np.ndarray:
    """The windowed performance curve of every seed (rows)."""
    return np.stack([moving_window(c, window) for c in np.asarray(correct)])


@dataclass(frozen=True)
class PairedComparison:
    """Variant ``a`` against ``b`` on the same seeds."""

    a: str
    b: str
    seeds: tuple[int, ...]
    values_a: tuple[float, ...]
    values_b: tuple[float, ...]
    difference: PairedDifference
    how: str
    correct_a: np.ndarray = None
    """``(n_seeds, steps)``: was each move of ``a`` correct (for learning curves)."""
    correct_b: np.ndarray = None

    def __str__(self) -> str:
        return (f"{self.a} − {self.b} ({self.how}): {self.difference}; means "
                f"{np.mean(self.values_a):.4f} vs {np.mean(self.values_b):.4f}")


def compare_paired(a: str, b: str = "baseline", seeds: Sequence[int] = range(10),
                   steps: int = 20000, how: str = "last", last: int = 1000,
                   experiment: RobotExperiment | None = None, wiring: str | None = None,
                   progress: bool = False) -> PairedComparison:
    """Run variants ``a`` and ``b`` on the same ``seeds`` and compare them, paired
    (``experiment`` and ``wiring`` as for :func:`run_variants`)."""
    _check_measure(how, last)
    seeds = tuple(int(s) for s in _check_seeds(seeds))
    runs = run_variants([a, b], seeds, steps, experiment, wiring, progress=progress)
    va = measure(runs[a]["final"], how, last)
    vb = measure(runs[b]["final"], how, last)
    return PairedComparison(a, b, seeds, tuple(va.tolist()), tuple(vb.tolist()),
                            paired_difference(va, vb), how, runs[a]["final"], runs[b]["final"])
