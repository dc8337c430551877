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

One :meth:`Controller.step`: sense → the LCS cycles, bottom-up → act →
trainer (:mod:`~dhlcs_edu.environments.robot.trainer`, the one judge) → rewards.
It returns a :class:`StepRecord`: the world snapshot, every LCS's trace, and what
the trainer said. An LCS whose matching pool is empty proposes nothing; its
output then reads ``0000`` downstream (heading 0, not active) — the paper does
not say; we use "silence" because it is what an inactive behaviour sends.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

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
COORDINATORS = ("selector", "pass_through")
"""The two kinds of coordinator; see the module docstring."""
_READS_INPUTS = ("reads", "inputs")
"""Marks a memoised target that must be computed each step from the node's inputs."""


def choose(action: int, n_inputs: int) -> int:
    """The input a selector coordinator's 4-bit ``action`` passes up: the last
    ``ceil(log2 n)`` bits, modulo ``n`` (two inputs: the last bit, 0 = the first)."""
    bits = max(1, (n_inputs - 1).bit_length())
    return (action & ((1 << bits) - 1)) % n_inputs


def world_seed(seed: int) -> int:
    """The world's seed within a controller's ``seed``: the same for every wiring and
    for the references, so runs with one seed share the object starts."""
    return int(np.random.SeedSequence(seed).generate_state(1)[0])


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


_JUDGEMENTS: dict[tuple, dict[tuple, Judgement]] = {}
"""The trainer's verdicts by situation, shared by every controller with the same wiring,
trainer settings and reward (they depend on nothing else): a cache, filled as
situations are met."""


class NodeVerdict(NamedTuple):
    """The trainer's verdict on one LCS in one situation: its ``target`` (None: judged
    by its choice, ``right`` the input to choose), and per possible answer (every output,
    or every choice for a selector; None, no winner, last) whether it is ``ok`` and the
    ``reward`` its winner is paid (None: the LCS's own)."""

    target: tuple[int, int] | None | tuple[str, str]
    right: int | None
    ok: tuple[bool, ...]
    reward: tuple[float | None, ...]


class Judgement(NamedTuple):
    """All the trainer says about one situation (:func:`trainer.situation`): the correct
    ``move`` and its ``behaviour``; per possible final output (None last) whether it is
    right (``final_ok``) and its heading error (``final_error``); one
    :class:`NodeVerdict` per LCS."""

    move: int
    behaviour: str
    final_ok: tuple[bool, ...]
    final_error: tuple[int, ...]
    nodes: tuple[NodeVerdict, ...]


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
    chosen: dict[str, str | None] = field(default_factory=dict)
    """Selector coordinators: the input each one passed up (None: no winner); empty
    for pass-through coordinators."""
    right_choice: dict[str, str] = field(default_factory=dict)
    """Selector coordinators: the input the trainer wanted passed up."""
    in_control: str | None = None
    """The basic behaviour whose output actually drove the robot (following the
    coordinators' choices down from the top); None when nothing did or the
    coordinators pass through."""
    activity: str = ""
    """The paper's word for the trainer's behaviour: "escaping", "avoiding",
    "chasing" (object visible) or "approaching" (toward the goal)."""
    reason: str = ""
    """Why that behaviour is in control (the trainer's priority)."""
    correct_heading: int = 0
    """The trainer's correct octant (``correct_move >> 1``)."""
    heading_error: int = trainer.NO_MOVE
    """Octants between the move and the correct move, 0..4; -1 when the robot did not move."""
    event: str = ""
    """What ended an episode on this step: "", "caught" or "goal" (counts in ``snapshot``)."""
    targets: dict[str, str] = field(default_factory=dict)
    """The trainer's target per LCS as text: 4 bits, ``###0`` when only the active bit
    is checked, or ``choose <input>`` for a selector coordinator."""
    rewards: dict[str, float] = field(default_factory=dict)
    """Strength paid to (or, if negative, taken from) each LCS's winner this step."""


class Controller:
    """The world plus the classifier systems of a :class:`Wiring`.

    ``params`` apply to every LCS (paper: 164 rules, strength 50, C_bid 0.45,
    GA 0.5/0.5/0.008; all run the same approach). ``seed`` drives everything:
    the world's object starts and every LCS's own generators. ``coordinators``
    says how a coordinator forms its output (see the module docstring);
    ``tolerance``, ``coordinator_target`` and ``reward_grades`` say how the trainer
    judges and pays (see :mod:`dhlcs_edu.environments.robot.trainer`).
    """

    def __init__(self, params: Params | None = None, wiring: Wiring | str = "hierarchical",
                 seed: int = 0, layout: Layout | None = None,
                 encoding=DEFAULT_ENCODING, tolerance: int = trainer.HEADING_TOLERANCE,
                 coordinator_target: str = "choice", coordinators: str = "selector",
                 reward_grades: Sequence[float] = (1.0,)):
        if isinstance(wiring, str):
            check_choice("wiring", wiring, list(WIRINGS))
            wiring = WIRINGS[wiring]
        check_encoding(encoding)
        self.params = params or Params()
        self.wiring, self.encoding, self.seed = wiring, encoding, seed
        check_choice("coordinators", coordinators, COORDINATORS)
        self.coordinators = coordinators
        self.tolerance = tolerance  # the three trainer settings are validated properties
        self.coordinator_target = coordinator_target
        self.reward_grades = reward_grades
        self.message_bits = sum(slice_lengths(encoding))
        check_wiring(wiring, self.message_bits)
        seeds = np.random.SeedSequence(seed).generate_state(len(wiring.nodes) + 1)
        self.world = World(layout, seed=np.random.default_rng(int(seeds[0])))
        self.systems: dict[str, ClassifierSystem] = {}
        self._plans = []
        self._among: dict[str, frozenset[str]] = {}
        behaviours = self._subtree_behaviours()
        self._behaviours = behaviours
        for node, node_seed in zip(wiring.nodes, seeds[1:], strict=True):
            plan = [self._input_plan(spec) for spec in node.inputs]
            lengths = [width for _, _, width in plan]
            cs = ClassifierSystem(self.params, seed=int(node_seed), condition_lengths=lengths,
                                  action_length=OUTPUT_BITS)
            self.systems[node.name] = cs
            below = tuple(behaviours.get(spec, frozenset()) for spec in node.inputs)
            selector = node.role == "coordinator" and coordinators == "selector"
            self._plans.append((node, cs, plan, lengths, below, selector))
            self._among[node.name] = frozenset().union(*below)
        self.performance = Performance()
        self._bind_verdicts()
        self.cycle = 0
        self.last_correct = False
        self.last_heading_error = trainer.NO_MOVE
        self.last_activity = 0

    # -- the trainer's settings: setting one takes the verdicts that match it ------------
    @property
    def tolerance(self) -> int:
        """Octants a heading may be off and still count as right: 0 (the trainer's own
        heading) or 1 (45°, "toward"). 2 is refused: a robot always 90° off (the "wrong"
        reference) would then score 1.0, a measure a wrong policy passes."""
        return self._tolerance

    @tolerance.setter
    def tolerance(self, value: int) -> None:
        if not isinstance(value, int) or isinstance(value, bool) or value not in (0, 1):
            raise ParameterError("tolerance", value, "octants: 0 (exact) or 1 (45° off "
                                 "still counts); at 2 a robot always 90° off would score 1")
        self._tolerance = value
        self._bind_verdicts()

    @property
    def coordinator_target(self) -> str:
        """How the trainer judges a coordinator (:data:`trainer.COORDINATOR_TARGETS`)."""
        return self._coordinator_target

    @coordinator_target.setter
    def coordinator_target(self, value: str) -> None:
        check_choice("coordinator_target", value, trainer.COORDINATOR_TARGETS)
        if value == "choice" and self.coordinators != "selector":
            raise ParameterError("coordinator_target", value,
                                 "'choice' needs coordinators = 'selector' (a pass-through "
                                 "coordinator makes no choice); use 'input', 'exact' or 'truth'")
        self._coordinator_target = value
        self._bind_verdicts()

    @property
    def reward_grades(self) -> tuple[float, ...]:
        """The reward's share for a right heading 0, 1, ... octants off."""
        return self._reward_grades

    @reward_grades.setter
    def reward_grades(self, value: Sequence[float]) -> None:
        self._reward_grades = check_grades(value)
        self._bind_verdicts()

    def _bind_verdicts(self) -> None:
        """Take the verdict tables of these settings (:data:`_JUDGEMENTS`), keyed on all
        that the verdicts depend on: the wiring, the coordinators, the trainer's three
        settings and the reward (before the systems exist, there is nothing to bind)."""
        if "_plans" not in self.__dict__:
            return
        self._judged = _JUDGEMENTS.setdefault(
            (self.wiring, self.coordinators, self._coordinator_target, self._tolerance,
             self._reward_grades, self.params.reward), {})

    def _input_plan(self, spec: str) -> tuple[str | None, int, int]:
        """(source node or None for the message, shift, width) of one input."""
        if spec.startswith("env:"):
            start, end = env_slice(spec, self.message_bits)
            return None, self.message_bits - end, end - start
        return spec, 0, OUTPUT_BITS

    def _subtree_behaviours(self) -> dict[str, frozenset[str]]:
        return subtree_behaviours(self.wiring)

    def _judgements(self, percept: Percept) -> Judgement:
        """The trainer's verdicts for this situation, tabulated (:class:`Judgement`): a
        memo by :func:`trainer.situation` around the trainer's own functions, so the
        trainer stays the one judge and a step only looks its answers up."""
        key = trainer.situation(percept)
        judged = self._judged.get(key)
        if judged is None:
            judged = self._judged[key] = self._judge(percept)
        return judged

    def _judge(self, percept: Percept) -> Judgement:
        move, behaviour = trainer.correct_move(percept)
        outputs = (*range(1 << OUTPUT_BITS), None)  # every output; None (no winner) last
        tolerance, grades = self.tolerance, self.reward_grades
        final_ok = tuple(trainer.is_right(o, (move, trainer.ALL), tolerance) for o in outputs)
        final_error = tuple(trainer.heading_error(o, percept, move) for o in outputs)
        mode, nodes = self.coordinator_target, []
        for node, cs, _, _, below, _ in self._plans:
            if trainer.target_reads_inputs(node.role, mode):
                nodes.append(NodeVerdict(_READS_INPUTS, None, (), ()))
                continue
            target = trainer.node_target(node.role, mode, below, percept, ())
            among = self._among[node.name]
            right = (trainer.right_choice(below, percept, among) if target is None else None)
            keys = (*range(len(node.inputs)), None) if target is None else outputs
            ok = tuple(trainer.node_right(node.role, mode, None if target is None else k,
                                          k if target is None else None, target, below,
                                          percept, tolerance, among, right) for k in keys)
            pay = tuple(_reward(cs, o, target, grades) if good else None
                        for o, good in zip(keys, ok, strict=True))
            nodes.append(NodeVerdict(target, right, ok, pay))
        return Judgement(move, behaviour, final_ok, final_error, tuple(nodes))

    def step(self, record: bool = True) -> StepRecord | None:
        """Sense, run every LCS bottom-up, act, judge and reward."""
        percept = self.world.percept()
        message = encode(percept, self.encoding)
        outputs: dict[str, int | None] = {}
        inputs: dict[str, list[int]] = {}
        choices: dict[str, int | None] = {}
        for node, cs, plan, _, _, selector in self._plans:
            values, joined = [], 0
            for source, shift, width in plan:
                value = ((message >> shift) & ((1 << width) - 1) if source is None
                         else outputs[source] or 0)
                values.append(value)
                joined = (joined << width) | value
            inputs[node.name] = values
            cs.record = record
            action = cs.decide(joined)
            if selector:
                choice = None if action is None else choose(action, len(values))
                choices[node.name] = choice
                action = None if choice is None else values[choice]
            outputs[node.name] = action
        final = outputs[self.wiring.top.name]
        action = None if final is None else (final >> 1, bool(final & 1))
        if action is None:
            self.world.step(None, False)
        else:
            self.world.step(*action)
        judged = self._judgements(percept)
        at = -1 if final is None else final  # a table's last entry is "no winner"
        correct = judged.final_ok[at]
        self.performance.record(correct)
        self.last_correct = correct
        self.last_heading_error = judged.final_error[at]
        self.last_activity = activity_index(percept)
        node_correct, traces, targets = {}, {}, {}
        for (node, cs, _, _, below, _), verdict in zip(self._plans, judged.nodes, strict=True):
            name = node.name
            target = verdict.target
            if target is _READS_INPUTS:
                ok, reward, target = self._judge_inputs(node, cs, below, percept, inputs[name],
                                                        outputs[name])
            else:
                key = choices[name] if target is None else outputs[name]
                at = -1 if key is None else key
                ok, reward = verdict.ok[at], verdict.reward[at]
            node_correct[name] = ok
            targets[name] = target
            traces[name] = cs.finish(ok, reward)
        self.cycle += 1
        if not record:
            return None
        return self._record(percept, message, inputs, outputs, choices, action,
                            judged.move, judged.behaviour, correct, node_correct, targets,
                            traces)

    def _judge_inputs(self, node, cs, below, percept, values, output):
        """The verdict on a node whose target reads its inputs (``coordinator_target``
        "input" or "exact"): the trainer's functions, called each step."""
        mode = self.coordinator_target
        target = trainer.node_target(node.role, mode, below, percept, values)
        ok = trainer.node_right(node.role, mode, output, None, target, below, percept,
                                self.tolerance, self._among[node.name])
        return ok, _reward(cs, output, target, self.reward_grades) if ok else None, target

    def _record(self, percept, message, inputs, outputs, choices, action, move, behaviour,
                correct, node_correct, targets, traces) -> StepRecord:
        names = {node.name: node for node, *_ in self._plans}
        chosen = {k: None if c is None else names[k].inputs[c] for k, c in choices.items()}
        right = {}
        for node, _, _, _, below, selector in self._plans:
            if selector:
                right[node.name] = node.inputs[trainer.right_choice(below, percept)]
        snapshot = self.world.snapshot()
        return StepRecord(
            cycle=self.cycle, percept=percept,
            message=bits_to_str(message, self.message_bits),
            inputs={node.name: tuple(bits_to_str(v, n) for v, n in zip(
                inputs[node.name], lengths, strict=True))
                for node, _, _, lengths, _, _ in self._plans},
            outputs={k: None if v is None else bits_to_str(v, OUTPUT_BITS)
                     for k, v in outputs.items()},
            action=action, correct_move=move, behaviour=behaviour, correct=correct,
            node_correct=node_correct, traces=traces, snapshot=snapshot,
            performance=self.performance.proportion,
            node_performance={k: cs.performance.proportion for k, cs in self.systems.items()},
            chosen=chosen, right_choice=right, in_control=self._driver(chosen),
            activity=trainer.activity(percept), reason=trainer.reason(percept),
            correct_heading=move >> 1, heading_error=self.last_heading_error,
            event=snapshot.last_event,
            targets={k: target_text(t, right.get(k)) for k, t in targets.items()},
            rewards={k: t.reward for k, t in traces.items()})

    def _driver(self, chosen: dict[str, str | None]) -> str | None:
        """The basic behaviour whose output reached the robot through the choices."""
        name = self.wiring.top.name
        roles = {node.name: node.role for node in self.wiring.nodes}
        while roles[name] == "coordinator":
            name = chosen.get(name)
            if name is None:
                return None
        return roles[name] if roles[name] in trainer.PRIORITY else None

    def run(self, steps: int) -> dict[str, np.ndarray]:
        """``steps`` steps without records. Returns per-step arrays: ``"final"`` (the
        robot's move was correct), one correctness array per LCS (by name),
        ``"heading_error"`` (octants, -1: no move), ``"activity"`` (index into
        :data:`~dhlcs_edu.environments.robot.trainer.ACTIVITIES`) and ``"caught"``."""
        final, error, activity, caught = [], [], [], []
        per_node = [(name, [], cs) for name, cs in self.systems.items()]
        world = self.world
        for _ in range(steps):  # plain lists: cheaper per step than numpy item stores
            before = world.catches
            self.step(record=False)
            activity.append(self.last_activity)
            final.append(self.last_correct)
            error.append(self.last_heading_error)
            caught.append(world.catches != before)
            for _, flags, cs in per_node:
                flags.append(cs.correct)
        out = {"final": np.array(final, dtype=bool)}
        out.update({name: np.array(flags, dtype=bool) for name, flags, _ in per_node})
        out["heading_error"] = np.array(error, dtype=np.int8)
        out["activity"] = np.array(activity, dtype=np.int8)
        out["caught"] = np.array(caught, dtype=bool)
        return out


def _reward(cs: ClassifierSystem, output: int | None, target, grades) -> float | None:
    """The strength paid to a right LCS's winner: None (the LCS's own ``reward``) unless
    the reward is graded (:func:`trainer.reward_for`)."""
    if target is None or len(grades) == 1:
        return None
    return cs.params.reward * trainer.reward_for(output, target, grades)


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
