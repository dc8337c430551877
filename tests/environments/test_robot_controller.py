"""Sensors, trainer, the five-LCS hierarchy and the robot experiment."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.hierarchy import (
    FLAT,
    MONOLITHIC,
    Controller,
    Node,
    Wiring,
    activity_index,
    choose,
)
from dhlcs_edu.environments.robot.plans import NO_OUTPUT, move, node_input, node_output, node_plans
from dhlcs_edu.environments.robot.sensors import encode, slice_lengths
from dhlcs_edu.environments.robot.wiring import WIRINGS
from dhlcs_edu.environments.robot.world import Percept
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.robot import ROBOT_PARAMS, RobotExperiment, robot_experiment_from_dict

BASE = Percept(object_octant=2, object_distance=30.0, object_visible=True, goal_octant=0,
               goal_distance=50.0, nearest_obstacle_octant=5, obstacle_distance=10.0,
               too_close=False, lair_octant=3, lair_distance=40.0, emergency=False)


def situation(**changes):
    return dataclasses.replace(BASE, **changes)


def test_default_message_layout():
    assert slice_lengths() == (4, 4, 4)
    p = situation(emergency=True, too_close=True)
    # chase slice: octant 2 + visible; avoid: octant 5 + too close; escape: 3 + emergency
    assert format(encode(p), "012b") == "0101" + "1011" + "0111"
    hidden = situation(object_visible=False)
    assert format(encode(hidden), "012b")[:4] == "0000"  # toward the goal (octant 0)


@pytest.mark.parametrize("changes, behaviour, heading", [
    ({}, "chase", 2),                                          # chasing the visible object
    ({"object_visible": False}, "chase", 0),                   # approaching the goal
    ({"too_close": True}, "avoid", 1),                         # away from obstacle octant 5
    ({"too_close": True, "emergency": True}, "escape", 3),     # escaping beats avoiding
    ({"emergency": True, "object_visible": False}, "escape", 3),
])
def test_trainer_priority(changes, behaviour, heading):
    move, b = trainer.correct_move(situation(**changes))
    assert b == behaviour
    assert move == trainer.move_code(heading)


def test_basic_behaviour_targets():
    p = situation()
    assert trainer.behaviour_target("avoid", p) == (0, trainer.ACTIVE_ONLY)
    assert trainer.is_right(0b1110, trainer.behaviour_target("avoid", p))   # inactive: OK
    assert not trainer.is_right(0b1111, trainer.behaviour_target("avoid", p))
    escape = trainer.behaviour_target("escape", situation(emergency=True))
    assert trainer.is_right(trainer.move_code(3), escape, tolerance=0)
    assert not trainer.is_right(trainer.move_code(4), escape, tolerance=0)
    assert trainer.is_right(trainer.move_code(4), escape, tolerance=1)
    assert not trainer.is_right(trainer.move_code(5), escape, tolerance=1)
    assert not trainer.is_right(None, escape)


def test_octant_difference_wraps():
    assert trainer.octant_difference(0, 7) == 1
    assert trainer.octant_difference(1, 5) == 4
    assert trainer.octant_difference(6, 2) == 4


def judge(c, node, percept, values, output=None, choice=None):
    """The trainer's verdict for one coordinator of controller ``c``."""
    below = next(plan.below for plan in c.plans if plan.node == node)
    target = trainer.node_target(node.role, c.coordinator_target, below, percept, values)
    return target, trainer.node_right(node.role, c.coordinator_target, output, choice, target,
                                      below, percept, c.tolerance)


def test_pass_through_coordinator_targets_are_the_right_input():
    c = Controller(ROBOT_PARAMS, seed=0, coordinators="pass_through",
                   coordinator_target="input")
    c2, c3 = c.wiring.nodes[3], c.wiring.nodes[4]
    chase_out, avoid_out, escape_out = 0b0101, 0b0011, 0b1110
    assert judge(c, c2, situation(), [chase_out, avoid_out])[0] == (chase_out, trainer.ALL)
    assert judge(c, c2, situation(too_close=True), [chase_out, avoid_out])[0][0] == avoid_out
    assert judge(c, c3, situation(too_close=True), [avoid_out, escape_out])[0][0] == avoid_out
    assert judge(c, c3, situation(emergency=True), [avoid_out, escape_out])[0][0] == escape_out


@pytest.mark.parametrize("changes, c2_choice, c3_choice", [
    ({}, 0, 0), ({"too_close": True}, 1, 0), ({"emergency": True}, 0, 1),
    ({"emergency": True, "too_close": True}, 1, 1),
])
def test_selector_coordinators_are_judged_by_their_choice(changes, c2_choice, c3_choice):
    c = Controller(ROBOT_PARAMS, seed=0)
    p = situation(**changes)
    for node, right in ((c.wiring.nodes[3], c2_choice), (c.wiring.nodes[4], c3_choice)):
        assert judge(c, node, p, [0, 0], choice=right) == (None, True)
        assert judge(c, node, p, [0, 0], choice=1 - right)[1] is False
        assert judge(c, node, p, [0, 0], choice=None)[1] is False   # no winner


def test_choose_reads_the_last_bits():
    assert [choose(a, 2) for a in (0b0000, 0b1111, 0b0110, 0b1001)] == [0, 1, 0, 1]
    assert [choose(a, 3) for a in range(4)] == [0, 1, 2, 0]


def test_a_selector_passes_the_chosen_input_up_unchanged():
    c = Controller(ROBOT_PARAMS, seed=3)
    for _ in range(300):
        r = c.step()
        for name in ("coordinator2", "coordinator3"):
            node = c.wiring.nodes[3 if name == "coordinator2" else 4]
            action = r.traces[name].action
            if action is None:
                assert r.outputs[name] is None and r.chosen[name] is None
                continue
            k = choose(int(action, 2), 2)
            assert r.chosen[name] == node.inputs[k]
            assert r.outputs[name] == r.inputs[name][k]
            assert r.node_correct[name] == (r.chosen[name] == r.right_choice[name])
            assert r.targets[name] == f"choose {r.right_choice[name]}"
        if r.in_control is not None:
            assert r.outputs["coordinator3"] == (r.outputs[r.in_control] or "0000")


def test_step_record_says_what_the_trainer_wanted():
    c = Controller(ROBOT_PARAMS, seed=1)
    for _ in range(200):
        r = c.step()
        assert r.activity == trainer.activity(r.percept)
        assert r.correct_heading == r.correct_move >> 1
        assert r.reason
        if r.action is None or not r.action[1]:
            assert r.heading_error == trainer.NO_MOVE
        else:
            assert r.heading_error == trainer.octant_difference(r.action[0], r.correct_heading)
            assert r.correct == (r.heading_error <= c.tolerance)
        assert r.event == r.snapshot.last_event


@pytest.mark.parametrize("changes, word", [
    ({}, "chasing"), ({"object_visible": False}, "approaching"),
    ({"too_close": True}, "avoiding"), ({"too_close": True, "emergency": True}, "escaping"),
])
def test_activity_uses_the_papers_words(changes, word):
    p = situation(**changes)
    assert trainer.activity(p) == word
    assert trainer.ACTIVITIES[activity_index(p)] == word


def test_graded_reward_pays_an_exact_heading_more():
    target = (trainer.move_code(3), trainer.ALL)
    grades = (1.0, 0.5)
    assert trainer.reward_for(trainer.move_code(3), target, grades) == 1.0
    assert trainer.reward_for(trainer.move_code(4), target, grades) == 0.5
    assert trainer.reward_for(trainer.move_code(2), target, grades) == 0.5
    assert trainer.reward_for(0b0000, (0, trainer.ACTIVE_ONLY), grades) == 1.0
    c = Controller(ROBOT_PARAMS, seed=2, reward_grades=grades)
    paid = set()
    for _ in range(400):
        r = c.step()
        for name in ("chase", "avoid", "escape"):
            if r.node_correct[name] and r.traces[name].winner >= 0:
                paid.add(r.rewards[name])
    assert paid <= {ROBOT_PARAMS.reward, ROBOT_PARAMS.reward / 2}
    assert ROBOT_PARAMS.reward / 2 in paid and ROBOT_PARAMS.reward in paid


def test_level_inputs_are_the_concatenated_lower_outputs():
    c = Controller(ROBOT_PARAMS, seed=4)
    for _ in range(200):
        r = c.step()
        silent = {k: v or "0000" for k, v in r.outputs.items()}
        assert r.inputs["chase"] == (r.message[0:4],)
        assert r.inputs["avoid"] == (r.message[4:8],)
        assert r.inputs["escape"] == (r.message[8:12],)
        assert r.inputs["coordinator2"] == (silent["chase"], silent["avoid"])
        assert r.inputs["coordinator3"] == (silent["coordinator2"], silent["escape"])
        t3 = r.traces["coordinator3"]
        assert t3.messages == r.inputs["coordinator3"]
        if r.outputs["coordinator3"] is not None:
            heading, move = r.action
            assert format(heading, "03b") + str(int(move)) == r.outputs["coordinator3"]


def test_five_lcs_use_the_paper_parameters():
    c = Controller(ROBOT_PARAMS, seed=0)
    assert list(c.systems) == ["chase", "avoid", "escape", "coordinator2", "coordinator3"]
    for name, cs in c.systems.items():
        assert cs.store.n == 164 and (cs.store.strength == 50).all()
        assert cs.params.c_bid == 0.45 and cs.params.p_mutation == 0.008
        assert cs.message_length == (4 if name in ("chase", "avoid", "escape") else 8)
        assert cs.store.action_length == 4


def trajectory(seed, steps=300, record=True, approach="baseline"):
    c = RobotExperiment().controller(approach, seed)
    out = []
    for _ in range(steps):
        r = c.step(record=record)
        snap = c.world.snapshot()
        out.append((snap.robot, snap.object, snap.episode,
                    r.traces["coordinator3"].to_dict() if r else None))
    return out


def test_same_seed_same_trajectory_and_traces():
    assert trajectory(5) == trajectory(5)
    assert [t[:3] for t in trajectory(5)] != [t[:3] for t in trajectory(6)]


def test_recording_does_not_change_the_trajectory():
    assert [t[:3] for t in trajectory(3, record=True)] == \
        [t[:3] for t in trajectory(3, record=False)]


def test_controller_learns_far_above_chance():
    """Chance: 3 of 8 headings (tolerance 1) and the move bit -> about 0.19; the
    first configuration reached about 0.43 in 10,000 steps."""
    c = RobotExperiment().controller("baseline", 1)
    flags = c.run(6000)
    assert flags["final"][-2000:].mean() > 0.85
    assert flags["coordinator3"][-2000:].mean() > 0.9
    assert (flags["heading_error"][-2000:] == trainer.NO_MOVE).mean() < 0.05


@pytest.mark.parametrize("wiring, names", [(FLAT, 4), (MONOLITHIC, 1)])
def test_flat_and_monolithic_wirings_run(wiring, names):
    c = Controller(ROBOT_PARAMS, wiring=wiring, seed=0)
    assert len(c.systems) == names
    r = c.step()
    assert len(r.traces) == names
    top = c.systems[wiring.top.name]
    assert top.message_length == 12 and top.store.split == (4, 4, 4)


def test_bad_wiring_and_settings_are_rejected():
    bad = Wiring("bad", (Node("x", "coordinator", ("nope",)),))
    with pytest.raises(ParameterError, match="nope"):
        Controller(wiring=bad)
    with pytest.raises(ParameterError, match="env:0:99"):
        Controller(wiring=Wiring("bad", (Node("x", "chase", ("env:0:99",)),)))
    with pytest.raises(ParameterError, match="wiring"):
        Controller(wiring="pyramid")
    with pytest.raises(ParameterError, match="tolerance"):
        Controller(tolerance=7)


@pytest.mark.parametrize("data, fragment", [
    ({"variants": ["baseline", "Z"]}, "variants"),
    ({"seeds": 0}, "seeds"),
    ({"wirng": "flat"}, "did you mean 'wiring'"),
    ({"layout": "missing.toml"}, "missing.toml"),
    ({"heading_tolerance": -1}, "tolerance"),
    ({"c_bid": 3}, "c_bid"),
    ({"coordinators": "vote"}, "coordinators = 'vote'"),
    ({"coordinator_target": "choice", "coordinators": "pass_through"}, "needs coordinators"),
    ({"reward_grades": [1.0, 2.0]}, "reward_grades"),
    ({"reward_grades": []}, "reward_grades"),
    ({"references": ["floor"]}, "references = 'floor'"),
    ({"wiring": ["flat", "flat"]}, "at most once"),
    ({"final_window": 0}, "final_window"),
    ({"seeds": [1, 1]}, "at most once"),
    ({"cover_below": 2}, "cover_below"),
    ({"batch": 0}, "batch = 0"),
    ({"batch": "ten"}, "batch = 'ten'"),
])
def test_bad_robot_configs(data, fragment):
    with pytest.raises((ValueError, OSError), match=fragment):
        robot_experiment_from_dict({"environment": "robot", **data})


def test_robot_defaults_are_documented_choices():
    exp = robot_experiment_from_dict({"environment": "robot"})
    assert exp.params == ROBOT_PARAMS
    assert not exp.params.bucket_brigade and exp.params.punishment == 5.0
    assert exp.params.covering and exp.params.cover_below == 0.2
    assert exp.coordinators == "selector" and exp.coordinator_target == "choice"
    assert exp.reward_grades == (1.0,) and exp.heading_tolerance == 0
    assert exp.params.p_cover_hash == 0.0 and exp.params.tax_life == 0.0005
    assert exp.variants[:6] == ("baseline", "A", "B", "C", "D", "E")
    assert exp.seeds == tuple(range(10)) and exp.steps == 20000
    assert np.isclose(exp.params.c_bid, 0.45)


def test_coordinator_target_modes():
    percept = situation(too_close=True)   # avoid in control, heading (5 + 4) % 8 = 1
    chase_out, avoid_out = trainer.move_code(2), trainer.move_code(7)
    targets = {}
    for mode in ("input", "exact", "truth"):
        c = Controller(ROBOT_PARAMS, seed=0, coordinators="pass_through", coordinator_target=mode)
        targets[mode] = judge(c, c.wiring.nodes[3], percept, [chase_out, avoid_out])[0]
    assert targets["input"] == targets["exact"] == (avoid_out, trainer.ALL)
    assert targets["truth"] == (trainer.move_code(1), trainer.ALL)
    with pytest.raises(ParameterError, match="coordinator_target"):
        Controller(coordinator_target="vote")
    with pytest.raises(ParameterError, match="needs coordinators = 'selector'"):
        Controller(coordinators="pass_through", coordinator_target="choice")
    with pytest.raises(ParameterError, match="coordinators"):
        Controller(coordinators="vote")


def test_exact_coordinators_use_no_heading_tolerance():
    for mode, tolerance in (("exact", 0), ("input", 1)):
        c = Controller(ROBOT_PARAMS, seed=2, coordinators="pass_through",
                       coordinator_target=mode)
        for _ in range(150):
            r = c.step()
            for node in c.wiring.nodes[3:]:
                values = [int(v, 2) for v in r.inputs[node.name]]
                out = r.outputs[node.name]
                target = judge(c, node, r.percept, values)[0]
                expected = trainer.is_right(None if out is None else int(out, 2), target,
                                            tolerance)
                assert r.node_correct[node.name] == expected


def test_a_multiplexer_file_is_not_a_robot_experiment():
    with pytest.raises(ParameterError, match="not a robot experiment"):
        robot_experiment_from_dict({"environment": "multiplexer6", "rules": "1:1"})


@settings(max_examples=60, deadline=None)
@given(wiring=st.sampled_from(["hierarchical", "flat", "monolithic"]),
       coordinators=st.sampled_from(["selector", "pass_through"]),
       messages=st.lists(st.integers(0, 4095), min_size=1, max_size=6),
       data=st.data())
def test_the_node_functions_on_arrays_are_the_functions_on_each_int(wiring, coordinators,
                                                                     messages, data):
    """The lockstep run calls the node functions on (B,) arrays, a single step on ints:
    each array element must be exactly the int function's answer for that robot."""
    plans = node_plans(WIRINGS[wiring], coordinators, 12)
    b = len(messages)
    actions = {p.name: data.draw(st.lists(st.integers(-1, 15), min_size=b, max_size=b))
               for p in plans}
    outputs, choices, joined = {}, {}, {}
    for plan in plans:
        values, joined[plan.name] = node_input(plan, np.array(messages), outputs)
        outputs[plan.name], choices[plan.name] = node_output(
            plan, np.array(actions[plan.name]), values)
    for k, message in enumerate(messages):
        one = {}
        for plan in plans:
            values, joined_one = node_input(plan, message, one)
            assert joined_one == joined[plan.name][k]
            one[plan.name], choice = node_output(plan, actions[plan.name][k], values)
            assert one[plan.name] == outputs[plan.name][k]
            if plan.selector:
                assert choice == choices[plan.name][k]
                assert (choice == NO_OUTPUT) == (actions[plan.name][k] < 0)
        assert move(one[plans[-1].name]) == (None if one[plans[-1].name] < 0 else (
            one[plans[-1].name] >> 1, bool(one[plans[-1].name] & 1)))


def test_a_silent_node_reads_as_0000_and_a_selector_passes_its_choice():
    plans = node_plans(WIRINGS["hierarchical"], "selector", 12)
    c2 = plans[3]
    values, joined = node_input(c2, 0, {"chase": NO_OUTPUT, "avoid": 0b1011})
    assert values == [0, 0b1011] and joined == 0b00001011
    assert node_output(c2, 0b0111, values) == (0b1011, 1)
    assert node_output(c2, 0b0110, values) == (0, 0)
    assert node_output(c2, NO_OUTPUT, values) == (NO_OUTPUT, NO_OUTPUT)
    chase = plans[0]
    assert node_input(chase, 0b1010_0000_0001, {}) == ([0b1010], 0b1010)
    assert node_output(chase, 0b0110, [0b1010]) == (0b0110, NO_OUTPUT)
