"""How each classifier system of the controller reads its inputs and forms its output.

A :class:`NodePlan` per node of a :class:`~dhlcs_edu.environments.robot.wiring.Wiring`
says where each of its conditions comes from (:class:`InputPart`: a slice of the
environmental message or a lower node's 4-bit output) and whether it is a selector.
The functions below are the controller's one definition of a node's step; the single
:meth:`~dhlcs_edu.environments.robot.controller.Controller.step` and the lockstep run
(:mod:`~dhlcs_edu.environments.robot.batch`) both call them, the first on Python ints,
the second on numpy (B,) int arrays (one value per robot): they use only ``>>``,
``&``, ``|`` and :func:`silent`, which work on both.

An output is a 4-bit int, or :data:`NO_OUTPUT` (-1) when the node's matching pool
was empty. A node that reads a silent node reads ``0000`` (heading 0, not active) —
the paper does not say; we use "silence" because it is what an inactive behaviour
sends.

A coordinator is one of two kinds (``coordinators``; the paper does not say):

* ``"selector"`` (default): Dorigo & Colombetti's *suppression*. The
  coordinator **chooses which of its inputs is passed up**, unchanged. Its
  rule's 4-bit action encodes the choice in its last bit(s) (:func:`choose`):
  ``xxx0`` passes the first input, ``xxx1`` the second; the first three bits
  are not read. Inputs are listed lowest priority first, so a default hierarchy
  can express the job in two rules: a general ``####;#### → ###0`` ("pass the
  lower-priority behaviour") and a more specific exception ``####;###1 → ###1``
  ("unless the higher-priority behaviour is active"). A selector adds no heading
  error of its own: the robot's heading is exactly the chosen behaviour's.
* ``"pass_through"`` (the first configuration): the coordinator's 4-bit action
  *is* its output; to pass an input up it must copy its four bits.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from dhlcs_edu.environments.robot.wiring import (
    OUTPUT_BITS,
    Node,
    Wiring,
    env_slice,
    subtree_behaviours,
)
from dhlcs_edu.environments.robot.world import move_of

NO_OUTPUT = -1
"""The output (and the choice) of a node whose matching pool was empty."""


class InputPart(NamedTuple):
    """One condition of a node: ``width`` bits of the message shifted right by
    ``shift`` (``source`` None), or the output of the node named ``source``."""

    source: str | None
    shift: int
    width: int


class NodePlan(NamedTuple):
    """One node as the controller runs it: its ``inputs`` (one :class:`InputPart` per
    condition) and their ``widths``, the basic behaviours ``below`` each input (the
    trainer's ``input_behaviours``) and ``among`` all of them, and whether it is a
    ``selector`` coordinator."""

    node: Node
    inputs: tuple[InputPart, ...]
    widths: tuple[int, ...]
    below: tuple[frozenset[str], ...]
    selector: bool
    among: frozenset[str]

    @property
    def name(self) -> str:
        return self.node.name


def input_part(spec: str, message_bits: int) -> InputPart:
    """The :class:`InputPart` of one input spec of a node (``"env:START:END"`` or a
    node name)."""
    if spec.startswith("env:"):
        start, end = env_slice(spec, message_bits)
        return InputPart(None, message_bits - end, end - start)
    return InputPart(spec, 0, OUTPUT_BITS)


@functools.lru_cache(maxsize=32)
def node_plans(wiring: Wiring, coordinators: str, message_bits: int) -> tuple[NodePlan, ...]:
    """The plan of every node of ``wiring``, bottom-up (read from the wiring once)."""
    behaviours = subtree_behaviours(wiring)
    out = []
    for node in wiring.nodes:
        parts = tuple(input_part(spec, message_bits) for spec in node.inputs)
        below = tuple(behaviours.get(spec, frozenset()) for spec in node.inputs)
        selector = node.role == "coordinator" and coordinators == "selector"
        out.append(NodePlan(node, parts, tuple(p.width for p in parts), below, selector,
                            frozenset().union(*below)))
    return tuple(out)


def silent(output):
    """A lower node's output as its reader sees it: ``max(output, 0)``, so
    :data:`NO_OUTPUT` reads as ``0000`` (an int, or elementwise on an array)."""
    if type(output) is np.ndarray:
        return np.maximum(output, 0)
    return output if output > 0 else 0


def node_input(plan: NodePlan, message, outputs) -> tuple[list, int]:
    """The node's input: its values, one per condition (its slices of the ``message``
    and the ``outputs``, by node name, of the nodes below it, silence read as 0), and
    all its conditions' bits in order as one message (its LCS's input)."""
    values, joined = [], 0
    for source, shift, width in plan.inputs:
        value = ((message >> shift) & ((1 << width) - 1) if source is None
                 else silent(outputs[source]))
        values.append(value)
        joined = (joined << width) | value
    return values, joined


def choose(action, n_inputs: int):
    """The input a selector coordinator's 4-bit ``action`` passes up: the last
    ``ceil(log2 n)`` bits, modulo ``n`` (two inputs: the last bit, 0 = the first)."""
    bits = max(1, (n_inputs - 1).bit_length())
    return (action & ((1 << bits) - 1)) % n_inputs


def node_output(plan: NodePlan, action, values) -> tuple:
    """``(output, choice)`` of a node whose LCS answered ``action`` (NO_OUTPUT: none):
    a selector passes up the chosen input's value (its ``choice``, an input index), any
    other node outputs its action (``choice`` NO_OUTPUT)."""
    if not plan.selector:
        return action, NO_OUTPUT
    n = len(values)
    if type(action) is np.ndarray:
        choice = np.where(action >= 0, choose(action, n), NO_OUTPUT)
        picked = np.choose(np.maximum(choice, 0), values)
        return np.where(choice >= 0, picked, NO_OUTPUT), choice
    if action < 0:
        return NO_OUTPUT, NO_OUTPUT
    choice = choose(action, n)
    return values[choice], choice


def move(final: int) -> tuple[int, bool] | None:
    """The robot's move from the top node's output: (heading octant, move bit), or
    None (no winner: the robot stands still); decoded by
    :func:`~dhlcs_edu.environments.robot.world.move_of`."""
    return None if final < 0 else move_of(final)
