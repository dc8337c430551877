"""The pymunk (7.x) space behind the world: walls, obstacles, robot, zones.

Top-down, so no gravity. The robot is a dynamic circle pulled along by a
kinematic "control body" through a ``PivotJoint`` and a ``GearJoint`` with
``max_bias = 0`` (pymunk's tank example): the joints act like friction that
drags the robot toward the control body's velocity, while contacts with walls
and obstacles stay hard, so the robot stops at a wall instead of passing
through it (a kinematic robot would tunnel through static shapes).

pymunk finds a contact only once shapes overlap, so at the substep of an
impact the robot may sink into a wall by up to one substep's travel
(``robot_speed / substeps``, 0.5 units by default, a quarter of its radius);
the contact pushes it back out over the next substeps. Its centre never gets
near the wall's inner face, let alone past it.

The moving object, the goal and the lair are sensor shapes that collide with
nothing; queries skip them through :data:`BLOCKERS`.
"""

from __future__ import annotations

from dataclasses import dataclass

import pymunk

from dhlcs_edu.environments.robot.world.layout import Layout

CAT_ROBOT = 0b0001
CAT_WALL = 0b0010
CAT_OBSTACLE = 0b0100
CAT_SENSOR = 0b1000

BLOCKERS = pymunk.ShapeFilter(mask=CAT_WALL | CAT_OBSTACLE)
"""Query filter that sees only walls and obstacles (not the robot, not sensors)."""

WALL_RADIUS = 1.0
"""Half-thickness of the wall segments, which lie just outside the arena so
their inner faces are the arena's edges. The paper gives no value; we use 1.0
(walls 2 units thick, 4 times the robot's 0.5-unit substep)."""

ROBOT_MASS = 1.0
"""The robot's mass. The paper gives no value; only the ratios to the joint
forces below matter."""

LINEAR_FRICTION_FORCE = 10.0
"""``max_force`` of the pivot joint. The paper gives no value; we use 10: at
mass 1 and 2 substeps per tick, that is enough impulse to reverse from full
speed one way to full speed the other way within one substep, yet small enough
not to shove the robot into a wall it is pressed against (1000 did, by ~0.1)."""

ANGULAR_FRICTION_FORCE = 1000.0
"""``max_force`` of the gear joint, which stops contacts from spinning the robot.
The paper gives no value; any large value works, since the robot's contacts
are frictionless and never push it to spin."""


@dataclass
class Bodies:
    """The pymunk objects the world touches every tick."""

    space: pymunk.Space
    robot: pymunk.Body
    control: pymunk.Body
    object: pymunk.Body


def build_space(layout: Layout) -> Bodies:
    """A fresh space for ``layout``; the object is parked at the goal until an episode starts."""
    space = pymunk.Space()
    _add_walls(space, layout.arena_width, layout.arena_height)
    for polygon in layout.obstacles:
        _add_static(space, pymunk.Poly(space.static_body, polygon), CAT_OBSTACLE)
    for zone in (layout.goal, layout.lair):
        _add_sensor(space, pymunk.Circle(space.static_body, zone.radius, zone.centre))
    robot, control = _add_robot(space, layout)
    moving_object = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    moving_object.position = layout.goal.centre
    space.add(moving_object)
    _add_sensor(space, pymunk.Circle(moving_object, layout.object_radius))
    return Bodies(space=space, robot=robot, control=control, object=moving_object)


def _add_static(space: pymunk.Space, shape: pymunk.Shape, category: int) -> None:
    """Add a wall or obstacle shape that only the robot bumps into."""
    shape.friction = 0.0  # the robot slides along walls instead of sticking
    shape.elasticity = 0.0
    shape.filter = pymunk.ShapeFilter(categories=category, mask=CAT_ROBOT)
    space.add(shape)


def _add_sensor(space: pymunk.Space, shape: pymunk.Shape) -> None:
    """Add a zone or marker shape that collides with nothing."""
    shape.sensor = True
    shape.filter = pymunk.ShapeFilter(categories=CAT_SENSOR, mask=0)
    space.add(shape)


def _add_walls(space: pymunk.Space, width: float, height: float) -> None:
    """Four thick segments whose inner faces are the arena's edges."""
    r = WALL_RADIUS
    corners = [(-r, -r), (width + r, -r), (width + r, height + r), (-r, height + r)]
    for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
        _add_static(space, pymunk.Segment(space.static_body, a, b, r), CAT_WALL)


def _add_robot(space: pymunk.Space, layout: Layout) -> tuple[pymunk.Body, pymunk.Body]:
    """The dynamic robot and the kinematic control body that drives it."""
    moment = pymunk.moment_for_circle(ROBOT_MASS, 0, layout.robot_radius)
    robot = pymunk.Body(ROBOT_MASS, moment)
    robot.position = layout.robot_start
    shape = pymunk.Circle(robot, layout.robot_radius)
    shape.friction = 0.0
    shape.elasticity = 0.0
    shape.filter = pymunk.ShapeFilter(categories=CAT_ROBOT, mask=CAT_WALL | CAT_OBSTACLE)
    control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    control.position = layout.robot_start
    pivot = pymunk.PivotJoint(control, robot, (0, 0), (0, 0))
    pivot.max_bias = 0  # no position correction: velocity matching only
    pivot.max_force = LINEAR_FRICTION_FORCE
    gear = pymunk.GearJoint(control, robot, 0.0, 1.0)
    gear.max_bias = 0
    gear.max_force = ANGULAR_FRICTION_FORCE
    space.add(robot, shape, control, pivot, gear)
    return robot, control
