"""The exercise kinds: compute a value, write a rule (set), choose / predict,
implement a function, explain in words.

Every exercise reads the student's answer from one variable (``var``) of the
notebook's namespace and returns a :class:`Result` with one of four outcomes:

- ``correct``;
- ``for review``: an answer in words, which no program can judge; the
  structured part (which statements are true) was right, and the text is left
  for the student to compare with the model answer and rubric, and for the
  instructor to read (an :class:`ExplainExercise` never says ``correct``);
- ``not attempted``: the variable is undefined or still the starter
  placeholder (``...``, ``"..."``, or a function whose body is only ``...``);
- ``incorrect``: a one-line message saying *what* is wrong (wrong type, wrong
  length, off by a factor, matches too much) without printing the answer.

A student's mistake never raises: a bad rule symbol, a wrong type, a function
that raises or loops forever (stopped after :data:`CALL_SECONDS`), all become
one-line ``incorrect`` messages. Each exercise also
carries its reference solution (``solution_code``, source that sets ``var``)
and at least two typical wrong answers (``wrong_answers``, source too); the
tests inject both into the notebook and into :meth:`Exercise.check_source`.
"""

from __future__ import annotations

import dis
import math
import numbers
import re
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from decimal import Decimal
from typing import Any

import numpy as np

CORRECT = "correct"
INCORRECT = "incorrect"
NOT_ATTEMPTED = "not attempted"
FOR_REVIEW = "for review"
OUTCOMES = (CORRECT, INCORRECT, NOT_ATTEMPTED, FOR_REVIEW)

_MISSING = object()
CALL_SECONDS = 5.0
"""How long a student's function may take on one test case before check() stops it
(an endless loop would otherwise hang the notebook)."""


class TooSlow(Exception):
    """A student's function ran past :data:`CALL_SECONDS`."""


@contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`TooSlow` inside the block after ``seconds`` (a real-time alarm).
    Only where the OS and the thread allow it (the main thread on POSIX, as in a
    notebook kernel); elsewhere the block runs unlimited."""
    if not hasattr(signal, "setitimer") or threading.current_thread() is not \
            threading.main_thread():
        yield
        return

    def alarm(signum, frame):
        raise TooSlow

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class Wrong(Exception):
    """Raised inside a checker to report an incorrect answer (one line)."""


class ForReview(Wrong):
    """Raised by :meth:`ExplainExercise.judge` when the judgeable part is right and the
    text needs a human. A subclass of :class:`Wrong`, so a caller that knows only
    ``Wrong`` counts it as not correct, never as correct."""


@dataclass(frozen=True)
class Result:
    """The outcome of one check: ``status`` (one of :data:`OUTCOMES`) and a one-line
    ``message``. Shows itself as one coloured line in a notebook."""

    exercise_id: str
    status: str
    message: str = ""

    @property
    def correct(self) -> bool:
        return self.status == CORRECT

    def __str__(self) -> str:
        label = {CORRECT: "Correct", INCORRECT: "Not yet", NOT_ATTEMPTED: "Not attempted",
                 FOR_REVIEW: "For review"}[self.status]
        return f"[{self.exercise_id}] {label}: {self.message}" if self.message else \
            f"[{self.exercise_id}] {label}"

    __repr__ = __str__

    def _repr_html_(self) -> str:
        import html
        colour = {CORRECT: "#1a7f37", INCORRECT: "#b35900", NOT_ATTEMPTED: "#57606a",
                  FOR_REVIEW: "#0969da"}
        mark = {CORRECT: "&#10004;", INCORRECT: "&#10008;", NOT_ATTEMPTED: "&#9711;",
                FOR_REVIEW: "&#9998;"}
        return (f'<div style="color:{colour[self.status]}; font-weight:600">'
                f"{mark[self.status]} {html.escape(str(self))}</div>")


def is_placeholder(value: Any) -> bool:
    """The untouched starter: ``...``, an empty or ``"..."`` string, or a stub function."""
    if value is Ellipsis or value is None:
        return True
    if isinstance(value, str):
        return value.strip() in ("", "...", "…")
    if isinstance(value, list | tuple) and value and all(v is Ellipsis for v in value):
        return True
    if isinstance(value, dict) and value and all(
            isinstance(v, str | type(Ellipsis) | type(None)) and is_placeholder(v)
            for v in value.values()):
        return True  # an explain exercise's untouched {"true": ..., "why": "..."}
    if callable(value) and hasattr(value, "__code__"):
        return is_stub(value)
    return False


_TRIVIAL = {"RESUME", "NOP", "LOAD_CONST", "RETURN_VALUE", "RETURN_CONST", "POP_TOP",
            "CACHE", "PRECALL", "COPY_FREE_VARS", "MAKE_CELL"}


def is_stub(func: Callable) -> bool:
    """A function whose body does nothing (``...``, ``pass``, a docstring)."""
    try:
        instructions = list(dis.get_instructions(func))
    except TypeError:
        return False
    return all(ins.opname in _TRIVIAL for ins in instructions) and all(
        ins.argval is None or ins.argval is Ellipsis
        for ins in instructions if ins.opname in ("LOAD_CONST", "RETURN_CONST"))


def describe(value: Any) -> str:
    """A short type name for messages: 'a str', 'a list of 3 items', 'None'."""
    if value is None:
        return "None"
    if isinstance(value, bool):
        return "a bool"
    if isinstance(value, str):
        return "a str"
    if isinstance(value, list | tuple | set):
        return f"a {type(value).__name__} of {len(value)} items"
    if isinstance(value, numbers.Number):
        return "a number"
    return f"a {type(value).__name__}"


def one_line(err: BaseException) -> str:
    """An exception as ``Name: first line of the message``."""
    text = str(err).strip().splitlines()
    return f"{type(err).__name__}: {text[0]}" if text else type(err).__name__


@dataclass
class Exercise:
    """Base class: an id ("03.2"), a title, the variable it reads, hints, the
    reference solution and typical wrong answers. Subclasses implement
    :meth:`judge`, which raises :class:`Wrong` with a one-line message or
    returns a praise line."""

    id: str
    title: str
    var: str
    hints: Sequence[str]
    solution_code: str
    wrong_answers: Sequence[str]
    starter: str = ""
    explanation: str = ""
    kind: str = field(default="value", init=False)

    # -- the student-facing API -------------------------------------------------
    def check(self, value: Any = _MISSING) -> Result:
        """Check the answer: ``value`` if given, else the bound notebook variable."""
        from dhlcs_edu.teaching.exercises import bound_namespace

        if value is _MISSING:
            namespace = bound_namespace()
            if namespace is None:
                return Result(self.id, NOT_ATTEMPTED, "run the notebook's setup cell first "
                              "(it calls bind(globals()))")
            return self.evaluate(namespace)
        return self.evaluate({self.var: value})

    def hint(self, level: int = 1) -> None:
        """Print hint ``level`` (1 = gentlest); the last one is close to the answer."""
        print(self.hint_text(level))

    def hint_text(self, level: int = 1) -> str:
        if not isinstance(level, int) or isinstance(level, bool) or level < 1:
            return f"hint level = {level!r}: use 1..{len(self.hints)}"
        if level > len(self.hints):
            return (f"{self.id} has only {len(self.hints)} hints (hint(1)..hint("
                    f"{len(self.hints)})); solution() shows the answer and why")
        more = (f" (more: hint({level + 1}))" if level < len(self.hints) else
                " (that was the last hint; solution() shows the answer)")
        return f"Hint {level}/{len(self.hints)} for {self.id}: {self.hints[level - 1]}{more}"

    def solution(self) -> None:
        """Print the reference solution (and why it is right)."""
        print(self.solution_text())

    def solution_text(self) -> str:
        text = f"Solution to {self.id} ({self.title}):\n{self.solution_code.strip()}"
        return text + (f"\n\nWhy: {self.explanation}" if self.explanation else "")

    # -- for the checker and the tests --------------------------------------------
    def evaluate(self, namespace: dict) -> Result:
        """Check ``namespace[var]``; never raises for a student's mistake."""
        value = namespace.get(self.var, _MISSING)
        if value is _MISSING:
            return Result(self.id, NOT_ATTEMPTED,
                          f"`{self.var}` is not defined yet: fill in and run the exercise cell")
        if is_placeholder(value):
            return Result(self.id, NOT_ATTEMPTED,
                          f"`{self.var}` is still the starter placeholder: replace the ...")
        try:
            praise = self.judge(value)
        except ForReview as review:
            return Result(self.id, FOR_REVIEW, str(review))
        except Wrong as wrong:
            return Result(self.id, INCORRECT, str(wrong))
        except Exception as err:  # a bug in the checker, not the student's fault
            return Result(self.id, INCORRECT, f"the checker could not judge this answer "
                          f"({one_line(err)}): check its type and shape; if they are right, "
                          "this is a bug in dhlcs-edu, please report it")
        return Result(self.id, CORRECT, praise or "well done")

    def check_source(self, source: str, namespace: dict | None = None) -> Result:
        """Run an answer cell's ``source`` in a fresh namespace, then check it. A cell
        that raises is reported in one line, as ``dhlcs check`` does."""
        ns: dict = dict(namespace or {})
        try:
            exec(compile(source, f"<exercise {self.id}>", "exec"), ns)
        except Exception as err:
            return Result(self.id, INCORRECT, f"the answer cell raised {one_line(err)}")
        return self.evaluate(ns)

    def judge(self, value: Any) -> str:
        raise NotImplementedError


# -- compute a value ----------------------------------------------------------------
@dataclass
class ValueExercise(Exercise):
    """A number (or a list of numbers) computed by hand or by a formula.

    ``expected`` is a zero-argument function that computes the answer *with
    the library*, so the exercise and the engine cannot drift apart.

    The precision is stated (``precision_text()``, appended to the starter's
    comment) and judged exactly as stated: ``integer=True`` means a whole number,
    which must be exact; otherwise ``digits`` significant digits or, for values of
    very different sizes, ``decimals`` decimal places: an answer is right when it
    rounds, at that precision, to what the reference rounds to (0.67 and 0.6667
    for 2/3 to 2 significant digits; not 0.66). A value that agrees only to one
    place fewer is "close: give more digits", never a direction.

    ``mistakes`` maps a typical wrong value (a function of the expected one, a
    list for a list answer) to the message that explains it, e.g. ``(lambda e:
    e / 0.45, "you forgot C_bid")``. Off-by-a-factor-of-10/100, a wrong sign and
    (for lists) swapped positions are recognised for you.
    """

    expected: Callable[[], Any] = None
    digits: int | None = None
    decimals: int | None = None
    tolerance: float | None = None
    """An absolute tolerance, where the question fits one better than digits: every
    value within ±tolerance of the reference is right."""
    mistakes: Sequence[tuple[Callable[[Any], Any], str]] = ()
    integer: bool = False
    kind: str = field(default="value", init=False)

    def __post_init__(self) -> None:
        if not self.integer and self.digits is None and self.decimals is None and \
                self.tolerance is None:
            self.digits = 3
        if self.starter and "#" in self.starter and self.precision_text() not in self.starter:
            self.starter = self.starter.rstrip() + f" ({self.precision_text()})"

    def precision_text(self) -> str:
        each = "each " if self.starter.split("=", 1)[-1].lstrip().startswith("[") else ""
        if self.integer:
            return f"{each}exact: a whole number"
        if self.tolerance is not None:
            return f"{each}within ±{self.tolerance:g}"
        if self.decimals is not None:
            return f"{each}to {self.decimals} decimal places or more"
        return f"{each}to {self.digits} significant digits or more"

    def places(self, reference: float) -> int:
        """The decimal places the stated precision asks for, for this reference."""
        if self.tolerance is not None:
            return max(0, math.ceil(-math.log10(self.tolerance)))
        if self.decimals is not None:
            return self.decimals
        exponent = math.floor(math.log10(abs(reference))) if reference else 0
        return self.digits - 1 - exponent

    def _close(self, a: float, b: float, fewer: int = 0) -> bool:
        """Does ``a`` round to what ``b`` rounds to at the stated precision (``fewer``
        places less)? Integers: exact. Both ends of the rounding cell count."""
        if self.integer:
            return a == b
        if self.tolerance is not None:
            return abs(a - b) <= self.tolerance * (10 if fewer else 1) * (1 + 1e-9)
        k = self.places(b) - fewer
        rounded = round(b, k)
        return abs(a - rounded) <= 0.5 * 10.0 ** -k * (1 + 1e-9) + 1e-15

    def judge(self, value: Any) -> str:
        expected = self.expected()
        if isinstance(expected, list | tuple | np.ndarray):
            return self._judge_sequence(value, list(np.asarray(expected, dtype=float)))
        number = self._number(value)
        expected = float(expected)
        if self._close(number, expected):
            return "that is the library's value, to the precision asked"
        close = not self.integer and self._close(number, expected, fewer=1)
        if close and self._too_few_places(number, expected):
            raise Wrong(f"close: give more digits ({self.precision_text()})")
        for wrong, message in self.mistakes:
            try:
                if self._close(number, float(wrong(expected))):
                    raise Wrong(message)
            except (ArithmeticError, TypeError, ValueError):
                continue
        if self.integer and abs(number - expected) == 1:
            raise Wrong("off by one: count again (is the first or the last one included?)")
        if close:
            raise Wrong(f"close, but the last digit asked for is off: round (do not cut "
                        f"off), {self.precision_text()}")
        if expected != 0:
            ratio = number / expected
            for factor in (10, 100, 1000):
                if math.isclose(ratio, factor, rel_tol=1e-2) or \
                        math.isclose(ratio, 1 / factor, rel_tol=1e-2):
                    raise Wrong(f"off by a factor of {factor}: check the units or a "
                                "missing percent")
            if math.isclose(ratio, -1, rel_tol=1e-2):
                raise Wrong("right size, wrong sign")
            if ratio > 1:
                raise Wrong("too large")
            raise Wrong("too small")
        raise Wrong("not the right value")

    def _number(self, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, numbers.Real | np.number):
            raise Wrong(f"expected a number, got {describe(value)}")
        number = float(value)
        if not math.isfinite(number):
            raise Wrong(f"expected a finite number, got {number}")
        if self.integer and number != int(number):
            raise Wrong("expected a whole number (a count), got a fraction")
        return number

    def _too_few_places(self, number: float, reference: float) -> bool:
        """Did the student write fewer decimal places than the precision asks for?"""
        exponent = Decimal(repr(number)).as_tuple().exponent
        written = -exponent if isinstance(exponent, int) and exponent < 0 else 0
        return written < self.places(reference)

    def _all_close(self, got: list[float], want: list[float], fewer: int = 0) -> bool:
        return all(self._close(a, b, fewer) for a, b in zip(got, want, strict=True))

    def _judge_sequence(self, value: Any, expected: list[float]) -> str:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, list | tuple):
            raise Wrong(f"expected a list of {len(expected)} numbers, got {describe(value)}")
        if len(value) != len(expected):
            raise Wrong(f"wrong length: expected {len(expected)} numbers, got {len(value)}")
        numbers_ = [self._number(v) for v in value]
        bad = [i for i, (a, b) in enumerate(zip(numbers_, expected, strict=True))
               if not self._close(a, b)]
        if not bad:
            return "every value is right, to the precision asked"
        if not self.integer and self._all_close(numbers_, expected, fewer=1) and any(
                self._too_few_places(numbers_[i], expected[i]) for i in bad):
            raise Wrong(f"close: give more digits at position{'s' if len(bad) > 1 else ''} "
                        f"{', '.join(str(i) for i in bad[:4])} (counting from 0), "
                        f"{self.precision_text()}")
        for wrong, message in self.mistakes:
            try:
                other = [float(x) for x in wrong(list(expected))]
            except (ArithmeticError, TypeError, ValueError):
                continue
            if len(other) == len(numbers_) and self._all_close(numbers_, other):
                raise Wrong(message)
        if len(bad) == 2:
            i, j = bad
            swapped = list(numbers_)
            swapped[i], swapped[j] = swapped[j], swapped[i]
            if self._all_close(swapped, expected):
                raise Wrong(f"swapped? positions {i} and {j} (counting from 0) hold each "
                            "other's values: check the order the comment asks for")
        if sorted(numbers_) != numbers_ and self._all_close(sorted(numbers_), sorted(expected)):
            raise Wrong("the right values in the wrong order: check the order the comment "
                        "asks for")
        where = ", ".join(str(i) for i in bad[:4])
        plural = "s" if len(bad) > 1 else ""
        if all(self._close(-numbers_[i], expected[i]) for i in bad):
            raise Wrong(f"right size, wrong sign at position{plural} {where} (counting "
                        "from 0)")
        if self.integer:
            if all(abs(numbers_[i] - expected[i]) == 1 for i in bad):
                raise Wrong(f"off by one at position{plural} {where} (counting from 0): "
                            "counts must be exact")
        elif self._all_close(numbers_, expected, fewer=1):
            raise Wrong(f"close, but the last digit asked for is off at position{plural} "
                        f"{where} (counting from 0): round (do not cut off), "
                        f"{self.precision_text()}")
        raise Wrong(f"{len(bad)} of {len(expected)} values {'is' if len(bad) == 1 else 'are'} "
                    "wrong "
                    f"(position{plural} {where}, counting from 0)")


# -- choose or predict ------------------------------------------------------------------
@dataclass
class ChoiceExercise(Exercise):
    """Pick one of ``options`` (a prediction before running, or a multiple choice).

    ``answer`` is the right option; ``feedback`` maps each wrong option to the
    message that says what that choice misunderstands. ``normalise`` makes
    answers such as ``"b"`` and ``"B "`` equal.
    """

    options: Sequence[Any] = ()
    answer: Any = None
    feedback: dict = field(default_factory=dict)
    kind: str = field(default="choice", init=False)

    def _norm(self, value: Any) -> Any:
        return value.strip().upper() if isinstance(value, str) else value

    def judge(self, value: Any) -> str:
        options = {self._norm(o): o for o in self.options}
        if not isinstance(value, str | int | float) or isinstance(value, bool):
            raise Wrong(f"expected one of the options as a str, got {describe(value)}")
        key = self._norm(value)
        if key not in options:
            raise Wrong(f"{value!r} is not one of the options "
                        f"{', '.join(repr(o) for o in self.options)}")
        if key == self._norm(self.answer):
            return "right; solution() says why"
        raise Wrong(self.feedback.get(options[key], "not this one; try hint()"))


# -- write a rule or a rule set -----------------------------------------------------------
@dataclass
class RuleExercise(Exercise):
    """A rule text (``"1#0:1"``) or a list of rule texts, judged by behaviour.

    ``target(message) -> action | None`` says, for every message of
    ``message_length`` bits (or of ``condition_lengths``), which action the
    rule set must produce (None: it must not match). The rule set answers a
    message the way the engine's auction does (``decide``), with the
    parameters ``params``. ``max_rules`` limits the set's size (a default
    hierarchy must be small); ``condition_only`` judges bare conditions
    (``"1#0"``) by which messages they match.
    """

    target: Callable[[str], str | None] = None
    condition_lengths: tuple[int, ...] = (3,)
    max_rules: int | None = None
    min_rules: int = 1
    condition_only: bool = False
    params: dict = field(default_factory=dict)
    kind: str = field(default="rule", init=False)

    def judge(self, value: Any) -> str:
        from dhlcs_edu.engine.rules import parse_rules
        from dhlcs_edu.errors import RuleSyntaxError

        texts = [value] if isinstance(value, str) else value
        if not isinstance(texts, list | tuple) or not all(isinstance(t, str) for t in texts):
            raise Wrong(f"expected a rule as a str (or a list of str), got {describe(value)}")
        texts = [t.strip() for t in texts]  # a stray space is not the mistake to report
        if self.max_rules is not None and len(texts) > self.max_rules:
            raise Wrong(f"too many rules: {len(texts)}; use at most {self.max_rules}")
        if len(texts) < self.min_rules:
            raise Wrong(f"too few rules: {len(texts)}; this needs at least {self.min_rules}")
        if self.condition_only:
            if any(":" in t for t in texts):
                raise Wrong("give the condition only (such as '1#0'), without ':' and an "
                            "action")
            for t in texts:  # each alone, so that a message shows what the student wrote
                try:
                    parse_rules([t + ":0"])
                except RuleSyntaxError as err:
                    raise Wrong(f"not a valid condition: {err.reason}".replace(
                        f"{t}:0", t)) from None
            texts = [t + ":0" for t in texts]
        try:
            rules = parse_rules(list(texts))
        except RuleSyntaxError as err:
            raise Wrong(f"not a valid rule: {err.reason}") from None
        lengths = tuple(len(c) for c in rules[0].conditions)
        if lengths != tuple(self.condition_lengths):
            raise Wrong(self._length_message(lengths))
        return self._judge_behaviour([str(r) for r in rules])

    def _length_message(self, lengths: tuple[int, ...]) -> str:
        want = self.condition_lengths
        if len(lengths) != len(want):
            return (f"wrong number of conditions: {len(lengths)}; this needs {len(want)} "
                    "(separate conditions with ';')")
        return (f"wrong length: the condition has {'+'.join(map(str, lengths))} symbols, "
                f"the messages have {'+'.join(map(str, want))} bits")

    def messages(self) -> list[str]:
        n = sum(self.condition_lengths)
        return [format(m, f"0{n}b") for m in range(2 ** n)]

    def _split(self, bits: str) -> str:
        out, start = [], 0
        for n in self.condition_lengths:
            out.append(bits[start:start + n])
            start += n
        return ";".join(out)

    def _judge_behaviour(self, texts: list[str]) -> str:
        from dhlcs_edu.engine.params import Params
        from dhlcs_edu.teaching.lessons.matching import rule_shares

        params = Params(**{"ga_period": 0, **self.params})
        actions = [t.split(":")[-1] for t in texts]
        too_much, too_little, wrong_action, tied = [], [], [], []
        for bits in self.messages():
            want = self.target(bits)
            shares = rule_shares(texts, bits, params)
            got = {actions[i] for i in shares}  # a tie of rules with one action is no tie
            if self.condition_only:
                got = {"match"} if got else set()
                want = None if want is None else "match"
            if not got and want is not None:
                too_little.append(bits)
            elif got and want is None:
                too_much.append(bits)
            elif len(got) > 1 and want in got:
                tied.append((bits, sorted(shares)))
            elif got and got != {want}:
                wrong_action.append(bits)
        n = len(self.messages())
        if too_much and too_little:
            raise Wrong(f"matches the wrong messages: it misses {len(too_little)} of the "
                        f"{n} messages it should match (e.g. {self._split(too_little[0])}) "
                        f"and matches {len(too_much)} it should not (e.g. "
                        f"{self._split(too_much[0])})")
        if too_much:
            raise Wrong(f"matches too much: it also matches {len(too_much)} of the {n} "
                        f"messages it should not (e.g. {self._split(too_much[0])})")
        if too_little:
            raise Wrong(f"matches too little: it misses {len(too_little)} of the {n} "
                        f"messages it should match (e.g. {self._split(too_little[0])})")
        if wrong_action:
            raise Wrong(f"wrong action on {len(wrong_action)} of the {n} messages "
                        f"(e.g. {self._split(wrong_action[0])})")
        if tied:
            bits, rules = tied[0]
            raise Wrong(f"a tie on {len(tied)} of the {n} messages: on "
                        f"{self._split(bits)} rules {', '.join(map(str, rules))} bid the same "
                        f"and each would win {1 / len(rules):.0%} of the auctions, one of "
                        "them with the wrong action; the right rule must bid more")
        return f"it gives the right answer on all {n} messages"


# -- implement a small function --------------------------------------------------------------
@dataclass
class FunctionExercise(Exercise):
    """A function the student writes, compared with a library reference on cases.

    ``reference`` is the library function (or a thin wrapper of it); ``cases``
    is a zero-argument function returning argument tuples. The first failing
    case is named (its arguments and what the function returned), so the
    student can debug it, but the reference's output is not printed.
    """

    reference: Callable = None
    cases: Callable[[], list[tuple]] = None
    equal: Callable[[Any, Any], bool] = None
    mistakes: Sequence[tuple[Callable, str]] = ()
    """Typical wrong functions and what each gets wrong: when the student's function
    returns what one of them returns on every case, its message is added. Like the
    reference, they are called only after the student's function has returned."""
    kind: str = field(default="function", init=False)

    def judge(self, value: Any) -> str:
        if not callable(value):
            raise Wrong(f"expected a function, got {describe(value)}")
        cases = self.cases()
        return self.judge_outcomes(cases, run_cases(value, cases))

    def judge_outcomes(self, cases: list[tuple], outcomes: list[dict]) -> str:
        """Judge what the student's function did on ``cases`` (``outcomes[i]`` is
        ``{"returned": value}``, ``{"raised": "Name: message"}``, ``{"too_slow": True}``
        or ``{"invalid": "what it returned"}``;
        a missing outcome means the run was stopped). The reference outputs are
        computed here, after every call of the student's function has returned, so
        the function can never read them (``dhlcs check`` calls this in the grader
        with outcomes from a sandboxed process)."""
        for k, args in enumerate(cases):
            outcome = outcomes[k] if k < len(outcomes) else {"too_slow": True}
            if "too_slow" in outcome:
                raise Wrong(f"{self._call(args)} did not finish within {CALL_SECONDS:g} s: "
                            "is there an endless loop?")
            if "raised" in outcome:
                raise Wrong(f"{self._call(args)} raised {outcome['raised']}")
            if "invalid" in outcome:
                raise Wrong(f"{self._call(args)} {outcome['invalid']}")
            got = outcome.get("returned")
            want = self.reference(*args)
            if got is None and want is not None:
                raise Wrong(f"{self._call(args)} returned None: did you forget `return`?")
            if type(want) is bool and not isinstance(got, bool | np.bool_):
                raise Wrong(f"{self._call(args)} returned {describe(got)}; expected True or "
                            "False")
            same = self.equal(got, want) if self.equal else got == want
            if not same:
                raise Wrong(f"{self._call(args)} returned {got!r}, which is not right"
                            + self._diagnosis(cases, outcomes))
        return f"it agrees with the library on all {len(cases)} test cases"

    def _diagnosis(self, cases: list[tuple], outcomes: list[dict]) -> str:
        """": " and the message of the typical mistake the outcomes match on every
        case, or "" (never a verdict on its own: the function is already wrong)."""
        if len(outcomes) < len(cases) or any("returned" not in o for o in outcomes):
            return ""
        same = self.equal or (lambda a, b: a == b)
        for wrong, message in self.mistakes:
            try:
                if all(same(o["returned"], wrong(*args))
                       for args, o in zip(cases, outcomes, strict=True)):
                    return f": {message}"
            except Exception:
                continue
        return ""

    def _call(self, args: tuple) -> str:
        return f"{self.var}({', '.join(repr(a) for a in args)})"


def run_cases(func: Callable, cases: list[tuple]) -> list[dict]:
    """Call ``func`` on a copy of every case (:data:`CALL_SECONDS` each), before any
    reference output exists; the outcomes :meth:`FunctionExercise.judge_outcomes` reads."""
    import copy

    outcomes: list[dict] = []
    for args in cases:
        try:
            with time_limit(CALL_SECONDS):
                outcomes.append({"returned": func(*copy.deepcopy(args))})
        except TooSlow:
            outcomes.append({"too_slow": True})
            break
        except Exception as err:
            outcomes.append({"raised": one_line(err)})
            break
    return outcomes


# -- explain in words ---------------------------------------------------------------------
LETTERS = "ABCDEFGH"
REVIEW_CHARS = 400
"""How much of the student's text a for-review message quotes (for the gradebook)."""


@dataclass
class ExplainExercise(Exercise):
    """An answer in words, in two parts; it never says "correct".

    - ``statements``: ``(text, true?, why)`` claims, lettered A, B, ...; the student
      lists the letters of the true ones under ``"true"``. Among them are
      plausible wrong claims that capture the usual misconceptions. This part is
      judged exactly; a wrong pick gets that statement's ``why``.
    - the explanation in the student's own words, under ``"why"``. No program can
      judge it, so once the statements are right the status is
      :data:`FOR_REVIEW`: ``solution()`` shows the model answer (``explanation``)
      and the ``rubric`` (points to tick), and the gradebook shows the text to the
      instructor. ``points`` (accepted words, a question) only give *hints*: the
      question is shown when the text mentions none of the words; a keyword never
      decides a verdict.

    The answer is ``{"true": ["A", "C"], "why": "..."}`` (``"true"`` may also be a
    str such as ``"A C"``); without ``statements`` it is the text alone.
    """

    statements: Sequence[tuple[str, bool, str]] = ()
    rubric: Sequence[str] = ()
    points: Sequence[tuple[tuple[str, ...], str]] = ()
    min_words: int = 8
    kind: str = field(default="explain", init=False)

    @property
    def true_letters(self) -> list[str]:
        return [LETTERS[i] for i, (_, truth, _) in enumerate(self.statements) if truth]

    def statements_text(self) -> str:
        """The statements as the notebook shows them (one per line, lettered)."""
        return "\n".join(f"- **{LETTERS[i]}**: {text}"
                          for i, (text, _, _) in enumerate(self.statements))

    def judge(self, value: Any) -> str:
        if not self.statements:
            return self._review(self._text(value))
        if not isinstance(value, dict):
            raise Wrong(f"expected a dict {{'true': [letters], 'why': your text}}, got "
                        f"{describe(value)}")
        unknown = [k for k in value if k not in ("true", "why")]
        if unknown or "true" not in value or "why" not in value:
            raise Wrong("the answer needs exactly two keys: 'true' (the letters of the true "
                        "statements) and 'why' (your explanation)")
        self._judge_statements(value["true"])
        why = value["why"]
        if why is Ellipsis or (isinstance(why, str) and is_placeholder(why)):
            raise Wrong("the statements are right; now explain in your own words under "
                        "'why' (the text is for review, not graded by keywords)")
        return self._review(self._text(why))

    def _letters(self, marked: Any) -> set[str]:
        n = len(self.statements)
        if marked is Ellipsis:
            raise Wrong(f"list the letters of the true statements under 'true' "
                        f"(A..{LETTERS[n - 1]}; [] if none is true)")
        if isinstance(marked, str):
            items = marked.replace(",", " ").split()
            if len(items) == 1 and len(items[0]) > 1:
                items = list(items[0])
        elif isinstance(marked, list | tuple | set | frozenset):
            items = list(marked)
        else:
            raise Wrong(f"'true' should be a list of letters such as ['A', 'C'], got "
                        f"{describe(marked)}")
        letters = set()
        for item in items:
            if not isinstance(item, str) or item.strip().upper() not in LETTERS[:n]:
                raise Wrong(f"{item!r} under 'true' is not a statement letter: use "
                            f"A..{LETTERS[n - 1]}")
            letters.add(item.strip().upper())
        return letters

    def _judge_statements(self, marked: Any) -> None:
        letters = self._letters(marked)
        wrong = [i for i, (_, truth, _) in enumerate(self.statements)
                 if (LETTERS[i] in letters) != truth]
        if not wrong:
            return
        first = wrong[0]
        text, truth, why = self.statements[first]
        verdict = "is true" if truth else "is not true"
        more = (f" ({len(wrong) - 1} more of your {len(self.statements)} choices "
                f"{'is' if len(wrong) == 2 else 'are'} wrong too)" if len(wrong) > 1 else "")
        raise Wrong(f"statement {LETTERS[first]} {verdict}: {why}{more}")

    def _text(self, value: Any) -> str:
        if not isinstance(value, str):
            raise Wrong(f"expected your explanation as a str, got {describe(value)}")
        return value

    def _review(self, text: str) -> str:
        words = len(text.split())
        notes = []
        if words < self.min_words:
            notes.append(f"it is very short ({words} words): explain in a sentence or two")
        for accepted, question in self.points:
            if not any(re.search(r"(?<!\w)" + re.escape(w.lower()), text.lower())
                       for w in accepted):
                notes.append(f"you have not mentioned: {question}")
        quoted = " ".join(text.split())
        if len(quoted) > REVIEW_CHARS:
            quoted = quoted[:REVIEW_CHARS - 3] + "..."
        head = "statements right; " if self.statements else ""
        raise ForReview(
            f"{head}your text is for review (no program can judge it): compare it with the "
            "model answer and tick the rubric in solution()"
            + ("; hints: " + "; ".join(notes) if notes else "")
            + f" | your text: \"{quoted}\"")

    def solution_text(self) -> str:
        text = f"Model answer to {self.id} ({self.title}):\n{self.explanation.strip()}"
        if self.statements:
            text += "\n\nThe statements:"
            for i, (statement, truth, why) in enumerate(self.statements):
                text += f"\n  {LETTERS[i]} ({'true' if truth else 'false'}): {statement} {why}"
            text += f"\nTrue: {self.true_letters}"
        if self.rubric:
            text += "\n\nTick what your text says (a good answer makes every point):"
            text += "".join(f"\n  [ ] {point}" for point in self.rubric)
        return text


def explain_starter(var: str, length: str = "two or three sentences") -> str:
    """The answer cell of an :class:`ExplainExercise` with statements."""
    return (f'{var} = {{\n'
            f'    "true": ...,       # a list of the letters of the true statements\n'
            f'    "why": """...""",  # your explanation in your own words: {length}\n'
            f'}}\n')


def explain_source(var: str, true: Sequence[str], why: str) -> str:
    """Source that sets ``var`` to an explain answer (for solutions and wrong answers)."""
    return f'{var} = {{"true": {list(true)!r}, "why": {why!r}}}\n'
