"""Small hand-made layouts shared by the world tests."""


def small_layout_data(**changes) -> dict:
    """A 40 x 20 arena: robot west, goal south-east, lair north-east, no obstacles."""
    data = {
        "name": "small",
        "emergency_distance": 8.0,
        "sight_range": 30.0,
        "too_close_distance": 1.0,
        "min_start_distance": 5.0,
        "arena": {"width": 40.0, "height": 20.0},
        "robot": {"x": 5.0, "y": 10.0, "radius": 2.0, "speed": 1.0},
        "object": {"radius": 1.0, "speed": 0.5},
        "goal": {"x": 34.0, "y": 4.0, "radius": 2.0},
        "lair": {"x": 35.0, "y": 15.0, "radius": 3.0},
        "obstacles": [],
    }
    data.update(changes)
    return data
