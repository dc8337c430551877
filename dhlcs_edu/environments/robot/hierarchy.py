"""The paper's distributed controller: five classifier systems in three levels.

Paper, section V: "a set of five classifier systems that is organized in
three levels with hierarchical architecture. The lower level ... consists of
three LCSs, each one of them has independent basic behavior ... levels two
and three each of them consist of one LCS that achieves coordination between
behaviors and determines final action." Lower LCSs read 4 bits and write 4;
levels 2 and 3 read 8 and write 4; every LCS holds 164 rules.

The wiring is data (:class:`Wiring`): a list of nodes, bottom-up, each
reading slices of the environmental message or the outputs of earlier nodes;
the last node drives the robot. Besides the paper's hierarchy we ship the two
architectures Dorigo & Colombetti compared: *flat* (one coordinator over the
three basic behaviours) and *monolithic* (one LCS on all 12 bits).

One :meth:`Controller.step`: sense → the LCS cycles, bottom-up → act →
trainer → rewards. It returns the world snapshot plus every LCS's trace.
An LCS whose matching pool is empty proposes nothing; its output then reads
``0000`` downstream (heading 0, not active) — the paper does not say; we use
"silence" because it is what an inactive behaviour sends.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dhlcs_edu.engine.classifier_system import ClassifierSystem, Trace
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.performance import Performance
from dhlcs_edu.engine.rules import bits_to_str
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.sensors import (
    DEFAULT_ENCODING,
    check_encoding,
    encode,
    slice_lengths,
)
from dhlcs_edu.environments.robot.world import Layout, Percept, Snapshot, World
from dhlcs_edu.errors import ParameterError, check_choice

OUTPUT_BITS = 4
"""Every LCS writes 4 bits: a heading octant (3 bits) and an active/move bit."""
ROLES = ("chase", "avoid", "escape", "coordinator", "monolithic")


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


def _env_slice(spec: str, message_bits: int) -> tuple[int, int]:
    try:
        _, start, end = spec.split(":")
        start, end = int(start), int(end)
    except ValueError:
        raise ParameterError("inputs", spec, "expected 'env:START:END' or a node name") from None
    if not 0 <= start < end <= message_bits:
        raise ParameterError("inputs", spec, f"bits must lie within 0..{message_bits}")
    return start, end


def check_wiring(wiring: Wiring, message_bits: int) -> None:
    """Raise unless every node's inputs exist (earlier nodes or message slices)."""
    seen: set[str] = set()
    if not wiring.nodes:
        raise ParameterError("wiring.nodes", (), "needs at least one node")
    for node in wiring.nodes:
        check_choice(f"{node.name}.role", node.role, ROLES)
        for spec in node.inputs:
            if spec.startswith("env:"):
                _env_slice(spec, message_bits)
            elif spec not in seen:
                raise ParameterError(f"{node.name}.inputs", spec,
                                     f"must name an earlier node ({', '.join(sorted(seen))})"
                                     " or an env:START:END slice")
        if node.name in seen:
            raise ParameterError("wiring", node.name, "node names must be unique")
        seen.add(node.name)


@dataclass
class StepRecord:
    """One controller step, as plain data: what was sensed, proposed, done and judged."""

    cycle: int
    percept: Percept
    message: str
    inputs: dict[str, tuple[str, ...]]
    outputs: dict[str, str | None]
    action: tuple[int, bool] | None
    correct_move: int
    behaviour: str
    correct: bool
    node_correct: dict[str, bool]
    traces: dict[str, Trace]
    snapshot: Snapshot
    performance: float
    node_performance: dict[str, float] = field(default_factory=dict)


class Controller:
    """The world plus the classifier systems of a :class:`Wiring`.

    ``params`` apply to every LCS (paper: 164 rules, strength 50, C_bid 0.45,
    GA 0.5/0.5/0.008; all run the same approach). ``seed`` drives everything:
    the world's object starts and every LCS's own generators. ``tolerance`` and
    ``coordinator_target`` set how the trainer judges (see :mod:`dhlcs_edu.environments.robot.trainer`).
    """

    def __init__(self, params: Params | None = None, wiring: Wiring | str = "hierarchical",
                 seed: int = 0, layout: Layout | None = None,
                 encoding=DEFAULT_ENCODING, tolerance: int = trainer.HEADING_TOLERANCE,
                 coordinator_target: str = "input"):
        if isinstance(wiring, str):
            check_choice("wiring", wiring, list(WIRINGS))
            wiring = WIRINGS[wiring]
        check_encoding(encoding)
        self.params = params or Params()
        if not isinstance(tolerance, int) or isinstance(tolerance, bool) or not 0 <= tolerance <= 4:
            raise ParameterError("tolerance", tolerance, "octants: an integer in 0..4")
        self.wiring, self.encoding, self.seed = wiring, encoding, seed
        check_choice("coordinator_target", coordinator_target, trainer.COORDINATOR_TARGETS)
        self.tolerance = tolerance
        self.coordinator_target = coordinator_target
        self.message_bits = sum(slice_lengths(encoding))
        check_wiring(wiring, self.message_bits)
        seeds = np.random.SeedSequence(seed).generate_state(len(wiring.nodes) + 1)
        self.world = World(layout, seed=np.random.default_rng(int(seeds[0])))
        self.systems: dict[str, ClassifierSystem] = {}
        self._plans = []
        for node, node_seed in zip(wiring.nodes, seeds[1:], strict=True):
            plan = [self._input_plan(spec) for spec in node.inputs]
            lengths = [width for _, _, width in plan]
            cs = ClassifierSystem(self.params, seed=int(node_seed), condition_lengths=lengths,
                                  action_length=OUTPUT_BITS)
            self.systems[node.name] = cs
            self._plans.append((node, cs, plan, lengths))
        self._behaviours = self._subtree_behaviours()
        self.performance = Performance()
        self.cycle = 0

    def _input_plan(self, spec: str) -> tuple[str | None, int, int]:
        """(source node or None for the message, shift, width) of one input."""
        if spec.startswith("env:"):
            start, end = _env_slice(spec, self.message_bits)
            return None, self.message_bits - end, end - start
        return spec, 0, OUTPUT_BITS

    def _subtree_behaviours(self) -> dict[str, frozenset[str]]:
        out: dict[str, frozenset[str]] = {}
        for node in self.wiring.nodes:
            if node.role in ("chase", "avoid", "escape"):
                out[node.name] = frozenset([node.role])
            elif node.role == "monolithic":
                out[node.name] = frozenset(trainer.PRIORITY)
            else:
                out[node.name] = frozenset().union(
                    *(out[s] for s in node.inputs if s in out))
        return out

    def target(self, node: Node, percept: Percept, input_values: list[int]) -> tuple[int, int]:
        """What the trainer expects of ``node`` (a (value, care) pair)."""
        if node.role in ("chase", "avoid", "escape"):
            return trainer.behaviour_target(node.role, percept)
        if node.role == "monolithic":
            return trainer.correct_move(percept)[0], trainer.ALL
        control = trainer.in_control(self._behaviours[node.name], percept)
        if self.coordinator_target == "truth":
            return trainer.move_code(trainer.heading(control, percept)), trainer.ALL
        for spec, value in zip(node.inputs, input_values, strict=True):
            if control in self._behaviours.get(spec, ()):
                return value, trainer.ALL
        return input_values[0], trainer.ALL

    def step(self, record: bool = True) -> StepRecord | None:
        """Sense, run every LCS bottom-up, act, judge and reward."""
        percept = self.world.percept()
        message = encode(percept, self.encoding)
        outputs: dict[str, int | None] = {}
        inputs: dict[str, list[int]] = {}
        for node, cs, plan, _ in self._plans:
            values, joined = [], 0
            for source, shift, width in plan:
                value = ((message >> shift) & ((1 << width) - 1) if source is None
                         else outputs[source] or 0)
                values.append(value)
                joined = (joined << width) | value
            inputs[node.name] = values
            cs.record = record
            outputs[node.name] = cs.decide(joined)
        final = outputs[self.wiring.top.name]
        action = None if final is None else (final >> 1, bool(final & 1))
        if action is None:
            self.world.step(None, False)
        else:
            self.world.step(*action)
        move, behaviour = trainer.correct_move(percept)
        correct = trainer.is_right(final, (move, trainer.ALL), self.tolerance)
        self.performance.record(correct)
        self.last_correct = correct
        node_correct, traces = {}, {}
        for node, cs, _, _ in self._plans:
            tolerance = (0 if node.role == "coordinator" and self.coordinator_target == "exact"
                         else self.tolerance)
            ok = trainer.is_right(outputs[node.name],
                                  self.target(node, percept, inputs[node.name]), tolerance)
            node_correct[node.name] = ok
            traces[node.name] = cs.finish(ok)
        self.cycle += 1
        if not record:
            return None
        return StepRecord(
            cycle=self.cycle, percept=percept,
            message=bits_to_str(message, self.message_bits),
            inputs={node.name: tuple(bits_to_str(v, n) for v, n in zip(
                inputs[node.name], lengths, strict=True))
                for node, _, _, lengths in self._plans},
            outputs={k: None if v is None else bits_to_str(v, OUTPUT_BITS)
                     for k, v in outputs.items()},
            action=action, correct_move=move, behaviour=behaviour, correct=correct,
            node_correct=node_correct, traces=traces, snapshot=self.world.snapshot(),
            performance=self.performance.proportion,
            node_performance={k: cs.performance.proportion for k, cs in self.systems.items()})

    def run(self, steps: int) -> dict[str, np.ndarray]:
        """``steps`` steps without records; returns per-step correctness flags,
        ``"final"`` for the robot's moves and one array per LCS."""
        flags = {"final": np.zeros(steps, dtype=bool)}
        flags.update({name: np.zeros(steps, dtype=bool) for name in self.systems})
        final = flags["final"]
        per_node = [(flags[name], cs) for name, cs in self.systems.items()]
        for t in range(steps):
            self.step(record=False)
            final[t] = self.last_correct
            for array, cs in per_node:
                array[t] = cs.correct
        return flags
