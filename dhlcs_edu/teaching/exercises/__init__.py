"""The exercise registry: every exercise, looked up by its id ("03.2").

One module per notebook, ``nbNN.py`` (``nb01.py`` for ``notebooks/01_*.ipynb``),
each defining ``EXERCISES``, a list of exercise objects from :mod:`.core` whose
ids start with ``"NN."``. The registry finds the modules by name, so adding a
notebook's exercises means adding one file; nothing here changes.

In a notebook::

    from dhlcs_edu.teaching.exercises import bind, exercise
    bind(globals())                  # once, in the setup cell
    ...
    exercise("03.2").check()         # reads the variable the exercise names
    exercise("03.2").hint()          # hint(2), hint(3): more and more help
    exercise("03.2").solution()
"""

from __future__ import annotations

import importlib
import pkgutil
import re
from functools import cache

from dhlcs_edu.teaching.exercises.core import (
    CORRECT,
    FOR_REVIEW,
    INCORRECT,
    NOT_ATTEMPTED,
    OUTCOMES,
    ChoiceExercise,
    Exercise,
    ExplainExercise,
    ForReview,
    FunctionExercise,
    Result,
    RuleExercise,
    ValueExercise,
    Wrong,
)

__all__ = ["CORRECT", "FOR_REVIEW", "ForReview", "INCORRECT", "NOT_ATTEMPTED", "OUTCOMES", "ChoiceExercise", "Exercise",
           "ExplainExercise", "FunctionExercise", "Result", "RuleExercise", "ValueExercise",
           "Wrong", "all_exercises", "bind", "bound_namespace", "exercise", "notebook_exercises"]

ID_PATTERN = re.compile(r"^(\d\d)\.(\d+)$")
_MODULE = re.compile(r"^nb(\d\d)$")
_namespace: dict | None = None


class UnknownExercise(LookupError):
    """An exercise id that no module defines (the message lists what exists)."""


def bind(namespace: dict) -> None:
    """Let ``check()`` read answers from the notebook's variables (``globals()``)."""
    global _namespace
    if not isinstance(namespace, dict):
        raise TypeError(f"bind(namespace) needs a dict such as globals(), got "
                        f"{type(namespace).__name__}")
    _namespace = namespace


def bound_namespace() -> dict | None:
    return _namespace


@cache
def _modules() -> dict[str, object]:
    """Number ("03") -> the imported ``nbNN`` module, for every module in this package."""
    found = {}
    for info in pkgutil.iter_modules(__path__):
        m = _MODULE.match(info.name)
        if m:
            found[m.group(1)] = importlib.import_module(f"{__name__}.{info.name}")
    return dict(sorted(found.items()))


@cache
def _registry() -> dict[str, Exercise]:
    registry: dict[str, Exercise] = {}
    for number, module in _modules().items():
        for ex in getattr(module, "EXERCISES", ()):
            m = ID_PATTERN.match(ex.id)
            if not m or m.group(1) != number:
                raise ValueError(f"{module.__name__}: exercise id {ex.id!r} must look like "
                                 f"'{number}.N'")
            if ex.id in registry:
                raise ValueError(f"{module.__name__}: exercise id {ex.id!r} is defined twice")
            registry[ex.id] = ex
    return registry


def exercise(exercise_id: str) -> Exercise:
    """The exercise with this id ("03.2")."""
    try:
        return _registry()[str(exercise_id).strip()]
    except KeyError:
        known = ", ".join(_registry()) or "none"
        raise UnknownExercise(f"no exercise {exercise_id!r}; known: {known}") from None


def notebook_exercises(number: str) -> list[Exercise]:
    """The exercises of notebook ``number`` ("03"), in id order."""
    key = lambda e: int(ID_PATTERN.match(e.id).group(2))  # noqa: E731
    return sorted((e for e in _registry().values() if e.id.startswith(f"{number}.")), key=key)


def all_exercises() -> list[Exercise]:
    """Every registered exercise, by notebook then number."""
    return [e for number in _modules() for e in notebook_exercises(number)]
