"""The experiment's outputs: curves and summaries written for people to read.

:func:`write_outputs` writes, from a :class:`~dhlcs_edu.experiments.comparison.Comparison`:
``performance.png`` (eq. (1), the windowed curve and the windowed exact headings with
95% bands, references included), ``lcs-accuracy.png`` (each LCS's windowed accuracy per
configuration), ``performance.csv`` (the curves every ``CSV_STRIDE`` steps, per
configuration and seed), ``seeds.csv`` (one row per run), ``summary.csv`` and
``summary.md``. Figures are drawn with matplotlib, imported only when one is drawn (the
core never imports it).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from dhlcs_edu.engine.performance import moving_window
from dhlcs_edu.environments.robot.trainer import ACTIVITIES
from dhlcs_edu.experiments.comparison import Comparison
from dhlcs_edu.experiments.robot import RobotExperiment
from dhlcs_edu.experiments.statistics import CONFIDENCE, band

CSV_STRIDE = 100
"""``performance.csv`` keeps every 100th step of each curve (the full per-step table
of a 20,000-step experiment would be millions of rows)."""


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


PLOT_POINTS = 2000
"""At most about this many points of each curve are drawn (every k-th step, the first and
the last always): a figure 1,000 pixels wide shows no more, and drawing all 20,000 steps of
some hundred curves and bands took seconds. The CSV and the tables keep every step."""


def plotted_steps(steps: int) -> np.ndarray:
    """The 0-based steps drawn of a ``steps``-step curve (:data:`PLOT_POINTS`)."""
    every = max(1, steps // PLOT_POINTS)
    return np.unique(np.r_[0, np.arange(every - 1, steps, every), steps - 1])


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
    at = plotted_steps(exp.steps)
    x = at + 1
    for v in exp.labels:
        style = (0, (2, 3)) if v in same else ("--" if v.endswith("-intended") else "-")
        label = f"{v} (identical to {same[v]})" if v in same else v
        curves = comparison.curves(v)[:, at]
        lo, hi = band(curves)
        (line,) = ax.plot(x, curves.mean(axis=0), linestyle=style, lw=1.4, label=label)
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.12, lw=0)
        windows = comparison.windows(v)[:, at]
        lo, hi = band(windows)
        ax2.plot(x, windows.mean(axis=0), linestyle=style, lw=1.0, color=line.get_color())
        ax2.fill_between(x, lo, hi, color=line.get_color(), alpha=0.10, lw=0)
        exact = comparison.exact_windows(v)[:, at]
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
            a.plot(x, v[:, at].mean(axis=0), color=greys.get(policy, "0.5"), lw=0.9,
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
    at = plotted_steps(exp.steps)
    x = at + 1
    for ax, label in zip(axes.ravel(), labels, strict=False):
        for name in comparison.lcs_names(label):
            ax.plot(x, comparison.windows(label, name).mean(axis=0)[at], lw=0.9, label=name)
        ax.plot(x, comparison.windows(label).mean(axis=0)[at], lw=1.2, color="black",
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
    summary, and each row is one run, so a single re-run checks it (tests/experiments/test_docs.py)."""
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
