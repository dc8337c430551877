"""One Holland-style classifier system and its execution cycle.

The cycle follows the paper's three components (section II) and the
performance-system steps of section VI, each step a separate method in the
paper's order:

 1. :meth:`read_detectors`  – place the detector message(s) on the message list
 2. :meth:`compute_statistics` – specificity statistics of the approach
 3. :meth:`match`           – which classifiers match
 4. :meth:`admit`           – which matching classifiers enter the matching pool
 5. :meth:`auction`         – bids; the highest (effective) bid wins
 6. :meth:`collect_taxes`   – Tax_bid and Tax_life
 7. :meth:`clear`           – clearinghouse: the winner pays its bid (bucket brigade)
 8. :meth:`effect`          – the winner's action goes to the effectors
 9. :meth:`reinforce`       – the environment's reward goes to the winner
10. :meth:`run_ga_if_due`   – the GA, every ``ga_period`` cycles

:meth:`step` runs a whole cycle and returns a plain :class:`Trace` record.
The message list holds the detector messages only; the winner's action goes
straight to the effectors (as in Goldberg's SCS, where one winner acts).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine import auction, clearinghouse, covering, ga, taxes
from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.engine.params import PARAM_NAMES, Params
from dhlcs_edu.engine.performance import Performance
from dhlcs_edu.engine.randomness import BLOCK, BlockStream, generators
from dhlcs_edu.engine.rules import bits_to_str, match, parse_rules
from dhlcs_edu.engine.store import random_store, store_from_rules
from dhlcs_edu.errors import ParameterError, is_int
from dhlcs_edu.files import read_json

STATE_FORMAT = "dhlcs-edu/classifier-system"
STATE_VERSION = 1
_CACHE_LIMIT = 4096


class Payment(NamedTuple):
    """Strength moved by the clearinghouse or the reinforcement program."""

    payer: int  # -1: the environment
    payee: int  # -1: out of the system
    amount: float
    kind: str  # "bid", "reward" or "punishment"


@dataclass
class Trace:
    """Everything one cycle did; plain data for notebooks and the TUI.

    ``matched`` and ``admitted`` are rule indices; ``bids`` are the bids of the
    admitted rules in the same order; ``taxes`` has one entry per rule.
    ``winner_rule`` and ``winner_strength`` are taken at the end of the cycle but
    before a GA event, which may replace the winner (then ``ga`` says so). The
    record keeps the cycle's masks and derives the index lists on first use,
    so recording every cycle stays cheap.
    """

    cycle: int
    message: int
    condition_lengths: tuple[int, ...]
    matched_mask: np.ndarray
    admitted_mask: np.ndarray
    all_bids: np.ndarray
    winner: int
    winner_rule: str | None
    winner_strength: float | None
    action: str | None
    taxes: np.ndarray
    payments: tuple[Payment, ...]
    reward: float
    correct: bool | None
    ga: tuple[ga.Birth, ...] = field(default=())
    cover: covering.Cover | None = None

    @cached_property
    def messages(self) -> tuple[str, ...]:
        """The message list, one bit string per condition."""
        return split_message(self.message, self.condition_lengths)

    @cached_property
    def matched(self) -> np.ndarray:
        return np.flatnonzero(self.matched_mask)

    @cached_property
    def admitted(self) -> np.ndarray:
        return np.flatnonzero(self.admitted_mask)

    @cached_property
    def bids(self) -> np.ndarray:
        return self.all_bids[self.admitted]

    def to_dict(self) -> dict:
        """A JSON-able dict."""
        return {
            "cycle": self.cycle, "messages": list(self.messages),
            "matched": self.matched.tolist(), "admitted": self.admitted.tolist(),
            "bids": self.bids.tolist(), "winner": self.winner, "winner_rule": self.winner_rule,
            "winner_strength": self.winner_strength,
            "action": self.action, "taxes": self.taxes.tolist(),
            "payments": [p._asdict() for p in self.payments], "reward": self.reward,
            "correct": self.correct, "ga": [vars(b) for b in self.ga],
            "cover": self.cover._asdict() if self.cover is not None else None,
        }


def forget_replaced(winner: int, births: Sequence[ga.Birth]) -> int:
    """The previous winner for the next cycle: -1 if the GA replaced it."""
    if winner >= 0 and any(b.replaced == winner for b in births):
        return -1
    return winner


def split_message(message: int, lengths: Sequence[int]) -> tuple[str, ...]:
    """An integer message as bit strings, one per condition."""
    text = bits_to_str(message, sum(lengths))
    out, start = [], 0
    for n in lengths:
        out.append(text[start:start + n])
        start += n
    return tuple(out)


class ClassifierSystem:
    """A classifier store plus the execution cycle.

    Give ``rules`` (text or a list of rule strings) to load a rule set, or
    ``condition_lengths`` and ``action_length`` for ``params.n_rules`` random
    rules. ``seed`` drives every random choice.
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
        self._invalidate()
        self._reset_cycle()

    # -- helpers ----------------------------------------------------------------
    def _invalidate(self) -> None:
        """Forget everything derived from the rules (after the GA)."""
        self.eligible: np.ndarray | None = None
        self._coef: np.ndarray | None = None
        self._cache: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}
        self._texts: list[str] | None = None

    def _reset_cycle(self) -> None:
        self.message = 0
        self.matched = self.admitted = self.bids = self.ebids = None
        self.winner, self.payment, self.payee = -1, 0.0, -1
        self.taxes: np.ndarray | None = None
        self.action: int | None = None
        self.reward, self.correct, self.births = 0.0, None, []
        self.winner_rule: str | None = None
        self.winner_strength: float | None = None
        self.covered: covering.Cover | None = None

    @property
    def message_length(self) -> int:
        return self.store.condition_length

    def encode(self, messages: int | str | Sequence[str]) -> int:
        """Detector message(s) -> one integer; checks the length."""
        length = self.message_length
        if type(messages) is int and messages >= 0 and messages >> length == 0:
            return messages  # the fast path: an integer of the right size
        if isinstance(messages, int | np.integer) and not isinstance(messages, bool):
            if not 0 <= messages < 2 ** length:
                raise ParameterError("message", int(messages),
                                     f"an integer message must lie in [0, 2**{length})")
            return int(messages)
        if isinstance(messages, str):
            text = messages
        elif isinstance(messages, list | tuple) and all(isinstance(m, str) for m in messages):
            text = "".join(messages)
        else:
            raise ParameterError("message", messages, f"must be an integer in [0, 2**{length}), "
                                 "a bit string, or a list of bit strings (one per condition)")
        text = text.replace(";", "")
        if len(text) != length or set(text) - {"0", "1"}:
            raise ParameterError("message", messages,
                                 f"must be {length} bits of 0/1 (conditions {self.store.split})")
        return int(text, 2)

    # -- the execution cycle ----------------------------------------------------
    def read_detectors(self, messages: int | str | Sequence[str]) -> None:
        """Step 1: read messages by detectors and place them on the message list."""
        self._reset_cycle()
        self.message = self.encode(messages)

    def compute_statistics(self) -> np.ndarray:
        """Step 2: the approach's specificity statistic, as the mask of rules whose σ
        passes its condition (recomputed only when the rules changed)."""
        if self.eligible is None:
            s = self.store
            self.eligible = self.approach.eligible(s.specificity, s.has_hash, self.params.x)
            p = self.params
            self._coef = auction.bid_coefficient(s.specificity, p.c_bid, p.bid_b1, p.bid_b2)
        return self.eligible

    def match(self) -> np.ndarray:
        """Step 3: compare the message list with all conditions.

        Everything that depends only on the message and the rules (the match
        mask, the admitted pool, the tax rates before the winner is known) is
        cached per message until the GA changes the rules.
        """
        if self.eligible is None:
            self.compute_statistics()
        hit = self._cache.get(self.message)
        if hit is None:
            hit = self._analyse(self.message)
            if len(self._cache) < _CACHE_LIMIT:
                self._cache[self.message] = hit
        self.matched, self._admitted_for_message, self._pool, self._rates = hit
        return self.matched

    def _analyse(self, message: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        p = self.params
        matched = match(self.store.care, self.store.value, message)
        admitted = matched & self.eligible
        if p.empty_pool == "all_matched" and not admitted.any():
            admitted = matched
        if p.tax_scheme == "paper":
            no_winner = np.zeros_like(matched)
            rates = taxes.paper_rates(matched, admitted, no_winner, p.tax_bid, p.tax_life)
        else:
            rates = taxes.goldberg_rates(matched, p.tax_bid, p.tax_life)
        for array in (matched, admitted, rates):
            array.flags.writeable = False  # shared by the cache and the traces
        return matched, admitted, admitted.nonzero()[0], rates

    def admit(self) -> np.ndarray:
        """Step 4: only matching classifiers passing the approach enter the matching
        pool (``empty_pool`` says what happens when none does)."""
        self.admitted = self._admitted_for_message
        return self.admitted

    def cover(self) -> covering.Cover:
        """Step 4b (``covering`` on, empty pool): a new rule for this message enters the
        pool; the derived data are refreshed as after the GA."""
        p = self.params
        self.covered = covering.cover(self.store, self.message, self.approach, p.x,
                                      p.p_cover_hash, self.rngs["cover"])
        if self.covered.replaced >= 0:
            if self.previous_winner == self.covered.replaced:
                self.previous_winner = -1  # the rule that earned the payment is gone
            self._invalidate()
            self.compute_statistics()
            self.match()
            self.admit()
        return self.covered

    def _needs_cover(self) -> bool:
        """An empty pool, or (``cover_below`` = φ > 0) a pool whose total strength is
        below φ times the store's mean (Wilson's ZCS)."""
        if len(self._pool) == 0:
            return True
        phi = self.params.cover_below
        if phi == 0:
            return False
        strength = self.store.strength  # pool total < φ·mean, without a division
        return float(strength[self._pool].sum()) * len(strength) < phi * float(strength.sum())

    def auction(self) -> int:
        """Step 5: every pool member bids; the highest effective bid wins (-1: none)."""
        p = self.params
        self.bids = auction.bids(self._coef, self.store.strength)
        noise = self.noise.next() if p.bid_noise > 0 else None
        self.ebids = auction.effective_bids(self.bids, noise, p.bid_noise)
        self.winner = auction.select_winner(self.ebids, self.admitted, float(self.tie.next()),
                                            pool=self._pool)
        return self.winner

    def collect_taxes(self) -> np.ndarray:
        """Step 6: Tax_bid and Tax_life under ``tax_scheme``; returns the tax per rule.

        Under the paper's scheme the winner is exempt from Tax_bid.
        """
        rates = self._rates
        if self.params.tax_scheme == "paper" and self.winner >= 0:
            rates = rates.copy()
            rates[self.winner] = 0.0
        self.taxes = taxes.collect(self.store.strength, rates)
        return self.taxes

    def clear(self) -> None:
        """Step 7: the clearinghouse; the winner pays the bid it made in step 5."""
        if self.winner < 0:
            return
        self.payment = float(self.bids[self.winner])
        self.payee = clearinghouse.clear(self.store.strength, self.winner, self.payment,
                                         self.previous_winner, self.params.bucket_brigade)

    def effect(self) -> int | None:
        """Step 8: the winner's action goes to the effectors (None: no winner)."""
        self.action = int(self.store.action_code[self.winner]) if self.winner >= 0 else None
        return self.action

    def reinforce(self, correct: bool, reward: float | None = None) -> float:
        """Step 9: reward (or punish) the winner; record the move for eq. (1).
        ``reward`` overrides ``params.reward`` for this cycle (a graded reward)."""
        self.correct = bool(correct)
        self.performance.record(self.correct)
        if self.winner >= 0:
            p = self.params
            self.reward = clearinghouse.reinforce(self.store.strength, self.winner,
                                                  self.correct, p.reward if reward is None else reward,
                                                  p.punishment)
        return self.reward

    def run_ga_if_due(self) -> list[ga.Birth]:
        """Step 10: every ``ga_period`` cycles, run the GA and refresh derived data."""
        p = self.params
        if p.ga_period and self.cycle % p.ga_period == 0:
            self.births = ga.run_ga(self.store, self.rngs["ga"], p.p_select, p.p_crossover,
                                    p.p_mutation, p.replacement, p.crowding_factor,
                                    p.crowding_subpop)
            self._invalidate()
            self.compute_statistics()
        return self.births

    # -- whole cycles -----------------------------------------------------------
    def decide(self, messages: int | str | Sequence[str]) -> int | None:
        """Steps 1-8: from detector messages to the effector action."""
        self.read_detectors(messages)
        self.compute_statistics()
        self.match()
        self.admit()
        if self.params.covering and self._needs_cover():
            self.cover()
        self.auction()
        self.collect_taxes()
        self.clear()
        return self.effect()

    def finish(self, correct: bool, reward: float | None = None) -> Trace | None:
        """Steps 9-10, then advance to the next cycle; returns the trace if recording.

        The winner's rule is read before the GA may replace it. If the GA replaced
        this cycle's winner, the next cycle's bucket-brigade payment goes to nobody:
        the rule that earned it is gone.
        """
        self.reinforce(correct, reward)
        self.cycle += 1
        self.winner_rule = (self.rule_text(self.winner)
                            if self.record and self.winner >= 0 else None)
        self.winner_strength = (float(self.store.strength[self.winner])
                                if self.record and self.winner >= 0 else None)
        births = self.run_ga_if_due()
        trace = self.trace() if self.record else None
        self.previous_winner = forget_replaced(self.winner, births)
        return trace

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

    def rule_text(self, i: int) -> str:
        """Rule i as text (cached until the GA changes the rules)."""
        if self._texts is None:
            self._texts = self.store.texts()
        return self._texts[i]

    def trace(self) -> Trace:
        """The record of the cycle just finished."""
        payments = []
        if self.winner >= 0:
            payments.append(Payment(self.winner, self.payee, self.payment, "bid"))
            if self.reward:
                kind = "reward" if self.reward > 0 else "punishment"
                payments.append(Payment(-1, self.winner, self.reward, kind))
        return Trace(
            cycle=self.cycle, message=self.message, condition_lengths=self.store.split,
            matched_mask=self.matched, admitted_mask=self.admitted, all_bids=self.bids,
            winner=self.winner,
            winner_rule=self.winner_rule, winner_strength=self.winner_strength,
            action=(bits_to_str(self.action, self.store.action_length)
                    if self.action is not None else None),
            taxes=self.taxes, payments=tuple(payments), reward=float(self.reward),
            correct=self.correct, ga=tuple(self.births), cover=self.covered)

    # -- save and load ----------------------------------------------------------
    def state_dict(self) -> dict:
        """The full state as JSON-able data (rules, strengths, parameters, RNG, cycle)."""
        return {
            "format": STATE_FORMAT, "version": STATE_VERSION, "seed": self.seed,
            "params": self.params.to_dict(), "condition_lengths": list(self.store.split),
            "rules": self.store.texts(), "strength": self.store.strength.tolist(),
            "cycle": self.cycle, "previous_winner": self.previous_winner,
            "performance": {"moves": self.performance.moves,
                            "correct": self.performance.correct,
                            "recent": self.performance._recent.tolist()},
            "rng": {"init": self.rngs["init"].bit_generator.state,
                    "ga": self.rngs["ga"].bit_generator.state,
                    "noise": self.noise.state(), "tie": self.tie.state(),
                    "cover": self.rngs["cover"].bit_generator.state},
        }

    @classmethod
    def from_state(cls, state: dict) -> ClassifierSystem:
        """Rebuild a system from :meth:`state_dict`, validating it first."""
        _validate_state(state)
        params = Params(**state["params"])  # missing newer parameters take their defaults
        cs = cls(params, rules=state["rules"], seed=state["seed"])
        if list(cs.store.split) != list(state["condition_lengths"]):
            raise ParameterError("condition_lengths", state["condition_lengths"],
                                 f"do not fit the rules {cs.store.split}")
        cs.store.strength[:] = state["strength"]
        cs.cycle, cs.previous_winner = state["cycle"], state["previous_winner"]
        perf = state["performance"]
        cs.performance.moves, cs.performance.correct = perf["moves"], perf["correct"]
        cs.performance._recent[:] = perf["recent"]
        rng = state["rng"]
        _restore_generator(cs.rngs["init"], rng["init"], "init")
        _restore_generator(cs.rngs["ga"], rng["ga"], "ga")
        if "cover" in rng:  # files written before covering existed have none
            _restore_generator(cs.rngs["cover"], rng["cover"], "cover")
        _restore_generator(cs.noise.rng, rng["noise"]["block_state"], "noise")
        _restore_generator(cs.tie.rng, rng["tie"]["block_state"], "tie")
        cs.noise.set_state(rng["noise"])
        cs.tie.set_state(rng["tie"])
        return cs

    def save(self, path: str | Path) -> None:
        """Write :meth:`state_dict` as JSON. It covers this classifier system only; an
        environment has its own state (see :func:`dhlcs_edu.experiments.experiment.save_run`)."""
        Path(path).write_text(json.dumps(self.state_dict()))

    @classmethod
    def load(cls, path: str | Path) -> ClassifierSystem:
        """Read a file written by :meth:`save` (validated; ParameterError if bad)."""
        return cls.from_state(read_json(path))


_STATE_KEYS = ("format", "version", "seed", "params", "condition_lengths", "rules",
               "strength", "cycle", "previous_winner", "performance", "rng")
_STREAM_KEYS = ("block_state", "position", "drawn")
_NEWER_PARAMS = ("covering", "p_cover_hash")
"""Parameters added after version 1 files were first written; a file without them
loads with their defaults (which leave the cycle as it was)."""


def _is_int(value, lo: int = 0, hi: float = float("inf")) -> bool:
    return is_int(value, lo, hi)


def _need(ok: bool, name: str, value, allowed: str) -> None:
    if not ok:
        raise ParameterError(f"state.{name}", value, allowed)


def _validate_state(state: dict) -> None:
    """Check the structure and ranges of a saved state; raise ParameterError."""
    if not isinstance(state, dict):
        raise ParameterError("state", type(state).__name__, "must be a JSON object")
    missing = [k for k in _STATE_KEYS if k not in state]
    if missing:
        raise ParameterError("state", sorted(state), f"missing keys: {', '.join(missing)}")
    if state["format"] != STATE_FORMAT or state["version"] != STATE_VERSION:
        raise ParameterError("state.format", f"{state['format']} v{state['version']}",
                             f"expected {STATE_FORMAT} v{STATE_VERSION}")
    _need(_is_int(state["seed"]), "seed", state["seed"], "must be an integer >= 0")
    params = state["params"]
    _need(isinstance(params, dict) and set(params) <= set(PARAM_NAMES)
          and set(PARAM_NAMES) - set(params) <= set(_NEWER_PARAMS), "params",
          sorted(params) if isinstance(params, dict) else params,
          f"must hold exactly the parameters {', '.join(PARAM_NAMES)}")
    rules = state["rules"]
    _need(isinstance(rules, list) and rules and all(isinstance(r, str) for r in rules),
          "rules", rules, "must be a non-empty list of rule strings")
    n = len(rules)
    strength = state["strength"]
    _need(isinstance(strength, list) and len(strength) == n and all(
        isinstance(x, int | float) and not isinstance(x, bool) and np.isfinite(x) and x >= 0
        for x in strength), "strength", f"{type(strength).__name__} of "
        f"{len(strength) if isinstance(strength, list) else '?'} values",
        f"need {n} finite numbers >= 0, one per rule")
    _need(_is_int(state["cycle"]), "cycle", state["cycle"], "must be an integer >= 0")
    _need(_is_int(state["previous_winner"], -1, n - 1), "previous_winner",
          state["previous_winner"], f"must be -1 or a rule index below {n}")
    perf = state["performance"]
    _need(isinstance(perf, dict) and set(perf) == {"moves", "correct", "recent"},
          "performance", perf, "must hold moves, correct and recent")
    _need(_is_int(perf["moves"]) and _is_int(perf["correct"], 0, perf["moves"]),
          "performance", perf, "needs 0 <= correct <= moves")
    _need(isinstance(perf["recent"], list) and len(perf["recent"]) == Performance().window
          and all(isinstance(x, bool) for x in perf["recent"]), "performance.recent",
          perf["recent"], f"must be {Performance().window} true/false values")
    rng = state["rng"]
    _need(isinstance(rng, dict) and set(rng) - {"cover"} == {"init", "ga", "noise", "tie"},
          "rng", sorted(rng) if isinstance(rng, dict) else rng,
          "must hold init, ga, noise, tie (and cover)")
    for name in ("noise", "tie"):
        stream = rng[name]
        _need(isinstance(stream, dict) and set(stream) == set(_STREAM_KEYS)
              and _is_int(stream["position"], 0, BLOCK) and isinstance(stream["drawn"], bool),
              f"rng.{name}", stream, f"needs block_state, position in 0..{BLOCK} and drawn")


def _restore_generator(generator: np.random.Generator, state, name: str) -> None:
    try:
        generator.bit_generator.state = state
    except (TypeError, ValueError, KeyError) as err:
        raise ParameterError(f"state.rng.{name}", type(state).__name__,
                             f"is not a {type(generator.bit_generator).__name__} state "
                             f"({err})") from None
