"""The record of the paper's experiment (section VII, Figs. 4–8) and what it reports.

:func:`~dhlcs_edu.experiments.jobs.compare` fills a :class:`Comparison` with the
per-step arrays of every (configuration, seed) run and of the reference policies on
the same seeds (the comparison is paired: the same world starts and the same initial
rules for every configuration). Per configuration the summary reports
(:meth:`Comparison.summary`):

* eq. (1) at the last step, the paper's measure (since the start: it hides what
  is happening now, so it is never reported alone);
* the performance over the last ``final_window`` steps, its worst seed, and the
  paired difference to the reference configuration (Student t over seeds,
  :mod:`dhlcs_edu.experiments.statistics`);
* the share of *exact* headings, of headings within one octant, and the mean
  heading error (octants) of the moves, so a policy that is always one octant off
  shows whatever the tolerance;
* catches per run, and as a share of the perfect robot's on the same seeds;
* the share of steps per behaviour (the trainer's: escaping, avoiding, chasing,
  approaching), the longest stretch without a move, each LCS's accuracy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine.performance import moving_window, proportion_correct
from dhlcs_edu.environments.robot.trainer import ACTIVITIES, NO_MOVE
from dhlcs_edu.experiments.robot import RobotExperiment
from dhlcs_edu.experiments.statistics import mean_ci

METRICS = ("final", "heading_error", "activity", "caught")
"""The per-step arrays every run and reference returns; the rest are per-LCS."""


def longest_still(heading_error: np.ndarray) -> int:
    """The longest stretch of consecutive steps without a move."""
    still = np.concatenate([[False], heading_error == NO_MOVE, [False]])
    edges = np.flatnonzero(np.diff(still.astype(np.int8)))
    return int((edges[1::2] - edges[::2]).max()) if len(edges) else 0



@dataclass
class Comparison:
    """``runs[label][key]``: (n_seeds, steps) arrays, seeds in ``experiment.seeds``
    order; ``references[policy]`` likewise. ``correct[label]`` is ``runs[label]["final"]``."""

    experiment: RobotExperiment
    runs: dict[str, dict[str, np.ndarray]]
    references: dict[str, dict[str, np.ndarray]]

    @property
    def correct(self) -> dict[str, np.ndarray]:
        return {label: arrays["final"] for label, arrays in self.runs.items()}

    def arrays(self, label: str) -> dict[str, np.ndarray]:
        return self.runs[label] if label in self.runs else self.references[label]

    def curves(self, label: str) -> np.ndarray:
        """Eq. (1) per seed and cycle, shape (n_seeds, steps)."""
        return np.stack([proportion_correct(c) for c in self.arrays(label)["final"]])

    def windows(self, label: str, key: str = "final") -> np.ndarray:
        """The windowed curve (``experiment.window``) per seed, shape (n_seeds, steps)."""
        return np.stack([moving_window(c, self.experiment.window)
                         for c in self.arrays(label)[key]])

    def exact_windows(self, label: str) -> np.ndarray:
        """The windowed share of exact headings per seed, shape (n_seeds, steps)."""
        return np.stack([moving_window(e == 0, self.experiment.window)
                         for e in self.arrays(label)["heading_error"]])

    def final(self, label: str) -> np.ndarray:
        """Eq. (1) at the last step, one value per seed."""
        return self.arrays(label)["final"].mean(axis=1)

    def last(self, label: str, key: str = "final") -> np.ndarray:
        """Performance over the last ``final_window`` steps, one value per seed."""
        return self.arrays(label)[key][:, -self.experiment.final_window:].mean(axis=1)

    def lcs_names(self, label: str) -> list[str]:
        return [k for k in self.arrays(label) if k not in METRICS]

    def row(self, label: str, kind: str) -> dict:
        """The summary of one configuration or reference (see the module docstring)."""
        a = self.arrays(label)
        final, last = self.final(label), self.last(label)
        lo, hi = mean_ci(final)
        llo, lhi = mean_ci(last)
        error = a["heading_error"]
        n = self.experiment.final_window
        recent = error[:, -n:]
        moved = recent != NO_MOVE
        catches = a["caught"].sum(axis=1)
        row = {"variant": label, "kind": kind, "seeds": len(final),
               "mean": float(final.mean()), "ci_low": lo, "ci_high": hi,
               "last": float(last.mean()), "last_low": llo, "last_high": lhi,
               "last_min": float(last.min()),
               "exact": float((recent == 0).mean()),
               "within_one": float(((recent == 0) | (recent == 1)).mean()),
               "heading_error": float(recent[moved].mean()) if moved.any() else math.nan,
               "catches": float(catches.mean()),
               "longest_still": max(longest_still(e) for e in error)}
        if "perfect" in self.references:
            ceiling = self.references["perfect"]["caught"].sum(axis=1)
            row["catch_share"] = float(catches.sum() / max(1, ceiling.sum()))
        shares = np.bincount(a["activity"].ravel(), minlength=len(ACTIVITIES)) / a[
            "activity"].size
        row.update({f"share_{name}": float(s) for name, s in zip(ACTIVITIES, shares,
                                                                 strict=True)})
        row["lcs"] = {name: float(self.last(label, name).mean())
                      for name in self.lcs_names(label)}
        return row

    def summary(self) -> list[dict]:
        """Per configuration, then per reference: the row of :meth:`row`, plus, for the
        configurations, the paired differences to ``experiment.reference_label`` of
        eq. (1) (``diff``) and of the last-window performance (``last_diff``)."""
        exp = self.experiment
        base = exp.reference_label
        rows = []
        for label in exp.labels:
            row = self.row(label, "run")
            if label != base:
                diff = self.final(label) - self.final(base)
                dlo, dhi = mean_ci(diff)
                ldiff = self.last(label) - self.last(base)
                llo, lhi = mean_ci(ldiff)
                row.update(diff=float(diff.mean()), diff_low=dlo, diff_high=dhi,
                           last_diff=float(ldiff.mean()), last_diff_low=llo,
                           last_diff_high=lhi)
            rows.append(row)
        rows += [self.row(policy, "reference") for policy in self.references]
        return rows
