"""The classifier store: a fixed-size population of rules with strengths.

Paper, section V: "The set of rules for all LCSs ... has the fixed size that
consists of 164 rules", each with "initial strength equal to 50".

The canonical data are two small integer arrays, ``symbols`` (N, L) with codes
0, 1, 2 (= '#') and ``actions`` (N, A) of bits, plus ``strength`` (N,). Every
other array (the match masks, σ, the '#'-flags) and the σ histogram are derived by
:meth:`refresh`, which the GA calls after it changes rules (covering: for its one rule).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine.rules import (
    HASH,
    Rule,
    bits_to_str,
    encode_bits,
    encode_conditions,
    parse_rules,
    specificity,
    symbols_to_str,
)
from dhlcs_edu.errors import ParameterError, check_probability

_TEXTS: dict[tuple, str] = {}
_TEXTS_LIMIT = 1 << 15
"""Rule texts by (split, action length, condition codes, action code); emptied when full."""


@dataclass
class ClassifierStore:
    """N classifiers. ``split`` gives the lengths of the conditions (e.g. (2, 2))."""

    symbols: np.ndarray
    actions: np.ndarray
    strength: np.ndarray
    split: tuple[int, ...]
    care: np.ndarray = field(init=False, repr=False)
    value: np.ndarray = field(init=False, repr=False)
    action_code: np.ndarray = field(init=False, repr=False)
    specificity: np.ndarray = field(init=False, repr=False)
    has_hash: np.ndarray = field(init=False, repr=False)
    histogram: list[int] = field(init=False, repr=False)
    """σ's histogram: ``histogram[s]`` rules have s specified (non-'#') positions, σ = s/L
    (what a built-in approach's threshold depends on; kept by :meth:`refresh`)."""

    def __post_init__(self) -> None:
        self.symbols = np.ascontiguousarray(self.symbols, dtype=np.int8)
        self.actions = np.ascontiguousarray(self.actions, dtype=np.int8)
        self.strength = np.ascontiguousarray(self.strength, dtype=np.float64)
        self.refresh()

    def refresh(self, row: int | None = None) -> None:
        """Recompute the derived arrays after the rules changed (``row``: only that rule
        changed; its entries are computed by the same formulas, into new arrays, so a
        record holding the old arrays keeps them as they were)."""
        if row is not None:
            codes = self.symbols[row].tolist()  # plain ints: one short row
            care = value = action = 0
            for c in codes:
                care, value = (care << 1) | (c != HASH), (value << 1) | (c == 1)
            for bit in self.actions[row].tolist():
                action = (action << 1) | bit
            length = len(codes)
            specified = length - codes.count(HASH)
            histogram = self.histogram
            histogram[int(self.specificity[row] * length + 0.5)] -= 1  # the rule replaced
            histogram[specified] += 1
            self.care = _with(self.care, row, care)
            self.value = _with(self.value, row, value)
            self.action_code = _with(self.action_code, row, action)
            self.specificity = _with(self.specificity, row, specified / length)
            self.has_hash = _with(self.has_hash, row, specified < length)
            return
        self.care, self.value = encode_conditions(self.symbols)
        self.action_code = encode_bits(self.actions)
        self.specificity = specificity(self.symbols)
        self.has_hash = (self.symbols == HASH).any(axis=1)
        specified = (self.symbols != HASH).sum(axis=1)
        self.histogram = np.bincount(specified, minlength=self.condition_length + 1).tolist()

    @property
    def n(self) -> int:
        """nclassifier, the number of classifiers."""
        return len(self.strength)

    @property
    def condition_length(self) -> int:
        return self.symbols.shape[1]

    @property
    def action_length(self) -> int:
        return self.actions.shape[1]

    def rule(self, i: int) -> Rule:
        """Classifier i as a :class:`Rule`."""
        return self.rule_of(self.symbols[i].tolist(), int(self.action_code[i]))

    def rule_of(self, codes: list[int], action_code: int) -> Rule:
        """The :class:`Rule` with condition ``codes`` (0, 1, 2 = '#') and action
        ``action_code`` (its bits as one integer), split as this store's conditions."""
        text = symbols_to_str(codes)
        conds, start = [], 0
        for n in self.split:
            conds.append(text[start:start + n])
            start += n
        return Rule(tuple(conds), bits_to_str(action_code, self.action_length))

    def rule_text(self, i: int) -> str:
        return self.text_of(self.symbols[i].tolist(), int(self.action_code[i]))

    def text_of(self, codes: list[int], action_code: int) -> str:
        """``str(self.rule_of(codes, action_code))``, remembered (a cover's record
        names its new rule: the formatting, done once per distinct rule, cost about a
        fifth of a cover)."""
        key = (self.split, self.action_length, tuple(codes), action_code)
        text = _TEXTS.get(key)
        if text is None:
            text = str(self.rule_of(codes, action_code))
            if len(_TEXTS) >= _TEXTS_LIMIT:
                _TEXTS.clear()
            _TEXTS[key] = text
        return text

    def texts(self) -> list[str]:
        return [self.rule_text(i) for i in range(self.n)]

    def copy(self) -> ClassifierStore:
        return ClassifierStore(self.symbols.copy(), self.actions.copy(), self.strength.copy(),
                               self.split)


def _with(array: np.ndarray, row: int, entry) -> np.ndarray:
    """A copy of ``array`` with ``entry`` at ``row``."""
    array = array.copy()
    array[row] = entry
    return array


def store_from_rules(rules: str | list[str] | list[Rule], initial_strength: float
                     ) -> ClassifierStore:
    """A store holding exactly the given rules, each at ``initial_strength``."""
    parsed = rules if rules and isinstance(rules[0], Rule) else parse_rules(rules)
    symbols = np.array([["01#".index(c) for c in r.condition] for r in parsed], dtype=np.int8)
    actions = np.array([[int(c) for c in r.action] for r in parsed], dtype=np.int8)
    strength = np.full(len(parsed), float(initial_strength))
    return ClassifierStore(symbols, actions, strength, tuple(map(len, parsed[0].conditions)))


def random_store(n_rules: int, split: tuple[int, ...], action_length: int, p_hash: float,
                 initial_strength: float, rng: np.random.Generator) -> ClassifierStore:
    """``n_rules`` random classifiers.

    Each condition position is '#' with probability ``p_hash`` and otherwise
    0 or 1 with equal probability (Goldberg's ``pgeneral``); action bits are
    fair coin flips.
    """
    if n_rules < 1:
        raise ParameterError("n_rules", n_rules, "must be at least 1")
    check_probability("p_hash", p_hash)
    length = sum(split)
    bits = rng.integers(0, 2, size=(n_rules, length), dtype=np.int8)
    hashes = rng.random((n_rules, length)) < p_hash
    symbols = np.where(hashes, np.int8(HASH), bits).astype(np.int8)
    actions = rng.integers(0, 2, size=(n_rules, action_length), dtype=np.int8)
    return ClassifierStore(symbols, actions, np.full(n_rules, float(initial_strength)), split)


class RuleRow(NamedTuple):
    """One rule as a viewer shows it, with what it did in the last cycle."""

    index: int
    rule: str
    strength: float
    specificity: float
    has_hash: bool
    matched: bool
    admitted: bool
    fired: bool
    born: bool


def store_view(store: ClassifierStore, texts: list[str] | None = None,
               matched: np.ndarray | None = None, admitted: np.ndarray | None = None,
               winner: int = -1, born: set[int] | frozenset[int] = frozenset()
               ) -> list[RuleRow]:
    """Every rule as a plain :class:`RuleRow`, in store order.

    ``matched``/``admitted`` are the last cycle's masks (None: no cycle yet), ``winner``
    the rule that fired, ``born`` the rules a GA event or covering wrote at the end of
    that cycle: a newborn neither matched nor bid, so its flags are off and a winner the
    GA replaced is not marked as fired.
    """
    texts = texts if texts is not None else store.texts()
    strength, spec, hashes = store.strength.tolist(), store.specificity.tolist(), \
        store.has_hash.tolist()
    m = matched.tolist() if matched is not None else [False] * store.n
    a = admitted.tolist() if admitted is not None else [False] * store.n
    return [RuleRow(i, texts[i], strength[i], spec[i], hashes[i], m[i] and i not in born,
                    a[i] and i not in born, i == winner and i not in born, i in born)
            for i in range(store.n)]
