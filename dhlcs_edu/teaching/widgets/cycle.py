"""Widget for notebook 04: one execution cycle, phase by phase
(:mod:`dhlcs_edu.teaching.lessons.cycle` runs the cycle and renders each phase).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons.cycle import (
    STEPS,
    WORKED_RULES,
    WORKED_STRENGTHS,
    cycle_records,
    render_phase,
    stepper_phases,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["cycle_stepper",
           # re-exported: notebooks copied before the lessons split import them from here
           "STEPS", "cycle_records"]


def cycle_stepper(rules=WORKED_RULES, strengths=WORKED_STRENGTHS, message: str = "10",
                  correct_action: int | None = 1) -> widgets.VBox:
    """Step through one cycle of the engine phase by phase: a ``phase`` slider and a
    Play button (linked with ``widgets.link``, so Python can set it too), a message
    dropdown, the tax scheme, the bucket brigade (with a previous winner) on or off.

    Controls: ``phase``, ``message``, ``scheme``, ``bucket_brigade``; ``box.play``
    (the Play widget) drives ``phase``.
    """
    n = len(rules[0].split(":")[0])
    messages = [format(m, f"0{n}b") for m in range(2 ** n)]
    phase = widgets.IntSlider(value=0, min=0, max=len(STEPS) - 1, description="step",
                              readout=False)
    play = widgets.Play(value=0, min=0, max=len(STEPS) - 1, interval=1200,
                        description="play")
    widgets.link((play, "value"), (phase, "value"))
    controls = {
        "phase": phase,
        "message": widgets.Dropdown(options=messages, value=message, description="message"),
        "scheme": widgets.ToggleButtons(options=["paper", "goldberg"], value="paper",
                                        description="taxes"),
        "bucket_brigade": widgets.Checkbox(value=False, description="bucket brigade, with "
                                           "rule 1 as the previous winner", indent=False,
                                           layout=widgets.Layout(width="auto")),
    }
    cache: dict = {}

    def render(phase, message, scheme, bucket_brigade):
        key = (message, scheme, bucket_brigade)
        if key not in cache:
            cache[key] = stepper_phases(rules, strengths, message, correct_action, scheme,
                                        bucket_brigade)
        return render_phase(cache[key], phase, rules)

    box = demo(controls, render)
    box.children = (widgets.HBox([play, phase]),) + tuple(
        c for c in box.children[0].children if c is not phase) + box.children[1:]
    box.play = play
    return box
