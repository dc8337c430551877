"""The default experiment judges the trainer's exact heading (course notes 5.10)."""

import numpy as np
import pytest

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.references import REFERENCES, run_reference
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.compare import judged_text
from dhlcs_edu.experiments.robot import RobotExperiment, load_robot_experiment


def test_the_shipped_default_judges_exact_headings():
    shipped = load_robot_experiment("experiments/paper.toml")
    for exp in (RobotExperiment(), shipped):
        assert exp.heading_tolerance == 0
        assert exp.controller().tolerance == 0
        assert "exactly" in judged_text(exp)
    assert {"lookup", "octant-off", "wrong", "random", "perfect"} <= set(shipped.references)


def test_paper_toml_spells_out_the_library_defaults():
    """The files that take the defaults (architectures, paper_long) and paper.toml, which
    spells every value out, must describe the same robot."""
    shipped = load_robot_experiment("experiments/paper.toml")
    default = RobotExperiment()
    assert shipped.params == default.params
    for key in ("heading_tolerance", "reward_grades", "coordinators", "coordinator_target",
                "steps", "window", "final_window"):
        assert getattr(shipped, key) == getattr(default, key), key


@pytest.mark.parametrize("tolerance", [2, 3, 4, -1])
def test_a_tolerance_that_lets_a_90_degree_error_pass_is_refused(tolerance):
    with pytest.raises(ParameterError, match="tolerance"):
        load_robot_experiment("experiments/paper.toml", {"heading_tolerance": tolerance})


def test_the_half_reward_file_keeps_the_earlier_default():
    exp = load_robot_experiment("experiments/paper_half_reward.toml")
    assert exp.heading_tolerance == 1 and exp.reward_grades == (1.0, 0.5)
    assert exp.params.tax_life == 0.001 and exp.params.p_cover_hash == 0.33
    assert "45°" in judged_text(exp)


def test_the_printed_file_is_unchanged_by_the_new_defaults():
    exp = load_robot_experiment("experiments/paper_printed.toml")
    assert exp.heading_tolerance == 1 and exp.reward_grades == (1.0,)
    assert exp.params.tax_life == 0.001 and not exp.params.covering


def test_every_reference_but_the_two_ceilings_scores_far_below_on_exact_headings():
    perfect = run_reference("perfect", 1, 600, tolerance=0)
    for policy in REFERENCES:
        run = run_reference(policy, 1, 600, tolerance=0)
        exact = float((run["heading_error"] == 0).mean())
        if policy in ("perfect", "lookup"):
            assert exact == 1.0 and run["final"].all()
        else:
            assert exact < 0.2 and run["final"].mean() < 0.2
            assert run["caught"].sum() <= perfect["caught"].sum()


def test_an_off_by_one_rule_is_not_paid_by_default():
    """At tolerance 0 a move an octant off is judged wrong, so it is punished, never paid:
    it cannot be a resting point."""
    c = RobotExperiment().controller("baseline", 0)
    target = (trainer.move_code(3), trainer.ALL)
    assert not trainer.is_right(trainer.move_code(4), target, c.tolerance)
    assert trainer.is_right(trainer.move_code(3), target, c.tolerance)
    assert np.isclose(trainer.reward_for(trainer.move_code(3), target, c.reward_grades), 1.0)
