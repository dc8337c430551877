"""Batched mode: many seeds advanced at once, through the same step functions.

Classroom sweeps run dozens of seeds. Here the strengths of B classifier
systems are stacked into a (B, N) array and every step of
:mod:`~dhlcs_edu.engine.cycle` runs once for all of them: the same functions a
single run calls, in their batch forms (``cycle.auction_batch`` and so on: (B, N)
arrays, the batch's :class:`~dhlcs_edu.engine.cycle.Winners`). As in a
single run, the match, the admission and the pre-winner tax rates depend only
on the message and the rules, so they are tabulated per message (a memo,
refreshed after each GA event); an approach with an admission function (a student's)
takes its pool from the strengths in every cycle, run by run, as a single run does. The random draws come from each run's own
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

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine import cycle
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.stack import STOPPED, Stack, check_fresh
from dhlcs_edu.errors import ParameterError

MAX_MESSAGE_BITS = 16
"""The batch tabulates every message (a byte per message and rule, per run): 2**16 of
them is the practical limit. The robot's lockstep, five systems per robot, stops at 12
(:data:`dhlcs_edu.environments.robot.batch.MAX_MESSAGE_BITS`)."""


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


def _check(systems: Sequence[ClassifierSystem]) -> Params:
    first = systems[0]
    check_fresh("systems", systems, lambda cs: cs.params == first.params and
                cs.store.n == first.store.n and cs.store.split == first.store.split,
                "every run of a batch needs the same parameters and rule layout")
    if first.message_length > MAX_MESSAGE_BITS:
        raise ParameterError("message length", first.message_length,
                             f"batched mode allows at most {MAX_MESSAGE_BITS} bits")
    return first.params


def run_systems(systems: Sequence[ClassifierSystem], environments: Sequence, steps: int
                ) -> BatchResult:
    """``steps`` cycles of fresh systems, run k against ``environments[k]``: row k of a
    :class:`~dhlcs_edu.engine.stack.Stack` (the batch core the robot's lockstep shares),
    its random blocks drawn a block ahead by a second thread."""
    p = _check(systems)
    batched = getattr(type(environments[0]), "batched", None)
    world = batched(environments) if batched else _EachRun(environments, systems)
    stack = Stack([systems], steps, prefetch=True)
    rules, strength = stack.groups[0], stack.strength
    admitted, rates = np.empty_like(strength, dtype=bool), np.empty_like(strength)
    # buffers the step functions write into every cycle (the records are not kept):
    # bids, effective bids, the winner selection's scratch, tax amounts
    bids, ebids, work, amounts = (np.empty_like(strength) for _ in range(4))
    correct = np.zeros((len(systems), steps), dtype=bool)
    everything = slice(0, len(systems))
    try:
        for t in range(steps):
            ties, noise = stack.draw(t)
            msg = world.messages(t)                                        # step 1
            rules.take(msg, admitted, rates)                               # steps 2-3 (memo)
            if p.covering:                                                 # step 3b
                stack.cover(everything, msg, admitted, rates)
            auction = cycle.auction_batch(stack.coefficient, strength, admitted,  # step 4
                                          noise, p.bid_noise, ties, (bids, ebids, work))
            winners = auction.winners
            cycle.taxation_batch(strength, rates, winners, p.tax_scheme,   # step 5
                                 (rates, amounts))
            cycle.clearinghouse_batch(strength, auction.bids, winners,     # step 6
                                      stack.previous, p.bucket_brigade)
            ok = world.judge(cycle.effector_batch(stack.action_code, winners).action)  # 7
            correct[:, t] = ok
            cycle.reinforcement_batch(strength, winners, ok, p.reward, p.punishment)  # 8
            stack.advance(t, winners.of_run)                               # step 9
    except BaseException:  # stopped part-way: no single run is in this state
        for cs in systems:
            cs.cycle = STOPPED
        raise
    finally:
        stack.release()
    stack.leave_as_single(steps, correct)
    world.finish(steps)
    return BatchResult(correct, list(systems), list(environments))
