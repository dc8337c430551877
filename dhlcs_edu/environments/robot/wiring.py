"""The controller's wiring: which classifier systems there are and what each reads.

Paper, section V: "a set of five classifier systems that is organized in three
levels with hierarchical architecture. The lower level ... consists of three LCSs,
each one of them has independent basic behavior ... levels two and three each of
them consist of one LCS that achieves coordination between behaviors and
determines final action." Lower LCSs read 4 bits and write 4; levels 2 and 3 read
8 and write 4.

The wiring is data (:class:`Wiring`): a list of nodes, bottom-up, each reading
slices of the environmental message or the outputs of earlier nodes; the last node
drives the robot. Besides the paper's hierarchy we ship the two architectures
Dorigo & Colombetti compared: *flat* (one coordinator over the three basic
behaviours) and *monolithic* (one LCS on all 12 bits).
"""

from __future__ import annotations

from dataclasses import dataclass

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.errors import ParameterError, check_choice

OUTPUT_BITS = 4
"""Every LCS writes 4 bits: a heading octant (3 bits) and an active/move bit."""
ROLES = ("chase", "avoid", "escape", "coordinator", "monolithic")
COORDINATORS = ("selector", "pass_through")
"""The two kinds of coordinator (see :mod:`~dhlcs_edu.environments.robot.plans`)."""


@dataclass(frozen=True)
class Node:
    """One classifier system of the controller.

    ``inputs`` are ``"env:START:END"`` (bits START..END-1 of the environmental
    message) or the names of earlier nodes (their 4-bit outputs); each input is
    one condition of the node's classifiers. ``role`` says how the trainer
    judges its output: a basic behaviour ("chase", "avoid", "escape"),
    "coordinator" or "monolithic" (judged on the final move).
    """

    name: str
    role: str
    inputs: tuple[str, ...]
    level: int = 1


@dataclass(frozen=True)
class Wiring:
    """Nodes in bottom-up order; the last one drives the robot."""

    name: str
    nodes: tuple[Node, ...]

    @property
    def top(self) -> Node:
        return self.nodes[-1]


HIERARCHICAL = Wiring("hierarchical", (
    Node("chase", "chase", ("env:0:4",), 1),
    Node("avoid", "avoid", ("env:4:8",), 1),
    Node("escape", "escape", ("env:8:12",), 1),
    Node("coordinator2", "coordinator", ("chase", "avoid"), 2),
    Node("coordinator3", "coordinator", ("coordinator2", "escape"), 3),
))
"""The paper's Fig. 3: three basic LCSs, level 2 over chasing/approaching and avoiding,
level 3 over level 2 and escaping (which input goes where is our reconstruction)."""

FLAT = Wiring("flat", HIERARCHICAL.nodes[:3] + (
    Node("coordinator", "coordinator", ("chase", "avoid", "escape"), 2),))
"""Dorigo & Colombetti's flat architecture: one coordinator (12 bits in) over the three."""

MONOLITHIC = Wiring("monolithic", (
    Node("monolithic", "monolithic", ("env:0:4", "env:4:8", "env:8:12"), 1),))
"""A single LCS reading all 12 bits and writing the final move."""

WIRINGS = {w.name: w for w in (HIERARCHICAL, FLAT, MONOLITHIC)}


def env_slice(spec: str, message_bits: int) -> tuple[int, int]:
    """``(start, end)`` of an ``"env:START:END"`` input: bits START..END-1 of the
    environmental message (bit 0 is the leftmost)."""
    try:
        _, start, end = spec.split(":")
        start, end = int(start), int(end)
    except ValueError:
        raise ParameterError("inputs", spec, "expected 'env:START:END' or a node name") from None
    if not 0 <= start < end <= message_bits:
        raise ParameterError("inputs", spec, f"bits must lie within 0..{message_bits}")
    return start, end


def subtree_behaviours(wiring: Wiring) -> dict[str, frozenset[str]]:
    """For each node, the basic behaviours whose outputs can reach it (the trainer's
    ``input_behaviours`` of the coordinators above it)."""
    out: dict[str, frozenset[str]] = {}
    for node in wiring.nodes:
        if node.role in ("chase", "avoid", "escape"):
            out[node.name] = frozenset([node.role])
        elif node.role == "monolithic":
            out[node.name] = frozenset(trainer.PRIORITY)
        else:
            out[node.name] = frozenset().union(*(out[s] for s in node.inputs if s in out))
    return out


def check_wiring(wiring: Wiring, message_bits: int) -> None:
    """Raise unless every node's inputs exist (earlier nodes or message slices)."""
    seen: set[str] = set()
    if not wiring.nodes:
        raise ParameterError("wiring.nodes", (), "needs at least one node")
    for node in wiring.nodes:
        check_choice(f"{node.name}.role", node.role, ROLES)
        for spec in node.inputs:
            if spec.startswith("env:"):
                env_slice(spec, message_bits)
            elif spec not in seen:
                raise ParameterError(f"{node.name}.inputs", spec,
                                     f"must name an earlier node ({', '.join(sorted(seen))})"
                                     " or an env:START:END slice")
        if node.name in seen:
            raise ParameterError("wiring", node.name, "node names must be unique")
        seen.add(node.name)


def levels(wiring: Wiring) -> list[list[int]]:
    """The wiring's node indices by level: a node reading only the message is on
    level 0, any other one level above the highest node it reads (the order a lockstep
    run decides them in: every node of a level at once)."""
    depth: dict[str, int] = {}
    for node in wiring.nodes:
        below = [depth[s] for s in node.inputs if s in depth]
        depth[node.name] = 1 + max(below) if below else 0
    names = [n.name for n in wiring.nodes]
    return [[names.index(n) for n in names if depth[n] == d]
            for d in range(max(depth.values()) + 1)]
