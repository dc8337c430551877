"""One Holland-style classifier system: a classifier store plus the execution cycle.

The cycle's steps are the functions of :mod:`~dhlcs_edu.engine.cycle`; this
class keeps the state between cycles (the store, the cycle counter, the
previous winner for the bucket brigade, the random streams, eq. (1)'s
counters) and offers each step as a method that feeds the step function from
that state and keeps its record in ``cs.last`` under the step's name:

 1. :meth:`detectors` -> ``Detectors``    6. :meth:`clearinghouse` -> ``Clearinghouse``
 2. :meth:`match`     -> ``Match``        7. :meth:`effector`      -> ``Effector``
 3. :meth:`admission` -> ``Admission``    8. :meth:`reinforcement` -> ``Reinforcement``
 3b. :meth:`cover`    -> ``Cover``/None   9. :meth:`advance`       -> ``Advance``
 4. :meth:`auction`   -> ``Auction``      then :meth:`trace`       -> :class:`Trace`
 5. :meth:`taxation`  -> ``Taxation``

Calling them in this order gives exactly what :meth:`step` gives (the bucket
brigade and the GA included); calling one too early raises a
:class:`~dhlcs_edu.errors.StepOrderError` that names the step to call first.
The message list holds the detector messages only; the winner's action goes
straight to the effectors (as in Goldberg's SCS, where one winner acts).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from dhlcs_edu.engine import auction as bidding
from dhlcs_edu.engine import clearinghouse as house
from dhlcs_edu.engine import covering, cycle, state, taxes
from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.engine.cycle import STEPS
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.performance import Performance
from dhlcs_edu.engine.randomness import BlockStream, generators
from dhlcs_edu.engine.rules import encode_message, parse_rules
from dhlcs_edu.engine.store import RuleRow, random_store, store_from_rules, store_view
from dhlcs_edu.engine.trace import Payment, Trace
from dhlcs_edu.errors import ParameterError, StepOrderError
from dhlcs_edu.files import read_json

__all__ = ["ClassifierSystem", "Payment", "Trace", "STEPS", "StepRecords"]

_CACHE_LIMIT = 4096
_EXEMPT_LIMIT = 16
"""At most this many winners' exempt tax rates are kept per message (a message has few
winners between rule changes; the entry is emptied when full, so memory stays bounded
at 4,096 messages x 16 arrays of N rates)."""
_record = tuple.__new__  # a step record without the keyword machinery (see cycle._record)
# the mechanisms' functions and the step records that decide() and finish() take every
# cycle, looked up once (the functions themselves, not copies of their arithmetic)
_bids, _effective_bids, _select_winner = bidding.bids, bidding.effective_bids, bidding.select_winner
_collect, _clear, _reinforce, _needed = taxes.collect, house.clear, house.reinforce, covering.needed
_Detectors, _Auction, _Taxation = cycle.Detectors, cycle.Auction, cycle.Taxation
_Clearinghouse, _Effector = cycle.Clearinghouse, cycle.Effector
_Reinforcement, _Advance = cycle.Reinforcement, cycle.Advance
_Analysis = tuple[cycle.Match, cycle.Admission, np.ndarray, dict[int, np.ndarray]]
"""A message's steps 2 and 3, its pre-winner tax rates and its exempted rates by winner."""
_READ, _MATCH, _ADMIT, _COVER, _AUCTION, _TAX, _CLEAR, _EFFECT, _REINFORCE, _ADVANCE = range(10)


class StepRecords:
    """The record of each step of the cycle in progress (or the last one), under the
    step's name (:data:`~dhlcs_edu.engine.cycle.STEPS`): ``cs.last.auction`` is the
    :class:`~dhlcs_edu.engine.cycle.Auction` that ``cs.auction()`` returned. None: that
    step has not been taken yet (``cover`` and ``advance`` are None again once the next
    cycle's ``detectors`` step starts)."""

    __slots__ = STEPS

    def __init__(self):
        for name in STEPS:
            setattr(self, name, None)

    def items(self) -> list[tuple[str, object]]:
        """``(step name, record)`` of every step taken, in the cycle's order."""
        return [(name, record) for name in STEPS
                if (record := getattr(self, name)) is not None]

    def __repr__(self) -> str:
        return "StepRecords(" + ", ".join(name for name, _ in self.items()) + ")"


class ClassifierSystem:
    """A classifier store plus the execution cycle.

    Give ``rules`` (text or a list of rule strings) to load a rule set, or
    ``condition_lengths`` and ``action_length`` for ``params.n_rules`` random
    rules. ``seed`` drives every random choice. ``record`` (default True) makes
    :meth:`step` and :meth:`finish` return a :class:`Trace`.

    The records of the cycle in progress (or the last one) stay readable in
    :attr:`last` (a :class:`StepRecords`) under the names of the steps that made them:
    ``cs.last.detectors``, ``cs.last.match``, … ``cs.last.advance``.
    """

    def __init__(self, params: Params | None = None, rules: str | Sequence[str] | None = None,
                 seed: int = 0, condition_lengths: Sequence[int] | None = None,
                 action_length: int | None = None):
        self.params = params or Params()
        self.seed = seed
        self.rngs = generators(seed)
        if rules is not None:
            self.store = store_from_rules(parse_rules(rules), self.params.initial_strength)
        else:
            if condition_lengths is None or action_length is None:
                raise ParameterError("rules", None, "give rules, or condition_lengths and "
                                     "action_length for random rules")
            self.store = random_store(self.params.n_rules, tuple(condition_lengths),
                                      action_length, self.params.p_hash,
                                      self.params.initial_strength, self.rngs["init"])
        self.approach = APPROACHES[self.params.approach]
        self.noise = BlockStream(self.rngs["noise"], "normal", width=self.store.n)
        self.tie = BlockStream(self.rngs["tie"], "uniform")
        self.performance = Performance()
        self.cycle = 0
        self.previous_winner = -1
        self.record = True
        self._n_messages = 2 ** self.store.condition_length
        self._action_length = self.store.action_length
        self.rules_changed()
        self._stage = _ADVANCE  # ready for detectors
        self.last = StepRecords()
        self._winner_rule: str | None = None
        self._hit: _Analysis | None = None

    # -- derived data, refreshed when the rules change ---------------------------
    def rules_changed(self) -> None:
        """Forget everything derived from the rules (after the GA or covering)."""
        self._statistics: cycle.Statistics | None = None
        self._memo: dict[int, _Analysis] = {}
        self._texts: list[str] | None = None
        self._actions: list[int] = self.store.action_code.tolist()

    def compute_statistics(self) -> cycle.Statistics:
        """The approach's threshold over σ, its eligible mask and the bid coefficients
        (computed again only after the rules changed)."""
        if self._statistics is None:
            self._statistics = cycle.compute_statistics(self.store, self.approach, self.params)
        return self._statistics

    def _analysed(self, message: int) -> _Analysis:
        """Match, admission and pre-winner tax rates of ``message``: a memo around the
        pure steps 2, 3 and 5's rates, kept until the rules change; its last entry keeps
        the paper's rates with a winner exempt, per winner (see :meth:`_taxation`)."""
        hit = self._memo.get(message)
        if hit is None:
            matching = cycle.match(self.store, message)
            admission = self.pool_of(matching.matched)
            rates = cycle.tax_rates(matching.matched, admission.admitted, self.params)
            for array in (matching.matched, admission.admitted, rates):
                array.flags.writeable = False  # shared by the memo and the traces
            hit = matching, admission, rates, {}
            if len(self._memo) < _CACHE_LIMIT and self.approach.admission is None:
                self._memo[message] = hit  # a student's admission reads the strengths
        return hit

    def pool_of(self, matched: np.ndarray) -> cycle.Admission:
        """Step 3 for the rules ``matched`` (a mask) as this system stands: the approach's
        σ threshold, or an approach's admission function (a student's,
        :meth:`~dhlcs_edu.engine.approaches.Approach.admit`) on the strengths now. A single
        run and the batch core (:mod:`~dhlcs_edu.engine.stack`) both take it here."""
        dynamic = None
        if self.approach.admission is not None:
            store = self.store
            dynamic = self.approach.admit(store.specificity, store.has_hash, matched,
                                          store.strength.copy())
        return cycle.admission(matched, self.compute_statistics(), self.params.empty_pool,
                               dynamic)

    def _out_of_order(self, step: int, before: int) -> StepOrderError:
        return StepOrderError(STEPS[step], STEPS[before], STEPS[self._stage])

    @property
    def message_length(self) -> int:
        return self.store.condition_length

    def encode(self, messages: int | str | Sequence[str]) -> int:
        """Detector message(s) -> one integer (:func:`~dhlcs_edu.engine.rules.encode_message`)."""
        return encode_message(messages, self.store.split)

    # -- the execution cycle, step by step ----------------------------------------
    def detectors(self, messages: int | str | Sequence[str]) -> cycle.Detectors:
        """Step 1: read messages by detectors and place them on the message list."""
        if type(messages) is int and 0 <= messages < self._n_messages:
            message = messages  # the common case, checked without a call
        else:
            message = self.encode(messages)
        if self._stage != _ADVANCE:
            raise self._out_of_order(_READ, _ADVANCE)
        self._stage = _READ
        last = self.last
        last.cover = last.advance = None
        self._winner_rule = None
        last.detectors = cycle.detectors(self.cycle, message)
        return last.detectors

    def match(self) -> cycle.Match:
        """Step 2: compare the message list with all conditions."""
        if self._stage != _READ:
            raise self._out_of_order(_MATCH, _READ)
        self._stage = _MATCH
        self._hit = self._analysed(self.last.detectors.message)
        self.last.match = self._hit[0]
        return self.last.match

    def admission(self) -> cycle.Admission:
        """Step 3: the matching rules passing the approach enter the matching pool
        (``empty_pool`` says what happens when none does)."""
        if self._stage != _MATCH:
            raise self._out_of_order(_ADMIT, _MATCH)
        self._stage = _ADMIT
        self.last.admission = self._hit[1]
        return self.last.admission

    def cover(self) -> covering.Cover | None:
        """Step 3b: with ``covering`` on and an empty pool (or, with ``cover_below`` = φ > 0,
        a pool weaker than φ × the store's mean: :func:`covering.needed`), a new rule for
        this message enters the pool (None: not needed). The derived data are refreshed as
        after the GA, and the match and admission are taken again over the new store."""
        if self._stage != _ADMIT:
            raise self._out_of_order(_COVER, _ADMIT)
        self._stage = _COVER
        p, last = self.params, self.last
        if not p.covering or not covering.needed(last.admission.pool, self.store.strength,
                                                 p.cover_below):
            return None
        message = last.detectors.message
        last.cover, self.previous_winner = cycle.cover(
            self.store, message, self.approach, p, self.rngs["cover"], self.previous_winner)
        if last.cover.replaced >= 0:
            self.rules_changed()
            self._hit = self._analysed(message)
            last.match, last.admission = self._hit[0], self._hit[1]
        return last.cover

    def auction(self) -> cycle.Auction:
        """Step 4: every pool member bids; the highest effective bid wins (-1: none)."""
        p = self.params
        if self._stage == _ADMIT and not (p.covering and covering.needed(
                self.last.admission.pool, self.store.strength, p.cover_below)):
            self._stage = _COVER  # nothing to cover: step 3b may be skipped
        if self._stage != _COVER:
            raise self._out_of_order(_AUCTION, _COVER if p.covering else _ADMIT)
        self._stage = _AUCTION
        noise = self.noise.next_scaled(p.bid_noise) if p.bid_noise > 0 else None
        self.last.auction = cycle.auction(self.compute_statistics().coefficient,
                                          self.store.strength, self.last.admission, noise,
                                          None, self.tie.next())
        return self.last.auction

    def taxation(self) -> cycle.Taxation:
        """Step 5: Tax_bid and Tax_life under ``tax_scheme`` (the paper's exempts the winner)."""
        if self._stage != _AUCTION:
            raise self._out_of_order(_TAX, _AUCTION)
        self._stage = _TAX
        last = self.last
        last.taxation = cycle.taxation(self.store.strength, self._hit[2], last.auction.winner,
                                       self.params.tax_scheme)
        return last.taxation

    def clearinghouse(self) -> cycle.Clearinghouse:
        """Step 6: the clearinghouse; the winner pays the bid it made in step 4."""
        if self._stage != _TAX:
            raise self._out_of_order(_CLEAR, _TAX)
        self._stage = _CLEAR
        last = self.last
        last.clearinghouse = cycle.clearinghouse(self.store.strength, last.auction.bids,
                                                 last.auction.winner, self.previous_winner,
                                                 self.params.bucket_brigade)
        return last.clearinghouse

    def effector(self) -> cycle.Effector:
        """Step 7: the winner's action goes to the effectors (None: no winner)."""
        if self._stage != _CLEAR:
            raise self._out_of_order(_EFFECT, _CLEAR)
        self._stage = _EFFECT
        self.last.effector = cycle.effector(self._actions, self.last.auction.winner)
        return self.last.effector

    def reinforcement(self, correct: bool, reward: float | None = None
                      ) -> cycle.Reinforcement:
        """Step 8: reward (or punish) the winner; record the move for eq. (1).
        ``reward`` overrides ``params.reward`` for this cycle (the robot's graded reward)."""
        if self._stage != _EFFECT:
            raise self._out_of_order(_REINFORCE, _EFFECT)
        self._stage = _REINFORCE
        p, last = self.params, self.last
        last.reinforcement = cycle.reinforcement(self.store.strength, last.auction.winner,
                                                 correct, p.reward if reward is None
                                                 else reward, p.punishment)
        self.performance.record(last.reinforcement.correct)
        return last.reinforcement

    def advance(self) -> cycle.Advance:
        """Step 9: count the cycle, run the GA when due, remember the winner for the
        next cycle's bucket brigade."""
        if self._stage != _REINFORCE:
            raise self._out_of_order(_ADVANCE, _REINFORCE)
        self._stage = _ADVANCE
        winner = self.last.auction.winner
        due = cycle.ga_due(self.cycle + 1, self.params.ga_period)
        if due and winner >= 0:
            self._winner_rule = self.rule_text(winner)  # the GA may replace it
        self.last.advance = advanced = cycle.advance(self.cycle, winner, self.store,
                                                     self.rngs["ga"], self.params)
        self.cycle, self.previous_winner = advanced.cycle, advanced.previous_winner
        if advanced.births:
            self.rules_changed()
        return advanced

    def trace(self) -> Trace:
        """The :class:`Trace` of the cycle whose steps ran last (after reinforcement)."""
        if self._stage not in (_REINFORCE, _ADVANCE) or self.last.reinforcement is None:
            raise StepOrderError("trace", "reinforcement", STEPS[self._stage])
        return self._trace()

    def _trace(self) -> Trace:
        """The :class:`Trace` of the records in :attr:`last`, without the order check:
        :func:`~dhlcs_edu.engine.trace.build_trace`'s one tuple, built here in place
        (every cycle of a recorded run builds one)."""
        last = self.last
        winner = last.auction.winner
        rule = self._winner_rule
        if rule is None and winner >= 0:
            rule = (self._texts or self._text_list())[winner]
        births = last.advance.births if self._stage == _ADVANCE else ()
        return _record(Trace, (last.detectors, self.store.split, self._action_length,
                               last.match, last.admission, last.cover, last.auction,
                               last.taxation, last.clearinghouse, last.effector,
                               last.reinforcement, births, rule))

    # -- whole cycles -------------------------------------------------------------
    def decide(self, messages: int | str | Sequence[str]) -> int | None:
        """Steps 1-7: from detector messages to the effector action.

        Exactly :meth:`detectors`, :meth:`match`, :meth:`admission`, :meth:`cover`,
        :meth:`auction`, :meth:`taxation`, :meth:`clearinghouse` and :meth:`effector`
        in order, with the same records (tested, bit for bit); only the order checks
        between the steps are left out, since this is the order. The robot runs this
        five times per step, so the step functions of :mod:`~dhlcs_edu.engine.cycle`
        are taken here without their own calls: every formula is still the mechanism's
        one function (``auction.bids``, ``effective_bids``, ``select_winner``,
        ``taxes.collect``, ``clearinghouse.clear``), only the records are assembled here
        (each marked with the step function that assembles it the same way)."""
        if self._stage != _ADVANCE:
            raise self._out_of_order(_READ, _ADVANCE)
        if type(messages) is int and 0 <= messages < self._n_messages:
            message = messages  # the common case, checked without a call
        else:
            message = self.encode(messages)
        last = self.last
        last.cover = last.advance = self._winner_rule = None
        last.detectors = _record(_Detectors, (self.cycle, message))  # cycle.detectors
        p, strength = self.params, self.store.strength
        hit = self._hit = self._memo.get(message) or self._analysed(message)
        last.match, last.admission = hit[0], hit[1]
        if p.covering and _needed(hit[1].pool, strength, p.cover_below):
            self._stage = _ADMIT
            self.cover()  # rare: the method, which takes steps 2 and 3 again
            hit = self._hit
        admission = hit[1]
        bids = _bids((self._statistics or self.compute_statistics()).coefficient,
                            strength)
        ebids = bids if p.bid_noise <= 0 else _effective_bids(
            bids, self.noise.next_scaled(p.bid_noise), None)
        winner = _select_winner(ebids, admission.admitted, self.tie.next(),
                                       admission.pool)
        last.auction = _record(_Auction, (bids, ebids, winner))  # cycle.auction
        rates = hit[2]  # cycle.taxation: the paper's rates with the winner exempt are kept
        if winner >= 0 and p.tax_scheme == "paper":  # per winner in the memo entry
            exempt = hit[3].get(winner)
            rates = self._exempt(hit, winner) if exempt is None else exempt
        last.taxation = _record(_Taxation, (rates, _collect(strength, rates)))
        if winner < 0:
            last.clearinghouse, action = cycle.NO_CLEARING, None
        else:
            amount = bids.item(winner)
            last.clearinghouse = _record(_Clearinghouse, (winner, _clear(
                strength, winner, amount, self.previous_winner, p.bucket_brigade), amount))
            action = self._actions[winner]
        last.effector = _record(_Effector, (action,))  # cycle.effector
        self._stage = _EFFECT
        return action

    @staticmethod
    def _exempt(hit: _Analysis, winner: int) -> np.ndarray:
        """The paper's rates of the memo entry ``hit`` with ``winner`` exempt, kept in the
        entry: they depend on the message and the winner only."""
        kept = hit[3]
        if len(kept) >= _EXEMPT_LIMIT:
            kept.clear()
        exempt = kept[winner] = taxes.exempt_winner(hit[2], winner)
        exempt.flags.writeable = False  # shared by the memo and the traces
        return exempt

    def finish(self, correct: bool, reward: float | None = None) -> Trace | None:
        """Steps 8-9: exactly :meth:`reinforcement` then :meth:`advance`, with the same
        records (tested, bit for bit), taken as :meth:`decide` takes its steps; returns
        the trace if ``record`` is on.

        If the GA replaced this cycle's winner, the next cycle's bucket-brigade
        payment goes to nobody: the rule that earned it is gone.
        """
        if self._stage != _EFFECT:
            raise self._out_of_order(_REINFORCE, _EFFECT)
        p, last = self.params, self.last
        winner = last.auction.winner
        correct = bool(correct)
        if winner < 0:
            last.reinforcement = _record(_Reinforcement, (correct, 0.0, None))
        else:  # cycle.reinforcement
            strength = self.store.strength
            change = _reinforce(strength, winner, correct, p.reward if reward is None
                                     else reward, p.punishment)
            last.reinforcement = _record(_Reinforcement,
                                         (correct, change, strength.item(winner)))
        self.performance.record(correct)
        counted = self.cycle + 1
        if p.ga_period and counted % p.ga_period == 0:  # cycle.ga_due
            self._stage = _REINFORCE
            self.advance()  # the method: it keeps the winner's text before the GA
        else:  # cycle.advance without a GA event
            self.cycle, self.previous_winner, self._stage = counted, winner, _ADVANCE
            last.advance = _record(_Advance, (counted, winner, ()))
        return self._trace() if self.record else None

    def step(self, messages: int | str | Sequence[str],
             judge: Callable[[int | None], bool] | bool = False) -> Trace | None:
        """One whole cycle. ``judge(action) -> correct`` (or a fixed bool)."""
        action = self.decide(messages)
        return self.finish(judge(action) if callable(judge) else judge)

    def run(self, environment, steps: int) -> np.ndarray:
        """``steps`` cycles against an environment with ``message()`` and
        ``judge(action)``; returns the correct/incorrect flag of every move."""
        correct = np.zeros(steps, dtype=bool)
        record, self.record = self.record, False
        try:
            for t in range(steps):
                action = self.decide(environment.message())
                ok = environment.judge(action)
                self.finish(ok)
                correct[t] = ok
        finally:
            self.record = record
        return correct

    # -- what a viewer reads ------------------------------------------------------
    @property
    def winner(self) -> int:
        """This cycle's winner (-1: none, or no auction yet)."""
        auction = self.last.auction
        return auction.winner if self._stage >= _AUCTION and auction else -1

    @property
    def correct(self) -> bool | None:
        """Was the last reinforced move correct (None before the first)."""
        reinforcement = self.last.reinforcement
        return reinforcement.correct if reinforcement is not None else None

    def rule_text(self, i: int) -> str:
        """Rule i as text (cached until the rules change)."""
        return (self._texts or self._text_list())[i]

    def _text_list(self) -> list[str]:
        self._texts = self.store.texts()
        return self._texts

    def view(self) -> list[RuleRow]:
        """Every rule as a plain row with the last cycle's matched/admitted/fired flags
        (see :func:`~dhlcs_edu.engine.store.store_view`)."""
        texts = self._texts or self._text_list()
        last = self.last
        if last.detectors is None or self._stage < _ADMIT:
            return store_view(self.store, texts)
        born = set()
        if last.advance is not None:
            born = {b.replaced for b in last.advance.births}
        winner = last.auction.winner if self._stage >= _AUCTION else -1
        return store_view(self.store, texts, last.match.matched,
                          last.admission.admitted, winner, born)

    # -- save and load (see dhlcs_edu.engine.state) -------------------------------
    def state_dict(self) -> dict:
        """The full state as JSON-able data (rules, strengths, parameters, RNG, cycle)."""
        return state.state_dict(self)

    @classmethod
    def from_state(cls, saved: dict) -> ClassifierSystem:
        """Rebuild a system from :meth:`state_dict`, validating it first."""
        state.validate_state(saved)
        cs = cls(Params(**saved["params"]), rules=saved["rules"], seed=saved["seed"])
        state.restore(cs, saved)
        return cs

    def save(self, path: str | Path) -> None:
        """Write :meth:`state_dict` as JSON. It covers this classifier system only; an
        environment has its own state (see :func:`dhlcs_edu.experiments.experiment.save_run`)."""
        Path(path).write_text(json.dumps(self.state_dict()))

    @classmethod
    def load(cls, path: str | Path) -> ClassifierSystem:
        """Read a file written by :meth:`save` (validated; ParameterError if bad)."""
        return cls.from_state(read_json(path))
