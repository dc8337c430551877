"""The trainer's verdicts on the controller, tabulated by situation.

The trainer (:mod:`~dhlcs_edu.environments.robot.trainer`) is the one judge. A
controller step does not call it for every LCS: the verdicts depend only on the
trainer's situation (:func:`trainer.situation`), the wiring and the trainer's
settings, so :func:`judge` computes every possible answer's verdict for a situation
once (:class:`Judgement`), and a step looks its answers up (:func:`node_verdict`).
Only targets that read a node's inputs (``coordinator_target`` "input" or "exact")
are computed each step (:func:`judge_inputs`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

from dhlcs_edu.engine.rules import bits_to_str
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.plans import NodePlan
from dhlcs_edu.environments.robot.wiring import OUTPUT_BITS, Wiring
from dhlcs_edu.environments.robot.world import Percept
from dhlcs_edu.errors import ParameterError

READS_INPUTS = ("reads", "inputs")
"""A :class:`NodeVerdict`'s target when it must be computed each step from the node's
inputs (:func:`judge_inputs`)."""


class Settings(NamedTuple):
    """What the trainer's verdicts depend on besides the situation: the ``wiring``, the
    kind of ``coordinators``, the trainer's ``coordinator_target`` and ``tolerance``, and
    the pay (``reward_grades`` of the LCSs' ``reward``)."""

    wiring: Wiring
    coordinators: str
    coordinator_target: str
    tolerance: int
    reward_grades: tuple[float, ...]
    reward: float


class NodeVerdict(NamedTuple):
    """The trainer's verdict on one LCS in one situation: its ``target`` (None: judged
    by its choice, ``right`` the input to choose; :data:`READS_INPUTS`: computed each
    step), and per possible answer (every output, or every choice for a selector; no
    winner last) whether it is ``ok`` and the ``reward`` its winner is paid (None: the
    LCS's own)."""

    target: tuple[int, int] | None | tuple[str, str]
    right: int | None
    ok: tuple[bool, ...]
    reward: tuple[float | None, ...]


class Judgement(NamedTuple):
    """All the trainer says about one situation (:func:`trainer.situation`): the correct
    ``move`` and its ``behaviour``; per possible final output (no winner last) whether it
    is right (``final_ok``) and its heading error (``final_error``); one
    :class:`NodeVerdict` per LCS."""

    move: int
    behaviour: str
    final_ok: tuple[bool, ...]
    final_error: tuple[int, ...]
    nodes: tuple[NodeVerdict, ...]

    def of_final(self, final: int) -> tuple[bool, int]:
        """The final output's verdict, eq. (1)'s correct move, and its heading error;
        ``final`` -1 (the top LCS had no winner) reads the tables' last entry."""
        return self.final_ok[final], self.final_error[final]


JUDGEMENTS: dict[Settings, dict[tuple, Judgement]] = {}
"""The trainer's verdicts by situation, shared by every controller with the same
:class:`Settings` (they depend on nothing else, not on the approach): a cache, filled
as situations are met."""


def verdict_tables(settings: Settings) -> dict[tuple, Judgement]:
    """The shared table of :data:`JUDGEMENTS` for ``settings``."""
    return JUDGEMENTS.setdefault(settings, {})


def judgement(tables: dict[tuple, Judgement], plans: Sequence[NodePlan], settings: Settings,
              percept: Percept) -> Judgement:
    """The trainer's verdicts for this situation: looked up in ``tables`` (from
    :func:`verdict_tables`), computed with :func:`judge` the first time."""
    key = trainer.situation(percept)
    judged = tables.get(key)
    if judged is None:
        judged = tables[key] = judge(plans, settings, percept)
    return judged


def judge(plans: Sequence[NodePlan], settings: Settings, percept: Percept) -> Judgement:
    """Every possible answer's verdict in the situation of ``percept``, from the
    trainer's own functions."""
    move, behaviour = trainer.correct_move(percept)
    outputs = (*range(1 << OUTPUT_BITS), None)  # every output; None (no winner) last
    tolerance, mode = settings.tolerance, settings.coordinator_target
    final_ok = tuple(trainer.is_right(o, (move, trainer.ALL), tolerance) for o in outputs)
    final_error = tuple(trainer.heading_error(o, percept, move) for o in outputs)
    nodes = []
    for plan in plans:
        node, below, among = plan.node, plan.below, plan.among
        if trainer.target_reads_inputs(node.role, mode):
            nodes.append(NodeVerdict(READS_INPUTS, None, (), ()))
            continue
        target = trainer.node_target(node.role, mode, below, percept, ())
        right = (trainer.right_choice(below, percept, among) if target is None else None)
        keys = (*range(len(node.inputs)), None) if target is None else outputs
        ok = tuple(trainer.node_right(node.role, mode, None if target is None else k,
                                      k if target is None else None, target, below,
                                      percept, tolerance, among, right) for k in keys)
        pay = tuple(reward_paid(settings, o, target) if good else None
                    for o, good in zip(keys, ok, strict=True))
        nodes.append(NodeVerdict(target, right, ok, pay))
    return Judgement(move, behaviour, final_ok, final_error, tuple(nodes))


def judge_inputs(plan: NodePlan, settings: Settings, percept: Percept, values: Sequence[int],
                 output: int | None) -> tuple[bool, float | None, tuple[int, int]]:
    """``(ok, reward, target)`` of a node whose target reads its inputs
    (``coordinator_target`` "input" or "exact"): the trainer's functions, called each
    step. ``output`` None: no winner."""
    node, mode = plan.node, settings.coordinator_target
    target = trainer.node_target(node.role, mode, plan.below, percept, values)
    ok = trainer.node_right(node.role, mode, output, None, target, plan.below, percept,
                            settings.tolerance, plan.among)
    return ok, reward_paid(settings, output, target) if ok else None, target


def node_verdict(verdict: NodeVerdict, plan: NodePlan, settings: Settings, percept: Percept,
                 values: Sequence[int], output: int, choice: int) -> tuple:
    """``(ok, reward, target)`` of one node this step: its answer (``choice`` if it is
    judged by its choice, else ``output``; -1: no winner) looked up in ``verdict``, or,
    for a target that reads the inputs, :func:`judge_inputs`. ``reward`` None: the LCS's
    own."""
    target = verdict.target
    if target is READS_INPUTS:
        return judge_inputs(plan, settings, percept, values, None if output < 0 else output)
    at = choice if target is None else output  # -1, no winner: the tables' last entry
    return verdict.ok[at], verdict.reward[at], target


def node_verdicts(verdicts: Sequence[NodeVerdict], plan: NodePlan, settings: Settings,
                  percepts: Sequence[Percept], values: Sequence[Sequence[int]] | None,
                  outputs: Sequence[int], choices: Sequence[int]) -> tuple[list, list]:
    """:func:`node_verdict` for one node of many robots (robot k: ``verdicts[k]``,
    ``percepts[k]``, ``outputs[k]``, ``choices[k]`` and, needed only for a target that
    reads the inputs, ``values[k]``): the lists of ``ok`` and of ``reward``."""
    if verdicts and verdicts[0].target is READS_INPUTS:  # the node's role and mode decide
        judged = [judge_inputs(plan, settings, p, v, None if o < 0 else o)
                  for p, v, o in zip(percepts, values, outputs, strict=True)]
        return [j[0] for j in judged], [j[1] for j in judged]
    at = [c if v.target is None else o
          for v, o, c in zip(verdicts, outputs, choices, strict=True)]
    return ([v.ok[a] for v, a in zip(verdicts, at, strict=True)],
            [v.reward[a] for v, a in zip(verdicts, at, strict=True)])


def reward_paid(settings: Settings, output: int | None, target) -> float | None:
    """The strength paid to a right LCS's winner: None (the LCS's own ``reward``) unless
    the reward is graded (:func:`trainer.reward_for`)."""
    grades = settings.reward_grades
    if target is None or len(grades) == 1:
        return None
    return settings.reward * trainer.reward_for(output, target, grades)


def activity_index(p: Percept) -> int:
    """:func:`trainer.activity` as an index into ``trainer.ACTIVITIES`` (fast path)."""
    if p.emergency:
        return 0
    if p.too_close:
        return 1
    return 2 if p.object_visible else 3


def target_text(target: tuple[int, int] | None, choice: str | None) -> str:
    """A trainer target as text (see :attr:`StepRecord.targets`)."""
    if target is None:
        return f"choose {choice}"
    value, care = target
    return "###" + str(value & 1) if care == trainer.ACTIVE_ONLY else bits_to_str(value, 4)


def check_grades(grades) -> tuple[float, ...]:
    """``reward_grades``: 1 to 5 shares in [0, 1], for headings 0, 1, ... octants off."""
    ok = isinstance(grades, list | tuple) and 1 <= len(grades) <= 5 and all(
        isinstance(g, int | float) and not isinstance(g, bool) and 0 <= g <= 1 for g in grades)
    if not ok:
        raise ParameterError("reward_grades", grades, "a list of 1 to 5 shares in [0, 1] "
                             "(the reward's share for a heading 0, 1, ... octants off)")
    return tuple(float(g) for g in grades)
