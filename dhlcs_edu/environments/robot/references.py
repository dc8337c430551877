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
per-LCS ones, built in one place from the robot's :class:`Path` (:func:`run_arrays`).
:func:`run_references` runs every policy of a seed, each exactly as alone: the world
is a function of its seed and of the moves it is given, so the lookup robot, which
tabulates on the perfect robot's path, drives that path again only where its move
differs from the perfect move somewhere on it (checked, never assumed; for the
hierarchical, flat and monolithic wirings on seeds 0-9 × 20,000 steps it never does:
its path is the perfect robot's, and so are its arrays).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from typing import NamedTuple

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


class Path(NamedTuple):
    """One robot's run in the world of a seed: per step the percept it sensed, the
    4-bit move it made and whether it caught the object on that step."""

    percepts: list[Percept]
    moves: list[int]
    caught: list[bool]


def drive(seed: int, steps: int, layout: Layout | None,
          choose: Callable[[Percept], int]) -> Path:
    """``steps`` steps in the world of ``seed`` (:func:`world_seed`), each the move
    ``choose(percept)``. The world is a function of its seed and of the moves it is
    given, so two policies whose moves agree on every step of one path have that path."""
    world = World(layout, seed=np.random.default_rng(world_seed(seed)))
    percepts: list[Percept] = []
    moves: list[int] = []
    caught: list[bool] = []
    for _ in range(steps):
        percept = world.percept()
        move = choose(percept)
        before = world.catches
        world.step(*move_of(move))
        percepts.append(percept)
        moves.append(move)
        caught.append(world.catches != before)
    return Path(percepts, moves, caught)


def verdict_table(tolerance: int = trainer.HEADING_TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
    """The trainer's verdicts on every 4-bit move given every correct move, as two
    (16, 16) tables indexed ``[correct, move]``: eq. (1)'s "correct move"
    (:func:`trainer.is_right`, the heading within ``tolerance`` octants) and the heading
    error (:func:`trainer.heading_error`). A reference's path is judged by looking its
    moves up here, so the trainer stays the one judge."""
    codes = range(16)
    ok = np.array([[trainer.is_right(m, (c, trainer.ALL), tolerance) for m in codes]
                   for c in codes], dtype=bool)
    error = np.array([[trainer.heading_error(m, None, c) for m in codes] for c in codes],
                     dtype=np.int8)
    return ok, error


def run_arrays(path: Path, tolerance: int = trainer.HEADING_TOLERANCE
               ) -> dict[str, np.ndarray]:
    """A reference's per-step arrays from its path, the one place they are built:
    ``final`` (bool) and ``heading_error`` (int8) by the trainer's verdicts on each move
    against the correct move (:func:`verdict_table`), ``activity`` (int8,
    :func:`activity_index`) and ``caught`` (bool), as :meth:`Controller.run` names them."""
    steps = len(path.moves)
    correct = np.fromiter((trainer.correct_move(p)[0] for p in path.percepts),
                          dtype=np.int64, count=steps)
    moves = np.asarray(path.moves, dtype=np.int64).reshape(steps)
    ok, error = verdict_table(tolerance)
    return {"final": ok[correct, moves], "heading_error": error[correct, moves],
            "activity": np.fromiter(map(activity_index, path.percepts), dtype=np.int8,
                                    count=steps),
            "caught": np.asarray(path.caught, dtype=bool).reshape(steps)}


def _perfect_move(percept: Percept) -> int:
    return trainer.correct_move(percept)[0]


def _tables(path: Path, wiring: Wiring) -> dict[str, dict[int, int]]:
    """:func:`lookup_tables` from the perfect robot's path."""
    counts: dict[str, dict[int, Counter]] = {n.name: {} for n in wiring.nodes}
    steps: Counter = Counter()  # the answers depend on (situation, message) alone
    first: dict[tuple, Percept] = {}
    for p in path.percepts:
        key = (trainer.situation(p), encode(p))
        steps[key] += 1
        first.setdefault(key, p)
    for key, n in steps.items():  # in the order first seen, so each table's too
        answers, inputs = _right_outputs(wiring, first[key], key[1])
        for name, answer in answers.items():
            counts[name].setdefault(inputs[name], Counter())[answer] += n
    return {name: {key: min(c, key=lambda a: (-c[a], a)) for key, c in table.items()}
            for name, table in counts.items()}


def lookup_tables(seed: int, steps: int, layout: Layout | None = None,
                  wiring: Wiring = HIERARCHICAL) -> dict[str, dict[int, int]]:
    """Per LCS of ``wiring``: input → the trainer's most frequent answer for it, over
    ``steps`` steps of the perfect robot in the world of ``seed`` (ties: the smaller
    answer)."""
    return _tables(drive(seed, steps, layout, _perfect_move), wiring)


def lookup_move(tables: dict[str, dict[int, int]], wiring: Wiring, message: int) -> int:
    """The final move of the lookup controller for one message."""
    outputs: dict[str, int] = {}
    for plan in plans(wiring):  # a coordinator's answer is the index of its choice
        values, joined = node_input(plan, message, outputs)
        answer = tables[plan.name].get(joined, 0)
        outputs[plan.name] = node_output(plan, answer, values)[0]
    return outputs[wiring.top.name]


def _lookup_policy(tables: dict[str, dict[int, int]], wiring: Wiring
                   ) -> Callable[[Percept], int]:
    """The lookup controller as a policy (a function of the message, memoised by it)."""
    moves: dict[int, int] = {}

    def choose(percept: Percept) -> int:
        message = encode(percept)
        move = moves.get(message)
        if move is None:
            move = moves[message] = lookup_move(tables, wiring, message)
        return move

    return choose


def _policy(policy: str, seed: int) -> Callable[[Percept], int]:
    """The move of ``policy`` (not "lookup") as a function of the percept."""
    if policy == "perfect":
        return _perfect_move
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1,)))
    return lambda percept: policy_move(policy, trainer.correct_move(percept)[0], rng)


def run_references(policies: Sequence[str], seed: int, steps: int,
                   layout: Layout | None = None,
                   tolerance: int = trainer.HEADING_TOLERANCE,
                   wiring: Wiring = HIERARCHICAL) -> dict[str, dict[str, np.ndarray]]:
    """:func:`run_reference` of every policy of ``policies`` on ``seed``, each exactly
    as alone, with one world run less: "lookup" tabulates on the perfect robot's own
    path, and where the lookup controller makes the perfect move on every step of
    that path, that path is its own (:func:`drive`) and is not run again."""
    for policy in policies:
        check_choice("reference", policy, REFERENCES)
    paths: dict[str, Path] = {}
    if "perfect" in policies or "lookup" in policies:
        paths["perfect"] = drive(seed, steps, layout, _perfect_move)
    for policy in policies:
        if policy in paths:
            continue
        if policy == "lookup":
            perfect = paths["perfect"]
            choose = _lookup_policy(_tables(perfect, wiring), wiring)
            same = all(choose(p) == m for p, m in zip(perfect.percepts, perfect.moves,
                                                       strict=True))
            paths[policy] = perfect if same else drive(seed, steps, layout, choose)
        else:
            paths[policy] = drive(seed, steps, layout, _policy(policy, seed))
    arrays: dict[int, dict[str, np.ndarray]] = {}  # a shared path: its arrays once
    out = {}
    for policy in policies:
        path = paths[policy]
        if id(path) not in arrays:
            arrays[id(path)] = run_arrays(path, tolerance)
        out[policy] = {k: v.copy() for k, v in arrays[id(path)].items()}
    return out


def run_reference(policy: str, seed: int, steps: int, layout: Layout | None = None,
                  tolerance: int = trainer.HEADING_TOLERANCE,
                  wiring: Wiring = HIERARCHICAL) -> dict[str, np.ndarray]:
    """``steps`` steps of a reference ``policy`` in the world of ``seed`` (``wiring``:
    the controller the "lookup" policy imitates)."""
    check_choice("reference", policy, REFERENCES)
    return run_references((policy,), seed, steps, layout, tolerance, wiring)[policy]
