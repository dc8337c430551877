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


def _step_by_step(seed, steps, choose, tolerance):
    """A reference run written out step by step, as the kit first wrote it: the
    definition :func:`references.run_arrays` and the shared paths are checked against."""
    world = World(seed=np.random.default_rng(world_seed(seed)))
    out = {"final": np.zeros(steps, dtype=bool), "heading_error": np.zeros(steps, np.int8),
           "activity": np.zeros(steps, np.int8), "caught": np.zeros(steps, dtype=bool)}
    for t in range(steps):
        p = world.percept()
        correct, _ = trainer.correct_move(p)
        move = choose(p, correct)
        out["activity"][t] = trainer.ACTIVITIES.index(trainer.activity(p))
        before = world.catches
        world.step(move >> 1, bool(move & 1))
        out["final"][t] = trainer.is_right(move, (correct, trainer.ALL), tolerance)
        out["heading_error"][t] = trainer.heading_error(move, p)
        out["caught"][t] = world.catches != before
    return out


def _assert_same_run(got, want):
    assert list(got) == list(want)
    for key, array in want.items():
        assert got[key].dtype == array.dtype, key
        np.testing.assert_array_equal(got[key], array, err_msg=key)


@pytest.mark.parametrize("tolerance", [0, 1])
@pytest.mark.parametrize("policy", ["random", "perfect", "octant-off", "wrong"])
def test_a_reference_is_its_step_by_step_run(policy, tolerance):
    from dhlcs_edu.environments.robot import references

    rng = np.random.default_rng(np.random.SeedSequence(4, spawn_key=(1,)))
    want = _step_by_step(4, 400, lambda p, correct: references.policy_move(
        policy, correct, rng), tolerance)
    _assert_same_run(run_reference(policy, 4, 400, tolerance=tolerance), want)


def test_all_policies_of_a_seed_together_are_each_alone():
    from dhlcs_edu.environments.robot.references import run_references

    together = run_references(REFERENCES, 2, 500, tolerance=0)
    assert list(together) == list(REFERENCES)
    for policy in REFERENCES:
        _assert_same_run(together[policy], run_reference(policy, 2, 500, tolerance=0))
    assert together["lookup"]["final"] is not together["perfect"]["final"]  # own arrays


def test_a_lookup_robot_that_leaves_the_perfect_path_is_run_on_its_own(monkeypatch):
    """Where the lookup controller's move differs from the perfect one on the perfect
    robot's path, its own path is driven (here a table that never passes up escape)."""
    from dhlcs_edu.environments.robot import references

    real = references._tables

    def broken(path, wiring):
        tables = real(path, wiring)
        tables["coordinator3"] = dict.fromkeys(tables["coordinator3"], 0)
        return tables

    monkeypatch.setattr(references, "_tables", broken)
    tables = broken(references.drive(3, STEPS, None, references._perfect_move),
                    references.HIERARCHICAL)
    want = _step_by_step(3, STEPS, lambda p, _: references.lookup_move(
        tables, references.HIERARCHICAL, references.encode(p)), 0)
    got = references.run_references(("perfect", "lookup"), 3, STEPS, tolerance=0)
    _assert_same_run(got["lookup"], want)
    assert not want["final"].all()  # it did leave the path
    _assert_same_run(got["perfect"], run_reference("perfect", 3, STEPS, tolerance=0))


@pytest.mark.parametrize("wiring", ["hierarchical", "flat", "monolithic"])
def test_the_lookup_tables_count_every_step(wiring):
    """Per LCS and input: the trainer's most frequent answer over the perfect robot's
    steps, counted here one step at a time (ties: the smaller answer)."""
    from collections import Counter

    from dhlcs_edu.environments.robot import references
    from dhlcs_edu.environments.robot.hierarchy import WIRINGS

    w = WIRINGS[wiring]
    path = references.drive(5, 900, None, references._perfect_move)
    counts = {}
    for p in path.percepts:
        answers, inputs = references._right_outputs(w, p, references.encode(p))
        for name, answer in answers.items():
            counts.setdefault(name, {}).setdefault(inputs[name], Counter())[answer] += 1
    want = {name: {key: min(c, key=lambda a: (-c[a], a)) for key, c in table.items()}
            for name, table in counts.items()}
    got = references.lookup_tables(5, 900, wiring=w)
    assert got == want and all(list(got[n]) == list(want[n]) for n in want)
