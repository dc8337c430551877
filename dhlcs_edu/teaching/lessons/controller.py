"""Lesson of notebook 09: one step of the five-LCS controller, laid out.

The controller (:class:`~dhlcs_edu.environments.robot.controller.Controller`) does
every step and returns a :class:`~dhlcs_edu.environments.robot.hierarchy.StepRecord`;
:func:`record_html` lays the record out: the world (``render_ascii``), each LCS's
input, matching pool, winner and output, which input each coordinator passed up,
and what the trainer wanted.
"""

from __future__ import annotations

import html
from collections.abc import Callable

from dhlcs_edu.environments.robot.controller import Controller
from dhlcs_edu.environments.robot.records import StepRecord
from dhlcs_edu.environments.robot.world import render_ascii
from dhlcs_edu.teaching.lessons import text_table_html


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


def step_to(state: dict, target: int, fresh: Callable[[], Controller]) -> StepRecord | None:
    """Bring ``state["controller"]`` to ``target`` steps done and return the record of its
    last step (``state["record"]``; None at step 0). A controller already past ``target``
    is replaced by ``fresh()`` and run again from the start: the same seed gives the same
    run, so going back replays it. The steps before the last one run without records."""
    c = state.get("controller")
    if c is None or c.cycle > target:
        c = state["controller"] = fresh()
        state["record"] = None
    if c.cycle < target:
        if target - 1 > c.cycle:
            c.run(target - 1 - c.cycle)
        state["record"] = c.step()
    return state["record"]


def render_step(state: dict, steps: int, fresh: Callable[[], Controller]) -> str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.controller.controller_stepper` after
    ``steps`` steps (:func:`step_to`, then :func:`record_html`)."""
    record = step_to(state, steps, fresh)
    if record is None:
        return ("<p>Step 0: nothing has happened yet. Press <b>Step</b> (or Play) to "
                "sense, run the five LCSs bottom-up, move and be judged.</p>")
    return record_html(record, state["controller"])
