"""Batched mode: many seeds of the multiplexer advanced at once.

Classroom sweeps run dozens of seeds. Here the arrays of B classifier
systems are stacked into (B, N) arrays and every step of the cycle is one
numpy operation for all runs. The arithmetic is the same functions in the
same order as the single run, and the random draws come from each run's own
generators in the same blocks, so **run k of a batch gives exactly the
result of a single run with seed k** (tests check strengths, rules and moves).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine import auction, ga, taxes
from dhlcs_edu.engine.classifier_system import ClassifierSystem, forget_replaced
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.randomness import BLOCK
from dhlcs_edu.engine.rules import match
from dhlcs_edu.engine.store import ClassifierStore
from dhlcs_edu.environments.multiplexer import Multiplexer, correct_output
from dhlcs_edu.errors import ParameterError


@dataclass
class BatchResult:
    """``correct[k, t]``: was move t of run k correct; ``systems[k]``: run k's final state."""

    correct: np.ndarray
    systems: list[ClassifierSystem]
    environments: list[Multiplexer]


def make_run(params: Params, seed: int, rules=None, address_bits: int = 2
             ) -> tuple[ClassifierSystem, Multiplexer]:
    """One classifier system and its multiplexer, both seeded from ``seed``."""
    length = 2 ** address_bits + address_bits
    cs = ClassifierSystem(params, rules=rules, seed=seed, condition_lengths=[length],
                          action_length=1)
    return cs, Multiplexer(cs.rngs["environment"], address_bits)


def _stack(systems: list[ClassifierSystem], name: str) -> np.ndarray:
    return np.stack([getattr(cs.store, name) for cs in systems])


def run_batch(params: Params, seeds: Sequence[int], steps: int, rules=None,
              address_bits: int = 2) -> BatchResult:
    """Run the multiplexer for ``steps`` cycles with every seed in ``seeds``."""
    if params.covering:
        raise ParameterError("covering", True, "batched mode does not cover yet; run the "
                             "seeds one by one (ClassifierSystem.run) or set covering = false")
    runs = [make_run(params, s, rules, address_bits) for s in seeds]
    systems = [cs for cs, _ in runs]
    envs = [env for _, env in runs]
    for cs in systems:
        cs.compute_statistics()
    b = len(systems)
    strength = _stack(systems, "strength")
    symbols, actions = _stack(systems, "symbols"), _stack(systems, "actions")
    for k, cs in enumerate(systems):  # the stores now live inside the batch arrays
        cs.store = ClassifierStore(symbols[k], actions[k], strength[k], cs.store.split)
    care, value = _stack(systems, "care"), _stack(systems, "value")
    action_code = _stack(systems, "action_code")
    eligible = np.stack([cs.eligible for cs in systems])
    coef = np.stack([cs._coef for cs in systems])
    n_messages = 2 ** systems[0].message_length
    every_run = np.arange(b)
    # matched[k, m, i]: does rule i of run k match message m (recomputed after each GA)
    table = np.empty((b, n_messages, care.shape[1]), dtype=bool)
    for m in range(n_messages):
        table[:, m] = match(care, value, m)
    previous = np.full(b, -1)
    correct = np.zeros((b, steps), dtype=bool)
    p = params
    noisy = p.bid_noise > 0
    for t in range(steps):
        i = t % BLOCK
        if i == 0:
            signals = np.stack([env.stream.refill() for env in envs])
            ties = np.stack([cs.tie.refill() for cs in systems])
            if noisy:
                noise = np.stack([cs.noise.refill() for cs in systems])
        msg = signals[:, i]
        matched = table[every_run, msg]
        admitted = matched & eligible
        if p.empty_pool == "all_matched":
            empty = ~admitted.any(axis=1)
            admitted[empty] = matched[empty]
        bid = auction.bids(coef, strength)
        ebid = auction.effective_bids(bid, noise[:, i] if noisy else None, p.bid_noise)
        winner = auction.select_winners(ebid, admitted, ties[:, i])
        rows = np.flatnonzero(winner >= 0)
        w = winner[rows]
        if p.tax_scheme == "paper":
            winner_mask = np.zeros_like(matched)
            winner_mask[rows, w] = True
            rates = taxes.paper_rates(matched, admitted, winner_mask, p.tax_bid, p.tax_life)
        else:
            rates = taxes.goldberg_rates(matched, p.tax_bid, p.tax_life)
        taxes.collect(strength, rates)
        pay = bid[rows, w]
        strength[rows, w] -= pay
        if p.bucket_brigade:
            has_prev = previous[rows] >= 0
            strength[rows[has_prev], previous[rows][has_prev]] += pay[has_prev]
        right = action_code[rows, w] == correct_output(msg[rows], address_bits)
        correct[rows, t] = right
        strength[rows[right], w[right]] += p.reward
        if p.punishment:
            wr, ww = rows[~right], w[~right]
            strength[wr, ww] += -np.minimum(p.punishment, strength[wr, ww])
        previous = winner
        if p.ga_period and (t + 1) % p.ga_period == 0:
            for k, cs in enumerate(systems):
                births = ga.run_ga(cs.store, cs.rngs["ga"], p.p_select, p.p_crossover,
                                   p.p_mutation, p.replacement, p.crowding_factor,
                                   p.crowding_subpop)
                previous[k] = forget_replaced(int(previous[k]), births)
                cs._invalidate()
                cs.compute_statistics()
                care[k], value[k] = cs.store.care, cs.store.value
                for m in range(n_messages):
                    table[k, m] = match(care[k], value[k], m)
                action_code[k], eligible[k], coef[k] = (cs.store.action_code, cs.eligible,
                                                        cs._coef)
    _write_back(systems, envs, correct, previous, steps)
    return BatchResult(correct, systems, envs)


def _write_back(systems, envs, correct, previous, steps) -> None:
    """Leave each run's objects as a single run of ``steps`` cycles would."""
    pos = steps % BLOCK or BLOCK
    for k, (cs, env) in enumerate(zip(systems, envs, strict=True)):
        cs.cycle, cs.previous_winner = steps, int(previous[k])
        for stream in (cs.tie, cs.noise, env.stream):
            if stream.block is not None:
                stream.position = pos
        for ok in correct[k]:
            cs.performance.record(bool(ok))
        if steps:
            env.signal = int(env.stream.block[pos - 1])
