"""Lesson of notebook 07: the paper's five approaches over a classifier store.

The thresholds, the eligible rules and the matching pool come from
:mod:`dhlcs_edu.engine.approaches` (``Approach.threshold_over``, ``eligible_over``,
``pool``, ``specificity_statistics``, ``threshold_table``); the stores are the
engine's ``random_store``, as the robot's LCSs start. These functions only lay
it out.
"""

from __future__ import annotations

import html
import math

import numpy as np

from dhlcs_edu.engine.approaches import (
    APPROACHES,
    specificity_statistics,
    threshold_table,
)
from dhlcs_edu.engine.store import ClassifierStore, random_store
from dhlcs_edu.teaching.lessons import error_html, table_html
from dhlcs_edu.teaching.plots import PALETTE, new_figure

SHOWN = 12
"""How many pool members the explorer lists by name."""


def robot_store(condition_length: int, n_rules: int = 164, p_hash: float = 0.5,
                seed: int = 0) -> ClassifierStore:
    """A random store as a robot LCS starts (4-bit action, strength 50)."""
    return random_store(n_rules, (condition_length,), 4, p_hash, 50.0,
                        np.random.default_rng(seed))


def _fmt(t: float) -> str:
    return "∞" if t == math.inf else "NaN" if math.isnan(t) else f"{t:.4f}"


def approaches_table_html(store: ClassifierStore, names=None) -> str:
    """Every approach's threshold over ``store`` and how many rules it would admit."""
    rows = [[r["name"], r["printed"], r["comparison"], _fmt(r["threshold"]),
             f"{r['eligible']} / {r['n']}"] for r in threshold_table(store, names)]
    return table_html(["approach", "printed condition", "σ ? t", "threshold t",
                       "admitted if matched"], rows)


def render_approach(approach: str, condition_length: int, n_rules: int, p_hash: float,
                    seed: int, message: str) -> tuple[str, object] | str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.approaches.approach_explorer`."""
    store = robot_store(condition_length, n_rules, p_hash, seed)
    a = APPROACHES[approach]
    stats = specificity_statistics(store)
    t = a.threshold_over(store)
    eligible = a.eligible_over(store)
    fig, ax = new_figure()
    levels = np.arange(condition_length + 1) / condition_length
    counts = [(store.specificity == v).sum() for v in levels]
    admitted = [(eligible & (store.specificity == v)).sum() for v in levels]
    ax.bar(levels, counts, width=0.6 / condition_length, color="#d0d7de", label="rules")
    ax.bar(levels, admitted, width=0.6 / condition_length, color=PALETTE[2],
           label="admitted if matched")
    if math.isfinite(t):
        ax.axvline(t, color=PALETTE[1], ls="--", label=f"threshold {t:.4f}")
    ax.set_xlabel("specificity σ")
    ax.set_ylabel("rules")
    ax.set_title(f"approach {approach}: σ {a.comparison} t over {n_rules} random rules")
    ax.legend(fontsize=8)
    text = (f"<p><b>{html.escape(approach)}</b>: {html.escape(a.printed)}</p>"
            f"<p>Step 2 over the store: Mean_#(σ) = {_fmt(stats.mean_with_hash)} "
            f"({stats.n_with_hash} rules with '#'), Mean(σ) = {_fmt(stats.mean)}, "
            f"STDEV(σ) = {stats.stdev:.4f}; {stats.n_all_hash} all-'#' rules. Threshold "
            f"t = <b>{_fmt(t)}</b>: {int(eligible.sum())} of {n_rules} rules can enter "
            f"the pool.</p><p><i>{html.escape(a.summary)}</i></p>")
    bits = message.strip()
    if len(bits) != condition_length or set(bits) - {"0", "1"}:
        return (text + error_html(f"message {message!r}: give {condition_length} bits of 0/1 "
                                  "to see its matching pool"), fig)
    pool = a.pool(store, int(bits, 2))
    baseline = APPROACHES["baseline"].pool(store, int(bits, 2))
    listed = ", ".join(f"{store.rule_text(int(i))} (σ {store.specificity[i]:.2f})"
                       for i in pool[:SHOWN]) + (" …" if len(pool) > SHOWN else "")
    return (text + f"<p>Message <code>{bits}</code>: {len(baseline)} rules match, "
            f"<b>{len(pool)}</b> enter the matching pool{': ' + listed if len(pool) else ''}"
            f".</p>" + ("" if len(pool) else error_html(
                "the pool is empty: no auction, no action (Params.empty_pool = 'no_winner')")),
            fig)
