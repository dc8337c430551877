"""The world's fast paths give the same floats as the plain ones: pymunk's C calls
against pymunk's methods, the written-out and vectorised octants against the
definition, and the batch functions (percepts, step_worlds) against the single calls."""

import math
from dataclasses import fields

import numpy as np
import pymunk
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.environments.robot.world import Percept, World, percepts, step_worlds
from dhlcs_edu.environments.robot.world.geometry import (
    distance,
    octant,
    octant_from_degrees,
    octants,
)
from dhlcs_edu.environments.robot.world.layout import load_layout
from dhlcs_edu.environments.robot.world.physics import (
    BLOCKERS,
    build_space,
    line_blocked,
    nearest_blocker,
    position,
    step_space,
)
from dhlcs_edu.environments.robot.world.records import PERCEPT_FIELDS, make_percept

LAYOUT = load_layout()
finite = st.floats(-1e6, 1e6, allow_nan=False, allow_subnormal=False)


def defined_octant(dx, dy):
    """The octant as geometry's docstring defines it."""
    if dx == 0 and dy == 0:
        return 0
    return octant_from_degrees(math.degrees(math.atan2(dy, dx)))


def boundary_vectors():
    """Directions on, and one float either side of, every sector boundary."""
    angles = np.deg2rad(22.5 + 45.0 * np.arange(-9, 10))
    x, y = np.cos(angles), np.sin(angles)
    xs = np.concatenate([x, np.nextafter(x, 2), np.nextafter(x, -2), x, x, -x])
    ys = np.concatenate([y, y, y, np.nextafter(y, 2), np.nextafter(y, -2), -y])
    return xs, ys


# ----- octants ---------------------------------------------------------------


@given(finite, finite)
def test_octant_is_its_definition(dx, dy):
    assert octant(dx, dy) == defined_octant(dx, dy)


def test_octant_is_its_definition_on_the_boundaries():
    for dx, dy in zip(*boundary_vectors(), strict=True):
        assert octant(float(dx), float(dy)) == defined_octant(float(dx), float(dy))


@given(st.lists(st.tuples(finite, finite), min_size=1, max_size=40))
def test_vectorised_octants_are_the_scalar_ones(pairs):
    dx = np.array([p[0] for p in pairs])
    dy = np.array([p[1] for p in pairs])
    assert octants(dx, dy).tolist() == [octant(x, y) for x, y in pairs]


def test_vectorised_octants_on_boundaries_zeros_and_a_grid():
    xs, ys = boundary_vectors()
    xs = np.concatenate([xs, [0.0, -0.0, 0.0, 1e-300, -5.0]])
    ys = np.concatenate([ys, [0.0, 0.0, -0.0, 0.0, 0.0]])
    expected = [octant(float(x), float(y)) for x, y in zip(xs, ys, strict=True)]
    assert octants(xs, ys).tolist() == expected
    grid = octants(xs.reshape(-1, 1), ys.reshape(1, -1))  # broadcast to 2-D
    assert grid.shape == (len(xs), len(ys))
    assert grid[3, 7] == octant(float(xs[3]), float(ys[7]))


def test_octants_fall_back_to_math_where_numpy_could_differ(monkeypatch):
    """An arctan2 off by a few units in the last place (as a vectorised libm may be)
    must not move any angle across a boundary."""
    real = np.arctan2
    monkeypatch.setattr(np, "arctan2", lambda y, x: real(y, x) * (1 + 8 * 2.0 ** -52))
    xs, ys = boundary_vectors()
    expected = [octant(float(x), float(y)) for x, y in zip(xs, ys, strict=True)]
    assert octants(xs, ys).tolist() == expected


# ----- pymunk's C calls against pymunk's methods ------------------------------


@given(st.floats(-5, 125), st.floats(-5, 85), st.floats(0, 130))
def test_nearest_blocker_is_pymunks_point_query(x, y, reach):
    bodies = build_space(LAYOUT)
    hit = bodies.space.point_query_nearest((x, y), reach, BLOCKERS)
    fast = nearest_blocker(bodies, (x, y), reach)
    assert fast == (None if hit is None else (hit.point.x, hit.point.y, hit.distance))


@given(st.tuples(st.floats(0, 120), st.floats(0, 80)),
       st.tuples(st.floats(0, 120), st.floats(0, 80)), st.sampled_from([0.0, 1.0]))
def test_line_blocked_is_pymunks_segment_query(a, b, radius):
    bodies = build_space(LAYOUT)
    assert line_blocked(bodies, a, b, radius) == (
        bodies.space.segment_query_first(a, b, radius, BLOCKERS) is not None)


def test_stepping_through_c_is_pymunks_step():
    fast, slow = build_space(LAYOUT), build_space(LAYOUT)
    rng = np.random.default_rng(3)
    for tick in range(400):
        if tick % 25 == 0:
            velocity = tuple(rng.uniform(-1, 1, 2))
            for bodies in (fast, slow):
                bodies.robot.velocity = bodies.control.velocity = velocity
        step_space(fast, 0.5, 2)
        slow.space.step(0.5)
        slow.space.step(0.5)
        assert position(fast.c_robot) == tuple(slow.robot.position)
    assert isinstance(slow.robot.position, pymunk.Vec2d)


# ----- records ------------------------------------------------------------------


percept_values = st.fixed_dictionaries({
    "object_octant": st.integers(0, 7), "object_distance": st.floats(0, 200),
    "object_visible": st.booleans(), "goal_octant": st.integers(0, 7),
    "goal_distance": st.floats(0, 200), "nearest_obstacle_octant": st.integers(0, 7),
    "obstacle_distance": st.floats(0, 200), "too_close": st.booleans(),
    "lair_octant": st.integers(0, 7), "lair_distance": st.floats(0, 200),
    "emergency": st.booleans()})


@given(percept_values)
def test_make_percept_is_the_dataclass(values):
    record = make_percept(dict(values))
    plain = Percept(**values)
    assert record == plain and repr(record) == repr(plain) and hash(record) == hash(plain)
    assert record.to_dict() == plain.to_dict()
    with pytest.raises(AttributeError):
        record.emergency = not record.emergency  # still frozen


def test_the_world_fills_every_percept_field():
    assert PERCEPT_FIELDS == tuple(f.name for f in fields(Percept))
    assert tuple(vars(World(seed=0).percept())) == PERCEPT_FIELDS


# ----- many worlds --------------------------------------------------------------


def drive(worlds, codes):
    """One tick of ``codes`` (4-bit move codes or None), one world at a time."""
    for world, code in zip(worlds, codes, strict=True):
        world.step(None, False) if code is None else world.step(code >> 1, bool(code & 1))


moves = st.one_of(st.none(), st.integers(0, 15))
batch_moves = st.one_of(st.none(), st.integers(-1, 15))  # a batch writes -1: no winner


@given(seeds=st.lists(st.integers(0, 2**32 - 1), min_size=1, max_size=6),
       ticks=st.lists(st.lists(moves, min_size=6, max_size=6), min_size=1, max_size=60),
       reset=st.booleans())
def test_percepts_of_many_worlds_are_each_worlds_percept(seeds, ticks, reset):
    batch = [World(LAYOUT, seed=s, reset_robot=reset) for s in seeds]
    alone = [World(LAYOUT, seed=s, reset_robot=reset) for s in seeds]
    for k, codes in enumerate(ticks):
        codes = codes[:len(seeds)]
        expected = [w.percept() for w in alone]
        if k % 3 == 2:
            batch[0].percept()  # some worlds have theirs cached already
        got = percepts(batch)
        assert repr(got) == repr(expected)  # same values, same types (int, not np.int64)
        assert got == expected
        assert [w.percept() for w in batch] == got  # and cached
        drive(batch, codes)
        drive(alone, codes)


@given(seeds=st.lists(st.integers(0, 1000), min_size=1, max_size=5),
       ticks=st.lists(st.lists(batch_moves, min_size=5, max_size=5), min_size=1,
                      max_size=120))
def test_step_worlds_is_stepping_each_world(seeds, ticks):
    batch = [World(LAYOUT, seed=s) for s in seeds]
    alone = [World(LAYOUT, seed=s) for s in seeds]
    for codes in ticks:
        codes = codes[:len(seeds)]
        before = [w.catches for w in alone]
        caught = step_worlds(batch, codes)
        drive(alone, [None if c is not None and c < 0 else c for c in codes])
        assert caught == [w.catches != b for w, b in zip(alone, before, strict=True)]
        assert [repr(w.snapshot()) for w in batch] == [repr(w.snapshot()) for w in alone]


def defined_percept(world):
    """The percept as its fields' docstrings define it, from pymunk's own queries."""
    layout, space = world.layout, world.space
    (rx, ry), (ox, oy) = robot, moving = world.robot_position, world.object_position
    (gx, gy), (lx, ly) = layout.goal.centre, layout.lair.centre
    hit = space.point_query_nearest(robot, math.hypot(layout.arena_width,
                                                      layout.arena_height), BLOCKERS)
    gap = max(0.0, hit.distance - layout.robot_radius)
    seen = distance(robot, moving)
    return Percept(
        object_octant=defined_octant(ox - rx, oy - ry), object_distance=seen,
        object_visible=seen <= layout.sight_range
        and space.segment_query_first(robot, moving, 0, BLOCKERS) is None,
        goal_octant=defined_octant(gx - rx, gy - ry), goal_distance=distance(robot, (gx, gy)),
        nearest_obstacle_octant=defined_octant(hit.point.x - rx, hit.point.y - ry),
        obstacle_distance=gap, too_close=gap <= layout.too_close_distance,
        lair_octant=defined_octant(lx - rx, ly - ry), lair_distance=distance(robot, (lx, ly)),
        emergency=distance(moving, (gx, gy)) <= layout.emergency_distance)


@given(seed=st.integers(0, 1000), codes=st.lists(moves, min_size=1, max_size=150),
       hold=st.integers(1, 20))
def test_the_percept_is_its_definition(seed, codes, hold):
    """Along a path that drives, stands still and turns on the spot (the remembered
    surroundings of a robot that has not moved), into walls and obstacles."""
    world = World(LAYOUT, seed=seed)
    for code in codes:
        for _ in range(hold):
            expected = defined_percept(world)
            got = world.percept()
            assert repr(got) == repr(expected) and got == expected
            drive([world], [code])


def robot_body(world):
    """The robot's pymunk body: the one dynamic body of the world's space."""
    return next(b for b in world.space.bodies if b.body_type == pymunk.Body.DYNAMIC)


@given(seed=st.integers(0, 1000), codes=st.lists(moves, min_size=1, max_size=60),
       hold=st.integers(1, 30), reset=st.booleans())
def test_where_pymunk_keeps_the_object_moves_no_robot(seed, codes, hold, reset):
    """The world moves pymunk's object body only when its space is read (the body is a
    sensor no query sees): a world whose space is read every tick drives its robot
    exactly as one whose space is never read, into walls and obstacles."""
    looked = World(LAYOUT, seed=seed, reset_robot=reset)
    unseen = World(LAYOUT, seed=seed, reset_robot=reset)
    for code in codes:
        for _ in range(hold):
            bodies = looked.space.bodies
            assert looked.object_position in {tuple(b.position) for b in bodies
                                              if b.body_type == pymunk.Body.KINEMATIC}
            drive([looked, unseen], [code, code])
            assert looked.robot_position == unseen.robot_position
            assert looked.percept() == unseen.percept()
    one, other = robot_body(looked), robot_body(unseen)
    assert (one.position, one.velocity, one.angle, one.angular_velocity) == (
        other.position, other.velocity, other.angle, other.angular_velocity)


def test_step_worlds_wants_one_move_per_world():
    with pytest.raises(ValueError, match="one code per world"):
        step_worlds([World(LAYOUT)], [0, 1])


def test_a_long_lockstep_run_catches_and_matches():
    """Long enough for episodes to end both ways, in a paper-sized batch of robots."""
    seeds = range(96)
    batch = [World(LAYOUT, seed=s) for s in seeds]
    alone = [World(LAYOUT, seed=s) for s in seeds]
    rng = np.random.default_rng(7)
    for _ in range(150):
        codes = [int(c) for c in rng.integers(0, 16, len(batch))]
        assert percepts(batch) == [w.percept() for w in alone]
        step_worlds(batch, codes)
        drive(alone, codes)
    assert sum(w.episode for w in batch) > 0
    assert [w.snapshot() for w in batch] == [w.snapshot() for w in alone]
