"""Worlds placed in a chosen situation, for exercises, notebooks and tests.

:func:`situation` builds a world with the robot and the moving object where you
say (the object then carries on toward the goal as usual); :data:`SITUATIONS`
names a few that show each of the trainer's four behaviours. Positions are in
the layout's world units (the default arena is 100 x 60, y up).

The TUI's prepared situations, derived from any layout, are
:mod:`dhlcs_edu.environments.robot.world.situations`; this module places the robot and the
object at positions you choose, and names the five positions notebook 08 uses (one of them,
an obstacle beside the robot during an emergency, is exercise 08.2's).
"""

from __future__ import annotations

from dhlcs_edu.environments.robot.world import Layout, World

SITUATIONS: dict[str, dict[str, tuple[float, float]]] = {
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

    ``robot`` may also be the name of one of :data:`SITUATIONS`. A position that
    overlaps an obstacle or lies outside the arena raises ``ValueError`` naming it.
    """
    if isinstance(robot, str):
        if robot not in SITUATIONS:
            raise ValueError(f"situation = {robot!r}: known: {', '.join(SITUATIONS)}")
        named = SITUATIONS[robot]
        robot, object = named["robot"], object or named["object"]
    world = World(layout, seed=seed)
    world.place_robot(*robot)
    if object is not None:
        world.place_object(*object)
    return world
