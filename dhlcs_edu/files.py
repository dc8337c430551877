"""The one place that reads TOML and JSON files; bad files raise ParameterError."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

from dhlcs_edu.errors import ParameterError


def read_text(path: str | Path) -> str:
    """A file's text; an unreadable file raises ParameterError naming it."""
    try:
        return Path(path).read_text()
    except OSError as err:
        raise ParameterError("FILE", str(path), f"cannot be read ({err.strerror})") from None


def read_toml(path: str | Path) -> dict:
    """A TOML file as a dict; unreadable or invalid files raise ParameterError."""
    text = read_text(path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ParameterError("FILE", str(path), f"is not valid TOML ({err})") from None


def read_json(path: str | Path):
    """A JSON file's content; unreadable or invalid files raise ParameterError."""
    text = read_text(path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise ParameterError("FILE", str(path), f"is not valid JSON ({err})") from None
