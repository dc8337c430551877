"""A pure ASCII picture of a :class:`~dhlcs_edu.environments.robot.world.records.Snapshot`.

The outer ring of characters is the arena's wall; the cells inside map the
arena linearly, world y up, so screen row 0 is the top (north) of the arena.
A cell shows whatever covers its centre; the last layer drawn wins:
hearing circle, lair, goal, obstacles, object, robot. Everything small still
shows: the cell holding an item's centre always gets its glyph.

Pure and vectorised with numpy: the same snapshot and size give the same
lines, and a 120 x 40 frame takes well under a millisecond.
"""

from __future__ import annotations

import math

import numpy as np

from dhlcs_edu.environments.robot.world.geometry import grid_inside_convex, octant_from_degrees
from dhlcs_edu.environments.robot.world.records import Snapshot

MIN_WIDTH = 10
MIN_HEIGHT = 5

WALL = "#"
OBSTACLE = "%"
GOAL = "G"
LAIR = "L"
OBJECT = "o"
ROBOT_BODY = "@"
HEARING = "."
ROBOT_ARROWS = (">", "/", "^", "\\", "<", "/", "v", "\\")
"""Robot centre glyph per heading octant 0..7 (ASCII-safe, so ``/`` stands for
both north-east and south-west, and ``\\`` for north-west and south-east)."""
BANNERS = (" !! EMERGENCY !! ", " EMERGENCY ", "!!")
"""Written into the top wall while the emergency is heard (the longest that fits)."""

LEGEND: dict[str, str] = {
    WALL: "arena wall",
    OBSTACLE: "obstacle",
    GOAL: "goal",
    LAIR: "lair",
    OBJECT: "moving object",
    ROBOT_BODY: "robot body",
    ">": "robot centre, heading east",
    "^": "robot centre, heading north",
    "<": "robot centre, heading west",
    "v": "robot centre, heading south",
    "/": "robot centre, heading north-east or south-west",
    "\\": "robot centre, heading north-west or south-east",
    HEARING: "emergency: edge of the hearing circle around the goal",
    "!": "emergency banner in the top wall",
}
"""Glyph -> meaning, for UIs that print a key beside the picture."""


def render_ascii(snapshot: Snapshot, width: int, height: int) -> list[str]:
    """Draw ``snapshot`` as exactly ``height`` strings of exactly ``width`` characters."""
    _check_size("width", width, MIN_WIDTH)
    _check_size("height", height, MIN_HEIGHT)
    canvas = np.full((height, width), ord(" "), dtype=np.uint8)
    canvas[[0, -1], :] = ord(WALL)
    canvas[:, [0, -1]] = ord(WALL)
    _draw_interior(canvas[1:-1, 1:-1], snapshot)
    if snapshot.emergency:
        _draw_banner(canvas[0], width)
    return [row.tobytes().decode("ascii") for row in canvas]


def _check_size(name: str, value: object, minimum: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ValueError(f"{name} must be an int >= {minimum}, got {value!r}")


class _Grid:
    """Cell-centre coordinates of the interior, and world -> cell conversion."""

    def __init__(self, rows: int, columns: int, arena: tuple[float, float]) -> None:
        self.rows, self.columns = rows, columns
        self.arena_height = arena[1]
        self.cell_w = arena[0] / columns
        self.cell_h = arena[1] / rows
        self.xs = ((np.arange(columns) + 0.5) * self.cell_w)[None, :]
        self.ys = (arena[1] - (np.arange(rows) + 0.5) * self.cell_h)[:, None]

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """Row and column of the cell containing world point ``(x, y)``, clamped."""
        column = min(self.columns - 1, max(0, math.floor(x / self.cell_w)))
        row = min(self.rows - 1, max(0, math.floor((self.arena_height - y) / self.cell_h)))
        return row, column

    def disc(self, x: float, y: float, radius: float) -> np.ndarray:
        """Cells whose centre lies in the disc, plus the cell holding its centre."""
        inside = np.hypot(self.xs - x, self.ys - y) <= radius
        inside[self.cell(x, y)] = True
        return inside


def _draw_interior(interior: np.ndarray, snapshot: Snapshot) -> None:
    grid = _Grid(interior.shape[0], interior.shape[1], snapshot.arena)
    gx, gy, _ = snapshot.goal
    if snapshot.emergency:
        interior[_outline(grid.disc(gx, gy, snapshot.emergency_distance))] = ord(HEARING)
    for (x, y, radius), glyph in ((snapshot.lair, LAIR), (snapshot.goal, GOAL)):
        interior[grid.disc(x, y, radius)] = ord(glyph)
    for polygon in snapshot.obstacles:
        interior[grid_inside_convex(grid.xs, grid.ys, polygon)] = ord(OBSTACLE)
    ox, oy, object_radius = snapshot.object
    interior[grid.disc(ox, oy, object_radius)] = ord(OBJECT)
    rx, ry, heading, robot_radius = snapshot.robot
    interior[grid.disc(rx, ry, robot_radius)] = ord(ROBOT_BODY)
    arrow = ROBOT_ARROWS[octant_from_degrees(math.degrees(heading))]
    interior[grid.cell(rx, ry)] = ord(arrow)


def _outline(inside: np.ndarray) -> np.ndarray:
    """Cells of ``inside`` with a 4-neighbour outside it (the arena's edge is not an edge)."""
    padded = np.pad(inside, 1, constant_values=True)
    core = padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    return inside & ~core


def _draw_banner(top_row: np.ndarray, width: int) -> None:
    for banner in BANNERS:
        if len(banner) <= width - 2:
            start = (width - len(banner)) // 2
            top_row[start : start + len(banner)] = np.frombuffer(banner.encode(), dtype=np.uint8)
            return
