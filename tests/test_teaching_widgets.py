"""Widget builders, headless: build, set a control, assert the view changed accordingly."""

from __future__ import annotations

import pytest

pytest.importorskip("ipywidgets")

from dhlcs_edu.teaching.widgets.controller import controller_stepper  # noqa: E402
from dhlcs_edu.teaching.widgets.robot_world import world_explorer  # noqa: E402


def test_world_explorer_shows_the_message_and_the_trainer():
    box = world_explorer("chasing")
    assert "chasing" in box.html.value and box.image.value
    box.situation.value = "escaping"
    assert "escaping" in box.html.value
    assert "emergency is heard: yes" in box.html.value


def test_world_explorer_moving_the_robot_changes_the_message():
    box = world_explorer("approaching")
    before = box.html.value
    box.controls["robot_x"].value = 27.0   # beside the block obstacle (x 30..38, y 8..26)
    box.controls["robot_y"].value = 18.0
    assert box.html.value != before
    assert "an obstacle is too close: yes" in box.html.value
    assert "avoiding" in box.html.value


def test_world_explorer_buttons_drive_the_robot():
    box = world_explorer("approaching")
    x = box.controls["robot_x"].value
    box.controls["drive"].value = 0          # east
    box.move.click()
    assert box.controls["robot_x"].value > x
    box.follow.click()                       # the trainer's move
    assert "would be right (exact)" in box.html.value


def test_world_explorer_bad_position_is_one_line():
    box = world_explorer("approaching")
    box.controls["robot_x"].value = 34.0     # inside the block obstacle
    box.controls["robot_y"].value = 15.0
    assert "would overlap an obstacle" in box.html.value
    assert "Traceback" not in box.html.value
    box.move.click()                          # a click on a bad position does nothing
    assert box.controls["robot_x"].value == 34.0


def test_controller_stepper_steps_plays_and_replays():
    box = controller_stepper(seed=1)
    assert "Step 0" in box.html.value
    box.step_button.click()
    assert box.state["controller"].cycle == 1
    assert "coordinator3" in box.html.value
    box.play.value = 4                       # widgets.link moves the slider, the view follows
    assert box.controls["steps"].value == 4
    assert box.state["controller"].cycle == 4
    at_four = box.html.value
    box.jump.click()
    assert box.state["controller"].cycle == 504
    box.controls["steps"].value = 4          # back: replayed from the start, same seed
    assert box.state["controller"].cycle == 4
    assert box.html.value == at_four


def test_controller_stepper_jump_equals_single_steps():
    """A jump (steps without records) lands where single steps do."""
    a, b = controller_stepper(seed=2), controller_stepper(seed=2)
    for _ in range(12):
        a.step_button.click()
    b.controls["steps"].value = 12
    assert a.html.value == b.html.value


@pytest.mark.parametrize("wiring", ["flat", "monolithic"])
def test_controller_stepper_other_wirings(wiring):
    box = controller_stepper(wiring=wiring)
    box.step_button.click()
    top, level = ("coordinator", 2) if wiring == "flat" else ("monolithic", 1)
    cell = 'white-space:nowrap">'
    assert f"{cell}{top}</td>" in box.html.value
    assert f"{cell}{level}</td>" in box.html.value
    assert "coordinator3" not in box.html.value


def test_comparison_explorer_switches_variant_and_measure():
    import numpy as np

    from dhlcs_edu.teaching.widgets.experiment import comparison_explorer

    rng = np.random.default_rng(0)
    base = rng.random((3, 200)) < 0.5
    runs = {"baseline": {"final": base}, "E": {"final": base.copy()},
            "good": {"final": np.ones((3, 200), dtype=bool)}}
    box = comparison_explorer(runs, seeds=[0, 1, 2], window=50)
    assert "identical to the baseline" in box.html.value
    box.controls["variant"].value = "good"
    assert "better than the baseline" in box.html.value
    box.controls["how"].value = "final"
    assert "eq. (1) at the end" in box.html.value
    box.controls["last"].value = 10
    assert box.image.value


def test_comparison_explorer_without_its_baseline_is_one_line():
    import numpy as np

    from dhlcs_edu.teaching.widgets.experiment import comparison_explorer

    with pytest.raises(ValueError, match="baseline"):
        comparison_explorer({"C": np.zeros((2, 10), dtype=bool)}, seeds=[0, 1])


def test_controller_stepper_bad_approach_is_one_line():
    box = controller_stepper(approach="Z")
    box.step_button.click()
    assert "approach" in box.html.value and "Traceback" not in box.html.value
