"""Batched mode: many seeds advanced at once, through the same step functions.

Classroom sweeps run dozens of seeds. Here the strengths of B classifier
systems are stacked into a (B, N) array and every step of
:mod:`~dhlcs_edu.engine.cycle` runs once for all of them: the same functions a
single run calls, in their batch forms (``cycle.auction_batch`` and so on: (B, N)
arrays, the batch's :class:`~dhlcs_edu.engine.cycle.Winners`). As in a
single run, the match, the admission and the pre-winner tax rates depend only
on the message and the rules, so they are tabulated per message (a memo,
refreshed after each GA event). The random draws come from each run's own
generators in the same blocks, so **run k of a batch gives exactly the result
of a single run with seed k** (tests check strengths, rules, moves and the whole
state).

The environment is a parameter: one object per run with ``message()`` and
``judge(action)`` (the multiplexer is one). An environment class may offer a
vectorised view, ``batched(environments)``, with ``messages(t)``, ``judge(actions)``
and ``finish(steps)``; :class:`~dhlcs_edu.environments.multiplexer.Multiplexer`
does, so its signals are drawn a block at a time.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine import covering, cycle
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.randomness import BLOCK
from dhlcs_edu.engine.rules import match
from dhlcs_edu.errors import ParameterError

MAX_MESSAGE_BITS = 16
"""The batch tabulates every message; 2**16 of them is the practical limit."""


@dataclass
class BatchResult:
    """``correct[k, t]``: was move t of run k correct; ``systems[k]``: run k's final state."""

    correct: np.ndarray
    systems: list[ClassifierSystem]
    environments: list


def run_batch(params: Params, seeds: Sequence[int], steps: int,
              make: Callable[[Params, int], tuple[ClassifierSystem, object]]) -> BatchResult:
    """``steps`` cycles with every seed in ``seeds``; ``make(params, seed)`` builds one
    run's (system, environment). The multiplexer's version, with its default ``make``, is
    :func:`dhlcs_edu.environments.multiplexer.run_batch`."""
    runs = [make(params, s) for s in seeds]
    return run_systems([cs for cs, _ in runs], [env for _, env in runs], steps)


class _EachRun:
    """The vectorised view of environments that have none: one call per run."""

    def __init__(self, environments: Sequence, systems: Sequence[ClassifierSystem]):
        self.environments, self.systems = environments, systems

    def messages(self, t: int) -> np.ndarray:
        return np.array([cs.encode(env.message())
                         for cs, env in zip(self.systems, self.environments, strict=True)])

    def judge(self, actions: np.ndarray) -> np.ndarray:
        return np.array([bool(env.judge(int(a) if a >= 0 else None))
                         for env, a in zip(self.environments, actions.tolist(), strict=True)])

    def finish(self, steps: int) -> None:
        pass


def tables(cs: ClassifierSystem, messages: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Steps 2, 3 and 5's rates of system ``cs`` for every message in ``messages`` at
    once: the ``matched`` and ``admitted`` masks and the pre-winner tax ``rates``, each
    (M, N), the same step functions a single run calls per message."""
    p, store = cs.params, cs.store
    matched = match(store.care, store.value, messages)  # one row per message
    admitted = cycle.admission_table(matched, cs.compute_statistics(), p.empty_pool)
    return matched, admitted, cycle.tax_rates(matched, admitted, p)


def draw_blocks(systems: Sequence[ClassifierSystem], ties: np.ndarray,
                noise: np.ndarray | None) -> None:
    """At a block boundary each system draws its next block of tie-breaks (and of bid
    noise, if ``noise`` is given) into its row: the numbers it draws alone."""
    for k, cs in enumerate(systems):
        cs.tie.refill(out=ties[k])
        if noise is not None:
            cs.noise.refill(out=noise[k])


def prefetched_blocks(systems: Sequence[ClassifierSystem], steps: int, noisy: bool
                      ) -> Iterator[tuple[np.ndarray, np.ndarray | None]]:
    """Every block of tie-breaks and bid noise that ``steps`` cycles need, cycle by
    cycle: ``ties[i]`` (B,) and ``noise[i]`` (B, N) are every run's draws for cycle i of
    the block. Each block is drawn by :func:`draw_blocks` (each run from its own
    streams, in order); the next one is drawn in a second thread while the batch runs
    on the current one (numpy draws without holding the GIL), into a second set of
    arrays. No block beyond the last one needed is drawn, so every stream ends where a
    single run leaves it."""
    b, n = len(systems), systems[0].store.n
    sets = [(np.empty((b, BLOCK)), np.empty((b, BLOCK, n)) if noisy else None)
            for _ in range(2)]

    def draw(j: int) -> tuple[np.ndarray, np.ndarray | None]:
        ties, noise = sets[j % 2]
        draw_blocks(systems, ties, noise)
        by_cycle = None if noise is None else np.ascontiguousarray(noise.transpose(1, 0, 2))
        return ties.T.copy(), by_cycle

    count = -(-steps // BLOCK)
    if count == 0:
        return
    with ThreadPoolExecutor(1, thread_name_prefix="dhlcs-draw") as pool:
        pending = pool.submit(draw, 0)
        for j in range(count):
            block = pending.result()
            if j + 1 < count:
                pending = pool.submit(draw, j + 1)
            yield block


def leave_as_single(cs: ClassifierSystem, steps: int, previous_winner: int,
                    correct: np.ndarray) -> None:
    """Leave system ``cs`` of a batch as ``steps`` single cycles would: its counter, the
    previous winner, its block streams' positions and eq. (1)'s counters."""
    cs.cycle, cs.previous_winner = steps, int(previous_winner)
    position = steps % BLOCK or BLOCK
    for stream in (cs.tie, cs.noise):
        if stream.block is not None:
            stream.position = position
    cs.performance.record_many(correct)


class _Rules:
    """The per-run data derived from the rules, stacked: a memo of steps 2, 3 and 5's
    rates for every message, refreshed for run k after its rules change."""

    def __init__(self, systems: Sequence[ClassifierSystem]):
        self.systems = systems
        b, n = len(systems), systems[0].store.n
        messages = 2 ** systems[0].message_length
        self.matched = np.empty((b, messages, n), dtype=bool)
        self.admitted = np.empty((b, messages, n), dtype=bool)
        self.rates = np.empty((b, messages, n))
        self.coefficient = np.empty((b, n))
        self.action_code = np.empty((b, n), dtype=np.uint64)
        self.admitted_rows = self.admitted.reshape(b * messages, n)  # views: row k·M + m
        self.rates_rows = self.rates.reshape(b * messages, n)        # is run k's message m
        for k in range(b):
            self.load(k)

    def load(self, k: int) -> None:
        cs = self.systems[k]
        self.matched[k], self.admitted[k], self.rates[k] = tables(
            cs, np.arange(self.matched.shape[1]))
        self.coefficient[k] = cs.compute_statistics().coefficient
        self.action_code[k] = cs.store.action_code


def _check(systems: Sequence[ClassifierSystem]) -> Params:
    p = systems[0].params
    for cs in systems:
        if cs.params != p or cs.store.n != systems[0].store.n or cs.store.split != \
                systems[0].store.split:
            raise ParameterError("systems", cs.seed, "every run of a batch needs the same "
                                 "parameters and rule layout")
        if cs.cycle != 0:
            raise ParameterError("systems", cs.seed, "a batch starts from fresh systems "
                                 f"(cycle 0), not cycle {cs.cycle}")
    if systems[0].approach.admission is not None:
        raise ParameterError("approach", p.approach, "an approach with an admission "
                             "function decides the pool from the strengths in every cycle, "
                             "which batched mode tabulates in advance: run it single")
    if systems[0].message_length > MAX_MESSAGE_BITS:
        raise ParameterError("message length", systems[0].message_length,
                             f"batched mode allows at most {MAX_MESSAGE_BITS} bits")
    return p


def run_systems(systems: Sequence[ClassifierSystem], environments: Sequence, steps: int
                ) -> BatchResult:
    """``steps`` cycles of fresh systems, run k against ``environments[k]``."""
    p = _check(systems)
    batched = getattr(type(environments[0]), "batched", None)
    world = batched(environments) if batched else _EachRun(environments, systems)
    rules = _Rules(systems)
    strength = np.stack([cs.store.strength for cs in systems])
    row_start = np.arange(len(systems)) * rules.admitted.shape[1]
    previous = np.full(len(systems), -1)
    correct = np.zeros((len(systems), steps), dtype=bool)
    noisy = p.bid_noise > 0
    blocks = prefetched_blocks(systems, steps, noisy)  # each run's draws, a block ahead
    try:
        for t in range(steps):
            i = t % BLOCK
            if i == 0:
                ties, noise = next(blocks)
            msg = world.messages(t)                                        # step 1
            at = row_start + msg  # run k's table row for its message
            admitted = rules.admitted_rows.take(at, axis=0)                # steps 2-3 (memo)
            if p.covering:                                                 # step 3b
                admitted = _cover(systems, rules, strength, msg, previous, admitted)
            auction = cycle.auction_batch(rules.coefficient, strength, admitted,  # step 4
                                          noise[i] if noisy else None, p.bid_noise, ties[i])
            winners = auction.winners
            cycle.taxation_batch(strength, rules.rates_rows.take(at, axis=0),  # step 5
                                 winners, p.tax_scheme)
            cycle.clearinghouse_batch(strength, auction.bids, winners, previous,  # step 6
                                      p.bucket_brigade)
            ok = world.judge(cycle.effector_batch(rules.action_code, winners).action)  # 7
            correct[:, t] = ok
            cycle.reinforcement_batch(strength, winners, ok, p.reward, p.punishment)  # 8
            previous = winners.of_run                                            # step 9
            if cycle.ga_due(t + 1, p.ga_period):
                for k, cs in enumerate(systems):
                    cs.store.strength[:] = strength[k]
                    advanced = cycle.advance(t, int(previous[k]), cs.store, cs.rngs["ga"], p)
                    previous[k] = advanced.previous_winner
                    cs.rules_changed()
                    rules.load(k)
                    strength[k] = cs.store.strength
    finally:
        blocks.close()  # the drawing thread ends with the batch
    _write_back(systems, strength, correct, previous, steps)
    world.finish(steps)
    return BatchResult(correct, list(systems), list(environments))


def _cover(systems, rules: _Rules, strength: np.ndarray, msg: np.ndarray,
           previous: np.ndarray, admitted: np.ndarray) -> np.ndarray:
    """Covering for the runs that need it (rare): :func:`covering.may_need` marks the
    runs whose pool may need a cover (empty, or with ``cover_below`` = φ > 0 weaker than
    φ × the mean), :func:`covering.needed` decides for each as in a single run, and the
    single run's step covers run k's store; then run k's tables are taken again.
    Returns every run's pool (``admitted``, (B, N)) after covering."""
    p = systems[0].params
    changed = False
    for k in np.flatnonzero(covering.may_need(admitted, strength, p.cover_below)).tolist():
        if not covering.needed(admitted[k].nonzero()[0], strength[k],
                               p.cover_below):
            continue
        cs = systems[k]
        cs.store.strength[:] = strength[k]
        record, previous[k] = cycle.cover(cs.store, int(msg[k]), cs.approach, cs.params,
                                          cs.rngs["cover"], int(previous[k]))
        if record.replaced >= 0:
            cs.rules_changed()
            rules.load(k)
            strength[k] = cs.store.strength
            changed = True
    if not changed:
        return admitted
    return rules.admitted[np.arange(len(systems)), msg]


def _write_back(systems, strength, correct, previous, steps) -> None:
    """Leave each run's system as a single run of ``steps`` cycles would."""
    for k, cs in enumerate(systems):
        cs.store.strength[:] = strength[k]
        leave_as_single(cs, steps, previous[k], correct[k])
