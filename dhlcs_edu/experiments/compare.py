"""The paper's experiment (section VII, Figs. 4–8): every approach, many seeds.

Each (variant, seed) run is an independent job: a fresh controller, the same
seed for every variant (so the comparison is paired: the same world starts and
the same initial rules), ``steps`` controller steps. Jobs run on any
:class:`concurrent.futures.Executor` — local processes by default, or a
``dask.distributed`` cluster (``Client.get_executor()``) for classrooms that
outgrow one machine. Results do not depend on the executor or on job order.

Outputs (:func:`write_outputs`):

* ``performance.csv`` — eq. (1) and the moving window per cycle, variant and seed;
* ``performance.png`` — one curve per variant: the mean over seeds and a 95% band;
* ``summary.csv`` / ``summary.md`` — final performance with its 95% CI, and the
  paired difference to the baseline with its CI (Student t over seeds).
"""

from __future__ import annotations

import csv
import os
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dhlcs_edu.engine.performance import moving_window, proportion_correct
from dhlcs_edu.experiments.robot import RobotExperiment

CONFIDENCE = 0.95


def run_job(exp: RobotExperiment, variant: str, seed: int) -> tuple[str, int, np.ndarray]:
    """One run: the final-move correctness flags of every step (a top-level
    function, so process pools and dask workers can import it)."""
    controller = exp.controller(variant, seed)
    return variant, seed, controller.run(exp.steps)["final"]


@dataclass
class Comparison:
    """``correct[variant]``: (n_seeds, steps) flags, seeds in ``experiment.seeds`` order."""

    experiment: RobotExperiment
    correct: dict[str, np.ndarray]

    def curves(self, variant: str) -> np.ndarray:
        """Eq. (1) per seed and cycle, shape (n_seeds, steps)."""
        return np.stack([proportion_correct(c) for c in self.correct[variant]])

    def final(self, variant: str) -> np.ndarray:
        """Eq. (1) at the last step, one value per seed."""
        return self.correct[variant].mean(axis=1)

    def summary(self) -> list[dict]:
        """Per variant: mean final performance, its CI, and the paired difference
        to the baseline (when the baseline was run) with its CI."""
        rows = []
        base = self.final("baseline") if "baseline" in self.correct else None
        for v in self.experiment.variants:
            final = self.final(v)
            lo, hi = mean_ci(final)
            row = {"variant": v, "mean": float(final.mean()), "ci_low": lo, "ci_high": hi,
                   "seeds": len(final)}
            if base is not None and v != "baseline":
                diff = final - base
                dlo, dhi = mean_ci(diff)
                row.update(diff=float(diff.mean()), diff_low=dlo, diff_high=dhi)
            rows.append(row)
        return rows


def mean_ci(values: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Student-t confidence interval of the mean (the interval is the mean itself
    for a single value or zero spread)."""
    from scipy import stats

    values = np.asarray(values, dtype=float)
    m = float(values.mean())
    if len(values) < 2 or values.std() == 0:
        return m, m
    half = stats.t.ppf((1 + confidence) / 2, len(values) - 1) * stats.sem(values)
    return m - float(half), m + float(half)


def band(curves: np.ndarray, confidence: float = CONFIDENCE) -> tuple[np.ndarray, np.ndarray]:
    """Per-cycle t confidence band of the mean over seeds (rows)."""
    from scipy import stats

    m = curves.mean(axis=0)
    if len(curves) < 2:
        return m, m
    half = stats.t.ppf((1 + confidence) / 2, len(curves) - 1) * stats.sem(curves, axis=0)
    return m - half, m + half


def compare(exp: RobotExperiment, executor: Executor | None = None,
            progress: bool = True) -> Comparison:
    """Run every (variant, seed) job of ``exp`` on ``executor`` (default: a local
    process pool with ``exp.workers`` or all cores)."""
    from tqdm import tqdm

    own = executor is None
    if own:
        executor = ProcessPoolExecutor(max_workers=exp.workers or os.cpu_count() or 1)
    jobs = [(v, s) for v in exp.variants for s in exp.seeds]
    results: dict[tuple[str, int], np.ndarray] = {}
    try:
        futures = [executor.submit(run_job, exp, v, s) for v, s in jobs]
        bar = tqdm(total=len(futures), desc="runs", unit="run", disable=None if progress else True)
        for future in as_completed(futures):
            variant, seed, flags = future.result()
            results[(variant, seed)] = flags
            bar.update(1)
        bar.close()
    finally:
        if own:
            executor.shutdown()
    correct = {v: np.stack([results[(v, s)] for s in exp.seeds]) for v in exp.variants}
    return Comparison(exp, correct)


def write_csv(comparison: Comparison, path: Path) -> None:
    """``variant, seed, cycle, correct, performance, moving_window`` for every step."""
    exp = comparison.experiment
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "seed", "cycle", "correct", "performance", "moving_window"])
        for v in exp.variants:
            for seed, flags in zip(exp.seeds, comparison.correct[v], strict=True):
                perf, win = proportion_correct(flags), moving_window(flags, exp.window)
                cycles = range(1, len(flags) + 1)
                w.writerows(zip([v] * len(flags), [seed] * len(flags), cycles,
                                flags.astype(int), np.round(perf, 5), np.round(win, 5),
                                strict=True))


def identical_to(comparison: Comparison) -> dict[str, str]:
    """Variants whose every run equals an earlier variant's (e.g. E as printed and the
    baseline), so the plot can say so instead of hiding one curve under another."""
    same: dict[str, str] = {}
    variants = comparison.experiment.variants
    for k, v in enumerate(variants):
        for u in variants[:k]:
            if u not in same and np.array_equal(comparison.correct[v], comparison.correct[u]):
                same[v] = u
                break
    return same


def write_png(comparison: Comparison, path: Path) -> None:
    """Top: mean eq. (1) over seeds with its 95% band, one curve per variant.
    Bottom: the mean moving-window performance, which shows learning sooner."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    exp = comparison.experiment
    same = identical_to(comparison)
    fig = Figure(figsize=(9, 8), dpi=110)  # no pyplot: the caller's backend is untouched
    FigureCanvasAgg(fig)
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    x = np.arange(1, exp.steps + 1)
    for v in exp.variants:
        curves = comparison.curves(v)
        lo, hi = band(curves)
        style = (0, (2, 3)) if v in same else ("--" if v.endswith("-intended") else "-")
        label = f"{v} (identical to {same[v]})" if v in same else v
        (line,) = ax.plot(x, curves.mean(axis=0), linestyle=style, lw=1.6, label=label)
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.12, lw=0)
        windows = np.stack([moving_window(c, exp.window) for c in comparison.correct[v]])
        ax2.plot(x, windows.mean(axis=0), linestyle=style, lw=0.8, color=line.get_color())
    ax.set_ylabel("eq. (1): correct moves / total moves")
    ax.set_title(f"{exp.wiring} controller: mean of {len(exp.seeds)} seeds "
                 f"and {CONFIDENCE:.0%} band")
    ax2.set_ylabel(f"last {exp.window} moves (mean)")
    ax2.set_xlabel("cycle")
    for a in (ax, ax2):
        a.set_ylim(0, 1)
        a.grid(alpha=0.3)
    ax.legend(ncol=2, fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path)


def summary_markdown(rows: list[dict]) -> str:
    """The summary as a Markdown table (Student-t intervals over seeds; near 0 or 1 a
    t-interval of a proportion can extend past the [0, 1] range — we report it as is)."""
    lines = ["| variant | final eq. (1) | 95% CI | Δ vs baseline | 95% CI of Δ |",
             "|---|---|---|---|---|"]
    for r in rows:
        diff = (f"{r['diff']:+.4f} | [{r['diff_low']:+.4f}, {r['diff_high']:+.4f}]"
                if "diff" in r else "— | —")
        lines.append(f"| {r['variant']} | {r['mean']:.4f} | "
                     f"[{r['ci_low']:.4f}, {r['ci_high']:.4f}] | {diff} |")
    return "\n".join(lines)


def write_outputs(comparison: Comparison, directory: str | Path) -> dict[str, Path]:
    """Write the CSV, the PNG and the summary tables into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = {name: directory / name for name in
             ("performance.csv", "performance.png", "summary.csv", "summary.md")}
    write_csv(comparison, paths["performance.csv"])
    write_png(comparison, paths["performance.png"])
    rows = comparison.summary()
    keys = ["variant", "seeds", "mean", "ci_low", "ci_high", "diff", "diff_low", "diff_high"]
    with paths["summary.csv"].open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    paths["summary.md"].write_text(
        summary_markdown(rows) + "\n\nIntervals: Student t over the seeds (paired for Δ); "
        "near 0 or 1 they can extend past [0, 1] and are reported as computed.\n")
    return paths
