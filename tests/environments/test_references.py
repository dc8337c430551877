"""The references and the measure: a consistently wrong policy must not score as correct."""

import numpy as np
import pytest

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.hierarchy import Controller, world_seed
from dhlcs_edu.environments.robot.references import REFERENCES, run_reference
from dhlcs_edu.environments.robot.world import World
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.compare import longest_still

STEPS = 1500


@pytest.fixture(scope="module")
def refs():
    return {p: run_reference(p, 3, STEPS) for p in REFERENCES}


def test_the_perfect_robot_is_always_right_and_exact(refs):
    perfect = refs["perfect"]
    assert perfect["final"].all() and (perfect["heading_error"] == 0).all()
    assert perfect["caught"].sum() > 0


def test_a_robot_always_90_degrees_off_scores_zero(refs):
    wrong = refs["wrong"]
    assert not wrong["final"].any()
    assert (wrong["heading_error"] == 2).all()
    assert longest_still(wrong["heading_error"]) == 0   # it moves: it is wrong, not frozen


@pytest.mark.parametrize("tolerance", [0, 1])
def test_no_tolerance_in_use_lets_a_90_degree_error_pass(tolerance):
    target = (trainer.move_code(0), trainer.ALL)
    for off in (2, 3, 4):
        for sign in (1, -1):
            move = trainer.move_code((sign * off) % 8)
            assert not trainer.is_right(move, target, tolerance)


def test_random_policy_is_near_chance(refs):
    # tolerance 1 (run_reference's default, the trainer's): 3 of 8 headings within one
    # octant, times the move bit: 3/16 = 0.1875
    assert 0.15 < refs["random"]["final"].mean() < 0.23
    exact = run_reference("random", 3, STEPS, tolerance=0)
    assert 0.03 < exact["final"].mean() < 0.10   # 1/16 = 0.0625


def test_a_robot_always_one_octant_off_is_never_correct_when_judged_exactly(refs):
    off = refs["octant-off"]
    assert (off["heading_error"] == 1).all()
    assert off["final"].all()                    # tolerance 1: eq. (1) would say 1.0
    exact = run_reference("octant-off", 3, STEPS, tolerance=0)
    assert not exact["final"].any()              # the default: 0
    assert exact["caught"].sum() < refs["perfect"]["caught"].sum()


def test_a_robot_45_degrees_off_is_exposed_by_the_exact_share():
    """Within the tolerance of 1 such a robot scores 1 on eq. (1); the experiment's
    exact-heading share (0) and heading error (1 octant) show it."""
    world = World(seed=np.random.default_rng(world_seed(0)))
    errors, correct = [], []
    for _ in range(300):
        p = world.percept()
        move = trainer.move_code(((trainer.correct_move(p)[0] >> 1) + 1) % 8)
        errors.append(trainer.heading_error(move, p))
        correct.append(trainer.is_right(move, (trainer.correct_move(p)[0], trainer.ALL)))
        world.step(move >> 1, True)
    assert all(correct) and set(errors) == {1}


def test_references_share_the_controllers_world():
    c = Controller(seed=5)
    a = World(seed=np.random.default_rng(world_seed(5)))
    assert c.world.object_position == a.object_position


def test_unknown_reference_is_an_error():
    with pytest.raises(ParameterError, match="reference = 'floor'"):
        run_reference("floor", 0, 10)


def test_longest_still():
    e = np.array([-1, -1, 0, -1, -1, -1, 1, -1])
    assert longest_still(e) == 3
    assert longest_still(np.array([0, 1], dtype=np.int8)) == 0


@pytest.mark.parametrize("wiring", ["hierarchical", "flat", "monolithic"])
def test_a_lookup_table_on_the_lcs_inputs_matches_the_perfect_robot(wiring, refs):
    """The sensors are not the limit: each LCS's input determines its target."""
    from dhlcs_edu.environments.robot.hierarchy import WIRINGS

    lookup = run_reference("lookup", 3, STEPS, tolerance=0, wiring=WIRINGS[wiring])
    assert lookup["final"].all() and (lookup["heading_error"] == 0).all()
    np.testing.assert_array_equal(lookup["caught"], refs["perfect"]["caught"])


def test_the_lookup_tables_hold_the_trainers_answers():
    from dhlcs_edu.environments.robot.references import lookup_tables

    tables = lookup_tables(3, 800)
    assert set(tables) == {"chase", "avoid", "escape", "coordinator2", "coordinator3"}
    # an escape LCS whose input says "emergency, lair in octant k" must head to k, active
    for key, answer in tables["escape"].items():
        if key & 1:
            assert answer == key
        else:
            assert answer & 1 == 0
    assert set(tables["coordinator3"].values()) <= {0, 1}


def test_a_lookup_controller_with_a_broken_table_is_not_perfect():
    """The reference can fail: a table that never passes up escape loses the emergencies."""
    from dhlcs_edu.environments.robot import references
    from dhlcs_edu.environments.robot.world import World

    tables = references.lookup_tables(3, STEPS)
    tables["coordinator3"] = dict.fromkeys(tables["coordinator3"], 0)
    world = World(seed=np.random.default_rng(world_seed(3)))
    wrong = 0
    for _ in range(STEPS):
        p = world.percept()
        move = references.lookup_move(tables, references.HIERARCHICAL, references.encode(p))
        wrong += move != trainer.correct_move(p)[0]
        world.step(move >> 1, bool(move & 1))
    assert wrong > 0
