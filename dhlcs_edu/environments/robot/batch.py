"""Batched mode for the robot: the controllers of many seeds (and approaches) advanced
in lockstep.

The paper's experiment runs every variant on ten seeds. :func:`run_controllers`
steps B fresh :class:`~dhlcs_edu.environments.robot.controller.Controller`\\ s
together; they may differ in their seed and in their approach (the approaches differ
only in step 3, the admission, which is per system anyway). Each robot keeps its own
world, stepped one by one, and the trainer's verdicts are each controller's own
tables; but the classifier systems' cycles run on one (L·B, N) array of strengths,
L classifier systems times B robots, through the same step functions of
:mod:`~dhlcs_edu.engine.cycle` a single controller calls (as
:mod:`dhlcs_edu.engine.batch` does for the multiplexer), and every node forms its
input, output and verdict with the functions of
:mod:`~dhlcs_edu.environments.robot.plans` and
:mod:`~dhlcs_edu.environments.robot.judging` that
:meth:`~dhlcs_edu.environments.robot.controller.Controller.step` calls, on (B,)
arrays:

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
all of it; the last cycle's step records, such as ``cs.last.auction``, are not kept).
Rare events go through the single-run functions on that system's own store:
covering (:func:`~dhlcs_edu.engine.cycle.cover`, and ZCS's φ test where the
vectorised shortcut cannot decide) and the GA
(:func:`~dhlcs_edu.engine.cycle.advance`). While the batch runs, each store's
strength is a row of the batch's array, so those functions change it in place.

Step 2 comes from a table of every message (the match depends only on the message
and the rules; after a cover only the new rule's column is taken again), and step 3
and step 5's rates follow by the step functions from each system's statistics, for
every robot at once; a system whose approach has an ``admission`` function (a
student's, which reads the strengths) takes its pool every step through that function
(:meth:`~dhlcs_edu.engine.approaches.Approach.admit`), as a single run takes it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dhlcs_edu.engine import cycle
from dhlcs_edu.engine.stack import STOPPED, Group, Stack, check_fresh
from dhlcs_edu.environments.robot import trainer, world
from dhlcs_edu.environments.robot.controller import Controller
from dhlcs_edu.environments.robot.judging import activity_index, node_verdicts
from dhlcs_edu.environments.robot.plans import (
    NO_OUTPUT,
    NodePlan,
    node_input,
    node_output,
)
from dhlcs_edu.environments.robot.records import run_arrays
from dhlcs_edu.environments.robot.sensors import encode_all
from dhlcs_edu.environments.robot.wiring import levels
from dhlcs_edu.errors import check_int

__all__ = ["run_controllers", "run_results"]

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
    but the seed and the approach: the same parameters otherwise, wiring, layout,
    encoding and trainer settings. If the batch stops part-way (an error, or an
    interrupt), its controllers are in the state of no single run: each is marked with
    cycle -1, and a batch refuses it. ``progress(t)``, if given, is called after every
    ``every`` steps and at the end with the steps done so far (for a progress bar; it
    cannot change the runs)."""
    check_int("steps", steps, 0)
    _check(controllers)
    if not controllers or steps == 0 or any(
            cs.store.condition_length > MAX_MESSAGE_BITS
            for cs in controllers[0].systems.values()):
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


def run_results(controllers: Sequence[Controller], steps: int,
                progress: Callable[[int], None] | None = None, every: int = 100
                ) -> list[dict[str, np.ndarray]]:
    """What :func:`run_controllers` returns (item k exactly ``controllers[k].run(steps)``'s
    arrays), for a caller that keeps only the arrays: a controller whose approach
    ``decides_as`` another's (:class:`~dhlcs_edu.engine.approaches.Approach`: B as printed
    decides as A, E as printed as the baseline) and that is otherwise an earlier
    controller of the batch (the same seed, hence the same rules, strengths, streams and
    world) is not run while that one's run stands in for it: every test that reads the
    approach, along the whole run, is checked to answer alike
    (:meth:`~dhlcs_edu.engine.stack.Stack.stand_in`). Where a test would once answer
    otherwise, that controller is run after the batch, as a batch of its own. So the
    arrays are always a single run's (tested). A controller that was not run is marked
    as in a stopped batch (:data:`STOPPED`), so no batch takes it for a fresh one; every
    other is left as its run leaves it."""
    check_int("steps", steps, 0)
    _check(controllers)
    leaders: list[int] = []
    twin_of: dict[int, int] = {}  # controller -> the leader standing in for it
    for k, c in enumerate(controllers):
        lead = next((j for j in leaders if _alike(controllers[j], c)), None)
        if lead is None:
            leaders.append(k)
        else:
            twin_of[k] = lead
    out: list[dict[str, np.ndarray] | None] = [None] * len(controllers)
    if not twin_of or steps == 0 or any(cs.store.condition_length > MAX_MESSAGE_BITS
                                       for cs in controllers[0].systems.values()):
        return run_controllers(controllers, steps, progress, every)
    batch = _Batch([controllers[j] for j in leaders], steps)
    row_of = {j: i for i, j in enumerate(leaders)}
    for k, lead in twin_of.items():
        for node in batch.nodes:
            r = node.rows.start + row_of[lead]
            batch.stack.stand_in(r, [*batch.stack.twins[r],
                                     controllers[k].systems[node.name].approach])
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
    for j, arrays in zip(leaders, batch.results(steps), strict=True):
        out[j] = arrays
    diverged = []
    for k, lead in twin_of.items():
        held = all(controllers[k].systems[node.name].approach in
                   batch.stack.twins[node.rows.start + row_of[lead]] for node in batch.nodes)
        if held:
            out[k] = {name: a.copy() for name, a in out[lead].items()}
            controllers[k].cycle = STOPPED
        else:
            diverged.append(k)
    if diverged:
        for k, arrays in zip(diverged, run_controllers([controllers[k] for k in diverged],
                                                       steps), strict=True):
            out[k] = arrays
    return out


def _alike(lead: Controller, c: Controller) -> bool:
    """May ``lead``'s run stand in for ``c``'s: is ``c`` ``lead`` but for an approach that
    ``decides_as`` ``lead``'s, with the same seed, the same rules, strengths and streams
    in every system, and every system's eligible mask the same now (a batch's
    controllers share all else)?"""
    if c.seed != lead.seed:
        return False
    for name, cs in c.systems.items():
        other = lead.systems[name]
        if (cs.approach.decides_as != other.approach.name
                or cs.approach.admission is not None or other.approach.admission is not None):
            return False
        same = (np.array_equal(cs.store.symbols, other.store.symbols)
                and np.array_equal(cs.store.actions, other.store.actions)
                and np.array_equal(cs.store.strength, other.store.strength)
                and all(g.bit_generator.state == other.rngs[key].bit_generator.state
                        for key, g in cs.rngs.items())
                and np.array_equal(cs.compute_statistics().eligible,
                                   other.compute_statistics().eligible))
        if not same:
            return False
    return True


def _check(controllers: Sequence[Controller]) -> None:
    if controllers:
        first = controllers[0]
        check_fresh("controllers", controllers, lambda c: (
            c.params.replace(approach=first.params.approach) == first.params
            and c.settings == first.settings and c.encoding == first.encoding
            and c.world.layout == first.world.layout),
            "every controller of a batch needs the same parameters (the approach may "
            "differ), wiring, layout and trainer settings")


class _Node:
    """One node of the wiring (its ``plan``, node ``index``) in every robot: its
    :class:`~dhlcs_edu.engine.stack.Group` of the batch's stack (rows ``rows``, the
    tables of every message it can read) and this step's messages."""

    def __init__(self, index: int, plan: NodePlan, controllers: Sequence[Controller]):
        self.index, self.plan, self.name = index, plan, plan.name
        self.systems = [c.systems[plan.name] for c in controllers]
        self.reads_inputs = trainer.target_reads_inputs(
            plan.node.role, controllers[0].settings.coordinator_target)
        self.message = np.zeros(len(controllers), dtype=np.int64)
        self.group: Group | None = None
        self.rows = slice(0, 0)

    def place(self, group: Group) -> None:
        """Its systems are ``group`` of the batch's stack."""
        self.group, self.rows = group, group.rows


class _Batch:
    """The batch's state: a :class:`~dhlcs_edu.engine.stack.Stack` of every robot's
    classifier systems, level by level, and every robot's per-step results."""

    def __init__(self, controllers: Sequence[Controller], steps: int):
        self.controllers = list(controllers)
        self.worlds = [c.world for c in controllers]
        first = controllers[0]
        self.encoding, self.settings = first.encoding, first.settings
        b = self.b = len(controllers)
        self.levels = levels(first.wiring)
        order = [j for level in self.levels for j in level]  # rows level by level
        self.nodes = [_Node(j, first.plans[j], controllers) for j in range(len(order))]
        self.stack = Stack([self.nodes[j].systems for j in order])
        for j, group in zip(order, self.stack.groups, strict=True):
            self.nodes[j].place(group)
        self.top = first.wiring.top.name
        self.systems = self.stack.systems  # row r's system
        self.params = self.stack.params  # all but the approach are shared
        self.strength = self.stack.strength
        rows, n = len(self.systems), self.systems[0].store.n
        self.matched = np.zeros((rows, n), dtype=bool)
        self.admitted = np.zeros((rows, n), dtype=bool)
        self.bids = np.zeros((rows, n))
        # buffers the batch step functions write into every step (their records are not
        # kept): effective bids, tax rates and amounts, scratch
        self.ebids, self.rates, self.taxes, self.work = (np.zeros((rows, n)) for _ in range(4))
        self.winner = np.full(rows, -1)
        self.ok = np.zeros(rows, dtype=bool)
        self.reward = np.zeros(rows)
        self.correct = np.zeros((rows, steps), dtype=bool)
        self.final = np.zeros((b, steps), dtype=bool)
        self.error = np.zeros((b, steps), dtype=np.int8)
        self.activity = np.zeros((b, steps), dtype=np.int8)
        self.caught = np.zeros((b, steps), dtype=bool)

    # -- one step of every robot ------------------------------------------------------
    def step(self, t: int) -> None:
        stack = self.stack
        draws = stack.draw(t)
        percepts = world.percepts(self.worlds)
        message = encode_all(percepts, self.encoding)
        outputs: dict[str, np.ndarray] = {}
        choices: dict[str, np.ndarray] = {}
        values: list[list[np.ndarray]] = [[] for _ in self.nodes]
        for level in self.levels:                                    # steps 1-4, 7
            for j in level:
                node = self.nodes[j]
                values[j], node.message = node_input(node.plan, message, outputs)
            self._decide(level, draws, values, outputs, choices)
        p, winners = self.params, cycle.winners(self.winner)        # steps 5-6
        rates = cycle.tax_rates(self.matched, self.admitted, p,     # every row at once
                                self.rates, self.work)
        cycle.taxation_batch(self.strength, rates, winners, p.tax_scheme, (rates, self.taxes))
        cycle.clearinghouse_batch(self.strength, self.bids, winners, stack.previous,
                                  p.bucket_brigade)
        self._act_and_judge(t, percepts, outputs, choices, values)
        ok = self.ok                                                 # steps 8-9
        cycle.reinforcement_batch(self.strength, winners, ok, self.reward[winners.rows],
                                  p.punishment)
        self.correct[:, t] = ok
        stack.advance(t, self.winner)

    def _decide(self, level: list[int], draws, values, outputs, choices) -> None:
        """Steps 1-4 and 7 for the systems of one level, of every robot at once."""
        p, stack = self.params, self.stack
        for j in level:
            node = self.nodes[j]
            node.group.take(node.message, self.admitted[node.rows],
                            matched=self.matched[node.rows])
        rows = slice(self.nodes[level[0]].rows.start, self.nodes[level[-1]].rows.stop)
        if p.covering:  # step 3b, each row as a single run decides
            messages = np.concatenate([self.nodes[j].message for j in level])
            stack.cover(rows, messages, self.admitted[rows], matched=self.matched[rows])
        ties, noise = draws
        auction = cycle.auction_batch(stack.coefficient[rows], self.strength[rows],
                                      self.admitted[rows], None if noise is None else
                                      noise[rows], p.bid_noise, ties[rows],
                                      (self.bids[rows], self.ebids[rows], self.work[rows]))
        self.winner[rows] = auction.winners.of_run
        action = cycle.effector_batch(stack.action_code[rows], auction.winners).action
        for j in level:
            node = self.nodes[j]
            start = node.rows.start - rows.start
            outputs[node.name], choices[node.name] = node_output(
                node.plan, action[start:start + self.b], values[j])

    def _act_and_judge(self, t: int, percepts, outputs, choices, values) -> None:
        """Each robot moves; the trainer's tables give every system's verdict and pay."""
        top = outputs[self.top].tolist()
        caught = world.step_worlds(self.worlds, top)  # each as move(f) steps it alone
        judged, final, error, activity = [], [], [], []
        for c, percept, f in zip(self.controllers, percepts, top, strict=True):
            j = c.judgement(percept)
            judged.append(j)
            ok, off = j.of_final(f)
            final.append(ok)
            error.append(off)
            activity.append(activity_index(percept))
        self.final[:, t], self.error[:, t] = final, error
        self.activity[:, t], self.caught[:, t] = activity, caught
        settings, reward, no_choice = self.settings, self.params.reward, [NO_OUTPUT] * self.b
        for node in self.nodes:
            out = outputs[node.name].tolist()
            ok, paid = node_verdicts(
                [j.nodes[node.index] for j in judged], node.plan, settings, percepts,
                np.stack(values[node.index], axis=1).tolist() if node.reads_inputs else None,
                out, choices[node.name].tolist() if node.plan.selector else no_choice)
            rows = node.rows
            self.ok[rows] = ok
            self.reward[rows] = [reward if r is None else r for r in paid]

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
            c.count_steps(self.final[k], self.error[k], self.activity[k])
            out.append(run_arrays(
                self.final[k], {node.name: self.correct[node.rows.start + k]
                                for node in self.nodes},
                self.error[k], self.activity[k], self.caught[k]))
        return out
