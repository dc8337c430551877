"""Widget for notebook 02: bids and win probabilities of an auction
(:mod:`dhlcs_edu.teaching.lessons.auction` computes and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons.auction import (
    render_auction,
    rule_bids,
    two_rule_win_probability,
    win_probabilities,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["auction_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "rule_bids", "two_rule_win_probability", "win_probabilities"]


def auction_explorer(rules: tuple[str, ...] = ("00;00:00", "##;##:11"),
                     strengths: tuple[float, ...] = (50.0, 50.0), c_bid: float = 0.45,
                     b1: float = 1.0, b2: float = 0.0, noise: float = 0.0) -> widgets.VBox:
    """Sliders for C_bid, b1, b2 and the bid noise; text boxes for the rules and their
    strengths. Shows every bid and the probability that each rule wins.

    Controls: ``rules_text``, ``strengths_text``, ``c_bid``, ``b1``, ``b2``, ``noise``.
    """
    slider = dict(continuous_update=False, readout_format=".3f",
                  style={"description_width": "initial"})
    controls = {
        "rules_text": widgets.Text(value=" ".join(rules), description="rules"),
        "strengths_text": widgets.Text(value=" ".join(f"{s:g}" for s in strengths),
                                       description="strengths"),
        "c_bid": widgets.FloatSlider(value=c_bid, min=0.05, max=1.0, step=0.05,
                                     description="C_bid", **slider),
        "b1": widgets.FloatSlider(value=b1, min=0.0, max=1.0, step=0.05, description="b1",
                                  **slider),
        "b2": widgets.FloatSlider(value=b2, min=0.0, max=1.0, step=0.05, description="b2",
                                  **slider),
        "noise": widgets.FloatSlider(value=noise, min=0.0, max=40.0, step=0.5,
                                     description="bid noise σ_noise", **slider),
    }
    return demo(controls, render_auction)
