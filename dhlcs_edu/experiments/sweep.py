"""Seed sweeps of a multiplexer experiment: many seeds in batched mode, and the
mean of eq. (1) with its confidence interval.

This is what ``dhlcs run FILE --seeds N`` prints, as a function returning a
plain record, for notebooks and scripts. Run k of the sweep is exactly the
single run with seed k (:mod:`dhlcs_edu.engine.batch`, through
:func:`dhlcs_edu.environments.multiplexer.run_batch`), so a sweep split into
chunks (for a progress bar) gives the same numbers as one batch.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine.performance import moving_window, proportion_correct
from dhlcs_edu.engine.store import ClassifierStore
from dhlcs_edu.environments.multiplexer import run_batch
from dhlcs_edu.errors import ParameterError, check_int
from dhlcs_edu.experiments.experiment import ENVIRONMENTS, Experiment, replace
from dhlcs_edu.experiments.statistics import CONFIDENCE, band, mean_ci


@dataclass(frozen=True)
class Sweep:
    """``correct[k, t]``: was move t of seed ``seeds[k]`` correct. ``final`` is eq. (1)
    at the end per seed; ``mean`` and ``ci`` (a ``confidence`` Student-t interval
    over the seeds) summarise it. ``stores[k]`` is seed k's final classifier store."""

    experiment: Experiment
    seeds: tuple[int, ...]
    correct: np.ndarray
    final: np.ndarray
    mean: float
    ci: tuple[float, float]
    stores: tuple[ClassifierStore, ...]
    confidence: float = CONFIDENCE

    def strongest(self, k: int = 0, keep: int = 5) -> list[tuple[str, float]]:
        """Seed ``seeds[k]``'s ``keep`` strongest rules as ``(rule text, strength)``."""
        store = self.stores[k]
        order = np.argsort(-store.strength, kind="stable")[:keep]
        return [(store.rule_text(int(i)), float(store.strength[i])) for i in order]

    def distinct_rules(self) -> np.ndarray:
        """How many different rules each seed's final store holds (the GA's diversity)."""
        return np.array([len(set(store.texts())) for store in self.stores])

    def curves(self) -> np.ndarray:
        """Eq. (1) per seed and cycle, shape (seeds, steps)."""
        return np.stack([proportion_correct(c) for c in self.correct])

    def windows(self, window: int | None = None) -> np.ndarray:
        """The moving-window proportion per seed and cycle (default: the experiment's)."""
        w = window or self.experiment.window
        return np.stack([moving_window(c, w) for c in self.correct])

    def band(self, windowed: bool = False, window: int | None = None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(mean, low, high) per cycle over the seeds, of eq. (1) or of the window."""
        curves = self.windows(window) if windowed else self.curves()
        lo, hi = band(curves, self.confidence)
        return curves.mean(axis=0), lo, hi

    def summary(self) -> dict:
        """JSON-able: the mean, the interval and every seed's final eq. (1)."""
        return {"proportion_correct": self.mean, "ci_low": self.ci[0], "ci_high": self.ci[1],
                "seeds": list(self.seeds), "steps": int(self.correct.shape[1]),
                "per_seed": {str(s): float(f) for s, f in
                             zip(self.seeds, self.final, strict=True)}}


def run_sweep(exp: Experiment, seeds: int | Sequence[int], steps: int | None = None,
              chunk: int = 16, progress: Callable[[int, int], None] | None = None,
              **changes) -> Sweep:
    """Run ``exp`` (a multiplexer experiment) with every seed, batched.

    ``seeds`` is a count N (seeds 0..N-1) or a list; ``steps`` overrides the
    experiment's; ``changes`` override any key (``bid_b1=1.0``). Seeds run
    ``chunk`` at a time and ``progress(done, total)`` is called after each chunk
    (for a progress bar); the result does not depend on ``chunk``.
    """
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        check_int("seeds", seeds, 1)
        seeds = range(seeds)
    if isinstance(seeds, str | bytes):
        raise ParameterError("seeds", seeds, "a count N >= 1 or a list of integers >= 0")
    seeds = tuple(check_int("seeds", s, 0) for s in seeds)
    if not seeds:
        raise ParameterError("seeds", [], "give at least one seed")
    check_int("chunk", chunk, 1)
    if steps is not None:
        changes["steps"] = steps
    if changes:
        exp = replace(exp, **changes)
    flags, stores = [], []
    for start in range(0, len(seeds), chunk):
        part = seeds[start:start + chunk]
        result = run_batch(exp.params, part, exp.steps, rules=exp.rules,
                           address_bits=ENVIRONMENTS[exp.environment])
        flags.append(result.correct)
        stores.extend(cs.store.copy() for cs in result.systems)
        if progress is not None:
            progress(start + len(part), len(seeds))
    correct = np.concatenate(flags)
    final = correct.mean(axis=1)
    return Sweep(exp, seeds, correct, final, float(final.mean()), mean_ci(final),
                 tuple(stores))
