"""Widgets for notebook 09: the five-LCS controller stepped one move at a time.

The controller (:class:`~dhlcs_edu.environments.robot.hierarchy.Controller`) does
every step and returns a :class:`~dhlcs_edu.environments.robot.hierarchy.StepRecord`;
the view lays the record out: the world (``render_ascii``), each LCS's input,
matching pool, winner and output, which input each coordinator passed up, and
what the trainer wanted.
"""

from __future__ import annotations

import html

import ipywidgets as widgets

from dhlcs_edu.environments.robot.hierarchy import Controller, StepRecord
from dhlcs_edu.environments.robot.world import render_ascii
from dhlcs_edu.experiments.robot import RobotExperiment
from dhlcs_edu.teaching.widgets import demo
from dhlcs_edu.teaching.widgets.robot_world import text_table_html

MAX_STEPS = 10000
"""The slider's range; a jump of many steps runs without records (several thousand
steps per second), so a jump stays near a second."""


def record_html(record: StepRecord, controller: Controller) -> str:
    """One step as HTML: the world, the trainer's verdict and a row per LCS."""
    picture = "\n".join(render_ascii(record.snapshot, 72, 22))
    action = ("no move (no LCS won)" if record.action is None else
              f"heading {record.action[0]}, {'move' if record.action[1] else 'stand'}")
    head = (f"<p><b>step {record.cycle}</b>: {record.activity} "
            f"({html.escape(record.reason)}). Message <code>{record.message}</code>. "
            f"Robot did: {action}; trainer's move {format(record.correct_move, '04b')} "
            f"(heading {record.correct_heading}) &rarr; "
            f"<b>{'right' if record.correct else 'wrong'}</b>. "
            f"In control: {record.in_control or '—'}. "
            f"eq. (1) so far: {record.performance:.3f}.</p>")
    rows, highlight = [], None
    for node in controller.wiring.nodes:
        name = node.name
        trace = record.traces[name]
        strength = "" if trace.winner_strength is None else f"{trace.winner_strength:.1f}"
        chose = "" if name not in record.chosen else (record.chosen[name] or "nothing")
        rows.append([name, node.level, " ; ".join(record.inputs[name]),
                     f"{len(trace.admitted)}/{len(trace.matched)}", trace.winner_rule or "—",
                     strength, record.outputs[name] or "none", chose,
                     record.targets.get(name, ""),
                     "yes" if record.node_correct[name] else "no",
                     f"{record.rewards.get(name, 0.0):+.1f}"])
        if name == controller.wiring.top.name:
            highlight = len(rows) - 1
    table = text_table_html(["LCS", "level", "input", "pool/matched", "winner", "S", "output",
                             "passed up", "trainer wants", "right?", "reward"], rows, highlight)
    return (head + table +
            f'<pre style="line-height:1.0; font-size:11px">{html.escape(picture)}</pre>')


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

    def advance(target: int) -> StepRecord | None:
        c = state.get("controller")
        if c is None or c.cycle > target:
            c = state["controller"] = fresh()
            state["record"] = None
        if c.cycle < target:
            if target - 1 > c.cycle:
                c.run(target - 1 - c.cycle)
            state["record"] = c.step()
        return state["record"]

    def render(steps: int) -> str:
        record = advance(steps)
        if record is None:
            return ("<p>Step 0: nothing has happened yet. Press <b>Step</b> (or Play) to "
                    "sense, run the five LCSs bottom-up, move and be judged.</p>")
        return record_html(record, state["controller"])

    slider = widgets.IntSlider(value=0, min=0, max=MAX_STEPS, description="steps done",
                               continuous_update=False,
                               layout=widgets.Layout(width="480px"))
    box = demo({"steps": slider}, render)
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
