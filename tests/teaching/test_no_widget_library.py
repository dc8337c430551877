"""The exercise registry, the checker and the gradebook judge answers without a widget
or plotting library: each is imported, and every exercise's solution judged, in a fresh
interpreter, which must not have loaded ipywidgets, matplotlib or textual.

(The static import scan of tests/test_core_boundaries.py covers the lessons too; this
test also sees what an import pulls in indirectly and what a check imports lazily.)
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

WIDGET_LIBRARIES = ("ipywidgets", "matplotlib", "textual", "IPython")
KIT = Path(__file__).resolve().parents[2]


def loaded_after(code: str) -> list[str]:
    """The widget and plotting libraries loaded after ``code`` ran in a fresh interpreter."""
    probe = (f"{code}\nimport json, sys\n"
             f"print(json.dumps([m for m in {WIDGET_LIBRARIES!r} if m in sys.modules]))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=KIT)
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("module", [
    "dhlcs_edu.teaching.exercises",
    "dhlcs_edu.teaching.checking",
    "dhlcs_edu.teaching.grading.gradebook",
    "dhlcs_edu.teaching.grading.grader",
    "dhlcs_edu.teaching.grading.plain",
    "dhlcs_edu.teaching.grading.sandbox",
    "dhlcs_edu.teaching.lessons.matching",
    "dhlcs_edu.teaching.lessons.robot_world",
    "dhlcs_edu.teaching.lessons.experiment",
    "dhlcs_edu.teaching.lessons.default_hierarchy",
    "dhlcs_edu.cli",
])
def test_import_loads_no_widget_library(module):
    assert loaded_after(f"import {module}") == []


def test_judging_every_solution_loads_no_widget_library():
    """Every check the gradebook runs outside the sandbox (expected values, rule sets on
    every message, reference functions), and the `dhlcs check` command line parser."""
    code = (
        "import contextlib, io\n"
        "from dhlcs_edu.cli import main\n"
        "from dhlcs_edu.teaching.exercises import all_exercises\n"
        "from dhlcs_edu.teaching.grading import grader\n"
        "with contextlib.redirect_stdout(io.StringIO()) as out, "
        "contextlib.suppress(SystemExit):\n"
        "    main(['check', '--help'])\n"
        "assert '--unsafe-no-sandbox' in out.getvalue(), out.getvalue()\n"
        "exercises = all_exercises()\n"
        "assert len(exercises) > 40, len(exercises)\n"
        "for ex in exercises:\n"
        "    r = ex.check_source(ex.solution_code)\n"
        "    assert r.status in ('correct', 'for review'), (ex.id, r)\n"
        "    for wrong in ex.wrong_answers:\n"
        "        ex.check_source(wrong)\n")
    assert loaded_after(code) == []


def test_the_probe_sees_a_widget_library():
    assert "ipywidgets" in loaded_after("import dhlcs_edu.teaching.widgets.matching")


WIDGET_MODULES = ["matching", "auction", "taxes", "bucket_brigade", "cycle", "ga",
                  "default_hierarchy", "approaches", "robot_world", "controller", "experiment"]


@pytest.mark.parametrize("topic", WIDGET_MODULES)
def test_a_widget_module_only_wires_its_lesson(topic):
    """A name a widget module re-exports (for notebooks copied before the split) is the
    lesson's own object, not a second copy; what it defines itself is a builder."""
    import importlib
    import inspect

    widget = importlib.import_module(f"dhlcs_edu.teaching.widgets.{topic}")
    lesson = importlib.import_module(f"dhlcs_edu.teaching.lessons.{topic}")
    for name in getattr(widget, "__all__", []):
        value = getattr(widget, name)
        if getattr(value, "__module__", None) == widget.__name__:
            continue
        owner = lesson if hasattr(lesson, name) else importlib.import_module(
            "dhlcs_edu.teaching.lessons")
        assert getattr(owner, name) is value, name
    own = [n for n, v in vars(widget).items()
           if inspect.isfunction(v) and v.__module__ == widget.__name__]
    assert own and all(n.endswith(("_explorer", "_stepper")) for n in own), own
