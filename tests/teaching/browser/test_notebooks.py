"""Every notebook in notebooks/, opened and run in JupyterLab in headless Chromium.

For each notebook: open it, Run All Cells, wait for the idle kernel, and check what the student
sees: no error or stderr output, every cell ran, every widget rendered as a widget (no text
repr, no "Error displaying widget"), no console error and no request off the machine. Where
`interactions.INTERACTIONS` has an entry for the notebook, its controls are then operated as a
person would and the visible output must change as it should. A screenshot of each notebook
after its interaction goes to out/browser/NAME.png.
"""

import pytest

from . import interactions, lab
from .conftest import NOTEBOOKS

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(300)]

NOTEBOOK_NAMES = sorted(path.stem for path in NOTEBOOKS.glob("*.ipynb"))


@pytest.mark.skipif(not NOTEBOOK_NAMES, reason="no notebooks in notebooks/ yet")
@pytest.mark.parametrize("name", NOTEBOOK_NAMES)
def test_notebook_in_browser(name, page, lab_server, console, screenshot_dir):
    notebook = lab.open_notebook(
        page, lab_server, f"notebooks/{name}.ipynb", NOTEBOOKS / f"{name}.ipynb"
    )
    lab.run_all_cells(notebook)
    assert lab.output_problems(notebook) == [], f"{name} after Run All Cells"
    assert console.problems() == [], f"{name} after Run All Cells"

    focus = None
    interact = interactions.INTERACTIONS.get(name)
    if interact is not None:
        focus = interact(page, notebook.panel)
        lab.wait_until_idle(notebook)
        assert lab.output_problems(notebook) == [], f"{name} after operating its widgets"
        assert console.problems() == [], f"{name} after operating its widgets"
    lab.screenshot(page, screenshot_dir / f"{name}.png", focus=focus)


def test_interactions_name_real_notebooks():
    """An interaction for a renamed or deleted notebook would silently never run."""
    assert set(interactions.INTERACTIONS) <= set(NOTEBOOK_NAMES)
