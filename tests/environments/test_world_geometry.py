"""Compass octants and the small geometry helpers of the world."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.environments.robot.world import octant
from dhlcs_edu.environments.robot.world.geometry import (
    HEADING_VECTORS,
    counter_clockwise,
    is_convex,
    octant_from_degrees,
    point_polygon_distance,
    signed_area,
)

DIRECTIONS = [
    ((1, 0), 0),
    ((1, 1), 1),
    ((0, 1), 2),
    ((-1, 1), 3),
    ((-1, 0), 4),
    ((-1, -1), 5),
    ((0, -1), 6),
    ((1, -1), 7),
]


@pytest.mark.parametrize(("vector", "expected"), DIRECTIONS)
def test_the_eight_compass_directions(vector, expected):
    assert octant(*vector) == expected


@pytest.mark.parametrize("k", range(8))
def test_heading_vectors_point_into_their_own_octant(k):
    assert octant(*HEADING_VECTORS[k]) == k
    assert math.hypot(*HEADING_VECTORS[k]) == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("angle", "expected"),
    [
        (22.5, 1),
        (67.5, 2),
        (112.5, 3),
        (157.5, 4),
        (202.5, 5),
        (-157.5, 5),
        (247.5, 6),
        (-112.5, 6),
        (292.5, 7),
        (-67.5, 7),
        (-22.5, 0),
        (337.5, 0),
        (180.0, 4),
        (-180.0, 4),
    ],
)
def test_an_exact_boundary_angle_belongs_to_the_counter_clockwise_octant(angle, expected):
    assert octant_from_degrees(angle) == expected


@pytest.mark.parametrize("k", range(8))
def test_vectors_just_either_side_of_a_boundary(k):
    boundary = math.radians(k * 45 + 22.5)
    before = boundary - 1e-9
    after = boundary + 1e-9
    assert octant(math.cos(before), math.sin(before)) == k
    assert octant(math.cos(after), math.sin(after)) == (k + 1) % 8


def test_zero_vector_is_east_by_convention():
    assert octant(0.0, 0.0) == 0
    assert octant(-0.0, 0.0) == 0


@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_octant_is_within_half_a_sector_of_the_true_angle(dx, dy):
    k = octant(dx, dy)
    assert 0 <= k < 8
    if math.hypot(dx, dy) > 1e-9:
        angle = math.degrees(math.atan2(dy, dx))
        error = (angle - 45 * k + 180) % 360 - 180
        assert -22.5 <= error <= 22.5


def test_polygon_helpers():
    square_cw = [(0, 0), (0, 1), (1, 1), (1, 0)]
    ccw = counter_clockwise(square_cw)
    assert signed_area(ccw) == 1.0
    assert is_convex(ccw)
    assert not is_convex([(0, 0), (4, 0), (1, 1), (0, 4)])
    assert point_polygon_distance((0.5, 0.5), ccw) == 0.0
    assert point_polygon_distance((3.0, 0.5), ccw) == 2.0
