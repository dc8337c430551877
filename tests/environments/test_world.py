"""The simulated world: actions, sensing, emergency, episodes, physics, determinism."""

import math
import subprocess
import sys

import numpy as np
import pytest

from dhlcs_edu.environments.robot.world import (
    EVENT_CAUGHT,
    EVENT_GOAL,
    Layout,
    Percept,
    Snapshot,
    World,
)
from dhlcs_edu.environments.robot.world.geometry import (
    point_in_convex_polygon,
    point_polygon_distance,
)

from .world_layouts import small_layout_data


def small_layout(**changes):
    """The shared small arena with a block in the middle."""
    changes.setdefault("obstacles", [{"vertices": [[15, 5], [20, 5], [20, 15], [15, 15]]}])
    return Layout.from_dict(small_layout_data(**changes))


def random_run(world, ticks, seed, keep=0.9):
    """Drive with random headings, each kept for a while; yield after every tick."""
    rng = np.random.default_rng(seed)
    heading = 0
    for _ in range(ticks):
        if rng.random() > keep:
            heading = int(rng.integers(8))
        world.step(heading, True)
        yield


# ----- actions -------------------------------------------------------------


@pytest.mark.parametrize("bad", [8, -1, 2.0, "north", True])
def test_bad_heading_is_rejected_with_parameter_value_and_range(bad):
    world = World(small_layout())
    with pytest.raises(ValueError) as caught:
        world.step(bad, True)
    message = str(caught.value)
    assert "heading" in message and repr(bad) in message and "0..7" in message


@pytest.mark.parametrize("k", range(8))
def test_each_heading_moves_the_robot_that_way(k):
    world = World(small_layout(), seed=1)
    world.place_robot(28.0, 12.0)
    x0, y0 = world.robot_position
    for _ in range(3):
        world.step(k, True)
    x1, y1 = world.robot_position
    angle = math.degrees(math.atan2(y1 - y0, x1 - x0))
    assert (angle - 45 * k + 180) % 360 - 180 == pytest.approx(0, abs=1e-6)
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(3.0, abs=0.05)


def test_standing_still():
    world = World(small_layout())
    start = world.robot_position
    world.step(None, True)
    world.step(3, False)
    assert world.robot_position == pytest.approx(start)
    assert world.heading == 3
    assert world.cycle == 2


def test_numpy_integer_headings_are_accepted():
    world = World(small_layout())
    world.step(np.int64(2), True)
    assert world.robot_position[1] > 10.0


# ----- sensing -------------------------------------------------------------


def test_visibility_is_blocked_by_an_obstacle():
    world = World(small_layout(), seed=0)
    world.place_object(30.0, 10.0)  # behind the block, 25 units away
    seen = world.percept()
    assert not seen.object_visible
    assert seen.object_octant == 0
    assert seen.object_distance == 25.0
    world.place_object(12.0, 18.0)  # in the clear, north-east
    assert world.percept().object_visible
    assert world.percept().object_octant == 1


def test_visibility_ends_at_sight_range():
    world = World(small_layout(sight_range=10.0, obstacles=[]), seed=0)
    world.place_object(15.0, 10.0)
    assert world.percept().object_visible  # exactly at range
    world.place_object(15.5, 10.0)
    assert not world.percept().object_visible


def test_percept_directions_and_distances():
    world = World(small_layout(), seed=0)
    seen = world.percept()
    assert isinstance(seen, Percept)
    assert seen.goal_octant == octant_between((5, 10), (34, 4))
    assert seen.lair_octant == 0 and seen.lair_distance == pytest.approx(math.hypot(30, 5))
    assert seen.nearest_obstacle_octant == 4  # the west wall, 5 - 2 = 3 units from the rim
    assert seen.obstacle_distance == pytest.approx(3.0)
    assert not seen.too_close


def octant_between(a, b):
    from dhlcs_edu.environments.robot.world import octant

    return octant(b[0] - a[0], b[1] - a[1])


def test_too_close_to_an_obstacle():
    world = World(small_layout(too_close_distance=1.0), seed=0)
    world.place_robot(13.0, 10.0)  # radius 2: the rim touches the block at x = 15
    seen = world.percept()
    assert seen.nearest_obstacle_octant == 0
    assert seen.obstacle_distance == pytest.approx(0.0, abs=1e-9)
    assert seen.too_close
    world.place_robot(11.5, 10.0)
    assert world.percept().obstacle_distance == pytest.approx(1.5)
    assert not world.percept().too_close


def test_placing_the_robot_inside_an_obstacle_is_refused():
    world = World(small_layout())
    with pytest.raises(ValueError, match="overlap"):
        world.place_robot(16.0, 10.0)


# ----- the emergency -------------------------------------------------------


def test_emergency_is_heard_exactly_at_the_threshold():
    world = World(small_layout(emergency_distance=4.0), seed=0)
    world.place_object(38.0, 4.0)  # goal at (34, 4): distance exactly 4
    assert world.emergency
    assert world.percept().emergency
    assert world.snapshot().emergency
    world.place_object(float(np.nextafter(38.0, 40.0)), 4.0)
    assert not world.emergency
    assert not world.percept().emergency


def test_emergency_switches_on_as_the_object_approaches():
    world = World(small_layout(obstacles=[]), seed=0)
    world.place_object(34.0, 17.0)  # 13 above the goal; 0.5 per tick
    heard = []
    while world.episode == 0:
        heard.append((world.object_position[1] - 4.0, world.emergency))
        world.step(None, False)
    assert [d <= 8.0 for d, _ in heard] == [h for _, h in heard]
    assert any(h for _, h in heard) and not all(h for _, h in heard)


# ----- episodes ------------------------------------------------------------


def test_catching_the_object_ends_the_episode():
    world = World(small_layout(), seed=0)
    world.place_object(*world.robot_position)
    world.step(None, False)
    assert world.last_event == EVENT_CAUGHT
    assert (world.episode, world.catches, world.goals_reached) == (1, 1, 0)
    assert math.dist(world.object_position, world.robot_position) >= 5.0


def test_object_reaching_the_goal_ends_the_episode():
    world = World(small_layout(), seed=0)
    world.place_object(34.0, 7.0)
    world.step(None, False)  # 2.5 from the goal: still out
    assert world.episode == 0
    world.step(None, False)  # 2.0 from the goal: reached
    assert world.last_event == EVENT_GOAL
    assert (world.episode, world.catches, world.goals_reached) == (1, 0, 1)
    assert not world.emergency  # the new start is outside the hearing range


def test_object_starts_have_a_clear_path_and_keep_their_distance():
    layout = small_layout()
    world = World(layout, seed=3)
    block = layout.obstacles[0]
    for _ in range(30):
        x, y = world.object_position
        assert math.dist((x, y), layout.goal.centre) > layout.emergency_distance
        assert math.dist((x, y), world.robot_position) >= layout.min_start_distance
        for t in np.linspace(0, 1, 50):  # the straight line to the goal misses the block
            point = (x + t * (34.0 - x), y + t * (4.0 - y))
            assert point_polygon_distance(point, block) >= layout.object_radius
        world.place_object(34.0, 6.0)
        world.step(None, False)


def test_the_robot_stays_put_between_episodes_unless_asked():
    for reset, expected in ((False, (3.0, 10.0)), (True, (5.0, 10.0))):
        world = World(small_layout(), seed=0, reset_robot=reset)
        world.place_robot(3.0, 10.0)
        world.place_object(34.0, 6.0)
        world.step(None, False)
        assert world.episode == 1
        assert world.robot_position == pytest.approx(expected)


def test_episodes_happen_in_a_long_run():
    world = World(seed=2)
    for _ in random_run(world, 3000, seed=4):
        pass
    assert world.episode == world.catches + world.goals_reached > 5


# ----- physics -------------------------------------------------------------


def test_robot_never_passes_through_obstacles_or_walls():
    world = World(seed=5)
    layout = world.layout
    radius = layout.robot_radius
    sink = layout.robot_speed / world.substeps + 0.05  # worst overlap at an impact
    for _ in random_run(world, 5000, seed=6):
        x, y = world.robot_position
        assert radius - sink <= x <= layout.arena_width - radius + sink
        assert radius - sink <= y <= layout.arena_height - radius + sink
        for polygon in layout.obstacles:
            assert not point_in_convex_polygon((x, y), polygon)
            assert point_polygon_distance((x, y), polygon) >= radius - sink


def test_robot_cannot_tunnel_through_a_thin_obstacle():
    thin = {"vertices": [[20, 0], [20.2, 0], [20.2, 20], [20, 20]]}
    layout = small_layout(obstacles=[thin], lair={"x": 5.0, "y": 4.0, "radius": 3.0})
    world = World(layout, seed=0)
    for _ in range(100):
        world.step(0, True)
        assert world.robot_position[0] < 20.0 - 1.5
    assert world.robot_position[0] == pytest.approx(18.0, abs=0.1)


def test_robot_slides_along_a_wall():
    world = World(small_layout(obstacles=[]), seed=0)
    world.place_robot(5.0, 17.0)
    for _ in range(10):
        world.step(1, True)  # north-east into the north wall
    x, y = world.robot_position
    assert y == pytest.approx(18.0, abs=0.1)
    assert x > 9.0


# ----- determinism and plain records -----------------------------------------


def trajectory(seed, ticks=400):
    world = World(seed=seed)
    frames = []
    for _ in random_run(world, ticks, seed=11):
        frames.append(world.snapshot())
    return frames


def test_same_seed_same_trajectory():
    assert trajectory(7) == trajectory(7)


def test_different_seeds_different_object_starts():
    starts = {World(seed=s).object_position for s in range(5)}
    assert len(starts) == 5


def test_a_generator_can_be_passed_in():
    a = World(seed=np.random.default_rng(9))
    b = World(seed=9)
    assert a.object_position == b.object_position


def test_snapshot_holds_only_plain_values():
    snapshot = World(seed=0).snapshot()
    assert isinstance(snapshot, Snapshot)

    def plain(value):
        if isinstance(value, tuple):
            return all(plain(v) for v in value)
        return type(value) in (int, float, bool, str)

    data = snapshot.to_dict()
    assert set(data) >= {
        "arena",
        "robot",
        "object",
        "goal",
        "lair",
        "obstacles",
        "emergency",
        "emergency_distance",
        "object_visible",
        "episode",
        "cycle",
        "catches",
        "goals_reached",
    }
    assert all(plain(v) for v in data.values())
    assert len(snapshot.robot) == 4 and len(snapshot.object) == 3


def test_the_world_never_imports_a_user_interface():
    code = (
        "import sys, dhlcs_edu.environments.robot.world as w; w.World().step(0, True); "
        "print(sorted(m for m in ('textual', 'ipywidgets', 'matplotlib') if m in sys.modules))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"


def test_placing_the_robot_outside_the_arena_is_refused():
    world = World(small_layout())
    with pytest.raises(ValueError, match="overlap"):
        world.place_robot(-10.0, 10.0)


def test_a_layout_with_no_room_for_an_object_start_fails_clearly():
    with pytest.raises(RuntimeError, match="no valid object start"):
        World(small_layout(emergency_distance=100.0))


def test_the_benchmark_reports_positive_timings():
    from dhlcs_edu.experiments.bench_world import measure

    timings = measure(ticks=50)
    assert set(timings) == {"step_us", "step_and_percept_us", "snapshot_us", "render_120x40_us"}
    assert all(value > 0 for value in timings.values())


def test_the_package_docstring_example_runs():
    import doctest

    import dhlcs_edu.environments.robot.world

    assert doctest.testmod(dhlcs_edu.environments.robot.world).failed == 0


def test_sense_vectors_is_a_named_record_of_the_percept():
    from dhlcs_edu.environments.robot.world import World
    from dhlcs_edu.environments.robot.world.world import SenseVectors

    world = World(seed=3)
    world.step(heading=1, move=True)
    v = world.sense_vectors()
    assert isinstance(v, SenseVectors) and len(v) == 10
    rx, ry = world.robot_position
    ox, oy = world.object_position
    assert (v.object_dx, v.object_dy) == (ox - rx, oy - ry)
    assert v.gap == world.percept().obstacle_distance
