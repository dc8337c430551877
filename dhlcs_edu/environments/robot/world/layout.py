"""Layouts: the fixed part of the simulated world, as data (paper, section V).

"The goal, obstacles and the lair will have a fixed position." A layout says
where they are, plus the sizes, speeds and distances the paper leaves open.
Layouts are TOML files read with the standard library's ``tomllib``; the
default one ships as ``layouts/default.toml`` beside this module.

A :class:`Layout` checks itself when built (see :mod:`.checks`), so a bad
layout never reaches the physics: the ``ValueError`` names the offending item,
for example ``obstacles[2] overlaps the goal``.
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dhlcs_edu.environments.robot.world.checks import check_layout
from dhlcs_edu.environments.robot.world.geometry import Point, Polygon, counter_clockwise
from dhlcs_edu.files import read_toml

LAYOUTS_DIR = Path(__file__).parent / "layouts"

_SCALARS = ("emergency_distance", "sight_range", "too_close_distance", "min_start_distance")
_TABLES: dict[str, tuple[str, ...]] = {
    "arena": ("width", "height"),
    "robot": ("x", "y", "radius", "speed"),
    "object": ("radius", "speed"),
    "goal": ("x", "y", "radius"),
    "lair": ("x", "y", "radius"),
}
_TOP_LEVEL = ("name", "obstacles", *_SCALARS, *_TABLES)
_OBSTACLE_KEYS = ("vertices",)


@dataclass(frozen=True)
class Zone:
    """A fixed circular zone (the goal or the lair): centre and radius."""

    x: float
    y: float
    radius: float

    @property
    def centre(self) -> Point:
        """The centre as an ``(x, y)`` tuple."""
        return (self.x, self.y)


@dataclass(frozen=True)
class Layout:
    """Everything fixed about one world. All lengths in world units, y up.

    The paper gives none of these numbers; the values in ``default.toml`` are
    ours and are explained there.
    """

    arena_width: float
    """Width of the rectangular arena; walls run along its edges."""
    arena_height: float
    """Height of the arena."""
    robot_start: Point
    """Where the robot's centre starts."""
    robot_radius: float
    """Radius of the (circular) robot."""
    robot_speed: float
    """Distance the robot moves per control tick when it moves freely."""
    object_radius: float
    """Radius of the moving object."""
    object_speed: float
    """Distance the moving object moves toward the goal per control tick."""
    goal: Zone
    """The goal the moving object heads for."""
    lair: Zone
    """The robot's lair (where it escapes to)."""
    obstacles: tuple[Polygon, ...]
    """Convex obstacle polygons, vertices stored counter-clockwise."""
    emergency_distance: float
    """The emergency is heard when distance(object, goal) <= this (paper: "the
    known fixed distance", value not given)."""
    sight_range: float
    """The robot sees the object only within this centre distance."""
    too_close_distance: float
    """``too_close`` is set when the robot's rim is at most this far from an
    obstacle or wall."""
    min_start_distance: float
    """A new object start is at least this far from the robot and the goal."""
    name: str = field(default="custom")
    """A label for menus and logs."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "obstacles", tuple(counter_clockwise(p) for p in self.obstacles))
        check_layout(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Layout:
        """Build a layout from a TOML-shaped mapping (see ``default.toml``)."""
        _check_keys(data, _TOP_LEVEL, "")
        tables = {name: _table(data, name) for name in _TABLES}
        number = {f"{t}.{k}": _number(tables[t], k, f"{t}.") for t in _TABLES for k in _TABLES[t]}
        scalars = {key: _number(data, key, "") for key in _SCALARS}
        return cls(
            arena_width=number["arena.width"],
            arena_height=number["arena.height"],
            robot_start=(number["robot.x"], number["robot.y"]),
            robot_radius=number["robot.radius"],
            robot_speed=number["robot.speed"],
            object_radius=number["object.radius"],
            object_speed=number["object.speed"],
            goal=Zone(number["goal.x"], number["goal.y"], number["goal.radius"]),
            lair=Zone(number["lair.x"], number["lair.y"], number["lair.radius"]),
            obstacles=_obstacles(data.get("obstacles", [])),
            name=_name(data.get("name", "custom")),
            **scalars,
        )

    def to_dict(self) -> dict[str, Any]:
        """The layout as a TOML-shaped dict; ``Layout.from_dict`` reads it back."""
        return {
            "name": self.name,
            **{key: getattr(self, key) for key in _SCALARS},
            "arena": {"width": self.arena_width, "height": self.arena_height},
            "robot": {
                "x": self.robot_start[0],
                "y": self.robot_start[1],
                "radius": self.robot_radius,
                "speed": self.robot_speed,
            },
            "object": {"radius": self.object_radius, "speed": self.object_speed},
            "goal": {"x": self.goal.x, "y": self.goal.y, "radius": self.goal.radius},
            "lair": {"x": self.lair.x, "y": self.lair.y, "radius": self.lair.radius},
            "obstacles": [{"vertices": [list(v) for v in poly]} for poly in self.obstacles],
        }


def default_layout_path() -> Path:
    """Path of the layout shipped with the package (``layouts/default.toml``)."""
    return LAYOUTS_DIR / "default.toml"


def load_layout(path: str | Path | None = None) -> Layout:
    """Read a layout TOML file; ``None`` gives the default layout (read once, then reused)."""
    if path is None:
        return _default_layout()
    return Layout.from_dict(read_toml(path))


@functools.cache
def _default_layout() -> Layout:
    """The shipped layout; layouts are immutable, so one copy serves every world."""
    return Layout.from_dict(read_toml(default_layout_path()))


def _check_keys(table: Mapping[str, Any], allowed: tuple[str, ...], prefix: str) -> None:
    """Reject keys not in ``allowed``, suggesting the nearest allowed key."""
    if not isinstance(table, Mapping):
        raise ValueError(f"{prefix.rstrip('.') or 'layout'} must be a table, got {table!r}")
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean '{prefix}{close[0]}'?" if close else ""
            raise ValueError(
                f"unknown key '{prefix}{key}' in layout{hint} (allowed: {', '.join(allowed)})"
            )


def _table(data: Mapping[str, Any], name: str) -> Mapping[str, Any]:
    """The sub-table ``name``, checked for unknown keys."""
    if name not in data:
        raise ValueError(f"layout is missing the table '[{name}]'")
    table = data[name]
    _check_keys(table, _TABLES[name], f"{name}.")
    return table


def _number(table: Mapping[str, Any], key: str, prefix: str) -> float:
    """``table[key]`` as a float; bools and non-numbers are rejected."""
    if key not in table:
        raise ValueError(f"layout is missing '{prefix}{key}'")
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{prefix}{key} must be a number, got {value!r} ({type(value).__name__})")
    return float(value)


def _name(value: Any) -> str:
    """The layout name, which must be a string."""
    if not isinstance(value, str):
        raise ValueError(f"name must be a string, got {value!r}")
    return value


def _obstacles(raw: Any) -> tuple[Polygon, ...]:
    """Parse ``[[obstacles]]`` tables into vertex tuples (shape only; geometry is checked later)."""
    if not isinstance(raw, list):
        raise ValueError(f"obstacles must be an array of tables, got {raw!r}")
    polygons = []
    for index, item in enumerate(raw):
        where = f"obstacles[{index}]"
        _check_keys(item, _OBSTACLE_KEYS, f"{where}.")
        vertices = item.get("vertices")
        if not isinstance(vertices, list) or len(vertices) < 3:
            raise ValueError(f"{where}.vertices must be a list of at least 3 [x, y] points")
        polygons.append(tuple(_vertex(v, f"{where}.vertices[{i}]") for i, v in enumerate(vertices)))
    return tuple(polygons)


def _vertex(value: Any, where: str) -> Point:
    """One ``[x, y]`` vertex as a float pair."""
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise ValueError(f"{where} must be an [x, y] pair, got {value!r}")
    return (_number({"x": value[0]}, "x", f"{where}."), _number({"y": value[1]}, "y", f"{where}."))
