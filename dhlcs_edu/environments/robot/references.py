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

Each reference is run on the world of :func:`~dhlcs_edu.environments.robot.hierarchy.world_seed`
(the same object starts a controller with that seed sees, as long as the
robot's moves agree) and returns the arrays of
:meth:`~dhlcs_edu.environments.robot.hierarchy.Controller.run` without the
per-LCS ones.
"""

from __future__ import annotations

import numpy as np

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.hierarchy import activity_index, world_seed
from dhlcs_edu.environments.robot.world import Layout, World
from dhlcs_edu.errors import check_choice

REFERENCES = ("random", "perfect", "octant-off", "wrong")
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


def run_reference(policy: str, seed: int, steps: int, layout: Layout | None = None,
                  tolerance: int = trainer.HEADING_TOLERANCE) -> dict[str, np.ndarray]:
    """``steps`` steps of a reference ``policy`` in the world of ``seed``."""
    check_choice("reference", policy, REFERENCES)
    world = World(layout, seed=np.random.default_rng(world_seed(seed)))
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1,)))
    final = np.zeros(steps, dtype=bool)
    error = np.zeros(steps, dtype=np.int8)
    activity = np.zeros(steps, dtype=np.int8)
    caught = np.zeros(steps, dtype=bool)
    for t in range(steps):
        percept = world.percept()
        correct, _ = trainer.correct_move(percept)
        move = policy_move(policy, correct, rng)
        activity[t] = activity_index(percept)
        before = world.catches
        world.step(move >> 1, bool(move & 1))
        final[t] = trainer.is_right(move, (correct, trainer.ALL), tolerance)
        error[t] = trainer.heading_error(move, percept)
        caught[t] = world.catches != before
    return {"final": final, "heading_error": error, "activity": activity, "caught": caught}
