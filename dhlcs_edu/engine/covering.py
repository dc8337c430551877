"""Covering: a new rule for a message that no admitted rule matches.

The paper has no covering operator: with a matching pool that is empty after
admission there is no winner and nothing is learned from that input. Covering
comes from Wilson's ZCS and XCS and from Robertson & Riolo's *create*
operator; it is off by default (``Params.covering``) so the paper's cycle runs
as printed.

When it is on and the pool is empty after step 3 (admission), :func:`cover`:

1. builds a condition that matches the current message: each position is the
   message's bit, or '#' with probability ``p_cover_hash``; the action is random;
2. gives it the store's mean strength: a newcomer then neither outbids every
   established rule at once nor is the first one the GA or the taxes remove
   (as the GA gives an offspring its parents' mean strength);
3. replaces the weakest rule (the first one, on a tie);
4. makes sure the matching-pool approach admits it. σ enters each approach's
   threshold, so the threshold is recomputed over the store *with the new rule
   in it*; while the approach refuses the rule, one more specified position
   (in a random order) becomes '#'. If even the all-'#' rule is refused, there
   is no cover and the record says why.

The covered rule then enters the pool and bids in the same cycle. Covering
draws from its own random stream ("cover"), so turning it on changes no other
stream.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine.approaches import APPROACHES, BUILT_IN, Approach
from dhlcs_edu.engine.randomness import coin_flips, permutation_list
from dhlcs_edu.engine.rules import HASH
from dhlcs_edu.engine.store import ClassifierStore


class Cover(NamedTuple):
    """What covering did in one cycle.

    ``replaced`` is the index of the rule it overwrote (-1: no cover, then
    ``reason`` says why), ``rule`` the new rule's text, ``strength`` its
    strength, ``generalised`` how many positions were turned into '#' so the
    approach would admit it, ``threshold`` the approach's threshold over the
    store with the new rule in it.
    """

    replaced: int
    rule: str | None
    strength: float
    generalised: int
    threshold: float
    reason: str = ""


def condition_for(message: int, length: int, p_cover_hash: float,
                  rng: np.random.Generator) -> np.ndarray:
    """Condition codes (0, 1, 2 = '#') that match ``message``; each bit becomes '#'
    with probability ``p_cover_hash``."""
    return np.array(_condition_codes(message, length, p_cover_hash, rng), dtype=np.int8)


def _condition_codes(message: int, length: int, p_cover_hash: float,
                     rng: np.random.Generator) -> list[int]:
    """:func:`condition_for` as a plain list (one draw of ``length`` uniforms, each
    compared with ``p_cover_hash`` as a Python float: the same comparison)."""
    return [HASH if u < p_cover_hash else (message >> (length - 1 - k)) & 1
            for k, u in enumerate(rng.random(length).tolist())]


def admits(approach: Approach, specificity: np.ndarray, has_hash: np.ndarray, x: float,
           i: int, strength: np.ndarray | None = None) -> tuple[bool, float]:
    """Does ``approach`` admit rule ``i`` of a store with these σ? (and the threshold).
    A dynamic approach is asked with rule i the only matching rule, at ``strength``."""
    if approach.admission is not None:
        matched = np.zeros(len(specificity), dtype=bool)
        matched[i] = True
        return bool(approach.admit(specificity, has_hash, matched, strength)[i]), math.nan
    t = approach.threshold(specificity, has_hash, x)
    s = specificity[i]
    return bool(s <= t if approach.inclusive else s < t), float(t)


SYMMETRIC: dict[str, Approach] = {name: APPROACHES[name] for name in BUILT_IN}
"""The built-in approaches, whose step-2 thresholds depend on the σ of the store only
through their multiset: means by :func:`math.fsum` (correctly rounded) and STDEV by
:func:`statistics.stdev` (exact), so neither depends on the rules' order, and a
rule's '#'-flag is σ < 1. For these, :class:`Admission` remembers each threshold by
the store's histogram of specified positions (tested against the plain call)."""

_MEMO: dict[tuple, object] = {}
_MEMO_LIMIT = 1 << 16
"""Thresholds of :data:`SYMMETRIC` approaches by (name, X, histogram), and the outcomes
of covering's generalisation by (name, X, the other rules' histogram, the new rule's
specified positions); emptied when full."""


def histogram(specificity: np.ndarray, length: int) -> list[int]:
    """How many rules have 0, 1, ... ``length`` specified positions (σ·L)."""
    specified = (specificity * length + 0.5).astype(np.intp)
    return np.bincount(specified, minlength=length + 1).tolist()


def remembered(approach: Approach, x: float, counts: list[int], compute):
    """A :data:`SYMMETRIC` approach's threshold over a store with this σ ``histogram``:
    remembered, or ``compute()`` (its threshold over any such store) the first time."""
    return _remembered((approach.name, x, tuple(counts)), compute)


def _remembered(key: tuple, compute):
    found = _MEMO.get(key)
    if found is None:
        found = compute()
        if len(_MEMO) >= _MEMO_LIMIT:
            _MEMO.clear()
        _MEMO[key] = found
    return found


class Admission:
    """Step 3's test of the covered rule while it is generalised: does ``approach``
    admit the store's rule ``victim`` when it has ``specified`` non-'#' positions
    (σ = specified / L), the rest of the store as it is, and what is the threshold?
    The same answer as :func:`admits` on the store's σ with that one entry changed:
    for a :data:`SYMMETRIC` approach remembered by the σ histogram (the threshold a
    function of it alone), for any other approach asked every time."""

    def __init__(self, store: ClassifierStore, victim: int, strength: float,
                 approach: Approach, x: float):
        self.store, self.victim, self.approach, self.x = store, victim, approach, x
        self.length = store.condition_length
        self.arrays: tuple | None = None
        self.counts: list[int] | None = None
        if SYMMETRIC.get(approach.name) is approach:
            self.counts = store.histogram.copy()
            self.counts[int(store.specificity[victim] * self.length + 0.5)] -= 1  # others
        self.strength = strength

    def __call__(self, specified: int) -> tuple[bool, float]:
        """(admitted, threshold) with the rule at ``specified`` positions."""
        if self.counts is None:
            return self._asked(specified)
        counts = self.counts
        counts[specified] += 1
        t = remembered(self.approach, self.x, counts, lambda: self._threshold(specified))
        counts[specified] -= 1
        s = specified / self.length
        return bool(s <= t if self.approach.inclusive else s < t), float(t)

    def generalise(self, specified: int) -> tuple[int, bool, float]:
        """Step 4 of covering for a rule with ``specified`` positions: (how many of them
        become '#', admitted, the threshold then). One more becomes '#' while the
        approach refuses the rule and some position is still specified. For a
        :data:`SYMMETRIC` approach the outcome, a function of the other rules' histogram
        alone, is remembered as well."""
        if self.counts is None:
            return self._generalised(specified)
        key = ("generalise", self.approach.name, self.x, tuple(self.counts), specified)
        return _remembered(key, lambda: self._generalised(specified))

    def _generalised(self, specified: int) -> tuple[int, bool, float]:
        generalised = 0
        while True:
            ok, threshold = self(specified - generalised)
            if ok or generalised == specified:
                return generalised, ok, threshold
            generalised += 1

    def _set(self, specified: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """The store's σ, '#'-flags (and strengths, for a dynamic approach: the covered
        rule at the store's mean) with the covered rule's entries set."""
        if self.arrays is None:
            store, strengths = self.store, None
            if self.approach.admission is not None:
                strengths = store.strength.copy()
                strengths[self.victim] = self.strength
            self.arrays = store.specificity.copy(), store.has_hash.copy(), strengths
        spec, has_hash, strengths = self.arrays
        spec[self.victim] = float(specified) / self.length
        has_hash[self.victim] = specified < self.length
        return spec, has_hash, strengths

    def _asked(self, specified: int) -> tuple[bool, float]:
        spec, has_hash, strengths = self._set(specified)
        return admits(self.approach, spec, has_hash, self.x, self.victim, strengths)

    def _threshold(self, specified: int):
        spec, has_hash, _ = self._set(specified)
        return self.approach.threshold(spec, has_hash, self.x)


def cover(store: ClassifierStore, message: int, approach: Approach, x: float,
          p_cover_hash: float, rng: np.random.Generator) -> Cover:
    """Replace the weakest rule by one that matches ``message`` and that ``approach``
    admits (generalised as far as needed); changes ``store`` in place.

    The draws, in order: ``length`` uniforms (the '#'s), the action bits
    (``rng.integers(0, 2, size=A, dtype=np.int8)``) and the order in which positions
    become '#' (``rng.permutation(length)``); taken by cheaper calls that give the same
    numbers and leave ``rng`` in the same state (:func:`~dhlcs_edu.engine.randomness.coin_flips`,
    :func:`~dhlcs_edu.engine.randomness.permutation_list`)."""
    length = store.condition_length
    codes = _condition_codes(message, length, p_cover_hash, rng)
    action = coin_flips(rng, store.action_length)
    strength = float(np.add.reduce(store.strength)) / store.n  # the mean, as ndarray.mean()
    victim = int(store.strength.argmin())
    admitted = Admission(store, victim, strength, approach, x)
    specified = [k for k in permutation_list(rng, length) if codes[k] != HASH]
    generalised, ok, threshold = admitted.generalise(len(specified))
    for k in specified[:generalised]:  # in the drawn order
        codes[k] = HASH
    if not ok:
        return Cover(-1, None, 0.0, generalised, threshold,
                     f"approach {approach.name} refuses even the all-'#' rule "
                     f"(threshold {threshold:g})")
    store.symbols[victim] = codes
    store.actions[victim] = action
    store.strength[victim] = strength
    store.refresh(victim)
    return Cover(victim, store.text_of(codes, int(store.action_code[victim])), strength,
                 generalised, threshold)


def decides_alike(record: Cover, store: ClassifierStore, approach: Approach, x: float
                  ) -> bool:
    """Would ``approach`` have decided every admission test of the cover ``record``
    (made on ``store``, as it stands now, after the cover) the way that cover's own
    approach did? The test's answers are all a cover reads of its approach: given the
    same draws, the same answers give the same rule (only the record's ``threshold``
    and ``reason`` would differ). The cover tried the rule with s0, s0 - 1, ... specified
    positions (s0 = the new rule's + ``generalised``) and was refused at all but the
    last, which it admitted if it covered: ``approach`` decides alike when its own
    generalisation from s0 (:meth:`Admission.generalise`) ends at the same place with the
    same answer. A dynamic ``approach`` is never judged alike."""
    if approach.admission is not None:
        return False
    length = store.condition_length
    if record.replaced >= 0:
        victim = record.replaced
        final = length - store.symbols[victim].tolist().count(HASH)
    else:  # no cover: the store is as it was, the victim its weakest rule again
        victim, final = int(store.strength.argmin()), 0
    test = Admission(store, victim, record.strength, approach, x)
    generalised, admitted, _ = test.generalise(final + record.generalised)
    return generalised == record.generalised and admitted == (record.replaced >= 0)


def needed(pool: np.ndarray, strength: np.ndarray, cover_below: float = 0.0) -> bool:
    """Does the pool need a cover? When it is empty; and, with ``cover_below`` = φ > 0
    (Wilson's ZCS), when its total strength is below φ times the store's mean strength:
    a pool whose rules have all lost their strength by being wrong."""
    if len(pool) == 0:
        return True
    if cover_below == 0:
        return False
    # pool total < φ·mean, without a division
    add = np.add.reduce  # the plain ufunc: no Python-level wrapper per call
    limit = cover_below * float(add(strength))
    n = len(strength)
    members = strength[pool].tolist()
    if min(members) >= 0 and max(members) * n >= limit:
        # A shortcut with the same answer: with no negative strength in the pool its
        # total is at least its strongest member's, so it is not below the limit either.
        return False
    return float(add(strength.take(pool))) * n < limit


def may_need(admitted: np.ndarray, strength: np.ndarray, cover_below: float = 0.0
             ) -> np.ndarray:
    """:func:`needed` for a batch, its shortcut vectorised: a (B,) mask of the runs that
    may need a cover, given their pools ``admitted`` (B, N) and strengths (B, N). Every
    other run certainly does not (its pool is not empty and, with φ > 0 and no negative
    strength, its strongest member alone reaches φ × the mean). The caller asks
    :func:`needed` itself for the runs marked, so the answers are exactly a single run's."""
    if cover_below == 0:
        return ~admitted.any(axis=1)  # the empty pools
    if strength.min() < 0:
        return np.ones(len(strength), dtype=bool)  # never seen: ask every run
    # each pool's strongest member (-inf: an empty pool), read where admitted
    strongest = np.maximum.reduce(strength, axis=1, where=admitted, initial=-np.inf)
    return ~(strongest * strength.shape[1] >= cover_below * np.add.reduce(strength, axis=1))
