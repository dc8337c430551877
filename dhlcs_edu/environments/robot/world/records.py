"""Plain records the world hands out: what the robot senses, and what a viewer draws.

Both are frozen dataclasses of plain Python values (floats, ints, bools,
strings, tuples), so they can be compared, logged, pickled and sent to a
notebook or a TUI without dragging the physics engine along.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any

from dhlcs_edu.environments.robot.world.geometry import Polygon

EVENT_NONE = ""
EVENT_CAUGHT = "caught"
"""The robot caught the moving object; a new episode has begun."""
EVENT_GOAL = "goal"
"""The moving object reached the goal; a new episode has begun."""


@dataclass(frozen=True)
class Percept:
    """What the robot senses at one moment, all relative to its centre.

    Octants are compass octants 0..7 (0 = east, counter-clockwise, see
    :func:`~dhlcs_edu.environments.robot.world.geometry.octant`). The direction fields are filled
    in even when the thing is out of sight; which of them a detector may use
    is the classifier system's business, not the world's.
    """

    object_octant: int
    """Direction of the moving object."""
    object_distance: float
    """Centre-to-centre distance to the moving object."""
    object_visible: bool
    """Object within ``sight_range`` and no obstacle on the line of sight."""
    goal_octant: int
    """Direction of the goal's centre."""
    goal_distance: float
    """Distance to the goal's centre."""
    nearest_obstacle_octant: int
    """Direction of the nearest point of any obstacle or wall."""
    obstacle_distance: float
    """Gap between the robot's rim and that nearest point (0 when touching)."""
    too_close: bool
    """``obstacle_distance <= too_close_distance``."""
    lair_octant: int
    """Direction of the lair's centre."""
    lair_distance: float
    """Distance to the lair's centre."""
    emergency: bool
    """The emergency sound: distance(object, goal) <= emergency_distance."""

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict."""
        return asdict(self)


PERCEPT_FIELDS = tuple(f.name for f in fields(Percept))
"""The names of :class:`Percept`'s fields, in order."""


def make_percept(values: dict[str, Any]) -> Percept:
    """``Percept(**values)`` for a dict holding exactly :data:`PERCEPT_FIELDS`, built
    without the frozen dataclass's field-by-field ``object.__setattr__`` (the world
    builds one record per robot per tick); the record is equal to, and behaves as,
    ``Percept(**values)`` (tested). The dict becomes the record's: do not reuse it."""
    record = _new(Percept)
    _set(record, "__dict__", values)
    return record


_new = object.__new__
_set = object.__setattr__


@dataclass(frozen=True)
class Snapshot:
    """Everything a renderer needs to draw one frame, and nothing else."""

    arena: tuple[float, float]
    """Arena ``(width, height)``; the world spans ``[0, width] x [0, height]``."""
    robot: tuple[float, float, float, float]
    """Robot ``(x, y, heading_radians, radius)``; heading is the last commanded octant."""
    object: tuple[float, float, float]
    """Moving object ``(x, y, radius)``."""
    goal: tuple[float, float, float]
    """Goal ``(x, y, radius)``."""
    lair: tuple[float, float, float]
    """Lair ``(x, y, radius)``."""
    obstacles: tuple[Polygon, ...]
    """Obstacle polygons, each a tuple of ``(x, y)`` vertices, counter-clockwise."""
    emergency: bool
    """The emergency is heard this tick."""
    emergency_distance: float
    """Hearing radius around the goal."""
    object_visible: bool
    """The robot can see the object this tick."""
    episode: int
    """Episodes finished so far (also the index of the current one, from 0)."""
    cycle: int
    """Control ticks since the world was built."""
    catches: int
    """Episodes that ended with the robot catching the object."""
    goals_reached: int
    """Episodes that ended with the object reaching the goal."""
    last_event: str = EVENT_NONE
    """What ended an episode on the last tick: ``""``, ``"caught"`` or ``"goal"``."""

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict (tuples stay tuples)."""
        return asdict(self)
