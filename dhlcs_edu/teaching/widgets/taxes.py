"""Widget for notebook 03: three rules' strengths under the taxes
(:mod:`dhlcs_edu.teaching.lessons.taxes` computes and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons.taxes import (
    ROLES,
    cycles_until_below,
    render_taxes,
    steady_state,
    strength_history,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["tax_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "ROLES", "cycles_until_below", "steady_state", "strength_history"]


def tax_explorer(scheme: str = "paper", tax_bid: float = 0.01, tax_life: float = 0.001,
                 cycles: int = 1000, reward: float = 22.5) -> widgets.VBox:
    """Pick the tax scheme and rates; watch three rules' strengths over the cycles.

    Controls: ``scheme``, ``tax_bid``, ``tax_life``, ``cycles``, ``reward``.
    """
    style = dict(continuous_update=False, style={"description_width": "initial"})
    controls = {
        "scheme": widgets.ToggleButtons(options=["paper", "goldberg"], value=scheme,
                                        description="scheme"),
        "tax_bid": widgets.FloatSlider(value=tax_bid, min=0, max=0.1, step=0.005,
                                       readout_format=".3f", description="Tax_bid", **style),
        "tax_life": widgets.FloatSlider(value=tax_life, min=0, max=0.02, step=0.0005,
                                        readout_format=".4f", description="Tax_life", **style),
        "cycles": widgets.IntSlider(value=cycles, min=10, max=3000, step=10,
                                    description="cycles", **style),
        "reward": widgets.FloatSlider(value=reward, min=0, max=45, step=2.5,
                                      description="reward R", **style),
    }
    return demo(controls, render_taxes)
