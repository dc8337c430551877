"""The ASCII renderer: golden frames of a hand-built snapshot, and exact dimensions."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.environments.robot.world import LEGEND, Snapshot, World, render_ascii


def tiny_snapshot(emergency=False, heading=0.0):
    """20 x 10 arena drawn 22 x 12, so each interior cell is one world unit."""
    return Snapshot(
        arena=(20.0, 10.0),
        robot=(3.5, 2.5, heading, 1.0),
        object=(10.5, 7.5, 0.5),
        goal=(17.5, 5.5, 1.0),
        lair=(1.5, 8.5, 1.0),
        obstacles=(((7.0, 1.0), (9.0, 1.0), (9.0, 5.0), (7.0, 5.0)),),
        emergency=emergency,
        emergency_distance=4.0,
        object_visible=True,
        episode=0,
        cycle=0,
        catches=0,
        goals_reached=0,
    )


QUIET = [
    "######################",
    "# L                  #",
    "#LLL                 #",
    "# L        o         #",
    "#                 G  #",
    "#                GGG #",
    "#       %%        G  #",
    "#   @   %%           #",
    "#  @>@  %%           #",
    "#   @   %%           #",
    "#                    #",
    "######################",
]

EMERGENCY = [
    "## !! EMERGENCY !! ###",
    "# L               .  #",
    "#LLL            .. ..#",
    "# L        o   .     #",
    "#              .  G  #",
    "#             .  GGG #",
    "#       %%     .  G  #",
    "#   @   %%     .     #",
    "#  @>@  %%      .. ..#",
    "#   @   %%        .  #",
    "#                    #",
    "######################",
]


def test_golden_frame():
    assert render_ascii(tiny_snapshot(), 22, 12) == QUIET


def test_golden_frame_with_the_emergency():
    assert render_ascii(tiny_snapshot(emergency=True), 22, 12) == EMERGENCY


@pytest.mark.parametrize("k", range(8))
def test_robot_arrow_follows_the_heading(k):
    frame = render_ascii(tiny_snapshot(heading=k * math.pi / 4), 22, 12)
    assert frame[8][4] == ">/^\\</v\\"[k]


@given(st.integers(10, 200), st.integers(5, 80), st.integers(0, 10_000))
def test_output_dimensions_are_exact(width, height, seed):
    snapshot = World(seed=seed % 7).snapshot()
    frame = render_ascii(snapshot, width, height)
    assert len(frame) == height
    assert all(len(line) == width for line in frame)


def test_items_outside_the_arena_are_clamped_not_crashing():
    snapshot = tiny_snapshot()
    far = Snapshot(**{**snapshot.to_dict(), "object": (-50.0, 99.0, 0.5)})
    frame = render_ascii(far, 22, 12)
    assert frame[1][1] == "o"


@pytest.mark.parametrize(
    ("width", "height", "name"),
    [(9, 12, "width"), (22, 4, "height"), (22.0, 12, "width"), (True, 12, "width")],
)
def test_bad_sizes_are_rejected(width, height, name):
    with pytest.raises(ValueError, match=f"{name} must be an int >= "):
        render_ascii(tiny_snapshot(), width, height)


def test_every_glyph_drawn_is_in_the_legend():
    snapshot = World(seed=3).snapshot()
    for emergency in (False, True):
        frame = render_ascii(Snapshot(**{**snapshot.to_dict(), "emergency": emergency}), 120, 40)
        glyphs = set("".join(frame)) - {" "}
        banner_letters = set("EMERGENCY")
        assert glyphs - banner_letters <= set(LEGEND)
