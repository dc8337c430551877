"""Prepared situations (dhlcs_edu.environments.robot.world.situations): each one puts the
world where its behaviour applies at once, for the default layout, and says clearly when
a layout does not allow it."""

from __future__ import annotations

import dataclasses

import pytest

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.world import load_layout
from dhlcs_edu.environments.robot.world.situations import SITUATIONS, prepared_world


@pytest.mark.parametrize("name, behaviour", [("obstacle", "avoid"), ("emergency", "escape"),
                                             ("in-sight", "chase"), ("near-goal", "chase")])
def test_each_situation_calls_for_its_behaviour(name, behaviour):
    world = prepared_world(name, seed=3)
    percept = world.percept()
    assert trainer.correct_move(percept)[1] == behaviour
    assert world.cycle == 0 and world.episode == 0
    if name == "in-sight":
        assert percept.object_visible  # chasing: the object is seen
    if name == "near-goal":
        assert not percept.object_visible  # approaching: head for the goal


def test_obstacle_is_right_ahead_of_the_robot():
    world = prepared_world("obstacle")
    percept = world.percept()
    assert percept.too_close and percept.nearest_obstacle_octant == world.heading == 0


def test_near_goal_turns_into_the_emergency_within_a_few_ticks():
    world = prepared_world("near-goal")
    assert not world.emergency
    for _ in range(10):
        world.step(None, False)
    assert world.emergency


def test_same_seed_same_world():
    a, b = prepared_world("in-sight", seed=7), prepared_world("in-sight", seed=7)
    for _ in range(30):
        a.step(0, True)
        b.step(0, True)
    assert a.snapshot() == b.snapshot()


def test_unknown_name_and_unfit_layout_are_clear_errors():
    with pytest.raises(ValueError, match="situation 'fire' is unknown; allowed: obstacle"):
        prepared_world("fire")
    layout = load_layout()
    blocked = dataclasses.replace(layout, obstacles=(((1.0, 1.0), (3.0, 1.0), (3.0, 3.0)),))
    with pytest.raises(ValueError, match="situation 'obstacle' does not fit layout"):
        prepared_world("obstacle", blocked)


def test_every_situation_has_a_title_and_a_behaviour():
    for name, situation in SITUATIONS.items():
        assert situation.name == name and situation.title and situation.behaviour
