"""Widget for notebook 07: pick an approach and a random store, see its threshold and
matching pool (:mod:`dhlcs_edu.teaching.lessons.approaches` computes and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.teaching.lessons.approaches import (
    approaches_table_html,
    render_approach,
    robot_store,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["approach_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "approaches_table_html", "robot_store"]


def approach_explorer(approach: str = "A", condition_length: int = 8, n_rules: int = 164,
                      p_hash: float = 0.5, seed: int = 0, message: str = "00000000"
                      ) -> widgets.VBox:
    """Pick an approach and a random store (condition length, size, p_hash, seed);
    see step 2's statistics and threshold, which σ levels pass step 4, and the
    matching pool of one message.

    Controls: ``approach``, ``condition_length``, ``n_rules``, ``p_hash``, ``seed``,
    ``message``.
    """
    slider = dict(continuous_update=False, style={"description_width": "initial"})
    controls = {
        "approach": widgets.Dropdown(options=list(APPROACHES), value=approach,
                                     description="approach"),
        "condition_length": widgets.IntSlider(value=condition_length, min=2, max=12,
                                              description="condition bits", **slider),
        "n_rules": widgets.IntSlider(value=n_rules, min=2, max=400, description="rules",
                                     **slider),
        "p_hash": widgets.FloatSlider(value=p_hash, min=0.0, max=1.0, step=0.05,
                                      description="p_hash", **slider),
        "seed": widgets.IntSlider(value=seed, min=0, max=99, description="seed", **slider),
        "message": widgets.Text(value=message, description="message"),
    }

    def keep_message_length(change):
        bits = controls["message"].value.strip()
        n = change["new"]
        controls["message"].value = (bits + "0" * n)[:n]

    controls["condition_length"].observe(keep_message_length, names="value")
    return demo(controls, render_approach)
