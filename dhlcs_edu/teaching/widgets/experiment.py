"""Widget for notebook 10: explore finished runs of the paper's experiment
(:mod:`dhlcs_edu.teaching.lessons.experiment` computes and renders the view).
"""

from __future__ import annotations

from collections.abc import Mapping

import ipywidgets as widgets
import numpy as np

from dhlcs_edu.teaching.lessons.experiment import correctness_flags, render_comparison
from dhlcs_edu.teaching.widgets import demo


def comparison_explorer(runs: Mapping[str, Mapping[str, np.ndarray]] | Mapping[str, np.ndarray],
                        seeds, baseline: str = "baseline", window: int = 500) -> widgets.VBox:
    """Pick a variant and a measure; see it against ``baseline`` on the same seeds.

    ``runs`` is what :func:`~dhlcs_edu.experiments.paired.run_variants` returned (or
    a mapping from variant to its ``(n_seeds, steps)`` correctness flags). Controls:
    ``variant``, ``how`` ("last" or "final"), ``last`` (steps)."""
    flags = correctness_flags(runs, baseline)
    steps = next(iter(flags.values())).shape[1]
    others = [v for v in flags if v != baseline] or [baseline]
    controls = {
        "variant": widgets.Dropdown(options=others, value=others[0], description="variant"),
        "how": widgets.ToggleButtons(options=[("last steps", "last"), ("eq. (1)", "final")],
                                     value="last", description="measure"),
        "last": widgets.IntSlider(value=min(1000, steps), min=1, max=steps,
                                  step=max(1, steps // 100), description="last steps",
                                  continuous_update=False),
    }

    def render(variant: str, how: str, last: int):
        return render_comparison(flags, baseline, list(seeds), variant, how, last,
                                 min(window, steps))

    return demo(controls, render)
