"""Lesson of notebook 06: default hierarchies on Goldberg's 6-multiplexer.

Every number comes from a batched seed sweep of the engine
(:func:`dhlcs_edu.experiments.sweep.run_sweep`) on the shipped experiment files
``experiments/goldberg_default_hierarchy.toml`` and ``goldberg_perfect.toml``;
these functions only choose the settings and lay the result out.
"""

from __future__ import annotations

import html

from dhlcs_edu.experiments.sweep import Sweep, run_sweep
from dhlcs_edu.teaching.lessons import table_html
from dhlcs_edu.teaching.plots_sweep import sweep_curves
from dhlcs_edu.teaching.sweeps import shipped_experiment

RULE_SETS = {"default hierarchy": "goldberg_default_hierarchy",
             "perfect rules": "goldberg_perfect"}
"""The two rule sets of the explorer and their experiment files."""
WEIGHTED = {"bid_b1": 0.25, "bid_b2": 0.75}
"""Goldberg's specificity-weighted bid (0.125 per position on 6 bits = 0.75 on σ)."""
PLAIN = {"bid_b1": 1.0, "bid_b2": 0.0}
"""The paper's bid C_bid·S."""
MAX_WIDGET_WORK = 40_000
"""Seed-cycles one render may run (about 0.2 s batched on this machine)."""


def hierarchy_sweep(rule_set: str, specificity_bids: bool, bid_noise: float, seeds: int,
                    steps: int) -> Sweep:
    """A seed sweep of one of :data:`RULE_SETS` with weighted or plain bids."""
    exp = shipped_experiment(RULE_SETS[rule_set])
    bids = WEIGHTED if specificity_bids else PLAIN
    return run_sweep(exp, seeds, steps=steps, bid_noise=bid_noise, **bids)


def render_hierarchy(rule_set: str, specificity_bids: bool, bid_noise: float, seeds: int,
                     steps: int) -> tuple[str, object]:
    """The view of :func:`~dhlcs_edu.teaching.widgets.default_hierarchy.hierarchy_explorer`."""
    seeds = max(2, min(seeds, MAX_WIDGET_WORK // steps))
    s = hierarchy_sweep(rule_set, specificity_bids, bid_noise, seeds, steps)
    bids = WEIGHTED if specificity_bids else PLAIN
    last = s.windows()[:, -1]
    top = s.strongest(0, keep=7)
    rows = [[html.escape(r), f"{v:.3f}"] for r, v in top]
    label = f"{rule_set}, {'weighted' if specificity_bids else 'plain'} bids"
    fig = sweep_curves({label: s}, references={"random policy": 0.5}, ylim=(0.3, 1.02))
    return (f"<p><b>{label}</b>: bid = C_bid·(b1 + b2·σ)·S with b1 = {bids['bid_b1']:g}, "
            f"b2 = {bids['bid_b2']:g}; bid noise σ = {bid_noise:g}. {seeds} seeds × {steps} "
            f"cycles, batched.</p><p>eq. (1) at the end: <b>{s.mean:.4f}</b>, 95% CI "
            f"[{s.ci[0]:.4f}, {s.ci[1]:.4f}]; last {s.experiment.window} moves: "
            f"{last.mean():.3f} (mean over seeds).</p>"
            "<p>Seed 0's strongest rules at the end:</p>"
            + table_html(["rule", "strength"], rows), fig)
