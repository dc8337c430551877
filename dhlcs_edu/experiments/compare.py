"""The paper's experiment (section VII, Figs. 4–8): every approach, many seeds,
measured honestly.

Each (configuration, seed) run is an independent job: a fresh controller, the
same seed for every configuration (so the comparison is paired: the same world
starts and the same initial rules), ``steps`` controller steps. The reference
policies (:mod:`dhlcs_edu.environments.robot.references`: random = the floor,
perfect = the ceiling, always-45°-off = the sloppy robot, always-90°-off = a
consistently wrong policy) run on the
same layout and seeds. Jobs run on any :class:`concurrent.futures.Executor` —
local processes by default, or a ``dask.distributed`` cluster
(``Client.get_executor()``). Results do not depend on the executor or on job order.

Per configuration the summary reports (:meth:`Comparison.summary`):

* eq. (1) at the last step, the paper's measure (since the start: it hides what
  is happening now, so it is never reported alone);
* the performance over the last ``final_window`` steps, its worst seed, and the
  paired difference to the reference configuration (Student t over seeds);
* the share of *exact* headings, of headings within one octant, and the mean
  heading error (octants) of the moves, so a policy that is always one octant off
  shows whatever the tolerance;
* catches per run, and as a share of the perfect robot's on the same seeds;
* the share of steps per behaviour (the trainer's: escaping, avoiding, chasing,
  approaching), the longest stretch without a move, each LCS's accuracy.

Outputs (:func:`write_outputs`): ``performance.png`` (eq. (1), the windowed curve
and the windowed exact headings with 95% bands, references included), ``lcs-accuracy.png`` (each LCS's
windowed accuracy per configuration), ``performance.csv`` (the curves every
``CSV_STRIDE`` steps, per configuration and seed), ``summary.csv``, ``summary.md``.
"""

from __future__ import annotations

import csv
import math
import multiprocessing
import os
import queue
import signal
import threading
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dhlcs_edu.engine.performance import moving_window, proportion_correct
from dhlcs_edu.environments.robot.batch import run_controllers
from dhlcs_edu.environments.robot.hierarchy import WIRINGS
from dhlcs_edu.environments.robot.references import run_reference
from dhlcs_edu.environments.robot.trainer import ACTIVITIES, NO_MOVE
from dhlcs_edu.experiments.progress import Interrupted, Progress
from dhlcs_edu.experiments.robot import RobotExperiment

CONFIDENCE = 0.95
CSV_STRIDE = 100
"""``performance.csv`` keeps every 100th step of each curve (the full per-step table
of a 20,000-step experiment would be millions of rows)."""
METRICS = ("final", "heading_error", "activity", "caught")
"""The per-step arrays every run and reference returns; the rest are per-LCS."""


PROGRESS_EVERY = 100
"""A worker of the local pool reports its job's progress every 100 lockstep steps."""
TABLE_BUDGET = 384 * 2**20
"""A lockstep job's tables of every message (:mod:`~dhlcs_edu.environments.robot.batch`)
stay within 384 MiB: a wiring whose LCSs read 12 bits (flat, monolithic) runs fewer
seeds per job."""
TABLE_BYTES = 10
"""Bytes per (message, rule) entry of those tables: two masks and a float."""
_REPORTS = None
"""In a worker of :func:`compare`'s own pool: the queue its jobs report progress to."""


def _worker_init(reports) -> None:
    """A worker of :func:`compare`'s pool: Ctrl-C is the parent's to handle (it cancels
    the queued jobs and ends the workers), and progress goes to ``reports``."""
    global _REPORTS
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _REPORTS = reports


def batch_job(exp: RobotExperiment, wiring: str, runs: Sequence[tuple[str, str]],
              seeds: Sequence[int], job: int = -1
              ) -> list[tuple[str, int, dict[str, np.ndarray]]]:
    """The runs of every ``(label, variant)`` of ``runs`` with every seed, all in one
    lockstep batch (:func:`run_controllers`: the approaches may differ): for each, exactly
    ``exp.controller(variant, seed, wiring).run(exp.steps)``, computed faster (a
    top-level function, so process pools and dask workers can import it). In a worker
    of :func:`compare`'s pool, ``(job, steps done)`` goes to its progress queue every
    :data:`PROGRESS_EVERY` steps."""
    keys = [(label, s) for label, _ in runs for s in seeds]
    controllers = [exp.controller(variant, s, wiring) for _, variant in runs for s in seeds]
    reports = _REPORTS
    progress = None if reports is None else (lambda t: reports.put((job, t)))
    return [(label, s, arrays) for (label, s), arrays in zip(
        keys, run_controllers(controllers, exp.steps, progress, PROGRESS_EVERY),
        strict=True)]


def batch_jobs(exp: RobotExperiment, workers: int) -> list[tuple[tuple, int]]:
    """The lockstep jobs of ``exp``: per wiring, every variant in one batch, the seeds
    split into at most ``exp.batch`` per job, into at least ``workers`` jobs where there
    are seeds enough (so every worker process has one), and into batches whose tables
    fit :data:`TABLE_BUDGET`. Each as ``(arguments of :func:`batch_job`, runs)``; the
    results do not depend on the split."""
    size = max(1, min(exp.batch, math.ceil(len(exp.seeds) / max(1, workers))))
    jobs = []
    for w in exp.wirings:
        runs = tuple((label, v) for label, wiring, v in exp.runs() if wiring == w)
        per_seed = len(runs) * sum((1 << cs.store.condition_length) * cs.store.n
                                   for cs in exp.controller(wiring=w).systems.values())
        fits = max(1, TABLE_BUDGET // (TABLE_BYTES * per_seed))
        for chunk in _chunks(exp.seeds, min(size, fits)):
            jobs.append(((exp, w, runs, chunk), len(runs) * len(chunk)))
    return jobs


def reference_job(exp: RobotExperiment, policy: str,
                  seed: int) -> list[tuple[str, int, dict[str, np.ndarray]]]:
    """One run of a reference policy on the experiment's layout and seed (a list of
    one, like :func:`batch_job`'s)."""
    return [(policy, seed, run_reference(policy, seed, exp.steps, exp.load_layout(),
                                         exp.heading_tolerance, WIRINGS[exp.wiring]))]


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


def mean_ci(values: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Student-t confidence interval of the mean (the interval is the mean itself
    for a single value or zero spread)."""
    values = np.asarray(values, dtype=float)
    m = float(values.mean())
    if len(values) < 2 or values.std() == 0:
        return m, m
    half = _t_quantile(confidence, len(values) - 1) * _sem(values)
    return m - float(half), m + float(half)


def band(curves: np.ndarray, confidence: float = CONFIDENCE) -> tuple[np.ndarray, np.ndarray]:
    """Per-cycle t confidence band of the mean over seeds (rows)."""
    m = curves.mean(axis=0)
    if len(curves) < 2:
        return m, m
    half = _t_quantile(confidence, len(curves) - 1) * _sem(curves)
    return m - half, m + half


def _t_quantile(confidence: float, df: int) -> float:
    """Student t's two-sided quantile, ``scipy.stats.t.ppf((1 + c) / 2, df)``, from
    ``scipy.special`` (the same function underneath; importing scipy.stats costs
    seconds in every notebook kernel)."""
    from scipy.special import stdtrit

    return float(stdtrit(df, (1 + confidence) / 2))


def _sem(values: np.ndarray) -> np.ndarray:
    """The standard error of the mean over axis 0 (``scipy.stats.sem``: ddof = 1)."""
    return values.std(axis=0, ddof=1) / np.sqrt(len(values))


def compare(exp: RobotExperiment, executor: Executor | None = None,
            progress: bool = True, estimate: bool | None = None) -> Comparison:
    """Run every (configuration, seed) job of ``exp`` and its references on
    ``executor`` (default: a local process pool with ``exp.workers`` or all cores).

    ``progress``: a bar of the steps done (per block of lockstep steps inside each
    job on the local pool; per finished job elsewhere) with an ETA, and one line with
    the estimated duration of a long run (``estimate``, default: as ``progress``). A Ctrl-C (KeyboardInterrupt) cancels the
    queued jobs, ends the local pool's worker processes and raises :class:`Interrupted`
    with the number of runs finished."""
    own = executor is None
    reports = None
    workers = exp.workers or os.cpu_count() or 1
    if own:
        context = multiprocessing.get_context()
        reports = context.Queue()
        executor = ProcessPoolExecutor(max_workers=workers,
                                       mp_context=context, initializer=_worker_init,
                                       initargs=(reports,))
    results: dict[tuple[str, int], dict[str, np.ndarray]] = {}
    refs: dict[tuple[str, int], dict[str, np.ndarray]] = {}
    jobs = [(batch_job, fargs, n) for fargs, n in batch_jobs(exp, workers)]
    jobs += [(reference_job, (exp, p, s), 1) for p in exp.references for s in exp.seeds]
    total = sum(n for _, _, n in jobs)
    bar = Progress(total * exp.steps, "step", "runs", bar=progress,
                   estimate=progress if estimate is None else estimate)
    bar.note(f"0/{total} runs")
    steps_done = [0] * len(jobs)  # per job, in steps x seeds
    futures: dict = {}
    try:
        for k, (fn, fargs, _) in enumerate(jobs):
            extra = (k,) if fn is batch_job else ()
            futures[executor.submit(fn, *fargs, *extra)] = k
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            for job, t in _drain(reports):
                n = jobs[job][2] * t
                bar.advance(n - steps_done[job])
                steps_done[job] = max(steps_done[job], n)
            for future in done:
                k = futures[future]
                for label, seed, arrays in future.result():
                    (refs if label in exp.references and label not in exp.labels
                     else results)[(label, seed)] = arrays
                bar.advance(jobs[k][2] * exp.steps - steps_done[k])
                steps_done[k] = jobs[k][2] * exp.steps
                bar.note(f"{len(results) + len(refs)}/{total} runs")
    except BaseException as err:  # a Ctrl-C, or a job that failed: the rest would be waste
        bar.close()
        for future in futures:
            future.cancel()
        if own:
            with _no_interrupts():  # a second Ctrl-C must not leave workers behind
                _end_pool(executor)
            own = False
        if isinstance(err, KeyboardInterrupt):
            raise Interrupted(len(results) + len(refs), total, "runs") from None
        raise
    finally:
        bar.close()
        if own:
            executor.shutdown()
    return Comparison(exp, _stack(results, exp.labels, exp.seeds),
                      _stack(refs, exp.references, exp.seeds))


def _drain(reports) -> list[tuple[int, int]]:
    """Every progress report waiting in the queue (none without a queue)."""
    out = []
    while reports is not None:
        try:
            out.append(reports.get_nowait())
        except queue.Empty:
            break
    return out


@contextmanager
def _no_interrupts():
    """SIGINT ignored inside the block (only the main thread can set handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _end_pool(executor: ProcessPoolExecutor) -> None:
    """Cancel the pool's queued jobs and end its worker processes now (SIGTERM, then
    SIGKILL after a second), without waiting for the running jobs. Python 3.14 has
    ``terminate_workers()`` for this; before it, the pool's process table is the way."""
    processes = list((getattr(executor, "_processes", None) or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=1)
        if p.is_alive():
            p.kill()
            p.join(timeout=1)


def _chunks(seeds: Sequence[int], size: int) -> list[tuple[int, ...]]:
    """``seeds`` in consecutive groups of ``size`` (the last may be shorter)."""
    return [tuple(seeds[i:i + size]) for i in range(0, len(seeds), size)]


def _stack(results, labels, seeds) -> dict[str, dict[str, np.ndarray]]:
    out = {}
    for label in labels:
        per_seed = [results[(label, s)] for s in seeds]
        out[label] = {k: np.stack([r[k] for r in per_seed]) for k in per_seed[0]}
    return out


def write_csv(comparison: Comparison, path: Path) -> None:
    """Every ``CSV_STRIDE``-th step of each configuration's and reference's curves:
    eq. (1), the windowed performance, the windowed share of exact headings, and
    each LCS's windowed accuracy (``lcs_<name>``, empty where a wiring lacks it)."""
    exp = comparison.experiment
    labels = list(exp.labels) + list(comparison.references)
    names = sorted({n for label in labels for n in comparison.lcs_names(label)})
    steps = np.arange(CSV_STRIDE, exp.steps + 1, CSV_STRIDE) - 1
    if exp.steps % CSV_STRIDE:
        steps = np.append(steps, exp.steps - 1)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "seed", "cycle", "performance", "windowed", "exact_windowed",
                    *(f"lcs_{n}" for n in names)])
        for label in labels:
            a = comparison.arrays(label)
            perf = comparison.curves(label)[:, steps]
            win = comparison.windows(label)[:, steps]
            exact = np.stack([moving_window(e == 0, exp.window)
                              for e in a["heading_error"]])[:, steps]
            lcs = {n: comparison.windows(label, n)[:, steps] for n in names if n in a}
            for k, seed in enumerate(exp.seeds):
                for j, t in enumerate(steps):
                    w.writerow([label, seed, t + 1, f"{perf[k, j]:.5f}", f"{win[k, j]:.5f}",
                                f"{exact[k, j]:.5f}",
                                *(f"{lcs[n][k, j]:.5f}" if n in lcs else "" for n in names)])


def identical_to(comparison: Comparison) -> dict[str, str]:
    """Configurations whose every run equals an earlier one's (e.g. E as printed and
    the baseline), so the plot can say so instead of hiding one curve under another."""
    same: dict[str, str] = {}
    labels = comparison.experiment.labels
    correct = comparison.correct
    for k, v in enumerate(labels):
        for u in labels[:k]:
            if u not in same and np.array_equal(correct[v], correct[u]):
                same[v] = u
                break
    return same


def _figure(size):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=110)  # no pyplot: the caller's backend is untouched
    FigureCanvasAgg(fig)
    return fig


def write_png(comparison: Comparison, path: Path) -> None:
    """Top: mean eq. (1) over seeds with its 95% band, one curve per configuration.
    Bottom: the mean windowed performance with its band, and the references (grey)."""
    exp = comparison.experiment
    same = identical_to(comparison)
    fig = _figure((9, 10.5))
    ax, ax2, ax3 = fig.subplots(3, 1, sharex=True)
    x = np.arange(1, exp.steps + 1)
    for v in exp.labels:
        style = (0, (2, 3)) if v in same else ("--" if v.endswith("-intended") else "-")
        label = f"{v} (identical to {same[v]})" if v in same else v
        curves = comparison.curves(v)
        lo, hi = band(curves)
        (line,) = ax.plot(x, curves.mean(axis=0), linestyle=style, lw=1.4, label=label)
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.12, lw=0)
        windows = comparison.windows(v)
        lo, hi = band(windows)
        ax2.plot(x, windows.mean(axis=0), linestyle=style, lw=1.0, color=line.get_color())
        ax2.fill_between(x, lo, hi, color=line.get_color(), alpha=0.10, lw=0)
        exact = comparison.exact_windows(v)
        lo, hi = band(exact)
        ax3.plot(x, exact.mean(axis=0), linestyle=style, lw=1.0, color=line.get_color())
        ax3.fill_between(x, lo, hi, color=line.get_color(), alpha=0.10, lw=0)
    greys = {"random": "0.55", "perfect": "0.2", "lookup": "0.35", "octant-off": "0.45",
             "wrong": "0.75"}
    dashes = {"octant-off": "-.", "lookup": (0, (4, 4))}
    for policy in comparison.references:
        values = (comparison.curves(policy), comparison.windows(policy),
                  comparison.exact_windows(policy))
        for a, v in zip((ax, ax2, ax3), values, strict=True):
            a.plot(x, v.mean(axis=0), color=greys.get(policy, "0.5"), lw=0.9,
                   linestyle=dashes.get(policy, ":"),
                   label=f"reference: {policy}" if a is ax else None)
    ax.set_ylabel("eq. (1): correct moves / total moves")
    ax.set_title(f"{' vs '.join(exp.wirings)} controller: mean of {len(exp.seeds)} seeds "
                 f"and {CONFIDENCE:.0%} band")
    ax2.set_ylabel(f"eq. (1), last {exp.window} moves")
    ax3.set_ylabel(f"exact headings, last {exp.window}")
    ax3.set_xlabel("cycle")
    ax.text(0.01, 0.02, judged_text(exp), transform=ax.transAxes, fontsize=7, va="bottom")
    for a in (ax, ax2, ax3):
        a.set_ylim(-0.02, 1.02)
        a.grid(alpha=0.3)
    ax.legend(ncol=3, fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path)


def write_lcs_png(comparison: Comparison, path: Path) -> None:
    """One panel per configuration: each LCS's windowed accuracy (mean over seeds)."""
    exp = comparison.experiment
    labels = exp.labels
    cols = min(3, len(labels))
    rows = math.ceil(len(labels) / cols)
    fig = _figure((4 * cols, 2.6 * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False))
    x = np.arange(1, exp.steps + 1)
    for ax, label in zip(axes.ravel(), labels, strict=False):
        for name in comparison.lcs_names(label):
            ax.plot(x, comparison.windows(label, name).mean(axis=0), lw=0.9, label=name)
        ax.plot(x, comparison.windows(label).mean(axis=0), lw=1.2, color="black",
                linestyle="--", label="final move")
        ax.set_title(label, fontsize=9)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="lower right")
    for ax in axes.ravel()[len(labels):]:
        ax.set_visible(False)
    fig.suptitle(f"each LCS's accuracy against its own trainer target "
                 f"(last {exp.window} cycles, mean of {len(exp.seeds)} seeds)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)


def _ci(lo: float, hi: float, sign: str = "") -> str:
    return f"[{lo:{sign}.3f}, {hi:{sign}.3f}]"


def summary_markdown(rows: list[dict], final_window: int = 1000) -> str:
    """Two Markdown tables: performance (with paired differences) and behaviour."""
    n = f"{final_window:,}"
    base = next((r["variant"] for r in rows if r["kind"] == "run" and "diff" not in r), "")
    lines = [f"| variant | eq. (1) at the end | 95% CI | last {n} steps | 95% CI | "
             f"worst seed | Δ last {n} vs {base} | 95% CI of Δ | Δ eq. (1) | 95% CI of Δ |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = r["variant"] if r["kind"] == "run" else f"*reference: {r['variant']}*"
        diff = (f"{r['last_diff']:+.3f} | {_ci(r['last_diff_low'], r['last_diff_high'], '+')}"
                f" | {r['diff']:+.3f} | {_ci(r['diff_low'], r['diff_high'], '+')}"
                if "diff" in r else "— | — | — | —")
        lines.append(f"| {name} | {r['mean']:.3f} | {_ci(r['ci_low'], r['ci_high'])} | "
                     f"{r['last']:.3f} | {_ci(r['last_low'], r['last_high'])} | "
                     f"{r['last_min']:.3f} | {diff} |")
    lines += ["", f"| variant | exact headings (last {n}) | within one octant | "
              "mean heading error (octants) | "
              "catches per run | of the perfect robot's | escaping / avoiding / chasing / "
              "approaching | longest stretch without a move | each LCS right "
              f"(last {n}) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = r["variant"] if r["kind"] == "run" else f"*reference: {r['variant']}*"
        shares = " / ".join(f"{r['share_' + a]:.2f}" for a in ACTIVITIES)
        lcs = ", ".join(f"{k} {v:.3f}" for k, v in r["lcs"].items()) or "—"
        share = f"{r['catch_share']:.0%}" if "catch_share" in r else "—"
        lines.append(f"| {name} | {r['exact']:.3f} | {r['within_one']:.3f} | "
                     f"{r['heading_error']:.2f} | "
                     f"{r['catches']:.1f} | {share} | {shares} | {r['longest_still']} | "
                     f"{lcs} |")
    return "\n".join(lines)


SUMMARY_KEYS = ["variant", "kind", "seeds", "mean", "ci_low", "ci_high", "last", "last_low",
                "last_high", "last_min", "diff", "diff_low", "diff_high", "last_diff",
                "last_diff_low", "last_diff_high", "exact", "within_one", "heading_error", "catches",
                "catch_share", "longest_still", *(f"share_{a}" for a in ACTIVITIES), "lcs"]


def write_outputs(comparison: Comparison, directory: str | Path) -> dict[str, Path]:
    """Write the CSVs, the two PNGs and the summary tables into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = {name: directory / name for name in
             ("performance.csv", "performance.png", "lcs-accuracy.png", "summary.csv",
              "summary.md", "seeds.csv")}
    write_csv(comparison, paths["performance.csv"])
    write_seeds_csv(comparison, paths["seeds.csv"])
    write_png(comparison, paths["performance.png"])
    write_lcs_png(comparison, paths["lcs-accuracy.png"])
    rows = comparison.summary()
    with paths["summary.csv"].open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=SUMMARY_KEYS)
        w.writeheader()
        w.writerows({**r, "lcs": " ".join(f"{k}={v:.4f}" for k, v in r["lcs"].items())}
                    for r in rows)
    exp = comparison.experiment
    paths["summary.md"].write_text(
        summary_markdown(rows, exp.final_window) +
        f"\n\n{len(exp.seeds)} seeds x {exp.steps:,} steps. {judged_text(exp)} "
        f"{LEGEND} Intervals: Student t over the "
        "seeds (paired for Δ); near 0 or 1 they can extend past [0, 1] and are reported as "
        "computed. References run on the same layout and seeds.\n")
    return paths


def write_seeds_csv(comparison: Comparison, path: Path) -> None:
    """One row per configuration or reference and seed: eq. (1) at the end, the last
    ``final_window`` steps, exact headings and catches. Small enough to commit beside a
    summary, and each row is one run, so a single re-run checks it (tests/test_docs.py)."""
    exp = comparison.experiment
    n = exp.final_window
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "seed", "eq1_end", f"last_{n}", f"exact_last_{n}", "catches"])
        for label in (*exp.labels, *comparison.references):
            a = comparison.arrays(label)
            for k, seed in enumerate(exp.seeds):
                w.writerow([label, seed, f"{a['final'][k].mean():.6f}",
                            f"{a['final'][k, -n:].mean():.6f}",
                            f"{(a['heading_error'][k, -n:] == 0).mean():.6f}",
                            int(a["caught"][k].sum())])


LEGEND = ("A catch: the robot reached the moving object before the object reached the "
          "goal; a loss: the object reached the goal first. The perfect robot's catches "
          "are the reference (what the trainer's behaviours catch; in a short run another "
          "policy can catch more by chance).")
"""What the catches column counts, printed under every summary."""


def judged_text(exp: RobotExperiment) -> str:
    """What eq. (1) counts as a correct move in ``exp``, in one sentence."""
    tol = exp.heading_tolerance
    if tol == 0:
        return "A correct move (eq. (1)) is the trainer's own heading, exactly."
    return (f"A correct move (eq. (1)) is a heading within {tol} octant{'s' * (tol > 1)} "
            f"({45 * tol}°) of the trainer's: a robot always {45 * tol}° off scores 1.0 on "
            "eq. (1), so read the exact headings beside it.")
