"""Widget for notebook 09: the five-LCS controller stepped one move at a time
(:mod:`dhlcs_edu.teaching.lessons.controller` steps it and lays out each step's record).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.environments.robot.controller import Controller
from dhlcs_edu.experiments.robot import RobotExperiment
from dhlcs_edu.teaching.lessons.controller import render_step
from dhlcs_edu.teaching.widgets import demo

MAX_STEPS = 10000
"""The slider's range; a jump of many steps runs without records (several thousand
steps per second), so a jump stays near a second."""


def controller_stepper(approach: str = "baseline", wiring: str = "hierarchical",
                       seed: int = 0, experiment: RobotExperiment | None = None
                       ) -> widgets.VBox:
    """A Step button, a Play control and a step slider (linked with ``widgets.link``)
    over one controller. Moving the slider back replays from the start (same seed,
    same run). Controls: ``steps``; plus ``box.play``, ``box.step_button``, ``box.jump``
    and ``box.state`` (``"controller"``: the live controller, ``"record"``: the last
    step's record)."""
    exp = experiment or RobotExperiment()
    state: dict = {}

    def fresh() -> Controller:
        import dataclasses
        return dataclasses.replace(exp, wiring=wiring).controller(approach, seed)

    slider = widgets.IntSlider(value=0, min=0, max=MAX_STEPS, description="steps done",
                               continuous_update=False,
                               layout=widgets.Layout(width="480px"))
    box = demo({"steps": slider}, lambda steps: render_step(state, steps, fresh))
    play = widgets.Play(value=0, min=0, max=MAX_STEPS, step=1, interval=400,
                        description="play")
    widgets.link((play, "value"), (slider, "value"))
    step_button = widgets.Button(description="Step", icon="step-forward")
    step_button.on_click(lambda _: setattr(slider, "value", min(MAX_STEPS, slider.value + 1)))
    jump = widgets.Button(description="+500 steps", icon="fast-forward")
    jump.on_click(lambda _: setattr(slider, "value", min(MAX_STEPS, slider.value + 500)))
    box.children = (widgets.HBox([step_button, play, jump]), *box.children)
    box.play, box.step_button, box.jump = play, step_button, jump
    box.state = state
    return box
