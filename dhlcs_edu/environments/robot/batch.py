"""Batched mode for the robot: the controllers of many seeds advanced in lockstep.

The paper's experiment runs every variant on ten seeds. :func:`run_controllers`
steps B fresh :class:`~dhlcs_edu.environments.robot.hierarchy.Controller`\\ s
together. Each robot keeps its own world, stepped one by one, and the trainer's
verdicts are each controller's own tables; but the classifier systems' cycles
run on one (L·B, N) array of strengths, L classifier systems times B robots,
through the same step functions of :mod:`~dhlcs_edu.engine.cycle` a single
controller calls (as :mod:`dhlcs_edu.engine.batch` does for the multiplexer):

* steps 1-4 (match, admission, covering, auction) level by level: the three
  basic behaviours of all B robots in one call, then the coordinators that read
  them, and so on up;
* steps 5-6 (taxes, clearinghouse) and then, after the robots moved, steps 8-9
  (reinforcement, GA) once for every classifier system of every robot.

Each classifier system still takes its own steps in its own order; only
different classifier systems' steps are interleaved, and they share nothing.
So **run k of a batch is exactly** ``controllers[k].run(steps)``: the same
per-step arrays, and afterwards the same state (rules, strengths, counters,
random streams, world), so a controller may go on stepping alone (tests check
all of it; the last cycle's step records, such as ``cs.bidding``, are not kept).
Rare events go through the single-run functions on that system's own store:
covering (:func:`~dhlcs_edu.engine.cycle.cover`, and ZCS's φ test where the
vectorised shortcut cannot decide) and the GA
(:func:`~dhlcs_edu.engine.cycle.advance`). While the batch runs, each store's
strength is a row of the batch's array, so those functions change it in place.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dhlcs_edu.engine import cycle
from dhlcs_edu.engine.stack import Group, Stack
from dhlcs_edu.environments.robot.hierarchy import _READS_INPUTS, Controller, activity_index
from dhlcs_edu.environments.robot.sensors import encode
from dhlcs_edu.errors import ParameterError, check_int

__all__ = ["run_controllers"]

STOPPED = -1
"""The cycle of a controller whose batch stopped part-way (see :func:`run_controllers`)."""
MAX_MESSAGE_BITS = 12
"""Every system's tables hold every message it can read: 2**12 of them (the flat
coordinator and the monolithic LCS read 12 bits) is the limit. A wiring that reads
more runs its controllers one by one (the same results, slower)."""


def run_controllers(controllers: Sequence[Controller], steps: int,
                    progress: Callable[[int], None] | None = None, every: int = 100
                    ) -> list[dict[str, np.ndarray]]:
    """``steps`` steps of every controller, in lockstep; item k is exactly what
    ``controllers[k].run(steps)`` returns, and controller k is left as that leaves it.

    The controllers must be fresh (cycle 0), each given once, and alike in everything
    but the seed: the same parameters, wiring, layout, encoding and trainer settings.
    If the batch stops part-way (an error, or an interrupt), its controllers are in the
    state of no single run: each is marked with cycle -1, and a batch refuses it.
    ``progress(t)``, if given, is called after every ``every`` steps and at the end
    with the steps done so far (for a progress bar; it cannot change the runs)."""
    check_int("steps", steps, 0)
    _check(controllers)
    if not controllers or steps == 0 or any(
            cs.store.condition_length > MAX_MESSAGE_BITS or cs.approach.admission is not None
            for cs in controllers[0].systems.values()):  # dynamic approach: one at a time
        return [c.run(steps) for c in controllers]
    batch = _Batch(controllers, steps)
    try:
        for t in range(steps):
            batch.step(t)
            if progress is not None and ((t + 1) % every == 0 or t + 1 == steps):
                progress(t + 1)
    except BaseException:
        for c in controllers:
            c.cycle = STOPPED
        raise
    finally:
        batch.release()
    return batch.results(steps)


def _check(controllers: Sequence[Controller]) -> None:
    first = controllers[0] if controllers else None
    if len({id(c) for c in controllers}) != len(controllers):
        raise ParameterError("controllers", [c.seed for c in controllers],
                             "each controller at most once (one robot, one world)")
    for c in controllers:
        if c.cycle == STOPPED:
            raise ParameterError("controllers", c.seed, "this controller was in a batch that "
                                 "stopped part-way; make a new one")
        if c.cycle != 0:
            raise ParameterError("controllers", c.seed, "a batch starts from fresh "
                                 f"controllers (cycle 0), not cycle {c.cycle}")
        same = (c.params == first.params and c.wiring == first.wiring
                and c.encoding == first.encoding and c.tolerance == first.tolerance
                and c.coordinator_target == first.coordinator_target
                and c.coordinators == first.coordinators
                and c.reward_grades == first.reward_grades
                and c.world.layout == first.world.layout)
        if not same:
            raise ParameterError("controllers", c.seed, "every controller of a batch needs "
                                 "the same parameters, wiring, layout and trainer settings")


def _levels(controllers: Sequence[Controller]) -> list[list[int]]:
    """The wiring's node indices by level: a node reading only the message is on
    level 0, any other one level above the highest node it reads."""
    depth: dict[str, int] = {}
    for node in controllers[0].wiring.nodes:
        below = [depth[s] for s in node.inputs if s in depth]
        depth[node.name] = 1 + max(below) if below else 0
    names = [n.name for n in controllers[0].wiring.nodes]
    return [[names.index(n) for n in names if depth[n] == d]
            for d in range(max(depth.values()) + 1)]


class _System:
    """One classifier system of the wiring (node ``index``) in every robot: its
    :class:`~dhlcs_edu.engine.stack.Group` of the batch's stack (rows ``rows``, the
    tables of every message it can read)."""

    def __init__(self, index: int, controllers: Sequence[Controller]):
        plans = [c._plans[index] for c in controllers]
        self.index = index
        self.node, _, self.plan, _, self.below, self.selector = plans[0]
        self.systems = [cs for _, cs, *_ in plans]
        self.n_inputs = len(self.node.inputs)
        self.choice: list[int] = []
        self.group: Group | None = None
        self.rows = slice(0, 0)

    def place(self, group: Group) -> None:
        self.group, self.rows = group, group.rows


class _Batch:
    """The batch's state: a :class:`~dhlcs_edu.engine.stack.Stack` of every robot's
    classifier systems, level by level, and every robot's per-step results."""

    def __init__(self, controllers: Sequence[Controller], steps: int):
        self.controllers = list(controllers)
        self.worlds = [c.world for c in controllers]
        self.encoding = controllers[0].encoding
        b = self.b = len(controllers)
        self.levels = _levels(controllers)
        order = [j for level in self.levels for j in level]  # rows level by level
        self.nodes = [_System(j, controllers) for j in range(len(order))]
        self.stack = Stack([self.nodes[j].systems for j in order])
        for j, group in zip(order, self.stack.groups, strict=True):
            self.nodes[j].place(group)
        self.index_of = {node.node.name: node.index for node in self.nodes}
        self.systems = self.stack.systems  # row r's system
        self.params = self.stack.params
        self.strength = self.stack.strength
        rows, n = len(self.systems), self.systems[0].store.n
        self.admitted = np.zeros((rows, n), dtype=bool)
        self.rates = np.zeros((rows, n))
        self.bids = np.zeros((rows, n))
        self.winner = np.full(rows, -1)
        self.ok = [False] * rows
        self.reward = [0.0] * rows
        self.correct = np.zeros((rows, steps), dtype=bool)
        self.final = np.zeros((b, steps), dtype=bool)
        self.error = np.zeros((b, steps), dtype=np.int8)
        self.activity = np.zeros((b, steps), dtype=np.int8)
        self.caught = np.zeros((b, steps), dtype=bool)
        self.robots = np.arange(b)  # row k of a per-robot array is robot k

    # -- one step of every robot ------------------------------------------------------
    def step(self, t: int) -> None:
        stack = self.stack
        i = stack.draw(t)
        percepts = [w.percept() for w in self.worlds]
        message = np.array([encode(p, self.encoding) for p in percepts], dtype=np.int64)
        outputs: list[np.ndarray | None] = [None] * len(self.nodes)
        values: list[list[np.ndarray]] = [[] for _ in self.nodes]
        for level in self.levels:                                    # steps 1-4, 7
            for j in level:
                values[j] = self._inputs(self.nodes[j], message, outputs)
            self._decide(level, i, values, outputs)
        p, winner = self.params, cycle.winners(self.winner)         # steps 5-6
        cycle.collect_taxes(self.strength, self.rates, winner, p.tax_scheme)
        cycle.clear(self.strength, self.bids, winner, stack.previous, p.bucket_brigade)
        self._act_and_judge(t, percepts, outputs, values)
        ok = np.array(self.ok)                                       # steps 8-9
        cycle.reinforce(self.strength, winner, ok, np.array(self.reward)[winner.rows],
                        p.punishment)
        self.correct[:, t] = ok
        stack.advance(t, self.winner)

    def _inputs(self, node: _System, message: np.ndarray, outputs) -> list[np.ndarray]:
        """A node's input values (B,) for every robot, as :meth:`Controller.step` forms
        them (an LCS that proposed nothing reads 0)."""
        vals = []
        for source, shift, width in node.plan:
            vals.append((message >> shift) & ((1 << width) - 1) if source is None
                        else np.maximum(outputs[self.index_of[source]], 0))
        return vals

    def _decide(self, level: list[int], i: int, values, outputs) -> None:
        """Steps 1-4 and 7 for the systems of one level, of every robot at once."""
        p, robots = self.params, self.robots
        for j in level:
            node = self.nodes[j]
            joined = np.zeros(self.b, dtype=np.int64)
            for v, (_, _, width) in zip(values[j], node.plan, strict=True):
                joined = (joined << width) | v
            node.message = joined
            self.admitted[node.rows] = node.group.admitted[robots, joined]
        rows = slice(self.nodes[level[0]].rows.start, self.nodes[level[-1]].rows.stop)
        if p.covering:
            self._cover(level, rows)
        for j in level:
            node = self.nodes[j]
            self.rates[node.rows] = node.group.rates[robots, node.message]
        admission = cycle.Admission(None, None, self.admitted[rows], None, False)
        stack = self.stack
        noise = stack.noise[rows, i] if stack.noisy else None
        bidding = cycle.auction(stack.coefficient[rows], self.strength[rows], admission, noise,
                                p.bid_noise, stack.ties[rows, i])
        self.bids[rows] = bidding.bids
        self.winner[rows] = bidding.winner.of_run
        action = cycle.effect(stack.action_code[rows], bidding.winner).action
        for j in level:
            node = self.nodes[j]
            start = node.rows.start - rows.start
            own = action[start:start + self.b]
            if node.selector:
                bits = max(1, (node.n_inputs - 1).bit_length())
                choice = np.where(own >= 0, (own & ((1 << bits) - 1)) % node.n_inputs, -1)
                node.choice = choice.tolist()
                own = np.where(choice >= 0, np.choose(np.maximum(choice, 0), values[j]), -1)
            outputs[j] = own

    def _cover(self, level: list[int], rows: slice) -> None:
        """Step 3b for every system of the level, through the stack (each row as a
        single run decides, :meth:`~dhlcs_edu.engine.stack.Stack.cover`)."""
        messages = np.concatenate([self.nodes[j].message for j in level])
        self.stack.cover(rows, messages, self.admitted[rows])

    def _act_and_judge(self, t: int, percepts, outputs, values) -> None:
        """Each robot moves; the trainer's tables give every system's verdict and pay."""
        nodes = self.nodes
        out = [o.tolist() for o in outputs]
        top = out[-1]
        for k, (c, world, percept) in enumerate(zip(self.controllers, self.worlds, percepts,
                                                    strict=True)):
            f = top[k]
            before = world.catches
            if f < 0:
                world.step(None, False)
            else:
                world.step(f >> 1, bool(f & 1))
            judged = c._judgements(percept)
            self.final[k, t] = judged.final_ok[f]  # f = -1: the tables' last entry, no winner
            self.error[k, t] = judged.final_error[f]
            self.activity[k, t] = activity_index(percept)
            self.caught[k, t] = world.catches != before
            for node, verdict in zip(nodes, judged.nodes, strict=True):
                r = node.rows.start + k
                if verdict.target is _READS_INPUTS:
                    o = out[node.index][k]
                    ok, reward, _ = c._judge_inputs(
                        node.node, node.systems[k], node.below, percept,
                        [int(v[k]) for v in values[node.index]], None if o < 0 else o)
                else:
                    key = node.choice[k] if verdict.target is None else out[node.index][k]
                    ok, reward = verdict.ok[key], verdict.reward[key]
                self.ok[r] = ok
                self.reward[r] = self.params.reward if reward is None else reward

    # -- afterwards -------------------------------------------------------------------
    def release(self) -> None:
        """Give each store its own strength array again."""
        self.stack.release()

    def results(self, steps: int) -> list[dict[str, np.ndarray]]:
        """Each controller's per-step arrays; each left as ``steps`` single steps leave it."""
        self.stack.leave_as_single(steps, self.correct)
        for cs in self.systems:
            cs.record = False  # as Controller.run leaves it
        out = []
        for k, c in enumerate(self.controllers):
            c.cycle = steps
            c.performance.record_many(self.final[k])
            c.last_correct = bool(self.final[k, -1])
            c.last_heading_error = int(self.error[k, -1])
            c.last_activity = int(self.activity[k, -1])
            arrays = {"final": self.final[k]}
            for node in self.nodes:
                arrays[node.node.name] = self.correct[node.rows.start + k]
            arrays.update(heading_error=self.error[k], activity=self.activity[k],
                          caught=self.caught[k])
            out.append(arrays)
        return out
