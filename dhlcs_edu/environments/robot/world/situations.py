"""Prepared situations: a fresh world set up so that one behaviour is needed now.

An instructor cannot wait minutes for an emergency or a catch. Each situation
places the robot and the moving object (with :meth:`World.place_robot` and
:meth:`World.place_object`) so that its behaviour applies at once:

* ``obstacle``: an obstacle right ahead of the robot (avoiding);
* ``emergency``: the object inside the hearing circle of the goal (escaping);
* ``in-sight``: the object in sight of the robot, far from the goal (chasing);
* ``near-goal``: the object just outside the hearing circle and out of sight,
  so the robot heads for the goal (approaching) and hears the emergency a few
  ticks later.

Positions are derived from the layout (its first obstacle, its goal, its
sight range), and every situation checks the percept it promises, so a layout
where one cannot be set up gives a ``ValueError`` naming it.

For exercises and notebooks, :func:`situation` places the robot and the object
where you say instead, and :data:`PLACEMENTS` names five such positions in the
default layout, one per behaviour (plus an obstacle beside the robot during an
emergency, exercise 08.2's). Positions are in world units (100 x 60, y up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dhlcs_edu.environments.robot.world.layout import Layout, load_layout
from dhlcs_edu.environments.robot.world.world import World


@dataclass(frozen=True)
class Situation:
    """A named situation: a title for menus and the behaviour it calls for."""

    name: str
    title: str
    behaviour: str


SITUATIONS: dict[str, Situation] = {s.name: s for s in (
    Situation("obstacle", "an obstacle right ahead", "avoiding"),
    Situation("emergency", "the emergency: the object near the goal, heard", "escaping"),
    Situation("in-sight", "the object in sight", "chasing"),
    Situation("near-goal", "the object near the goal, not yet heard, out of sight",
              "approaching"),
)}
"""The prepared situations by name, in menu order."""


def _obstacle_ahead(world: World, layout: Layout) -> None:
    """Robot just west of the first obstacle, facing east (its heading at the start)."""
    vertices = layout.obstacles[0]
    left = min(x for x, _ in vertices)
    ys = [y for x, y in vertices if x == left] or [y for _, y in vertices]
    y = sum(ys) / len(ys)
    world.place_robot(left - layout.robot_radius - layout.too_close_distance / 2, y)


def _object_west_of_goal(world: World, layout: Layout, gap: float) -> None:
    gx, gy = layout.goal.centre
    world.place_object(gx - gap, gy)


def _emergency(world: World, layout: Layout) -> None:
    world.place_robot(*layout.robot_start)
    _object_west_of_goal(world, layout, 0.6 * layout.emergency_distance)


def _in_sight(world: World, layout: Layout) -> None:
    rx, ry = layout.robot_start
    world.place_robot(rx, ry)
    world.place_object(rx + 0.5 * layout.sight_range, ry)


def _near_goal(world: World, layout: Layout) -> None:
    world.place_robot(*layout.robot_start)
    _object_west_of_goal(world, layout, layout.emergency_distance + 3 * layout.object_speed)


_PLACE = {"obstacle": _obstacle_ahead, "emergency": _emergency, "in-sight": _in_sight,
          "near-goal": _near_goal}
_PROMISE = {
    "obstacle": lambda p: p.too_close and p.nearest_obstacle_octant == 0 and not p.emergency,
    "emergency": lambda p: p.emergency and not p.too_close,
    "in-sight": lambda p: p.object_visible and not p.emergency and not p.too_close,
    "near-goal": lambda p: not p.object_visible and not p.emergency and not p.too_close,
}


def prepared_world(name: str, layout: Layout | None = None,
                   seed: int | np.random.Generator | None = 0) -> World:
    """A new :class:`World` in situation ``name`` (a key of :data:`SITUATIONS`).

    ``seed`` drives the object's later random starts as in :class:`World`.
    Raises ``ValueError`` for an unknown name, or when the layout does not allow
    the situation (a placement overlaps, or the percept is not the promised one).
    """
    if name not in SITUATIONS:
        raise ValueError(f"situation {name!r} is unknown; allowed: {', '.join(SITUATIONS)}")
    layout = load_layout() if layout is None else layout
    world = World(layout, seed=seed)
    try:
        _PLACE[name](world, layout)
    except ValueError as err:
        raise ValueError(f"situation {name!r} does not fit layout {layout.name!r}: {err}"
                         ) from None
    if not _PROMISE[name](world.percept()):
        raise ValueError(f"situation {name!r} does not fit layout {layout.name!r}: "
                         f"the percept is {world.percept()}")
    return world


PLACEMENTS: dict[str, dict[str, tuple[float, float]]] = {
    "approaching": {"robot": (15.0, 30.0), "object": (80.0, 55.0)},
    "chasing": {"robot": (50.0, 30.0), "object": (60.0, 28.0)},
    "avoiding": {"robot": (26.5, 18.0), "object": (10.0, 50.0)},
    "escaping": {"robot": (50.0, 30.0), "object": (82.0, 30.0)},
    "escaping near an obstacle": {"robot": (40.5, 20.0), "object": (80.0, 25.0)},
}
"""Named situations in the default layout: robot and object positions (the
trainer's behaviour in control is in the name; tests check it)."""


def situation(robot: tuple[float, float] | str = "approaching",
              object: tuple[float, float] | None = None, layout: Layout | None = None,
              seed: int = 0) -> World:
    """A world with the robot at ``robot`` and the moving object at ``object``.

    ``robot`` may also be the name of one of :data:`PLACEMENTS`. A position that
    overlaps an obstacle or lies outside the arena raises ``ValueError`` naming it.
    """
    if isinstance(robot, str):
        if robot not in PLACEMENTS:
            raise ValueError(f"situation = {robot!r}: known: {', '.join(PLACEMENTS)}")
        named = PLACEMENTS[robot]
        robot, object = named["robot"], object or named["object"]
    world = World(layout, seed=seed)
    world.place_robot(*robot)
    if object is not None:
        world.place_object(*object)
    return world
