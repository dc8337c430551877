"""Layouts: the shipped default loads, and bad layouts fail with a message naming the item."""

import copy

import pytest

from dhlcs_edu.environments.robot.world import Layout, default_layout_path, load_layout

from .world_layouts import small_layout_data


def small_layout(**changes):
    """The shared small arena (no obstacles), as a dict to break."""
    return small_layout_data(**changes)


def rejected(data):
    """The message of the ValueError raised for ``data``."""
    with pytest.raises(ValueError) as caught:
        Layout.from_dict(data)
    return str(caught.value)


def test_default_layout_loads_and_is_interesting():
    layout = load_layout()
    assert default_layout_path().name == "default.toml"
    assert (layout.arena_width, layout.arena_height) == (100.0, 60.0)
    assert 3 <= len(layout.obstacles) <= 4
    assert layout == load_layout(default_layout_path())


def test_layout_round_trips_through_to_dict():
    layout = load_layout()
    assert Layout.from_dict(layout.to_dict()) == layout


def test_clockwise_obstacles_are_stored_counter_clockwise():
    data = small_layout(obstacles=[{"vertices": [[15, 5], [15, 9], [19, 9], [19, 5]]}])
    polygon = Layout.from_dict(data).obstacles[0]
    assert polygon == ((19.0, 5.0), (19.0, 9.0), (15.0, 9.0), (15.0, 5.0))


def test_obstacle_overlapping_the_goal():
    data = small_layout(
        obstacles=[
            {"vertices": [[15, 5], [18, 5], [18, 8]]},
            {"vertices": [[31, 1], [33, 1], [33, 3], [31, 3]]},
        ]
    )
    assert rejected(data) == "obstacles[1] overlaps the goal"


def test_obstacle_overlapping_the_lair():
    data = small_layout(obstacles=[{"vertices": [[30, 12], [33, 12], [33, 14]]}])
    assert rejected(data) == "obstacles[0] overlaps the lair"


def test_obstacle_overlapping_the_robot_start():
    data = small_layout(obstacles=[{"vertices": [[6, 9], [9, 9], [9, 11], [6, 11]]}])
    assert rejected(data) == "obstacles[0] overlaps the robot start"


def test_items_outside_the_arena():
    data = small_layout(obstacles=[{"vertices": [[15, 5], [45, 5], [15, 8]]}])
    assert "obstacles[0] has vertex (45.0, 5.0) outside the 40.0 x 20.0 arena" in rejected(data)
    data = small_layout(goal={"x": 39.0, "y": 4.0, "radius": 2.0})
    assert rejected(data).startswith("goal at (39.0, 4.0) with radius 2.0 is outside")
    data = small_layout(robot={"x": 1.0, "y": 10.0, "radius": 2.0, "speed": 1.0})
    assert rejected(data).startswith("robot start (1.0, 10.0)")


def test_unreachable_lair():
    fence = {"vertices": [[25, 0], [27, 0], [27, 20], [25, 20]]}
    message = rejected(small_layout(obstacles=[fence]))
    assert message.startswith("the lair at (35.0, 15.0) is unreachable from the robot start")


def test_a_gap_narrower_than_the_robot_blocks_but_a_wide_one_does_not():
    narrow = {"vertices": [[25, 0], [27, 0], [27, 18.5], [25, 18.5]]}
    assert "unreachable" in rejected(small_layout(obstacles=[narrow]))
    wide = {"vertices": [[25, 0], [27, 0], [27, 14], [25, 14]]}
    assert Layout.from_dict(small_layout(obstacles=[wide])).obstacles


def test_unknown_keys_suggest_the_nearest():
    message = rejected(small_layout(obstacle=[]))
    assert message.startswith("unknown key 'obstacle' in layout; did you mean 'obstacles'?")
    data = small_layout()
    data["goal"] = {"x": 34.0, "y": 4.0, "radiu": 2.0}
    assert "unknown key 'goal.radiu' in layout; did you mean 'goal.radius'?" in rejected(data)
    data = small_layout(obstacles=[{"vertex": [[15, 5], [18, 5], [18, 8]]}])
    assert "did you mean 'obstacles[0].vertices'?" in rejected(data)


def test_bad_types_and_sizes():
    data = small_layout()
    data["goal"] = {"x": 34.0, "y": 4.0, "radius": "big"}
    assert rejected(data) == "goal.radius must be a number, got 'big' (str)"
    data["goal"] = {"x": 34.0, "y": 4.0, "radius": True}
    assert rejected(data).startswith("goal.radius must be a number")
    data["goal"] = {"x": 34.0, "y": 4.0, "radius": -1.0}
    assert rejected(data) == "goal.radius must be > 0, got -1.0"
    data = small_layout()
    del data["lair"]
    assert rejected(data) == "layout is missing the table '[lair]'"


def test_bad_polygons():
    concave = {"vertices": [[12, 4], [20, 4], [15, 6], [12, 12]]}
    assert "obstacles[0] is not convex" in rejected(small_layout(obstacles=[concave]))
    flat = {"vertices": [[12, 4], [14, 4], [16, 4]]}
    assert rejected(small_layout(obstacles=[flat])) == "obstacles[0] is degenerate (zero area)"
    assert "at least 3" in rejected(small_layout(obstacles=[{"vertices": [[1, 1], [2, 2]]}]))


def test_speed_that_could_tunnel_is_rejected():
    data = small_layout(robot={"x": 5.0, "y": 10.0, "radius": 2.0, "speed": 3.0})
    assert rejected(data).startswith("robot.speed must be <= robot.radius")


def test_default_file_is_not_modified_by_from_dict():
    data = load_layout().to_dict()
    before = copy.deepcopy(data)
    Layout.from_dict(data)
    assert data == before
