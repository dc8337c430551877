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
all of it; the last cycle's step records, such as ``cs.last.auction``, are not kept).
Rare events go through the single-run functions on that system's own store:
covering (:func:`~dhlcs_edu.engine.cycle.cover`, and ZCS's φ test where the
vectorised shortcut cannot decide) and the GA
(:func:`~dhlcs_edu.engine.cycle.advance`). While the batch runs, each store's
strength is a row of the batch's array, so those functions change it in place.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dhlcs_edu.engine import covering, cycle
from dhlcs_edu.engine.batch import draw_blocks, leave_as_single, tables
from dhlcs_edu.engine.randomness import BLOCK
from dhlcs_edu.engine.rules import match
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
    """One classifier system of the wiring (node ``index``) in every robot: its rows
    ``rows`` of the batch, and its tables of steps 2, 3 and 5's rates for every
    message (``matched``, ``admitted``, ``rates``: (B, M, N)), taken with the
    single-run step functions over all M messages at once, as
    :mod:`dhlcs_edu.engine.batch` does."""

    def __init__(self, index: int, controllers: Sequence[Controller], first_row: int):
        plans = [c._plans[index] for c in controllers]
        self.index = index
        self.node, _, self.plan, _, self.below, self.selector = plans[0]
        self.systems = [cs for _, cs, *_ in plans]
        self.rows = slice(first_row, first_row + len(controllers))
        b, n = len(self.systems), self.systems[0].store.n
        self.every_message = np.arange(1 << self.systems[0].store.condition_length)
        m = len(self.every_message)
        self.matched = np.zeros((b, m, n), dtype=bool)
        self.admitted = np.zeros((b, m, n), dtype=bool)
        self.rates = np.zeros((b, m, n))
        self.eligible = np.zeros((b, n), dtype=bool)
        self.n_inputs = len(self.node.inputs)
        self.choice: list[int] = []

    def tabulate(self, k: int, changed: int | None = None) -> None:
        """Run k's rules changed: take its tables again, whole, or (``changed``: covering
        replaced that one rule) only the columns that can differ: the new rule's, and
        those of the rules whose eligibility the new threshold flipped. Every column of
        the tables depends on its own rule only (step 3's ``empty_pool = "all_matched"``
        is the exception, and is always taken whole)."""
        cs = self.systems[k]
        p, stats = cs.params, cs.compute_statistics()
        if changed is None or p.empty_pool != "no_winner":
            self.matched[k], self.admitted[k], self.rates[k] = tables(cs, self.every_message)
            self.eligible[k] = stats.eligible
            return
        flipped = stats.eligible != self.eligible[k]
        flipped[changed] = True
        columns = flipped.nonzero()[0]
        store = cs.store
        matched = match(store.care[columns], store.value[columns], self.every_message)
        admitted = matched & stats.eligible[columns]
        self.matched[k][:, columns] = matched
        self.admitted[k][:, columns] = admitted
        self.rates[k][:, columns] = cycle.tax_rates(matched, admitted, p)
        self.eligible[k] = stats.eligible


class _Batch:
    """The batch's state: every system's strengths, bid coefficients, actions, random
    blocks and previous winners as (L·B, ...) arrays, system by system."""

    def __init__(self, controllers: Sequence[Controller], steps: int):
        self.controllers = list(controllers)
        self.worlds = [c.world for c in controllers]
        self.encoding = controllers[0].encoding
        b = self.b = len(controllers)
        self.levels = _levels(controllers)
        order = [j for level in self.levels for j in level]  # rows level by level
        self.nodes = [None] * len(order)
        for position, j in enumerate(order):
            self.nodes[j] = _System(j, controllers, position * b)
        self.by_row = [self.nodes[j] for j in order]
        self.index_of = {node.node.name: node.index for node in self.nodes}
        self.systems = [cs for node in self.by_row for cs in node.systems]  # row r's system
        self.params = p = self.systems[0].params
        rows, n = len(self.systems), self.systems[0].store.n
        self.strength = np.stack([cs.store.strength for cs in self.systems])
        for r, cs in enumerate(self.systems):
            cs.store.strength = self.strength[r]  # a view: single-run steps change the batch
        self.coefficient = np.empty((rows, n))
        self.action_code = np.empty((rows, n), dtype=np.int64)
        for r in range(rows):
            self.load(r)
        self.previous = np.array([cs.previous_winner for cs in self.systems])
        self.noisy = p.bid_noise > 0
        self.ties = np.empty((rows, BLOCK))
        self.noise = np.empty((rows, BLOCK, n) if self.noisy else 0)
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

    def load(self, r: int, changed: int | None = None) -> None:
        """Row r's rules changed (or are new; ``changed``: only that rule): take its
        derived data again."""
        node, k = self.by_row[r // self.b], r % self.b
        cs = node.systems[k]
        node.tabulate(k, changed)
        self.coefficient[r] = cs.compute_statistics().coefficient
        self.action_code[r] = cs.store.action_code

    # -- one step of every robot ------------------------------------------------------
    def step(self, t: int) -> None:
        i = t % BLOCK
        if i == 0:
            draw_blocks(self.systems, self.ties, self.noise if self.noisy else None)
        percepts = [w.percept() for w in self.worlds]
        message = np.array([encode(p, self.encoding) for p in percepts], dtype=np.int64)
        outputs: list[np.ndarray | None] = [None] * len(self.nodes)
        values: list[list[np.ndarray]] = [[] for _ in self.nodes]
        for level in self.levels:                                    # steps 1-4, 7
            for j in level:
                values[j] = self._inputs(self.nodes[j], message, outputs)
            self._decide(level, i, values, outputs)
        p, winner = self.params, cycle.winners(self.winner)         # steps 5-6
        cycle.taxation_batch(self.strength, self.rates, winner, p.tax_scheme)
        cycle.clearinghouse_batch(self.strength, self.bids, winner, self.previous,
                                  p.bucket_brigade)
        self._act_and_judge(t, percepts, outputs, values)
        ok = np.array(self.ok)                                       # steps 8-9
        cycle.reinforcement_batch(self.strength, winner, ok,
                                  np.array(self.reward)[winner.rows], p.punishment)
        self.correct[:, t] = ok
        self.previous = self.winner.copy()
        if cycle.ga_due(t + 1, p.ga_period):
            for r, cs in enumerate(self.systems):
                advanced = cycle.advance(t, int(self.previous[r]), cs.store, cs.rngs["ga"], p)
                self.previous[r] = advanced.previous_winner
                cs.rules_changed()
                self.load(r)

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
            self.admitted[node.rows] = node.admitted[robots, joined]
        rows = slice(self.nodes[level[0]].rows.start, self.nodes[level[-1]].rows.stop)
        if p.covering:
            self._cover(level, rows)
        for j in level:
            node = self.nodes[j]
            self.rates[node.rows] = node.rates[robots, node.message]
        noise = self.noise[rows, i] if self.noisy else None
        auction = cycle.auction_batch(self.coefficient[rows], self.strength[rows],
                                      self.admitted[rows], noise, p.bid_noise,
                                      self.ties[rows, i])
        self.bids[rows] = auction.bids
        self.winner[rows] = auction.winners.of_run
        action = cycle.effector_batch(self.action_code[rows], auction.winners).action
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
        """Step 3b for every system of the level: :func:`covering.may_need` marks the
        systems that may need a cover, and those ask :func:`covering.needed` itself."""
        p = self.params
        ask = covering.may_need(self.admitted[rows], self.strength[rows], p.cover_below)
        for r in (np.flatnonzero(ask) + rows.start).tolist():
            node, k = self.by_row[r // self.b], r % self.b
            cs, msg = node.systems[k], int(node.message[k])
            if not covering.needed(self.admitted[r].nonzero()[0], self.strength[r], p.cover_below):
                continue
            record, self.previous[r] = cycle.cover(cs.store, msg, cs.approach, p,
                                                   cs.rngs["cover"], int(self.previous[r]))
            if record.replaced >= 0:
                cs.rules_changed()
                self.load(r, record.replaced)
                self.admitted[r] = node.admitted[k, msg]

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
        for r, cs in enumerate(self.systems):
            cs.store.strength = self.strength[r].copy()

    def results(self, steps: int) -> list[dict[str, np.ndarray]]:
        """Each controller's per-step arrays; each left as ``steps`` single steps leave it."""
        for r, cs in enumerate(self.systems):
            leave_as_single(cs, steps, self.previous[r], self.correct[r])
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
