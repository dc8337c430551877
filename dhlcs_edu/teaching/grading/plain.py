"""Answers as plain data: the only thing a student's kernel hands to the grader.

:func:`encode` runs in the student's process and turns a value into JSON with its
*exact* type (``{"t": "int", "v": 3}``); an ``int`` subclass, a float-like object or
anything else that is not a plain value becomes ``{"t": "unsupported", ...}``, so no
method of a student's object ever runs in the grader. A function answer is exported
as its source text and the names it uses (modules, imported library functions, helper
functions as source, plain constants).

:func:`decode` runs in the grader and accepts only that format: it returns built-in
values (``int``, ``float``, ``str``, ``bool``, ``None``, ``...``, lists, tuples, dicts),
or raises :class:`Unsupported` / :class:`BadExport`. Everything it reads may have been
written by the student, so it checks every field.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

MAX_DEPTH = 20
MAX_ITEMS = 200_000
MAX_TEXT = 100_000


class Unsupported(Exception):
    """The answer is not a plain value (its type name is the message)."""


class BadExport(Exception):
    """The exported data is not in the format :func:`encode` writes."""


def _numpy_kinds() -> dict[type, str]:
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        return {}
    kinds: dict[type, str] = {np.bool_: "bool"}
    for t in (np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint16, np.uint32,
              np.uint64):
        kinds[t] = "int"
    for t in (np.float16, np.float32, np.float64):
        kinds[t] = "float"
    return kinds


def encode(value: Any, depth: int = 0, budget: list | None = None) -> dict:
    """``value`` as typed JSON data (never calls a method of a user-defined class)."""
    budget = [MAX_ITEMS] if budget is None else budget
    budget[0] -= 1
    if budget[0] < 0 or depth > MAX_DEPTH:
        return {"t": "unsupported", "type": "a value too large or too deeply nested"}
    t = type(value)
    if value is None:
        return {"t": "None"}
    if value is Ellipsis:
        return {"t": "Ellipsis"}
    if t is bool:
        return {"t": "bool", "v": value}
    if t is int:
        return {"t": "int", "v": value} if abs(value) < 10 ** 300 else \
            {"t": "unsupported", "type": "an int too large"}
    if t is float:
        return {"t": "float", "v": value}
    if t is str:
        return {"t": "str", "v": value[:MAX_TEXT]}
    if t is list or t is tuple:
        return {"t": t.__name__, "v": [encode(v, depth + 1, budget) for v in value]}
    if t is dict:
        return {"t": "dict", "v": [[encode(k, depth + 1, budget), encode(v, depth + 1, budget)]
                                   for k, v in dict.items(value)]}
    kinds = _numpy_kinds()
    if t in kinds:
        return {"t": kinds[t], "v": {"bool": bool, "int": int, "float": float}[kinds[t]](value)}
    import numpy as np
    if t is np.ndarray and value.dtype.type in kinds and value.size <= MAX_ITEMS:
        return {"t": "ndarray", "dtype": kinds[value.dtype.type],
                "v": [encode(v, depth + 1, budget) for v in value.tolist()]}
    import types
    if t is types.FunctionType:
        return encode_function(value)
    return {"t": "unsupported", "type": f"{t.__module__}.{t.__qualname__}"[:200]}


def _names(code) -> set[str]:
    """Every global name a code object (and the functions nested in it) reads."""
    names = set(code.co_names)
    for const in code.co_consts:
        if hasattr(const, "co_names"):
            names |= _names(const)
    return names


def _source(func) -> str | None:
    import inspect
    import textwrap
    try:
        return textwrap.dedent(inspect.getsource(func))
    except (OSError, TypeError):
        return None


def encode_function(func, depth: int = 0) -> dict:
    """A function as its source and what its source needs from the notebook's globals."""
    import builtins
    import types

    env: dict[str, dict] = {}
    scope = getattr(func, "__globals__", {})
    for name in sorted(_names(func.__code__)):
        if name not in scope or hasattr(builtins, name) and scope[name] is getattr(builtins, name):
            continue
        obj = scope[name]
        if isinstance(obj, types.ModuleType):
            env[name] = {"module": obj.__name__}
        elif type(obj) is types.FunctionType and obj.__module__ == "__main__":
            if depth < 3 and obj is not func:
                env[name] = encode_function(obj, depth + 1)
        elif isinstance(obj, type | types.FunctionType | types.BuiltinFunctionType) and \
                isinstance(getattr(obj, "__module__", None), str):
            env[name] = {"from": obj.__module__, "name": obj.__qualname__}
        else:
            env[name] = {"value": encode(obj)}
    return {"t": "function", "name": func.__name__, "source": _source(func), "env": env}


def export_answers(namespace: dict, wanted: dict[str, str], path: str) -> None:
    """Run in the kernel: write ``{exercise id: encoded value of its variable}``."""
    out = {}
    for exercise_id, var in wanted.items():
        out[exercise_id] = encode(namespace[var]) if var in namespace else {"t": "undefined"}
    Path(path).write_text(json.dumps(out))


# -- the grader's side -----------------------------------------------------------------
_SCALARS = {"bool": (bool,), "int": (int,), "float": (float, int), "str": (str,)}


def decode(data: Any, depth: int = 0, arrays: bool = False) -> Any:
    """Typed JSON data -> a built-in value (``arrays=True``: ``ndarray`` entries become
    numpy arrays, for the arguments of a sandboxed call; the grader keeps lists)."""
    if depth > MAX_DEPTH + 1 or type(data) is not dict or type(data.get("t")) is not str:
        raise BadExport("an exported value is not in the grader's format")
    t = data["t"]
    if t == "None":
        return None
    if t == "Ellipsis":
        return Ellipsis
    if t in _SCALARS:
        v = data.get("v")
        if type(v) not in _SCALARS[t] or (t != "bool" and type(v) is bool):
            raise BadExport(f"an exported {t} holds a {type(v).__name__}")
        return float(v) if t == "float" else v
    if t in ("list", "tuple", "ndarray"):
        items = data.get("v")
        if type(items) is not list:
            raise BadExport(f"an exported {t} has no items")
        values = [decode(v, depth + 1, arrays) for v in items]
        if t == "tuple":
            return tuple(values)
        if t == "ndarray" and arrays:
            import numpy as np
            kinds = {"bool": bool, "int": np.int64, "float": float}
            if data.get("dtype") not in kinds:
                raise BadExport("an exported array has an unknown dtype")
            return np.array(values, dtype=kinds[data["dtype"]])
        return values
    if t == "dict":
        pairs = data.get("v")
        if type(pairs) is not list or any(type(p) is not list or len(p) != 2 for p in pairs):
            raise BadExport("an exported dict is malformed")
        out = {}
        for k, v in pairs:
            key = decode(k, depth + 1, arrays)
            if type(key) not in (str, int, float, bool, tuple) and key is not None:
                raise BadExport("an exported dict has an unhashable key")
            out[key] = decode(v, depth + 1, arrays)
        return out
    if t == "unsupported":
        raise Unsupported(str(data.get("type", "an unknown type"))[:200])
    if t == "function":
        raise Unsupported("function")
    raise BadExport(f"unknown exported type {t[:40]!r}")


def read_export(path: Path, limit: int = 64 * 2 ** 20) -> dict | None:
    """The export file written in the sandbox, or None (missing, too large, not JSON)."""
    try:
        if path.stat().st_size > limit:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    return data if type(data) is dict else None
