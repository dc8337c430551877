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
all of it; the last cycle's step records, such as ``cs.bidding``, are not kept).
Rare events go through the single-run functions on that system's own store:
covering (:func:`~dhlcs_edu.engine.cycle.cover`, and ZCS's φ test where the
vectorised shortcut cannot decide) and the GA
(:func:`~dhlcs_edu.engine.cycle.advance`). While the batch runs, each store's
strength is a row of the batch's array, so those functions change it in place.

Step 3 comes from tables of every message (the match, the admission and the
pre-winner tax rates depend only on the message and the rules), except for a
system whose approach has an ``admission`` function (a student's, which reads the
strengths): its pool is taken every step through that function
(:meth:`~dhlcs_edu.engine.approaches.Approach.admit`), as a single run takes it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dhlcs_edu.engine import covering, cycle
from dhlcs_edu.engine.batch import draw_blocks, leave_as_single, tables
from dhlcs_edu.engine.randomness import BLOCK
from dhlcs_edu.engine.rules import match
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.controller import Controller
from dhlcs_edu.environments.robot.judging import activity_index, node_verdicts
from dhlcs_edu.environments.robot.plans import (
    NO_OUTPUT,
    NodePlan,
    move,
    node_input,
    node_output,
)
from dhlcs_edu.environments.robot.records import run_arrays
from dhlcs_edu.environments.robot.sensors import encode
from dhlcs_edu.environments.robot.wiring import levels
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
        same = (c.params.replace(approach=first.params.approach) == first.params
                and c.settings == first.settings and c.encoding == first.encoding
                and c.world.layout == first.world.layout)
        if not same:
            raise ParameterError("controllers", c.seed, "every controller of a batch needs "
                                 "the same parameters (the approach may differ), wiring, "
                                 "layout and trainer settings")


class _Node:
    """One node of the wiring (its ``plan``, node ``index``) in every robot: its rows
    ``rows`` of the batch, and its tables of steps 2, 3 and 5's rates for every
    message (``matched``, ``admitted``, ``rates``: (B, M, N)), taken with the
    single-run step functions over all M messages at once, as
    :mod:`dhlcs_edu.engine.batch` does. ``dynamic``: the robots whose approach decides
    the pool every step (an admission function)."""

    def __init__(self, index: int, plan: NodePlan, controllers: Sequence[Controller],
                 first_row: int):
        self.index, self.plan, self.name = index, plan, plan.name
        self.systems = [c.systems[plan.name] for c in controllers]
        self.rows = slice(first_row, first_row + len(controllers))
        b, n = len(self.systems), self.systems[0].store.n
        self.every_message = np.arange(1 << self.systems[0].store.condition_length)
        m = len(self.every_message)
        self.matched = np.zeros((b, m, n), dtype=bool)
        self.admitted = np.zeros((b, m, n), dtype=bool)
        self.rates = np.zeros((b, m, n))
        self.eligible = np.zeros((b, n), dtype=bool)
        self.dynamic = [k for k, cs in enumerate(self.systems) if cs.approach.admission]
        self.reads_inputs = trainer.target_reads_inputs(
            plan.node.role, controllers[0].settings.coordinator_target)
        self.message = np.zeros(b, dtype=np.int64)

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

    def pool(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Robot k's step 3 and 5's rates for this step's message: from the tables, or
        (a dynamic approach) through the approach's admission function on the store's
        strengths now, as a single run takes it."""
        cs, msg = self.systems[k], int(self.message[k])
        matched = self.matched[k, msg]
        if cs.approach.admission is None:
            return self.admitted[k, msg], self.rates[k, msg]
        store, p = cs.store, cs.params
        dynamic = cs.approach.admit(store.specificity, store.has_hash, matched,
                                    store.strength.copy())
        admitted = cycle.admit(matched, cs.compute_statistics(), p.empty_pool,
                               dynamic).admitted
        return admitted, cycle.tax_rates(matched, admitted, p)


class _Batch:
    """The batch's state: every system's strengths, bid coefficients, actions, random
    blocks and previous winners as (L·B, ...) arrays, system by system."""

    def __init__(self, controllers: Sequence[Controller], steps: int):
        self.controllers = list(controllers)
        self.worlds = [c.world for c in controllers]
        first = controllers[0]
        self.encoding, self.settings = first.encoding, first.settings
        b = self.b = len(controllers)
        self.levels = levels(first.wiring)
        order = [j for level in self.levels for j in level]  # rows level by level
        self.nodes: list[_Node] = [None] * len(order)
        for position, j in enumerate(order):
            self.nodes[j] = _Node(j, first.plans[j], controllers, position * b)
        self.by_row = [self.nodes[j] for j in order]
        self.top = first.wiring.top.name
        self.systems = [cs for node in self.by_row for cs in node.systems]  # row r's system
        self.params = p = self.systems[0].params  # all but the approach are shared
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
        self.ok = np.zeros(rows, dtype=bool)
        self.reward = np.zeros(rows)
        self.correct = np.zeros((rows, steps), dtype=bool)
        self.final = np.zeros((b, steps), dtype=bool)
        self.error = np.zeros((b, steps), dtype=np.int8)
        self.activity = np.zeros((b, steps), dtype=np.int8)
        self.caught = np.zeros((b, steps), dtype=bool)
        self.robots = np.arange(b)  # row k of a per-robot array is robot k
        self.pools: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        """This step's pools and tax rates of the rows whose approach is dynamic."""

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
        outputs: dict[str, np.ndarray] = {}
        choices: dict[str, np.ndarray] = {}
        values: list[list[np.ndarray]] = [[] for _ in self.nodes]
        for level in self.levels:                                    # steps 1-4, 7
            for j in level:
                node = self.nodes[j]
                values[j], node.message = node_input(node.plan, message, outputs)
            self._decide(level, i, values, outputs, choices)
        p, winner = self.params, cycle.winners(self.winner)         # steps 5-6
        cycle.collect_taxes(self.strength, self.rates, winner, p.tax_scheme)
        cycle.clear(self.strength, self.bids, winner, self.previous, p.bucket_brigade)
        self._act_and_judge(t, percepts, outputs, choices, values)
        ok = self.ok                                                 # steps 8-9
        cycle.reinforce(self.strength, winner, ok, self.reward[winner.rows], p.punishment)
        self.correct[:, t] = ok
        self.previous = self.winner.copy()
        if cycle.ga_due(t + 1, p.ga_period):
            for r, cs in enumerate(self.systems):
                advanced = cycle.advance(t, int(self.previous[r]), cs.store, cs.rngs["ga"],
                                         cs.params)
                self.previous[r] = advanced.previous_winner
                cs.rules_changed()
                self.load(r)

    def _decide(self, level: list[int], i: int, values, outputs, choices) -> None:
        """Steps 1-4 and 7 for the systems of one level, of every robot at once."""
        p, robots, pools = self.params, self.robots, self.pools
        for j in level:
            node = self.nodes[j]
            self.admitted[node.rows] = node.admitted[robots, node.message]
            for k in node.dynamic:
                r = node.rows.start + k
                pools[r] = node.pool(k)
                self.admitted[r] = pools[r][0]
        rows = slice(self.nodes[level[0]].rows.start, self.nodes[level[-1]].rows.stop)
        if p.covering:
            self._cover(level, rows)
        for j in level:
            node = self.nodes[j]
            self.rates[node.rows] = node.rates[robots, node.message]
            for k in node.dynamic:
                self.rates[node.rows.start + k] = pools.pop(node.rows.start + k)[1]
        admission = cycle.Admission(None, None, self.admitted[rows], None, False)
        noise = self.noise[rows, i] if self.noisy else None
        bidding = cycle.auction(self.coefficient[rows], self.strength[rows], admission, noise,
                                p.bid_noise, self.ties[rows, i])
        self.bids[rows] = bidding.bids
        self.winner[rows] = bidding.winner.of_run
        action = cycle.effect(self.action_code[rows], bidding.winner).action
        for j in level:
            node = self.nodes[j]
            start = node.rows.start - rows.start
            outputs[node.name], choices[node.name] = node_output(
                node.plan, action[start:start + self.b], values[j])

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
            record, self.previous[r] = cycle.cover(cs.store, msg, cs.approach, cs.params,
                                                   cs.rngs["cover"], int(self.previous[r]))
            if record.replaced >= 0:
                cs.rules_changed()
                self.load(r, record.replaced)
                pool = node.pool(k)  # steps 2-3 again over the changed store
                if r in self.pools:
                    self.pools[r] = pool
                self.admitted[r] = pool[0]

    def _act_and_judge(self, t: int, percepts, outputs, choices, values) -> None:
        """Each robot moves; the trainer's tables give every system's verdict and pay."""
        top = outputs[self.top].tolist()
        judged, final, error, activity, caught = [], [], [], [], []
        for c, world, percept, f in zip(self.controllers, self.worlds, percepts, top,
                                        strict=True):
            before = world.catches
            action = move(f)
            if action is None:
                world.step(None, False)
            else:
                world.step(*action)
            j = c.judgement(percept)
            judged.append(j)
            final.append(j.final_ok[f])  # f = -1: the tables' last entry, no winner
            error.append(j.final_error[f])
            activity.append(activity_index(percept))
            caught.append(world.catches != before)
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
        for r, cs in enumerate(self.systems):
            cs.store.strength = self.strength[r].copy()

    def results(self, steps: int) -> list[dict[str, np.ndarray]]:
        """Each controller's per-step arrays; each left as ``steps`` single steps leave it."""
        for r, cs in enumerate(self.systems):
            leave_as_single(cs, steps, self.previous[r], self.correct[r])
            cs.record = False  # as Controller.run leaves it
        out = []
        for k, c in enumerate(self.controllers):
            c.count_steps(self.final[k], self.error[k], self.activity[k])
            out.append(run_arrays(
                self.final[k], {node.name: self.correct[node.rows.start + k]
                                for node in self.nodes},
                self.error[k], self.activity[k], self.caught[k]))
        return out
