"""Rules: ternary conditions, binary actions, specificity and matching.

Paper, section II: rules are *if-then* strings of fixed length over the
ternary alphabet {0, 1, #} for conditions and {0, 1} for actions and messages;
``#`` ("don't care") matches either 0 or 1.

Text form: ``condition:action``, e.g. ``###000:0``. A classifier with several
conditions separates them with ``;`` (``00;00:00``, the paper's Fig. 2).
``->`` and ``→`` are accepted in place of ``:``.

Several conditions are matched *positionally*: condition i is tested against
message i of the message list. The paper gives no rule for this; we use
positional matching because Fig. 2 says ``##;##`` covers "sixteen messages",
i.e. all pairs of 2-bit messages. A k-condition classifier is therefore stored
as the concatenation of its conditions and matched against the concatenated
messages.

Messages: :func:`encode_message` and :func:`decode_message` turn bit strings (also
the two-condition ``c1;c2`` form) into integers and back.

Encoding used for speed: position i (0 = leftmost) of an L-symbol string is
bit ``L-1-i`` of an integer, so ``int("010011", 2)`` is the message
``010011``. A condition becomes two integers, ``care`` (1 where the symbol is
0 or 1) and ``value`` (the specified bits); a message m matches exactly when
``(m ^ value) & care == 0``. One numpy expression matches the whole store.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.errors import ParameterError, RuleSyntaxError

SYMBOLS = "01#"
HASH = 2  # the code of '#' in condition arrays
MAX_BITS = 63
_ARROW = re.compile(r"->|→")


@dataclass(frozen=True)
class Rule:
    """One parsed classifier: condition symbols (codes 0, 1, 2='#') and action bits."""

    conditions: tuple[str, ...]
    action: str

    @property
    def condition(self) -> str:
        """All conditions concatenated (what is matched)."""
        return "".join(self.conditions)

    @property
    def specificity(self) -> float:
        """σ = (number of non-# positions) / length."""
        c = self.condition
        return (len(c) - c.count("#")) / len(c)

    def __str__(self) -> str:
        return ";".join(self.conditions) + ":" + self.action


def parse_rule(text: str, line: int = 1, column: int = 1) -> Rule:
    """Parse ``c1[;c2...]:action``. Errors name the line and the 1-based column."""
    text = _ARROW.sub(":", text)
    if text.count(":") != 1:
        raise RuleSyntaxError(f"expected exactly one ':' between condition and action in {text!r}",
                              line, column, text)
    cond_text, action = text.split(":")
    conditions = tuple(cond_text.split(";"))
    col = column
    for cond in conditions:
        if not cond:
            raise RuleSyntaxError(f"empty condition in {text!r}", line, col, text)
        for k, ch in enumerate(cond):
            if ch not in SYMBOLS:
                raise RuleSyntaxError(f"invalid condition symbol {ch!r} in {text!r}; "
                                      "allowed: 0, 1, #", line, col + k, text)
        col += len(cond) + 1
    if not action:
        raise RuleSyntaxError(f"empty action in {text!r}", line, col, text)
    for k, ch in enumerate(action):
        if ch not in "01":
            raise RuleSyntaxError(f"invalid action symbol {ch!r} in {text!r}; allowed: 0, 1",
                                  line, col + k, text)
    return Rule(conditions, action)


def parse_rules(text: str | list[str] | tuple[str, ...]) -> list[Rule]:
    """Parse whitespace-separated rules (a string, or a list of strings).

    All rules must share one layout: the same condition lengths and the same
    action length; a mismatch is reported at the offending rule.
    """
    lines = text.splitlines() if isinstance(text, str) else list(text)
    rules: list[Rule] = []
    for lineno, line in enumerate(lines, start=1):
        for m in re.finditer(r"\S+", line):
            rule = parse_rule(m.group(), lineno, m.start() + 1)
            if rules:
                _check_same_layout(rules[0], rule, lineno, m.start() + 1)
            rules.append(rule)
    if not rules:
        raise RuleSyntaxError("no rules found", 1, 1, "")
    return rules


def _check_same_layout(first: Rule, rule: Rule, line: int, column: int) -> None:
    shape = tuple(map(len, first.conditions))
    if tuple(map(len, rule.conditions)) != shape:
        raise RuleSyntaxError(f"condition lengths {tuple(map(len, rule.conditions))} of "
                              f"{str(rule)!r} differ from the first rule's {shape}",
                              line, column, str(rule))
    if len(rule.action) != len(first.action):
        raise RuleSyntaxError(f"action length {len(rule.action)} of {str(rule)!r} differs "
                              f"from the first rule's {len(first.action)}",
                              line, column + len(";".join(rule.conditions)) + 1, str(rule))


def weights(length: int) -> np.ndarray:
    """Bit weights of positions 0..L-1 (leftmost is the most significant)."""
    if length > MAX_BITS:
        raise ValueError(f"length = {length}: at most {MAX_BITS} bits are supported")
    return np.left_shift(np.uint64(1), np.arange(length - 1, -1, -1, dtype=np.uint64))


def encode_conditions(symbols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Symbol codes (N, L) in {0,1,2} -> (care, value) uint64 arrays of shape (N,)."""
    w = weights(symbols.shape[1])
    care = ((symbols != HASH) * w).sum(axis=1, dtype=np.uint64)
    value = ((symbols == 1) * w).sum(axis=1, dtype=np.uint64)
    return care, value


def encode_bits(bits: np.ndarray) -> np.ndarray:
    """Binary arrays (N, A) -> integers (N,) with the leftmost bit most significant."""
    return (bits.astype(np.uint64) * weights(bits.shape[1])).sum(axis=1, dtype=np.uint64)


def match(care: np.ndarray, value: np.ndarray, message: int) -> np.ndarray:
    """Step 3 of the execution cycle: which classifiers match ``message``.

    Vectorised over the store: one xor, one and, one compare. ``message`` may be an
    array of M messages; the result then has one row per message, shape (M, N).
    """
    if isinstance(message, np.ndarray):
        return ((value ^ message.astype(np.uint64)[:, None]) & care) == 0
    return ((value ^ np.uint64(message)) & care) == 0


def specificity(symbols: np.ndarray) -> np.ndarray:
    """σ = (number of non-# positions) / length, per row of a symbol array."""
    return (symbols != HASH).sum(axis=1) / symbols.shape[1]


def bits_to_str(value: int, length: int) -> str:
    """An integer message as its bit string, leftmost bit first."""
    return format(int(value), f"0{length}b") if length else ""


def symbols_to_str(row: np.ndarray) -> str:
    """A row of condition codes (an array, or a list of ints) as text."""
    codes = row if isinstance(row, list) else np.asarray(row).tolist()
    return "".join([SYMBOLS[s] for s in codes])


def encode_message(messages, lengths: tuple[int, ...]) -> int:
    """Detector message(s) -> one integer (step 1's message list, positionally).

    ``messages`` is an integer in ``[0, 2**L)``, a bit string (``"0100"``, or
    ``"01;00"`` with one part per condition) or a list of bit strings, one per
    condition; ``L = sum(lengths)``. Raises ParameterError naming what is allowed.
    """
    length = sum(lengths)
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
                             f"must be {length} bits of 0/1 (conditions {tuple(lengths)})")
    return int(text, 2)


def decode_message(message: int, lengths: tuple[int, ...]) -> tuple[str, ...]:
    """An integer message list as bit strings, one per condition (the inverse of
    :func:`encode_message`): ``decode_message(5, (2, 2)) == ("01", "01")``."""
    text = bits_to_str(message, sum(lengths))
    out, start = [], 0
    for n in lengths:
        out.append(text[start:start + n])
        start += n
    return tuple(out)


def message_text(message: int, lengths: tuple[int, ...]) -> str:
    """An integer message list in the ``c1;c2`` text form."""
    return ";".join(decode_message(message, lengths))
