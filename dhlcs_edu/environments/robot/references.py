"""References for the robot experiment: policies measured on the same layout and seeds.

A learning curve means little without its floor and its ceiling (the team
guide: "compare with references measured on the same seeds"):

* ``"random"``, the floor: every step a random 4-bit output (a random heading,
  and a move bit that is 1 half the time), as a store of random rules that
  never learns would give. Eq. (1) expects 1/8 × 1/2 ≈ 0.06 at tolerance 0 and
  3/8 × 1/2 ≈ 0.19 at tolerance 1.
* ``"perfect"``, the ceiling: the trainer's own correct move on every step
  (:func:`~dhlcs_edu.environments.robot.trainer.correct_move`). Eq. (1) is 1 by
  construction; its catches are the most the trainer's behaviours can get.
* ``"octant-off"``: the correct move turned 45° (one octant) counter-clockwise on
  every step: the "sloppy" robot. Its exact headings are 0; at the default
  tolerance 0 its eq. (1) is 0 too, and at tolerance 1 it would score 1.0, which is
  why the kit judges at 0 (:data:`~dhlcs_edu.experiments.robot.DEFAULT_HEADING_TOLERANCE`).
* ``"wrong"``: the correct move turned 90° (two octants) counter-clockwise on
  every step, a policy that is consistently wrong. It must score 0 at every
  tolerance the kit allows (0 or 1); if a tolerance let it pass, the measure would
  be broken (tested).
* ``"lookup"``, the best any policy *on the LCSs' inputs* can do: the controller's
  wiring (hierarchical by default) with each LCS replaced by a lookup table from its
  input to the trainer's most frequent target for that input, tabulated while the
  perfect robot drives the same world (:func:`lookup_tables`). The robot then sees
  only what its five LCSs see. If it matches the perfect robot, the 4- and 8-bit
  inputs suffice, and the gap between a learned robot and the ceiling is learning,
  not sensing. An input the table never saw gets silence (``0000``) or the first
  input.

Each reference is run on the world of :func:`~dhlcs_edu.environments.robot.controller.world_seed`
(the same object starts a controller with that seed sees, as long as the
robot's moves agree) and returns the arrays of
:meth:`~dhlcs_edu.environments.robot.controller.Controller.run` without the
per-LCS ones.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.controller import world_seed
from dhlcs_edu.environments.robot.judging import activity_index
from dhlcs_edu.environments.robot.plans import (
    NodePlan,
    node_input,
    node_output,
    node_plans,
)
from dhlcs_edu.environments.robot.sensors import DEFAULT_ENCODING, encode, slice_lengths
from dhlcs_edu.environments.robot.wiring import HIERARCHICAL, Wiring
from dhlcs_edu.environments.robot.world import Layout, Percept, World, move_of
from dhlcs_edu.errors import check_choice

REFERENCES = ("random", "perfect", "lookup", "octant-off", "wrong")
"""The reference policies, floor first."""
TURNS = {"octant-off": 1, "wrong": 2}
"""Octants the "octant-off" (45°) and "wrong" (90°) policies turn away from the correct
heading."""
WRONG_TURN = TURNS["wrong"]


def policy_move(policy: str, correct: int, rng: np.random.Generator) -> int:
    """The 4-bit move of a reference ``policy`` given the trainer's correct move."""
    if policy == "random":
        return int(rng.integers(16))
    if policy == "perfect":
        return correct
    return trainer.move_code(((correct >> 1) + TURNS[policy]) % 8)


MESSAGE_BITS = sum(slice_lengths(DEFAULT_ENCODING))


def plans(wiring: Wiring) -> tuple[NodePlan, ...]:
    """The controller's node plans (:func:`~dhlcs_edu.environments.robot.plans.node_plans`)
    of the lookup controller: coordinators choose an input, as selectors do."""
    return node_plans(wiring, "selector", MESSAGE_BITS)


def _right_outputs(wiring: Wiring, p: Percept, message: int) -> tuple[dict, dict]:
    """What each LCS should answer (the trainer's target; a coordinator: the index of
    the input it should pass up) and each LCS's joined input, bottom-up."""
    outputs: dict[str, int] = {}
    answers: dict[str, int] = {}
    inputs: dict[str, int] = {}
    for plan in plans(wiring):
        node = plan.node
        values, inputs[node.name] = node_input(plan, message, outputs)
        if plan.selector:
            k = trainer.right_choice(plan.below, p)
            answers[node.name], outputs[node.name] = k, values[k]
        else:
            value, care = (trainer.correct_move(p)[0], trainer.ALL) if (
                node.role == "monolithic") else trainer.behaviour_target(node.role, p)
            answers[node.name] = outputs[node.name] = value if care == trainer.ALL else 0
    return answers, inputs


def lookup_tables(seed: int, steps: int, layout: Layout | None = None,
                  wiring: Wiring = HIERARCHICAL) -> dict[str, dict[int, int]]:
    """Per LCS of ``wiring``: input → the trainer's most frequent answer for it, over
    ``steps`` steps of the perfect robot in the world of ``seed`` (ties: the smaller
    answer)."""
    world = World(layout, seed=np.random.default_rng(world_seed(seed)))
    counts: dict[str, dict[int, Counter]] = {n.name: {} for n in wiring.nodes}
    seen: dict[tuple, tuple[dict, dict]] = {}  # the answers depend on these alone
    for _ in range(steps):
        p = world.percept()
        message = encode(p)
        key = (trainer.situation(p), message)
        if key not in seen:
            seen[key] = _right_outputs(wiring, p, message)
        answers, inputs = seen[key]
        for name, answer in answers.items():
            counts[name].setdefault(inputs[name], Counter())[answer] += 1
        move = trainer.correct_move(p)[0]
        world.step(*move_of(move))  # the correct move: its move bit is 1
    return {name: {key: min(c, key=lambda a: (-c[a], a)) for key, c in table.items()}
            for name, table in counts.items()}


def lookup_move(tables: dict[str, dict[int, int]], wiring: Wiring, message: int) -> int:
    """The final move of the lookup controller for one message."""
    outputs: dict[str, int] = {}
    for plan in plans(wiring):  # a coordinator's answer is the index of its choice
        values, joined = node_input(plan, message, outputs)
        answer = tables[plan.name].get(joined, 0)
        outputs[plan.name] = node_output(plan, answer, values)[0]
    return outputs[wiring.top.name]


def run_reference(policy: str, seed: int, steps: int, layout: Layout | None = None,
                  tolerance: int = trainer.HEADING_TOLERANCE,
                  wiring: Wiring = HIERARCHICAL) -> dict[str, np.ndarray]:
    """``steps`` steps of a reference ``policy`` in the world of ``seed`` (``wiring``:
    the controller the "lookup" policy imitates)."""
    check_choice("reference", policy, REFERENCES)
    tables = lookup_tables(seed, steps, layout, wiring) if policy == "lookup" else None
    moves: dict[int, int] = {}  # the lookup controller is a function of the message
    world = World(layout, seed=np.random.default_rng(world_seed(seed)))
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1,)))
    final = np.zeros(steps, dtype=bool)
    error = np.zeros(steps, dtype=np.int8)
    activity = np.zeros(steps, dtype=np.int8)
    caught = np.zeros(steps, dtype=bool)
    for t in range(steps):
        percept = world.percept()
        correct, _ = trainer.correct_move(percept)
        if tables is None:
            move = policy_move(policy, correct, rng)
        else:
            message = encode(percept)
            if message not in moves:
                moves[message] = lookup_move(tables, wiring, message)
            move = moves[message]
        activity[t] = activity_index(percept)
        before = world.catches
        world.step(*move_of(move))
        final[t] = trainer.is_right(move, (correct, trainer.ALL), tolerance)
        error[t] = trainer.heading_error(move, percept)
        caught[t] = world.catches != before
    return {"final": final, "heading_error": error, "activity": activity, "caught": caught}
