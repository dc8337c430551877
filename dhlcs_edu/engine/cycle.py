"""The execution cycle, one function per step, each returning a small frozen record.

The paper's cycle (sections II and VI), in its order; each step has one name, shared
by its function here, its record and the :class:`ClassifierSystem` method and
attribute (``cs.auction()`` returns an :class:`Auction`, kept as ``cs.last.auction``):

 1. :func:`detectors`     – the detector message(s) go on the message list
 2. :func:`match`         – which classifiers' conditions match the message
 3. :func:`admission`     – the approach's statistic of σ and its threshold
                            decide which matching classifiers enter the matching pool
 3b. :func:`cover`        – optional (:mod:`~dhlcs_edu.engine.covering`): a new rule if
                            the pool is empty
 4. :func:`auction`       – every pool member bids; the highest effective bid wins
 5. :func:`taxation`      – Tax_bid and Tax_life
 6. :func:`clearinghouse` – the winner pays its bid (bucket brigade)
 7. :func:`effector`      – the winner's action goes to the effectors
 8. :func:`reinforcement` – the environment's reward (or punishment) goes to the winner
 9. :func:`advance`       – the cycle counter, the previous winner for the bucket
                            brigade, and the GA every ``ga_period`` cycles

(The paper's words: "In AOC the processes auction, clearinghouse and taxation are
achieved"; detectors, effectors, reinforcement and advance are Goldberg's SCS.)

Every function takes what it needs as arguments: nothing comes from a hidden
earlier call. Steps 5-8 change ``strength`` in place (that is what they do in
the paper) and return what they did. Steps 4-8 also have a batch form for B runs
at once (strengths of shape (B, N)), ``auction_batch`` and so on, returning batch
records whose fields say what they hold. Each form calls the mechanism's own form,
and the two sit side by side in the mechanism's module (:mod:`~dhlcs_edu.engine.auction`,
:mod:`~dhlcs_edu.engine.taxes`, :mod:`~dhlcs_edu.engine.clearinghouse`), so a change to a
mechanism is made in one place. See :mod:`~dhlcs_edu.engine.batch`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine import auction as bidding
from dhlcs_edu.engine import clearinghouse as house
from dhlcs_edu.engine import covering, ga, taxes
from dhlcs_edu.engine.approaches import Approach
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.rules import match as match_rules
from dhlcs_edu.engine.store import ClassifierStore

STEPS = ("detectors", "match", "admission", "cover", "auction", "taxation", "clearinghouse",
         "effector", "reinforcement", "advance")
"""The steps of one cycle, in order (``cover`` does nothing unless it is needed): the
names of the step functions, of the :class:`ClassifierSystem` methods and of the
records kept in ``cs.last``."""


class Statistics(NamedTuple):
    """What depends only on the rules (recomputed when the GA or covering changes them):
    the approach's ``threshold`` over σ, the ``eligible`` mask of rules whose σ passes it,
    and each rule's bid ``coefficient`` C_bid·(b1 + b2·σ)."""

    threshold: float
    eligible: np.ndarray
    coefficient: np.ndarray


class Detectors(NamedTuple):
    """Step 1: the message list of cycle ``cycle`` (0-based) as one integer."""

    cycle: int
    message: int


class Match(NamedTuple):
    """Step 2: ``matched[i]`` is True when rule i's conditions match ``message``."""

    message: int
    matched: np.ndarray


class Admission(NamedTuple):
    """Step 3: the approach's ``threshold`` and ``eligible`` mask, the ``admitted`` mask
    (the matching pool), its indices ``pool``, and ``fallback``: True when nothing
    passed and ``empty_pool = "all_matched"`` admitted every match."""

    threshold: float
    eligible: np.ndarray
    admitted: np.ndarray
    pool: np.ndarray
    fallback: bool


class Auction(NamedTuple):
    """Step 4: every rule's ``bids`` and ``effective_bids`` (read them at the pool's
    indices) and the ``winner`` (-1: the pool was empty)."""

    bids: np.ndarray
    effective_bids: np.ndarray
    winner: int


class Taxation(NamedTuple):
    """Step 5: the tax ``rates`` (fractions of strength) and ``amounts`` per rule."""

    rates: np.ndarray
    amounts: np.ndarray


class Clearinghouse(NamedTuple):
    """Step 6: ``payer`` (the winner) paid ``amount`` to ``payee`` (-1: out of the
    system). ``payer`` is -1 when there was no winner."""

    payer: int
    payee: int
    amount: float


class Effector(NamedTuple):
    """Step 7: the effector ``action`` as an integer (None: no winner, nothing to do)."""

    action: int | None


class Reinforcement(NamedTuple):
    """Step 8: was the move ``correct``, the strength ``change`` paid to the winner
    (reward > 0, punishment < 0) and the winner's ``strength`` afterwards (None: no
    winner)."""

    correct: bool
    change: float
    strength: float | None


class Advance(NamedTuple):
    """Step 9: the new ``cycle`` counter, the ``previous_winner`` the next cycle's
    bucket brigade pays (-1 if the GA replaced it), and the GA's ``births``."""

    cycle: int
    previous_winner: int
    births: tuple[ga.Birth, ...]


# -- the records of a batch of B runs ---------------------------------------------
class Winners(NamedTuple):
    """A batch's winners: ``of_run[k]`` is run k's winner (-1: an empty pool); ``rows``
    are the runs that have one and ``rules`` their winners, as the steps index them."""

    of_run: np.ndarray
    rows: np.ndarray
    rules: np.ndarray


class BatchAuction(NamedTuple):
    """Step 4 of B runs: ``bids`` and ``effective_bids`` (B, N) and the ``winners``."""

    bids: np.ndarray
    effective_bids: np.ndarray
    winners: Winners


class BatchTaxation(NamedTuple):
    """Step 5 of B runs: the tax ``rates`` and ``amounts`` (B, N), one row per run."""

    rates: np.ndarray
    amounts: np.ndarray


class BatchClearinghouse(NamedTuple):
    """Step 6 of B runs, over the runs that have a winner (``Winners.rows``): their
    ``payers`` (the winners), ``payees`` (-1: out of the system) and ``amounts``."""

    payers: np.ndarray
    payees: np.ndarray
    amounts: np.ndarray


class BatchEffector(NamedTuple):
    """Step 7 of B runs: ``action[k]`` is run k's effector action (-1: no winner)."""

    action: np.ndarray


class BatchReinforcement(NamedTuple):
    """Step 8 of B runs: ``correct`` (B,) and the ``change`` paid to each winner, over
    the runs that have one (``Winners.rows``)."""

    correct: np.ndarray
    change: np.ndarray


def winners(winner: np.ndarray) -> Winners:
    """The :class:`Winners` of a (B,) array of winners."""
    rows = (winner >= 0).nonzero()[0]
    return _record(Winners, (winner, rows, winner[rows]))


NO_CLEARING = Clearinghouse(-1, -1, 0.0)
_record = tuple.__new__
"""``_record(Auction, (bids, ebids, winner))`` is ``Auction(bids, ebids, winner)`` without
the keyword-argument machinery: twice as fast, and these records are built every cycle."""


def compute_statistics(store: ClassifierStore, approach: Approach, p: Params,
                       threshold: float | None = None) -> Statistics:
    """The approach's statistic of σ over the whole store and its threshold (the
    paper's step 2 of each approach), and the bid coefficients. A built-in approach's
    threshold depends on the store's σ only through their multiset
    (:data:`~dhlcs_edu.engine.covering.SYMMETRIC`), so it is remembered by the σ
    histogram (:func:`~dhlcs_edu.engine.covering.remembered`), or given as
    ``threshold`` when it was just found over this very store (``Cover.threshold``)."""
    spec, has_hash = store.specificity, store.has_hash
    if covering.SYMMETRIC.get(approach.name) is not approach:
        threshold = approach.threshold(spec, has_hash, p.x)
    elif threshold is None:
        threshold = covering.remembered(
            approach, p.x, covering.histogram(spec, store.condition_length),
            lambda: approach.threshold(spec, has_hash, p.x))
    eligible = spec <= threshold if approach.inclusive else spec < threshold
    coefficient = bidding.bid_coefficient(spec, p.c_bid, p.bid_b1, p.bid_b2)
    return Statistics(float(threshold), eligible, coefficient)


def detectors(cycle: int, message: int) -> Detectors:
    """Step 1: place the detector message (already encoded, see
    :func:`~dhlcs_edu.engine.rules.encode_message`) on the message list."""
    return _record(Detectors, (cycle, message))


def match(store: ClassifierStore, message: int) -> Match:
    """Step 2: compare the message list with every condition."""
    return Match(message, match_rules(store.care, store.value, message))


def admission(matched: np.ndarray, statistics: Statistics, empty_pool: str,
              dynamic: np.ndarray | None = None) -> Admission:
    """Step 3: the matching rules whose σ passes the approach enter the matching pool.

    ``empty_pool`` says what happens when none does ("no_winner" or "all_matched").
    ``dynamic``: the pool a student's admission function chose this cycle
    (:meth:`Approach.admit`), used instead of the σ threshold.
    """
    admitted = matched & statistics.eligible if dynamic is None else dynamic.copy()
    fallback = empty_pool == "all_matched" and not admitted.any()
    if fallback:
        admitted = matched
    return Admission(statistics.threshold, statistics.eligible, admitted,
                     admitted.nonzero()[0], fallback)


def admission_table(matched: np.ndarray, statistics: Statistics, empty_pool: str
                    ) -> np.ndarray:
    """Step 3 for M messages at once (``matched`` (M, N), one row per message): the
    ``admitted`` mask of each, as :func:`admission` takes it for one message."""
    admitted = matched & statistics.eligible
    if empty_pool == "all_matched":
        empty = ~admitted.any(axis=1)
        admitted[empty] = matched[empty]
    return admitted


def cover(store: ClassifierStore, message: int, approach: Approach, p: Params,
          rng: np.random.Generator, previous_winner: int) -> tuple[covering.Cover, int]:
    """Step 3b, for an empty pool with ``covering`` on: a new rule for ``message`` replaces
    the weakest (see :mod:`~dhlcs_edu.engine.covering`). Returns the record and the
    previous winner, forgotten (-1) if it was the rule replaced. The caller then takes
    steps 2 and 3 again over the changed store."""
    record = covering.cover(store, message, approach, p.x, p.p_cover_hash, rng)
    if record.replaced >= 0 and record.replaced == previous_winner:
        previous_winner = -1  # the rule that earned the payment is gone
    return record, previous_winner


def auction(coefficient: np.ndarray, strength: np.ndarray, admission: Admission,
            noise: np.ndarray | None, bid_noise: float | None, u: float) -> Auction:
    """Step 4: ``bid = C_bid·(b1 + b2·σ)·strength``; ``ebid = bid + bid_noise·noise``;
    the highest effective bid in the pool wins, ties broken by the uniform ``u``.
    ``bid_noise`` None: ``noise`` is the term bid_noise·noise already (as a single run
    draws it, :meth:`~dhlcs_edu.engine.randomness.BlockStream.next_scaled`)."""
    bids = bidding.bids(coefficient, strength)
    ebids = bidding.effective_bids(bids, noise, bid_noise)
    winner = bidding.select_winner(ebids, admission.admitted, u, admission.pool)
    return _record(Auction, (bids, ebids, winner))


def auction_batch(coefficient: np.ndarray, strength: np.ndarray, admitted: np.ndarray,
                  noise: np.ndarray | None, bid_noise: float, u: np.ndarray,
                  out: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                  ) -> BatchAuction:
    """:func:`auction` for B runs: ``admitted`` (B, N) holds each run's matching pool,
    ``u`` (B,) each run's tie-break. ``out``: three (B, N) float arrays (a batch's
    buffers, reused every cycle) for the bids, the effective bids (unused without
    noise: they are the bids) and the winner selection's scratch; None: new arrays."""
    bids_out, ebids_out, work = (None, None, None) if out is None else out
    bids = bidding.bids(coefficient, strength, bids_out)
    ebids = bidding.effective_bids(bids, noise, bid_noise, ebids_out)
    return _record(BatchAuction, (bids, ebids, winners(
        bidding.select_winners(ebids, admitted, u, work))))


def tax_rates(matched: np.ndarray, admitted: np.ndarray, p: Params,
              out: np.ndarray | None = None, work: np.ndarray | None = None) -> np.ndarray:
    """Step 5's rates before the winner is known (see :mod:`~dhlcs_edu.engine.taxes`);
    into ``out`` if given, ``work`` a float array of its shape as scratch (a batch's
    buffers)."""
    if p.tax_scheme == "paper":
        return taxes.paper_rates(matched, admitted, None, p.tax_bid, p.tax_life, out, work)
    return taxes.goldberg_rates(matched, p.tax_bid, p.tax_life, out)


def taxation(strength: np.ndarray, rates: np.ndarray, winner: int, scheme: str) -> Taxation:
    """Step 5: take ``rate · strength`` from every rule. Under the paper's scheme the
    winner is exempt from Tax_bid (``rates`` come from :func:`tax_rates`)."""
    if scheme == "paper":
        rates = taxes.exempt_winner(rates, winner)
    return _record(Taxation, (rates, taxes.collect(strength, rates)))


def taxation_batch(strength: np.ndarray, rates: np.ndarray, winners: Winners,
                   scheme: str, out: tuple[np.ndarray, np.ndarray] | None = None
                   ) -> BatchTaxation:
    """:func:`taxation` for B runs: ``strength`` and ``rates`` (B, N). ``out``: two
    (B, N) float arrays for the record's rates (may be ``rates`` itself, the winners
    then exempted in place) and amounts (a batch's buffers); None: new arrays."""
    rates_out, amounts_out = (None, None) if out is None else out
    if scheme == "paper":
        rates = taxes.exempt_winners(rates, winners.rows, winners.rules, rates_out)
    elif rates_out is not None and rates_out is not rates:
        np.copyto(rates_out, rates)
        rates = rates_out
    return _record(BatchTaxation, (rates, taxes.collect(strength, rates, amounts_out)))


def clearinghouse(strength: np.ndarray, bids: np.ndarray, winner: int, previous_winner: int,
                  bucket_brigade: bool) -> Clearinghouse:
    """Step 6: the winner pays the bid it made in step 4, to the previous cycle's
    winner under the bucket brigade, otherwise out of the system."""
    if winner < 0:
        return NO_CLEARING
    amount = bids.item(winner)
    payee = house.clear(strength, winner, amount, previous_winner, bucket_brigade)
    return _record(Clearinghouse, (winner, payee, amount))


def clearinghouse_batch(strength: np.ndarray, bids: np.ndarray, winners: Winners,
                        previous_winner: np.ndarray, bucket_brigade: bool
                        ) -> BatchClearinghouse:
    """:func:`clearinghouse` for B runs; ``previous_winner`` (B,) is each run's."""
    rows, rules = winners.rows, winners.rules
    amounts = bids[rows, rules]
    payees = house.clear_batch(strength, rows, rules, amounts, previous_winner,
                               bucket_brigade)
    return _record(BatchClearinghouse, (rules, payees, amounts))


def effector(action_code, winner: int) -> Effector:
    """Step 7: the winner's action goes to the effectors (None: no winner).

    ``action_code`` holds each rule's action as an integer (a list or an array)."""
    return _record(Effector, (int(action_code[winner]) if winner >= 0 else None,))


def effector_batch(action_code: np.ndarray, winners: Winners) -> BatchEffector:
    """:func:`effector` for B runs: ``action_code`` (B, N); -1 where a run has no winner."""
    action = np.full(len(winners.of_run), -1, dtype=np.int64)
    action[winners.rows] = action_code[winners.rows, winners.rules]
    return _record(BatchEffector, (action,))


def reinforcement(strength: np.ndarray, winner: int, correct: bool, reward: float,
                  punishment: float) -> Reinforcement:
    """Step 8: pay ``reward`` to a correct winner; take ``punishment`` (at most its
    strength) from a wrong one."""
    if winner < 0:
        return _record(Reinforcement, (bool(correct), 0.0, None))
    correct = bool(correct)
    change = house.reinforce(strength, winner, correct, reward, punishment)
    return _record(Reinforcement, (correct, change, strength.item(winner)))


def reinforcement_batch(strength: np.ndarray, winners: Winners, correct: np.ndarray,
                        reward, punishment: float) -> BatchReinforcement:
    """:func:`reinforcement` for B runs: ``correct`` (B,) is every run's verdict,
    ``reward`` one value or one per winning run (``Winners.rows``)."""
    change = house.reinforce_batch(strength, winners.rows, winners.rules, correct, reward,
                                   punishment)
    return _record(BatchReinforcement, (correct, change))


def ga_due(cycle: int, ga_period: int) -> bool:
    """Is a GA event due once ``cycle`` cycles are complete? (never for period 0)"""
    return bool(ga_period) and cycle % ga_period == 0


def run_ga(store: ClassifierStore, rng: np.random.Generator, p: Params) -> tuple[ga.Birth, ...]:
    """One GA event on ``store`` with the parameters ``p`` (see :mod:`~dhlcs_edu.engine.ga`)."""
    return tuple(ga.run_ga(store, rng, p.p_select, p.p_crossover, p.p_mutation,
                           p.replacement, p.crowding_factor, p.crowding_subpop))


def forget_replaced(winner: int, births: Sequence[ga.Birth]) -> int:
    """The previous winner for the next cycle: -1 if the GA replaced it."""
    if winner >= 0 and any(b.replaced == winner for b in births):
        return -1
    return winner


def advance(cycle: int, winner: int, store: ClassifierStore, rng: np.random.Generator,
            p: Params) -> Advance:
    """Step 9: count the cycle; when ``cycle + 1`` is a multiple of ``ga_period``, run
    the GA; this cycle's winner becomes the next cycle's previous winner."""
    cycle += 1
    if not ga_due(cycle, p.ga_period):
        return _record(Advance, (cycle, winner, ()))
    births = run_ga(store, rng, p)
    return _record(Advance, (cycle, forget_replaced(winner, births), births))
