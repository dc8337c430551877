"""Checks that make a bad layout fail early, with a message naming the item.

Run by ``Layout.__post_init__``. Items are named as in the TOML file
(``goal.radius``, ``obstacles[2]``) so a student can find the line to fix.
"""

from __future__ import annotations

import math
from collections import deque
from typing import TYPE_CHECKING

import numpy as np

from dhlcs_edu.environments.robot.world.geometry import (
    Polygon,
    distance,
    grid_polygon_distance,
    is_convex,
    point_polygon_distance,
    signed_area,
)

if TYPE_CHECKING:
    from dhlcs_edu.environments.robot.world.layout import Layout, Zone

MAX_REACH_CELLS = 40_000
"""Upper bound on flood-fill cells. The paper gives no value; we use 40,000
because it keeps the reachability check of any layout to a few milliseconds."""


def check_layout(layout: Layout) -> None:
    """Raise ``ValueError`` naming the first problem found in ``layout``."""
    _check_sizes(layout)
    _check_speeds(layout)
    _check_inside_arena(layout)
    _check_polygons(layout.obstacles)
    _check_overlaps(layout)
    _check_lair_reachable(layout)


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise ValueError(message)


def _check_sizes(layout: Layout) -> None:
    """Sizes must be positive; the tolerance distances may be zero."""
    positive = {
        "arena.width": layout.arena_width,
        "arena.height": layout.arena_height,
        "robot.radius": layout.robot_radius,
        "robot.speed": layout.robot_speed,
        "object.radius": layout.object_radius,
        "object.speed": layout.object_speed,
        "goal.radius": layout.goal.radius,
        "lair.radius": layout.lair.radius,
        "emergency_distance": layout.emergency_distance,
        "sight_range": layout.sight_range,
    }
    for name, value in positive.items():
        _require(math.isfinite(value) and value > 0, f"{name} must be > 0, got {value!r}")
    for name in ("too_close_distance", "min_start_distance"):
        value = getattr(layout, name)
        _require(math.isfinite(value) and value >= 0, f"{name} must be >= 0, got {value!r}")


def _check_speeds(layout: Layout) -> None:
    """Speeds small enough that nothing can jump over anything in one tick."""
    _require(
        layout.robot_speed <= layout.robot_radius,
        f"robot.speed must be <= robot.radius ({layout.robot_radius!r}) so the robot "
        f"cannot tunnel through a wall in one tick, got {layout.robot_speed!r}",
    )
    _require(
        layout.object_speed <= layout.goal.radius,
        f"object.speed must be <= goal.radius ({layout.goal.radius!r}) so the object "
        f"cannot step over the goal, got {layout.object_speed!r}",
    )


def _circle_inside(x: float, y: float, radius: float, layout: Layout) -> bool:
    return (
        radius <= x <= layout.arena_width - radius and radius <= y <= layout.arena_height - radius
    )


def _check_inside_arena(layout: Layout) -> None:
    """Every circle and every obstacle vertex lies within the arena."""
    size = f"the {layout.arena_width!r} x {layout.arena_height!r} arena"
    x, y = layout.robot_start
    _require(
        _circle_inside(x, y, layout.robot_radius, layout),
        f"robot start ({x!r}, {y!r}) with radius {layout.robot_radius!r} is outside {size}",
    )
    for name, zone in (("goal", layout.goal), ("lair", layout.lair)):
        _require(
            _circle_inside(zone.x, zone.y, zone.radius, layout),
            f"{name} at ({zone.x!r}, {zone.y!r}) with radius {zone.radius!r} is outside {size}",
        )
    for index, polygon in enumerate(layout.obstacles):
        for vx, vy in polygon:
            _require(
                0 <= vx <= layout.arena_width and 0 <= vy <= layout.arena_height,
                f"obstacles[{index}] has vertex ({vx!r}, {vy!r}) outside {size}",
            )


def _check_polygons(obstacles: tuple[Polygon, ...]) -> None:
    """Obstacles are convex, non-degenerate polygons."""
    for index, polygon in enumerate(obstacles):
        where = f"obstacles[{index}]"
        _require(len(polygon) >= 3, f"{where} needs at least 3 vertices, got {len(polygon)}")
        _require(len(set(polygon)) == len(polygon), f"{where} repeats a vertex: {list(polygon)}")
        _require(abs(signed_area(polygon)) > 1e-9, f"{where} is degenerate (zero area)")
        _require(is_convex(polygon), f"{where} is not convex; split it into convex pieces")


def _circle_overlaps(polygon: Polygon, centre: tuple[float, float], radius: float) -> bool:
    return point_polygon_distance(centre, polygon) < radius


def _check_overlaps(layout: Layout) -> None:
    """No obstacle covers the goal, the lair or the robot's start; goal and lair are apart."""
    circles: list[tuple[str, tuple[float, float], float]] = [
        ("the goal", layout.goal.centre, layout.goal.radius),
        ("the lair", layout.lair.centre, layout.lair.radius),
        ("the robot start", layout.robot_start, layout.robot_radius),
    ]
    for index, polygon in enumerate(layout.obstacles):
        for label, centre, radius in circles:
            _require(
                not _circle_overlaps(polygon, centre, radius),
                f"obstacles[{index}] overlaps {label}",
            )
    gap = distance(layout.goal.centre, layout.lair.centre)
    _require(gap >= layout.goal.radius + layout.lair.radius, "the lair overlaps the goal")


def _check_lair_reachable(layout: Layout) -> None:
    """The robot can drive from its start into the lair (coarse grid flood fill)."""
    _require(
        lair_reachable(layout),
        f"the lair at ({layout.lair.x!r}, {layout.lair.y!r}) is unreachable from the robot "
        "start: obstacles block every path wide enough for the robot",
    )


def free_space_grid(layout: Layout) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell centres ``(xs, ys)`` and the mask of cells where the robot's centre fits.

    A cell is free when its centre is at least ``robot_radius - cell/2`` from
    every obstacle and wall: the grid is coarse, so a gap counts as passable
    when it is within about one cell of the robot's diameter. The cell is half
    the robot's radius, enlarged if needed to stay under ``MAX_REACH_CELLS``.
    """
    area = layout.arena_width * layout.arena_height
    cell = max(layout.robot_radius / 2, math.sqrt(area / MAX_REACH_CELLS))
    columns = max(1, math.ceil(layout.arena_width / cell))
    rows = max(1, math.ceil(layout.arena_height / cell))
    xs = (np.arange(columns) + 0.5) * (layout.arena_width / columns)
    ys = (np.arange(rows) + 0.5) * (layout.arena_height / rows)
    grid_x, grid_y = np.meshgrid(xs, ys)
    clearance = layout.robot_radius - cell / 2
    free = (
        (grid_x >= clearance)
        & (grid_x <= layout.arena_width - clearance)
        & (grid_y >= clearance)
        & (grid_y <= layout.arena_height - clearance)
    )
    for polygon in layout.obstacles:
        free &= grid_polygon_distance(grid_x, grid_y, polygon) >= clearance
    return grid_x, grid_y, free


def _cell_of(grid_x: np.ndarray, grid_y: np.ndarray, point: tuple[float, float]) -> tuple[int, int]:
    """Row and column of the cell whose centre is nearest ``point``."""
    row = int(np.argmin(np.abs(grid_y[:, 0] - point[1])))
    column = int(np.argmin(np.abs(grid_x[0, :] - point[0])))
    return row, column


def _flood(free: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Cells 4-connected to ``start`` through free cells (``start`` counts as free)."""
    open_cells = free.tolist()  # plain lists: much faster than numpy item access here
    rows, columns = free.shape
    reached = [[False] * columns for _ in range(rows)]
    reached[start[0]][start[1]] = True
    queue = deque([start])
    while queue:
        row, column = queue.popleft()
        for r, c in ((row + 1, column), (row - 1, column), (row, column + 1), (row, column - 1)):
            if 0 <= r < rows and 0 <= c < columns and open_cells[r][c] and not reached[r][c]:
                reached[r][c] = True
                queue.append((r, c))
    return np.array(reached, dtype=bool)


def _zone_cells(grid_x: np.ndarray, grid_y: np.ndarray, zone: Zone) -> np.ndarray:
    """Cells whose centre lies in the zone, plus the cell holding its centre."""
    cells = np.hypot(grid_x - zone.x, grid_y - zone.y) <= zone.radius
    cells[_cell_of(grid_x, grid_y, zone.centre)] = True
    return cells


def lair_reachable(layout: Layout) -> bool:
    """True if the flood fill from the robot start enters the lair."""
    grid_x, grid_y, free = free_space_grid(layout)
    reached = _flood(free, _cell_of(grid_x, grid_y, layout.robot_start))
    return bool(np.any(reached & _zone_cells(grid_x, grid_y, layout.lair)))
