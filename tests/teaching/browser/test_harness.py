"""The browser harness tested on its own fixture notebooks (tests/teaching/browser/fixtures/).

`widgets_fixture.ipynb` must pass every check, and each control must work when operated;
`broken_fixture.ipynb` breaks each check once, and the checks must say so.
"""

import re

import pytest
from playwright.sync_api import expect

from . import lab
from .conftest import FIXTURES

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(300)]


def test_fixture_widgets_render_and_respond(page, lab_server, console, screenshot_dir):
    notebook = lab.open_notebook(
        page, lab_server, "fixtures/widgets_fixture.ipynb", FIXTURES / "widgets_fixture.ipynb"
    )
    lab.run_all_cells(notebook)
    assert lab.output_problems(notebook) == []
    assert lab.widget_count(notebook) == 4  # VBox, HBox, HBox, Output
    panel = notebook.panel

    # Slider: two key presses move it from 3 to 5, and the interactive output follows.
    n = lab.slider(panel, "n")
    expect(lab.slider_readout(n)).to_have_text("3")
    expect(panel.get_by_text("square: 9")).to_be_visible()
    lab.press_slider(n, "ArrowRight", times=2)
    expect(lab.slider_readout(n)).to_have_text("5")
    expect(panel.get_by_text("square: 25")).to_be_visible(timeout=lab.CHANGE_TIMEOUT_MS)

    # Dragging it to the far right gives the maximum.
    lab.drag_slider(n, 1.0)
    expect(lab.slider_readout(n)).to_have_text("10")
    expect(panel.get_by_text("square: 100")).to_be_visible(timeout=lab.CHANGE_TIMEOUT_MS)

    # Button: each click runs the Python callback once.
    add_one = lab.button(panel, "Add one")
    add_one.click()
    expect(panel.get_by_text("clicks: 1")).to_be_visible(timeout=lab.CHANGE_TIMEOUT_MS)
    add_one.click()
    expect(panel.get_by_text("clicks: 2")).to_be_visible(timeout=lab.CHANGE_TIMEOUT_MS)

    # Play: the linked slider and the output advance on their own.
    step = lab.slider(panel, "step")
    lab.play_button(panel.locator(".jp-CodeCell").nth(2)).click()
    expect(lab.slider_readout(step)).not_to_have_text("0", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(panel.get_by_text(re.compile(r"step: ([3-9]|1\d|20)\b"))).to_be_visible(
        timeout=lab.CHANGE_TIMEOUT_MS
    )
    lab.screenshot(page, screenshot_dir / "fixture_widgets.png", focus=step)
    assert lab.output_problems(notebook) == []
    assert console.problems() == []


def test_checks_catch_what_is_broken(page, lab_server, console):
    notebook = lab.open_notebook(
        page, lab_server, "fixtures/broken_fixture.ipynb", FIXTURES / "broken_fixture.ipynb"
    )
    lab.run_all_cells(notebook)
    problems = "\n".join(lab.output_problems(notebook))
    assert "code cell 1" not in problems  # the one working widget passes
    assert "code cell 2 shows a widget as text: IntSlider(value=2" in problems
    assert 'code cell 3 shows "Error displaying widget"' in problems
    assert "code cell 6 shows an error" in problems and "ZeroDivisionError" in problems
    assert "code cell 7 did not run" in problems
    # The Javascript output logged an error: the console log has it.
    assert any("broken_fixture: an error from the notebook" in e for e in console.errors)
    # The image from example.com was never fetched, and the attempt was recorded.
    assert set(console.external_requests) == {"http://example.com/tracker.png"}
    assert lab.WIDGET_REPR.search("interactive(children=(IntSlider(value=3),))")
    assert not lab.WIDGET_REPR.search("square: 9")
