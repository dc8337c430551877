"""Widget for notebook 06: Goldberg's rule sets as a small seed sweep
(:mod:`dhlcs_edu.teaching.lessons.default_hierarchy` runs the sweep and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons.default_hierarchy import (
    PLAIN,
    RULE_SETS,
    WEIGHTED,
    render_hierarchy,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["hierarchy_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "PLAIN", "WEIGHTED"]


def hierarchy_explorer(rule_set: str = "default hierarchy", specificity_bids: bool = True,
                       bid_noise: float = 0.075, seeds: int = 8, steps: int = 2000
                       ) -> widgets.VBox:
    """Goldberg's 6-multiplexer rule sets as a small seed sweep: switch the
    specificity-weighted bids off and on, change the bid noise and the number of
    seeds; see eq. (1) with its CI, the curves and the strongest rules.

    Controls: ``rule_set``, ``specificity_bids``, ``bid_noise``, ``seeds`` (``steps``
    is fixed when the widget is built; seeds × steps is capped at
    :data:`~dhlcs_edu.teaching.lessons.default_hierarchy.MAX_WIDGET_WORK` so a change stays well under a second).
    """
    slider = dict(continuous_update=False, style={"description_width": "initial"})
    controls = {
        "rule_set": widgets.ToggleButtons(options=list(RULE_SETS), value=rule_set,
                                          description="rules"),
        "specificity_bids": widgets.Checkbox(value=specificity_bids,
                                             description="specificity-weighted bids"),
        "bid_noise": widgets.FloatSlider(value=bid_noise, min=0.0, max=0.3, step=0.025,
                                         description="bid noise", readout_format=".3f",
                                         **slider),
        "seeds": widgets.IntSlider(value=seeds, min=2, max=16, description="seeds", **slider),
    }
    return demo(controls, lambda **v: render_hierarchy(steps=steps, **v))
