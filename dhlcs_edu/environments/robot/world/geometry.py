"""Plane geometry for the world: compass octants, distances, convex polygons.

Pure functions on plain floats and tuples (plus a few numpy versions that work
on whole grids, used by the layout checks and the ASCII renderer). The y axis
points up, angles are counter-clockwise from east.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

Point = tuple[float, float]
Polygon = tuple[Point, ...]

OCTANT_COUNT = 8
OCTANT_WIDTH_DEGREES = 45.0
_HALF_OCTANT = OCTANT_WIDTH_DEGREES / 2
_RADIANS_TO_DEGREES = 180.0 / math.pi
_atan2 = math.atan2
_floor = math.floor

_DIAGONAL = math.sqrt(0.5)
HEADING_VECTORS: tuple[Point, ...] = (
    (1.0, 0.0),
    (_DIAGONAL, _DIAGONAL),
    (0.0, 1.0),
    (-_DIAGONAL, _DIAGONAL),
    (-1.0, 0.0),
    (-_DIAGONAL, -_DIAGONAL),
    (0.0, -1.0),
    (_DIAGONAL, -_DIAGONAL),
)
"""Unit vector of each compass octant 0..7 (0 = east, counter-clockwise).

Written out so that the axis directions are exact (``cos(pi/2)`` is not 0 in
floating point)."""


def octant_from_degrees(angle_degrees: float) -> int:
    """Compass octant 0..7 of an angle in degrees (counter-clockwise from east).

    ``k = floor((angle + 22.5) / 45) mod 8``: octant ``k`` is centred on
    ``k * 45`` degrees and covers ``[k*45 - 22.5, k*45 + 22.5)``, so an angle
    exactly on a boundary belongs to the counter-clockwise octant
    (22.5 -> 1, -22.5 -> 0, 157.5 -> 4). Any real angle is accepted.
    """
    return math.floor((angle_degrees + _HALF_OCTANT) / OCTANT_WIDTH_DEGREES) % OCTANT_COUNT


def octant(dx: float, dy: float) -> int:
    """Compass octant 0..7 of the direction ``(dx, dy)``; 0 = east, 2 = north.

    The angle is ``atan2(dy, dx)`` in degrees, encoded by
    :func:`octant_from_degrees` (a boundary angle goes to the counter-clockwise
    octant). For ``dx == dy == 0`` there is no direction; we return 0 (east)
    so that the result is always a valid octant. The paper gives no encoding
    of directions; we use eight 45-degree sectors because three bits encode
    them exactly.
    """
    if dx == 0 and dy == 0:
        return 0
    # octant_from_degrees(math.degrees(math.atan2(dy, dx))), written out because
    # the world calls it four times per tick; math.degrees(a) is a * (180 / pi)
    # (CPython's definition), so the floats are the same (tested).
    return _floor((_atan2(dy, dx) * _RADIANS_TO_DEGREES + _HALF_OCTANT)
                  / OCTANT_WIDTH_DEGREES) % OCTANT_COUNT


OCTANT_GUARD = 1e-9
"""How near (in octants) to a sector boundary :func:`octants` leaves an angle to
:func:`octant`. numpy's ``arctan2`` may differ from ``math.atan2`` in the last bits
on some hosts (vectorised libm); that can move an angle across a boundary only
when it lies within a few units in the last place (about 1e-15 octants) of one,
so every angle within this guard is recomputed with ``math``, and the octants are
the same integers as :func:`octant`'s on any host (tested)."""


def octants(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """:func:`octant` of many directions at once, as an int64 array of their
    broadcast shape: the same integers as :func:`octant` of each ``(dx, dy)``, on
    any host (see :data:`OCTANT_GUARD`)."""
    dx, dy = np.broadcast_arrays(np.asarray(dx, dtype=np.float64),
                                 np.asarray(dy, dtype=np.float64))
    sectors = (np.arctan2(dy, dx) * _RADIANS_TO_DEGREES + _HALF_OCTANT) / OCTANT_WIDTH_DEGREES
    result = np.floor(sectors).astype(np.int64) % OCTANT_COUNT
    result[(dx == 0) & (dy == 0)] = 0
    for i in np.flatnonzero(np.abs(sectors - np.rint(sectors)) < OCTANT_GUARD).tolist():
        result.flat[i] = octant(float(dx.flat[i]), float(dy.flat[i]))
    return result


def distance(a: Point, b: Point) -> float:
    """Euclidean distance between two points."""
    return math.hypot(b[0] - a[0], b[1] - a[1])


def signed_area(vertices: Sequence[Point]) -> float:
    """Signed area of a polygon (positive when the vertices run counter-clockwise)."""
    total = 0.0
    count = len(vertices)
    for i in range(count):
        x0, y0 = vertices[i]
        x1, y1 = vertices[(i + 1) % count]
        total += x0 * y1 - x1 * y0
    return total / 2


def edge_turns(vertices: Sequence[Point]) -> list[float]:
    """Cross product of each pair of consecutive edges (the turn at each vertex)."""
    count = len(vertices)
    turns = []
    for i in range(count):
        ax, ay = vertices[i - 1]
        bx, by = vertices[i]
        cx, cy = vertices[(i + 1) % count]
        turns.append((bx - ax) * (cy - by) - (by - ay) * (cx - bx))
    return turns


def is_convex(vertices: Sequence[Point], tolerance: float = 1e-9) -> bool:
    """True if the polygon turns the same way at every vertex (straight angles allowed)."""
    turns = edge_turns(vertices)
    return all(t >= -tolerance for t in turns) or all(t <= tolerance for t in turns)


def counter_clockwise(vertices: Sequence[Point]) -> Polygon:
    """The same polygon as a tuple, with its vertices in counter-clockwise order."""
    ordered = tuple((float(x), float(y)) for x, y in vertices)
    return ordered if signed_area(ordered) >= 0 else ordered[::-1]


def point_segment_distance(p: Point, a: Point, b: Point) -> float:
    """Distance from point ``p`` to the segment ``a``-``b``."""
    abx, aby = b[0] - a[0], b[1] - a[1]
    length_squared = abx * abx + aby * aby
    if length_squared == 0:
        return distance(p, a)
    t = ((p[0] - a[0]) * abx + (p[1] - a[1]) * aby) / length_squared
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - (a[0] + t * abx), p[1] - (a[1] + t * aby))


def point_in_convex_polygon(p: Point, polygon: Polygon) -> bool:
    """True if ``p`` is inside or on a counter-clockwise convex polygon."""
    count = len(polygon)
    for i in range(count):
        ax, ay = polygon[i]
        bx, by = polygon[(i + 1) % count]
        if (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) < 0:
            return False
    return True


def point_polygon_distance(p: Point, polygon: Polygon) -> float:
    """Distance from ``p`` to a counter-clockwise convex polygon (0 inside it)."""
    if point_in_convex_polygon(p, polygon):
        return 0.0
    count = len(polygon)
    return min(
        point_segment_distance(p, polygon[i], polygon[(i + 1) % count]) for i in range(count)
    )


def grid_inside_convex(xs: np.ndarray, ys: np.ndarray, polygon: Polygon) -> np.ndarray:
    """Boolean array: which points ``(xs, ys)`` lie inside or on a CCW convex polygon."""
    inside = np.ones(np.broadcast(xs, ys).shape, dtype=bool)
    count = len(polygon)
    for i in range(count):
        ax, ay = polygon[i]
        bx, by = polygon[(i + 1) % count]
        inside &= (bx - ax) * (ys - ay) - (by - ay) * (xs - ax) >= 0
    return inside


def grid_polygon_distance(xs: np.ndarray, ys: np.ndarray, polygon: Polygon) -> np.ndarray:
    """Array version of :func:`point_polygon_distance` over points ``(xs, ys)``."""
    best = np.full(np.broadcast(xs, ys).shape, np.inf)
    count = len(polygon)
    for i in range(count):
        ax, ay = polygon[i]
        bx, by = polygon[(i + 1) % count]
        abx, aby = bx - ax, by - ay
        t = np.clip(((xs - ax) * abx + (ys - ay) * aby) / (abx * abx + aby * aby), 0.0, 1.0)
        best = np.minimum(best, np.hypot(xs - (ax + t * abx), ys - (ay + t * aby)))
    best[grid_inside_convex(xs, ys, polygon)] = 0.0
    return best
