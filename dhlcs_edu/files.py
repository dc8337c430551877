"""The one place that reads TOML and JSON files; bad files raise ParameterError."""

from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path

from dhlcs_edu.errors import ParameterError


def read_text(path: str | Path) -> str:
    """A file's text; an unreadable file raises ParameterError naming it."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise ParameterError("FILE", str(path), f"cannot be read ({err.strerror})") from None
    except UnicodeDecodeError as err:
        raise ParameterError("FILE", str(path), f"is not a text file (byte {err.start + 1} is "
                             "not UTF-8); experiments and layouts are TOML text files"
                             ) from None


def read_toml(path: str | Path) -> dict:
    """A TOML file as a dict; unreadable or invalid files raise ParameterError."""
    text = read_text(path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ParameterError("FILE", str(path), f"is not valid TOML: {_where(err, text)}"
                             ) from None


def _where(err: tomllib.TOMLDecodeError, text: str) -> str:
    """``line L, column C: reason`` from tomllib's message (which puts the place at the
    end, ``Invalid value (at line 1, column 9)``), or ``reason`` alone."""
    message = str(err)
    m = re.search(r"\s*\(at line (\d+), column (\d+)\)$", message)
    if m:
        return f"line {m.group(1)}, column {m.group(2)}: {message[:m.start()].lower()}"
    m = re.search(r"\s*\(at end of document\)$", message)
    if m:
        lines = len(text.splitlines()) or 1
        return f"line {lines} (the end of the file): {message[:m.start()].lower()}"
    return message


def read_json(path: str | Path):
    """A JSON file's content; unreadable or invalid files raise ParameterError."""
    text = read_text(path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise ParameterError("FILE", str(path), f"is not valid JSON ({err})") from None
