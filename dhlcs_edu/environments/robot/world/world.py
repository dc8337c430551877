"""The simulated system of the paper (section V): a robot, a moving object,
a goal, obstacles, a lair and an emergency.

"The simulated environment consists of simulated autonomous robot that
perceives the following objects: a moving object, which moves toward the goal
and its initial position will be random. The goal, obstacles and the lair will
have a fixed position. In addition there is an emergency which could only be
heard when the distance between a moving object and the goal becomes less than
or equal to the known fixed distance."

One call of :meth:`World.step` is one control tick (one classifier-system
cycle). An episode ends when the robot catches the object or the object reaches
the goal; the next one starts at once with a new random object start.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from dhlcs_edu.environments.robot.world.geometry import (
    HEADING_VECTORS,
    OCTANT_COUNT,
    Point,
    distance,
    octant,
)
from dhlcs_edu.environments.robot.world.layout import Layout, load_layout
from dhlcs_edu.environments.robot.world.physics import (
    BLOCKERS,
    build_space,
    line_blocked,
    nearest_blocker,
    set_position,
    set_velocity,
    step_space,
)
from dhlcs_edu.environments.robot.world.records import (
    EVENT_CAUGHT,
    EVENT_GOAL,
    EVENT_NONE,
    Percept,
    Snapshot,
    make_percept,
)

DEFAULT_SUBSTEPS = 2
"""Physics substeps per control tick. The paper gives no value; we use 2
because at the default speed (1 unit/tick, radius 2) the robot then moves a
quarter of its radius per substep, far from tunnelling, at half the cost of 4."""

MAX_START_TRIES = 10_000
"""Random object starts tried before giving up (a layout with no room left)."""

_AT_REST: Point = (0.0, 0.0)
_hypot = math.hypot


class SenseVectors(NamedTuple):
    """The numbers a percept is made of (:meth:`World.sense_vectors`): the vectors from
    the robot's centre to the object, the goal, the lair and the nearest obstacle or
    wall point ((0, 0) if none: octant 0), the rim ``gap`` to that point and the
    object's distance to the goal. A tuple, so many of them make one numpy table."""

    object_dx: float
    object_dy: float
    goal_dx: float
    goal_dy: float
    lair_dx: float
    lair_dy: float
    blocker_dx: float
    blocker_dy: float
    gap: float
    object_goal: float


class _Near(NamedTuple):
    """What :meth:`World._sense_surroundings` finds around the robot's centre ``robot``:
    the nearest obstacle or wall point ``hit`` (``(x, y, distance)``, or None) and the
    percept's fields that depend on the robot's centre alone."""

    robot: Point | None
    hit: tuple[float, float, float] | None
    goal_octant: int
    goal_distance: float
    lair_octant: int
    lair_distance: float
    obstacle_octant: int
    gap: float
    too_close: bool


_NOWHERE = _Near(None, None, 0, 0.0, 0, 0.0, 0, 0.0, False)
"""A :class:`_Near` that matches no robot centre (before the first percept)."""

_vectors = tuple.__new__
"""``_vectors(SenseVectors, values)`` is ``SenseVectors(*values)`` without the argument
machinery (one record per robot per tick; the same for :class:`_Near`)."""


def hears_emergency(object_goal_distance: float, emergency_distance: float) -> bool:
    """The paper's emergency rule: heard exactly when the distance is <= the threshold."""
    return object_goal_distance <= emergency_distance


def check_heading(heading: object) -> int | None:
    """``heading`` as an int octant, or ``None``; anything else is a ``ValueError``."""
    if heading is None:
        return None
    if heading.__class__ is int and 0 <= heading < OCTANT_COUNT:
        return heading  # the common case, checked without the isinstance calls
    valid = isinstance(heading, int | np.integer) and not isinstance(heading, bool)
    if not valid or not 0 <= heading < OCTANT_COUNT:
        raise ValueError(
            f"heading must be None or an int octant in 0..{OCTANT_COUNT - 1} "
            f"(0 = east, counter-clockwise), got {heading!r}"
        )
    return int(heading)


class World:
    """The robot's world, stepped one control tick at a time.

    ``seed`` is an int (or ``None`` for fresh entropy) fed to
    ``numpy.random.default_rng``, or a ready ``numpy.random.Generator``; it only
    drives the object's random starts, so the same seed gives a bit-identical
    run, in one process and across processes on the same machine and versions
    (tested); pymunk promises nothing across platforms. ``reset_robot``: if True the robot is put back at
    the layout's start at every new episode; by default (False) it stays where
    it is, as a real robot would. ``substeps``: physics steps per tick.
    """

    def __init__(
        self,
        layout: Layout | None = None,
        seed: int | np.random.Generator | None = 0,
        *,
        reset_robot: bool = False,
        substeps: int = DEFAULT_SUBSTEPS,
    ) -> None:
        if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
            raise ValueError(f"substeps must be an int >= 1, got {substeps!r}")
        self.layout = load_layout() if layout is None else layout
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self.reset_robot = bool(reset_robot)
        self.substeps = substeps
        self._dt = 1.0 / substeps  # speeds are per tick, so a tick lasts 1 time unit
        self._bodies = build_space(self.layout)
        self._query_range = math.hypot(self.layout.arena_width, self.layout.arena_height)
        speed = self.layout.robot_speed
        self._velocities = tuple((speed * ux, speed * uy) for ux, uy in HEADING_VECTORS)
        self._remember_layout(self.layout)
        self._command: Point = _AT_REST
        self._robot_xy: Point = self.layout.robot_start
        self._heading = 0
        self.cycle = 0
        self.catches = 0
        self.goals_reached = 0
        self.last_event = EVENT_NONE
        self._version = 0  # bumped on every change; keys the percept cache
        self._percept: tuple[int, Percept] | None = None
        self._near = _NOWHERE  # what _sense_surroundings found, and where
        self._start_episode()

    def _remember_layout(self, layout: Layout) -> None:
        """Keep the layout's numbers the hot path reads, so that a tick looks each
        up once (the layout is frozen, so they never go stale)."""
        self._goal_xy = layout.goal.centre
        self._lair_xy = layout.lair.centre
        self._goal_radius = layout.goal.radius
        self._catch_distance = layout.robot_radius + layout.object_radius
        self._robot_radius = layout.robot_radius
        self._object_speed = layout.object_speed
        self._sight_range = layout.sight_range
        self._too_close_distance = layout.too_close_distance
        self._emergency_distance = layout.emergency_distance

    # ----- reading the state -------------------------------------------------

    @property
    def episode(self) -> int:
        """Episodes finished so far, which is also the index of the current one."""
        return self.catches + self.goals_reached

    @property
    def robot_position(self) -> Point:
        """The robot's centre."""
        return self._robot_xy

    @property
    def object_position(self) -> Point:
        """The moving object's centre."""
        return self._object_xy

    @property
    def heading(self) -> int:
        """The octant the robot faces: the last heading it was given (0 at first)."""
        return self._heading

    @property
    def space(self):  # -> pymunk.Space, untyped here to keep pymunk out of the signature
        """The pymunk space, for inspection and ``debug_draw``; changing it voids determinism.

        The moving object's body is put where the object is as the space is read: a
        tick does not move it, since it is a sensor that collides with nothing and no
        query of the world sees it (:data:`~.physics.BLOCKERS`), so where pymunk keeps
        it changes no robot's path (tested)."""
        bodies = self._bodies
        set_position(bodies.c_object, self._object_xy)
        return bodies.space

    @property
    def emergency(self) -> bool:
        """Is the emergency heard now? (distance(object, goal) <= emergency_distance)."""
        return hears_emergency(self._object_goal, self._emergency_distance)

    # ----- acting ------------------------------------------------------------

    def step(self, heading: int | None, move: bool) -> None:
        """Advance one control tick: drive the robot, move the object, end episodes.

        ``heading`` is a compass octant 0..7 (0 = east, counter-clockwise, 45
        degrees each) or ``None``. The robot moves at ``robot_speed`` toward
        ``heading`` if ``move`` is true; with ``move`` false it turns to face
        ``heading`` but stands still; with ``heading`` None it stands still.
        """
        if heading.__class__ is not int or not 0 <= heading < OCTANT_COUNT:
            heading = check_heading(heading)  # None, or an error, or another int type
        if heading is None:
            velocity = _AT_REST
        else:
            self._heading = heading
            velocity = self._velocities[heading] if move else _AT_REST
        bodies = self._bodies
        if velocity is not self._command and velocity != self._command:
            # pymunk moves bodies before it solves joints, so without this the
            # robot would lag one substep behind each new command.
            set_velocity(bodies.c_control, velocity)
            set_velocity(bodies.c_robot, velocity)
            self._command = velocity
        robot = self._robot_xy = step_space(bodies, self._dt, self.substeps)
        # the object moves object_speed along its straight line to the goal
        remaining, speed = self._object_goal, self._object_speed
        step = remaining if remaining < speed else speed  # min(speed, remaining), minus its call
        if step > 0:
            gx, gy = self._goal_xy
            x, y = self._object_xy
            self._set_object((x + (gx - x) * step / remaining, y + (gy - y) * step / remaining))
        self.cycle += 1
        self._version += 1
        # which event, if any, ends the episode now (a catch wins a tie)
        ox, oy = self._object_xy
        if _hypot(ox - robot[0], oy - robot[1]) <= self._catch_distance:  # distance(robot, object)
            self.catches += 1
            self.last_event = EVENT_CAUGHT
            self._start_episode()
        elif self._object_goal <= self._goal_radius:
            self.goals_reached += 1
            self.last_event = EVENT_GOAL
            self._start_episode()
        else:
            self.last_event = EVENT_NONE

    def place_robot(self, x: float, y: float) -> None:
        """Put the robot, at rest, with its centre at ``(x, y)`` (for exercises and tests)."""
        layout = self.layout
        radius = layout.robot_radius
        inside = radius <= x <= layout.arena_width - radius
        inside = inside and radius <= y <= layout.arena_height - radius
        hit = self._bodies.space.point_query_nearest((x, y), radius, BLOCKERS)
        if not inside or (hit is not None and hit.distance < radius):
            raise ValueError(
                f"robot at ({x!r}, {y!r}) with radius {radius!r} would overlap an obstacle "
                "or wall, or lie outside the arena"
            )
        self._teleport_robot((float(x), float(y)))

    def place_object(self, x: float, y: float) -> None:
        """Put the moving object at ``(x, y)``; it carries on toward the goal from there."""
        if not (0 <= x <= self.layout.arena_width and 0 <= y <= self.layout.arena_height):
            raise ValueError(f"object position ({x!r}, {y!r}) is outside the arena")
        hit = self._bodies.space.point_query_nearest((float(x), float(y)), 0, BLOCKERS)
        if hit is not None and hit.distance < 0:
            raise ValueError(f"object position ({x!r}, {y!r}) is inside an obstacle")
        self._set_object((float(x), float(y)))

    # ----- sensing -----------------------------------------------------------

    def percept(self) -> Percept:
        """What the robot senses now (computed once per state, then cached; what
        depends on the robot's centre alone is kept while the robot stands still)."""
        cached = self._percept
        if cached is not None and cached[0] == self._version:
            return cached[1]
        robot = self._robot_xy
        near = self._near
        if near[0] != robot:
            near = self._sense_surroundings(robot)
        _, _, goal_octant, goal_distance, lair_octant, lair_distance, obstacle_octant, gap, \
            too_close = near
        obj = self._object_xy
        odx, ody = obj[0] - robot[0], obj[1] - robot[1]
        object_distance = _hypot(odx, ody)
        # seen: within sight range and no obstacle on the straight line to it
        visible = (False if object_distance > self._sight_range
                   else not line_blocked(self._bodies, robot, obj, 0))
        result = make_percept({
            "object_octant": octant(odx, ody),
            "object_distance": object_distance,
            "object_visible": visible,
            "goal_octant": goal_octant,
            "goal_distance": goal_distance,
            "nearest_obstacle_octant": obstacle_octant,
            "obstacle_distance": gap,
            "too_close": too_close,
            "lair_octant": lair_octant,
            "lair_distance": lair_distance,
            "emergency": hears_emergency(self._object_goal, self._emergency_distance),
        })
        self._percept = (self._version, result)
        return result

    def sense_vectors(self) -> SenseVectors:
        """The numbers a percept is made of (see :class:`SenseVectors`)."""
        rx, ry = robot = self._robot_xy
        ox, oy = self._object_xy
        gx, gy = self._goal_xy
        lx, ly = self._lair_xy
        near = self._near
        if near[0] != robot:
            near = self._sense_surroundings(robot)
        hx, hy = (rx, ry) if near.hit is None else near.hit[:2]
        return _vectors(SenseVectors, (ox - rx, oy - ry, gx - rx, gy - ry, lx - rx, ly - ry,
                                       hx - rx, hy - ry, near.gap, self._object_goal))

    def _sense_surroundings(self, robot: Point) -> _Near:
        """The part of the percept that depends only on the robot's centre ``robot``
        (goal, lair and nearest obstacle or wall), kept in ``self._near`` while the
        robot stays put: the same inputs give the same floats."""
        rx, ry = robot
        hit = nearest_blocker(self._bodies, robot, self._query_range)
        if hit is None:  # cannot happen inside the walls; kept for safety
            obstacle_octant, gap = octant(0.0, 0.0), math.inf
        else:
            hx, hy, hit_distance = hit
            obstacle_octant = octant(hx - rx, hy - ry)
            gap = hit_distance - self._robot_radius
            gap = gap if gap > 0.0 else 0.0  # max(0.0, gap), minus its call
        gx, gy = self._goal_xy
        lx, ly = self._lair_xy
        gdx, gdy, ldx, ldy = gx - rx, gy - ry, lx - rx, ly - ry
        near = self._near = _vectors(_Near, (
            robot, hit, octant(gdx, gdy), _hypot(gdx, gdy), octant(ldx, ldy),
            _hypot(ldx, ldy), obstacle_octant, gap, gap <= self._too_close_distance))
        return near

    def snapshot(self) -> Snapshot:
        """A plain-value picture of the world for renderers and logs."""
        layout = self.layout
        goal, lair = layout.goal, layout.lair
        return Snapshot(
            arena=(layout.arena_width, layout.arena_height),
            robot=(*self._robot_xy, self._heading * math.pi / 4, layout.robot_radius),
            object=(*self._object_xy, layout.object_radius),
            goal=(goal.x, goal.y, goal.radius),
            lair=(lair.x, lair.y, lair.radius),
            obstacles=layout.obstacles,
            emergency=self.emergency,
            emergency_distance=layout.emergency_distance,
            object_visible=self.percept().object_visible,
            episode=self.episode,
            cycle=self.cycle,
            catches=self.catches,
            goals_reached=self.goals_reached,
            last_event=self.last_event,
        )

    def is_sensed(self) -> bool:
        """Is the percept of the present state cached already?"""
        cached = self._percept
        return cached is not None and cached[0] == self._version

    # ----- episodes ----------------------------------------------------------

    def _start_episode(self) -> None:
        """New random object start; the robot goes home only if ``reset_robot``."""
        if self.reset_robot:
            self._teleport_robot(self.layout.robot_start)
        self._set_object(self._random_object_start())

    def _set_object(self, xy: Point) -> None:
        self._object_xy = xy
        gx, gy = self._goal_xy
        self._object_goal = _hypot(gx - xy[0], gy - xy[1])  # distance(object, goal)
        self._version += 1  # (pymunk's object body follows when the space is read)

    def _teleport_robot(self, xy: Point) -> None:
        bodies = self._bodies
        for body in (bodies.robot, bodies.control):
            body.position = xy
            body.velocity = (0.0, 0.0)
        self._command = (0.0, 0.0)
        self._robot_xy = xy
        self._version += 1

    def _random_object_start(self) -> Point:
        """A random start with a clear straight path to the goal, away from robot and goal."""
        layout = self.layout
        margin = layout.object_radius
        width = layout.arena_width - 2 * margin
        height = layout.arena_height - 2 * margin
        for _ in range(MAX_START_TRIES):
            u, v = self.rng.random(2)
            candidate = (margin + width * float(u), margin + height * float(v))
            if self._good_start(candidate):
                return candidate
        raise RuntimeError(
            f"no valid object start found in {MAX_START_TRIES} tries; lower "
            "min_start_distance or emergency_distance, or move the obstacles"
        )

    def _good_start(self, candidate: Point) -> bool:
        """Far enough from robot and goal, off the obstacles, straight path clear."""
        layout = self.layout
        to_goal = distance(candidate, layout.goal.centre)
        to_robot = distance(candidate, self._robot_xy)
        if to_goal < layout.min_start_distance or not to_goal > layout.emergency_distance:
            return False
        if to_robot < max(layout.min_start_distance, layout.robot_radius + layout.object_radius):
            return False
        bodies = self._bodies
        if nearest_blocker(bodies, candidate, layout.object_radius) is not None:
            return False
        return not line_blocked(bodies, candidate, layout.goal.centre, layout.object_radius)


def percepts(worlds: Sequence[World]) -> list[Percept]:
    """What every robot senses now: ``[w.percept() for w in worlds]``, each cached in
    its world. (The octants of all robots in one numpy call, as
    :func:`~.geometry.octants` gives them, did not pay below about 90 robots, and
    do not now: per robot the pymunk queries, the distances (``math.hypot``; numpy's
    ``hypot`` may differ in the last bit) and the record stay, and while a robot
    stands still three of its four octants are remembered.)"""
    return [w.percept() for w in worlds]


def move_of(code: int | None) -> tuple[int | None, bool]:
    """A 4-bit move code (heading octant << 1 | move bit) as :meth:`World.step`'s
    ``(heading, move)``; None or a negative code (a batch writes -1 for "no winner")
    is ``(None, False)``: stand still. The one decoder of the code."""
    if code is None or code < 0:
        return None, False
    return code >> 1, bool(code & 1)


def step_worlds(worlds: Sequence[World], moves: Sequence[int | None]) -> list[bool]:
    """Step every world one tick with its 4-bit move code (:func:`move_of`), exactly as
    ``world.step(*move_of(code))`` one by one gives, and say which robots caught the
    object on this tick (``world.catches`` went up)."""
    if len(moves) != len(worlds):
        raise ValueError(f"moves must have one code per world ({len(worlds)}), "
                         f"got {len(moves)}")
    caught = []
    for world, code in zip(worlds, moves, strict=True):
        heading, move = move_of(code)
        world.step(heading, move)  # (a plain call: Python's star call costs more)
        caught.append(world.last_event == EVENT_CAUGHT)
    return caught
