"""Errors that name the parameter, the bad value and what is allowed."""

from __future__ import annotations

import difflib


class ParameterError(ValueError):
    """A parameter has a value outside what is allowed.

    The message always reads ``<name> = <value!r>: <what is allowed>``.
    """

    def __init__(self, name: str, value: object, allowed: str):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"{name} = {value!r}: {allowed}")


class StepOrderError(ParameterError):
    """A step of the execution cycle was called out of order.

    Reads ``step = 'auction': call admission() first (the last step was detectors())``.
    """

    def __init__(self, step: str, needed: str, last: str):
        self.step, self.needed, self.last = step, needed, last
        super().__init__("step", step, f"call {needed}() first (the last step was {last}())")


class RuleSyntaxError(ValueError):
    """A rule text has a bad symbol or length; names the line and column (1-based)."""

    def __init__(self, message: str, line: int, column: int, text: str = "",
                 where: str = "rule line"):
        self.line, self.column, self.text, self.reason = line, column, text, message
        super().__init__(f"{where} {line}, column {column}: {message}")


def is_int(value, lo: float = float("-inf"), hi: float = float("inf")) -> bool:
    """Is ``value`` a true integer (not a bool) with ``lo <= value <= hi``?"""
    return (isinstance(value, int) and not isinstance(value, bool)) and lo <= value <= hi


def check_int(name: str, value, lo: float = float("-inf"), hi: float = float("inf")) -> int:
    """Return ``value`` if it is an integer in ``[lo, hi]``; else raise ParameterError."""
    if not is_int(value, lo, hi):
        if hi == float("inf"):
            allowed = f"must be an integer >= {lo:g}" if lo > float("-inf") else "an integer"
        else:
            allowed = f"must be an integer in {lo:g}..{hi:g}"
        if isinstance(value, str):
            allowed += " (got text, not a number)"
        raise ParameterError(name, value, allowed)
    return value


def check_probability(name: str, value: float) -> None:
    """Raise unless ``0 <= value <= 1``."""
    if not isinstance(value, int | float) or isinstance(value, bool) or not 0 <= value <= 1:
        raise ParameterError(name, value, "a probability must lie in [0, 1]")


def check_choice(name: str, value: object, allowed: tuple[str, ...] | list[str]) -> None:
    """Raise unless ``value`` is one of ``allowed``; suggest the nearest."""
    if value not in allowed:
        raise ParameterError(name, value, f"allowed: {', '.join(map(str, allowed))}"
                             + suggestion(str(value), allowed))


KEY_CUTOFF = 0.7
"""How alike (difflib's ratio) an unknown key must be to a known one to be suggested:
'layot' -> 'layout' (0.91) is, 'colour' -> 'layout' (0.50) is not."""


def suggestion(word: str, candidates, cutoff: float = 0.5) -> str:
    """``" (did you mean 'x'?)"`` for the nearest candidate, or ``""``."""
    near = difflib.get_close_matches(word, [str(c) for c in candidates], n=1, cutoff=cutoff)
    return f" (did you mean {near[0]!r}?)" if near else ""


def check_keys(data: dict, known, source: str) -> None:
    """Raise for the first key of ``data`` not in ``known``, suggesting the nearest."""
    for key in data:
        if key not in known:
            raise ParameterError(f"{source}: key {key!r}", data[key],
                                 "unknown key" + (suggestion(key, known, KEY_CUTOFF) or
                                                  f"; known keys: {', '.join(known)}"))
