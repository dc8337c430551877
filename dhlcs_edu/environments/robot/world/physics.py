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
nothing; queries skip them through :data:`BLOCKERS`. So where pymunk keeps the
object's body changes nothing the world computes, and the world moves it only
when someone reads its space (:attr:`~.world.World.space`).

The world calls pymunk about five times per tick, so the hot calls here
(:func:`step_space`, :func:`position`, :func:`set_position`,
:func:`set_velocity`, :func:`nearest_blocker`, :func:`line_blocked`) go
straight to Chipmunk's C functions through ``pymunk.cp`` (pymunk's cffi
library, exported at its top level) with the C handles pymunk keeps on its
objects. They make exactly the C calls pymunk's own methods make, with the same
arguments, minus the Python wrapping (a ``Vec2d`` per position read, a
``PointQueryInfo`` per query, the lock and callback bookkeeping of
``Space.step``, none of which the world uses), so the results are the same
floats (tested against pymunk's methods). They cut the world's cost per tick
by about half.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from typing import Any

import pymunk
from pymunk import cp, ffi

from dhlcs_edu.environments.robot.world.layout import Layout

CAT_ROBOT = 0b0001
CAT_WALL = 0b0010
CAT_OBSTACLE = 0b0100
CAT_SENSOR = 0b1000

BLOCKERS = pymunk.ShapeFilter(mask=CAT_WALL | CAT_OBSTACLE)
"""Query filter that sees only walls and obstacles (not the robot, not sensors)."""
_C_BLOCKERS_MEMORY = ffi.new("cpShapeFilter *", tuple(BLOCKERS))  # owns the struct
_C_BLOCKERS = _C_BLOCKERS_MEMORY[0]
""":data:`BLOCKERS` as a C struct, built once (cffi would convert the tuple per call)."""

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
    """The pymunk objects the world touches every tick, and what the fast calls
    below need: their Chipmunk handles and one query record each to fill."""

    space: pymunk.Space
    robot: pymunk.Body
    control: pymunk.Body
    object: pymunk.Body
    c_space: Any = field(init=False, repr=False)
    c_robot: Any = field(init=False, repr=False)
    c_control: Any = field(init=False, repr=False)
    c_object: Any = field(init=False, repr=False)
    point_info: Any = field(init=False, repr=False)
    point_buffer: Any = field(init=False, repr=False)
    segment_info: Any = field(init=False, repr=False)

    def __post_init__(self) -> None:
        # pymunk keeps each object's Chipmunk handle in ``_space`` / ``_body``
        # (pymunk 7.x, pinned in pyproject); read once here, nowhere else.
        self.c_space = self.space._space
        self.c_robot = self.robot._body
        self.c_control = self.control._body
        self.c_object = self.object._body
        self.point_info = ffi.new("cpPointQueryInfo *")
        self.point_buffer = ffi.buffer(self.point_info)  # its bytes, for struct to read
        self.segment_info = ffi.new("cpSegmentQueryInfo *")


def step_space(bodies: Bodies, dt: float, substeps: int) -> tuple[float, float]:
    """``substeps`` calls of ``space.step(dt)`` (the world adds and removes nothing
    while stepping, has no callbacks and checks its bodies' masses when it builds them);
    returns the robot's centre afterwards (``position(bodies.c_robot)``)."""
    space = bodies.c_space
    for _ in range(substeps):
        _cp_step(space, dt)
    v = _cp_get_position(bodies.c_robot)
    return (v.x, v.y)


def position(handle) -> tuple[float, float]:
    """``body.position`` as a plain tuple, for a C body handle (``bodies.c_robot`` ...)."""
    v = _cp_get_position(handle)
    return (v.x, v.y)


def set_position(handle, xy: tuple[float, float]) -> None:
    """``body.position = xy`` for a C body handle."""
    _cp_set_position(handle, xy)


def set_velocity(handle, velocity: tuple[float, float]) -> None:
    """``body.velocity = velocity`` for a C body handle."""
    _cp_set_velocity(handle, velocity)


def nearest_blocker(bodies: Bodies, point: tuple[float, float],
                    max_distance: float) -> tuple[float, float, float] | None:
    """``space.point_query_nearest(point, max_distance, BLOCKERS)`` as ``(x, y,
    distance)`` of the hit (its ``point`` and ``distance``), or None for no hit."""
    if not _cp_point_query(bodies.c_space, point, max_distance, _C_BLOCKERS,
                           bodies.point_info):
        return None
    return _point_and_distance(bodies.point_buffer, _POINT_AT)


def line_blocked(bodies: Bodies, start: tuple[float, float], end: tuple[float, float],
                 radius: float) -> bool:
    """``space.segment_query_first(start, end, radius, BLOCKERS) is not None``."""
    return bool(_cp_segment_query(bodies.c_space, start, end, radius, _C_BLOCKERS,
                                  bodies.segment_info))


_cp_step = cp.cpSpaceStep
_cp_get_position = cp.cpBodyGetPosition
_cp_set_position = cp.cpBodySetPosition
_cp_set_velocity = cp.cpBodySetVelocity
_cp_point_query = cp.cpSpacePointQueryNearest
_cp_segment_query = cp.cpSpaceSegmentQueryFirst

_POINT_AT = ffi.offsetof("cpPointQueryInfo", "point")
_point_and_distance = struct.Struct("3d").unpack_from
"""Reads a ``cpPointQueryInfo``'s ``point.x``, ``point.y`` and ``distance`` (three
doubles in a row from ``_POINT_AT``) as one tuple: the same bytes as the struct's
fields, without a cdata object per field."""
if (ffi.sizeof("cpFloat") != 8
        or ffi.offsetof("cpPointQueryInfo", "distance") != _POINT_AT + 16):
    raise ImportError("pymunk's cpPointQueryInfo no longer holds its point and distance "
                      "as three doubles in a row; physics.nearest_blocker must read them "
                      "field by field")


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
