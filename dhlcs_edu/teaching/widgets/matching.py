"""Widgets for notebook 01: edit a condition or a rule set and watch the engine
match it (:mod:`dhlcs_edu.teaching.lessons.matching` computes and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons.matching import (
    FIG2_HOMOMORPHIC,
    FIG2_QUASI,
    coverage,
    render_matching,
    render_rule_set,
    system_answer,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["matching_explorer", "rule_set_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "FIG2_HOMOMORPHIC", "FIG2_QUASI", "coverage", "system_answer"]


def matching_explorer(condition: str = "1#0", message: str = "100") -> widgets.VBox:
    """Edit a condition, toggle the message bits, watch the match and σ.

    Controls: ``condition`` (text) and ``bit0``, ``bit1``, ... (toggle buttons,
    position 0 is the leftmost bit).
    """
    controls: dict[str, widgets.Widget] = {
        "condition": widgets.Text(value=condition, description="condition",
                                  continuous_update=True)}
    for i, b in enumerate(message):
        controls[f"bit{i}"] = widgets.ToggleButton(value=b == "1", description=f"bit {i}: {b}",
                                                   layout=widgets.Layout(width="80px"))

    def render(condition: str, **bits: bool) -> str:
        msg = "".join("1" if bits[f"bit{i}"] else "0" for i in range(len(bits)))
        for i, b in enumerate(msg):
            controls[f"bit{i}"].description = f"bit {i}: {b}"
        return render_matching(condition, msg)

    box = demo(controls, render)
    bits = widgets.HBox([controls[f"bit{i}"] for i in range(len(message))])
    box.children = (widgets.VBox([controls["condition"], bits]),) + box.children[1:]
    return box


def rule_set_explorer(rules: list[str] | None = None, message1: str = "00",
                      message2: str = "00") -> widgets.VBox:
    """Edit a two-condition rule set (Fig. 2), pick the two messages, watch which
    rules match, who wins the auction and what the set answers on all 16 pairs.

    Controls: ``rules_text`` (one rule per line), ``message1``, ``message2``
    (dropdowns) and ``specificity_bids`` (checkbox).
    """
    pairs = ["00", "01", "10", "11"]
    controls = {
        "rules_text": widgets.Textarea(value="\n".join(rules or FIG2_QUASI),
                                       description="rules", rows=5),
        "message1": widgets.Dropdown(options=pairs, value=message1, description="message 1"),
        "message2": widgets.Dropdown(options=pairs, value=message2, description="message 2"),
        "specificity_bids": widgets.Checkbox(value=True, description="specificity-weighted bids",
                                             indent=False, layout=widgets.Layout(width="auto")),
    }
    return demo(controls, render_rule_set)
