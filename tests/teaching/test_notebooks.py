"""Every notebook in notebooks/ runs top to bottom headless, as committed (every
exercise "not attempted") and with every reference solution injected into its
answer cell (every exercise "correct"). Generic over notebooks/*.ipynb, so a new
notebook is covered by adding the file."""

from __future__ import annotations

import re

import nbformat
import pytest

from dhlcs_edu.teaching.checking import exercise_cells, grade_variants
from dhlcs_edu.teaching.exercises import exercise, notebook_exercises

from ..paths import ROOT
from .notebook_helpers import NOTEBOOKS, inject, read, with_test_parameters

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")
TIMEOUT = 60
IDS = [p.name for p in NOTEBOOKS]


def test_clean_strips_outputs_and_widget_state_but_keeps_tags(tmp_path):
    from dhlcs_edu.teaching.clean import clean

    nb = read(NOTEBOOKS[1])
    code = next(c for c in nb.cells if c.cell_type == "code")
    code.outputs = [nbformat.v4.new_output("stream", text="x")]
    code.execution_count = 3
    nb.metadata["widgets"] = {"state": {}}
    tags = [c.metadata.get("tags") for c in nb.cells]
    assert clean(nb) and not clean(nb)
    assert code.outputs == [] and code.execution_count is None and "widgets" not in nb.metadata
    assert [c.metadata.get("tags") for c in nb.cells] == tags


def test_test_parameters_are_substituted():
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        "SEED = 0\nSTEPS = 2000  # tests: 50 (the run length)\nKEEP = 3  # not for tests",
        metadata={"tags": ["parameters"]})])
    assert with_test_parameters(nb).cells[0].source == "SEED = 0\nSTEPS = 50\nKEEP = 3  # not for tests"


def test_there_are_notebooks():
    assert len(NOTEBOOKS) >= 5  # 00-04 now; later authors add 05-10


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_committed_without_outputs(path):
    nb = read(path)
    dirty = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"
             and (c.get("outputs") or c.get("execution_count") is not None)]
    assert dirty == [], (f"cells {dirty} have outputs: run "
                         "uv run python -m dhlcs_edu.teaching.clean on the notebook")
    assert "widgets" not in nb.metadata, "saved widget state: run dhlcs_edu.teaching.clean"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_structure(path):
    """Title, objectives, prerequisites, time first; a `parameters` cell; a summary and a
    course note at the end; every answer cell holds exactly its exercise's starter."""
    nb = read(path)
    first, last = nb.cells[0].source, nb.cells[-1].source
    assert first.startswith("# ") and path.name[:2] in first.splitlines()[0]
    for word in ("Learning objectives", "Prerequisites", "Time"):
        assert word in first, f"the first cell lacks {word!r}"
    assert any("parameters" in c.metadata.get("tags", []) for c in nb.cells)
    assert "Summary" in last and "course_notes/" in last
    for note in re.findall(r"course_notes/[\w.-]+\.md", first + last):
        assert (ROOT / note).is_file(), f"{note} does not exist"
    assert f"course_notes/nb{path.name[:2]}_" in last, "point to the notebook's own note"
    cells = exercise_cells(nb)
    number = path.name[:2]
    assert sorted(cells.values()) == sorted(e.id for e in notebook_exercises(number)), \
        "the notebook's answer cells and the registered exercises differ"
    for index, exercise_id in cells.items():
        assert nb.cells[index].source.strip() == exercise(exercise_id).starter.strip(), \
            f"{exercise_id}: the answer cell drifted from the exercise's starter"
    if number != "00":
        assert len(cells) >= 2, "every notebook from 01 on has at least two exercises"
    order = [int(e.split(".")[1]) for e in cells.values()]
    assert order == sorted(order), f"the exercises appear out of order: {list(cells.values())}"
    for index, exercise_id in cells.items():
        ex = exercise(exercise_id)
        if ex.kind == "explain":
            assert ex.statements_text() in nb.cells[index - 1].source, \
                f"{exercise_id}: the cell above the answer must list the statements"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_runs_untouched_and_with_solutions(path):
    """Top to bottom twice in one kernel: as committed (every exercise "not attempted")
    and with every reference solution in its answer cell (every exercise "correct")."""
    untouched = with_test_parameters(read(path), path.name)
    solved = with_test_parameters(read(path), path.name)
    answers = {eid: exercise(eid).solution_code for eid in exercise_cells(solved).values()}
    inject(solved, answers)
    as_is, with_solutions = grade_variants([untouched, solved], path, TIMEOUT)
    assert as_is.error is None, as_is.error
    assert as_is.rows, "no exercise was graded"
    assert {r.status for r in as_is.rows} == {"not attempted"}, as_is.rows
    assert with_solutions.error is None, with_solutions.error
    wrong = [r for r in with_solutions.rows if r.status != (
        "for review" if exercise(r.exercise).kind == "explain" else "correct")]
    assert wrong == [], wrong


def test_the_paper_is_cited_in_full_where_the_kit_introduces_it():
    """Authors' full names, the title and the pointer to the bibliography, in the README,
    the start notebook and the notes' reading guide; 00.1 is answerable from the notes."""
    title = "Enhancement Approaches for Supporting Default Hierarchies Formation for Robot"
    texts = {"README.md": (ROOT / "README.md").read_text(),
             "course_notes/README.md": (ROOT / "course_notes/README.md").read_text(),
             "notebook 00": read(NOTEBOOKS[0]).cells[0].source}
    for where, text in texts.items():
        flat = " ".join(text.split())
        assert "Saeed Mohammed Baneamoon" in flat and "Rosalina Abdul Salam" in flat, where
        assert title in flat and "bibliography.md" in flat, where
    bibliography = (ROOT / "course_notes/bibliography.md").read_text()
    assert title in " ".join(bibliography.split()) and "Universiti Sains Malaysia" in bibliography
    symbols = (ROOT / "course_notes/01_classifier_system.md").read_text()
    assert "**C_bid = 0.45**" in symbols and "The symbols" in symbols


@pytest.mark.parametrize(("number", "widget", "after"), [
    ("03", "tax_explorer(", "03.5"), ("04", "bucket_brigade_explorer(", "04.4")])
def test_an_explorer_that_shows_an_answer_comes_after_its_exercise(number, widget, after):
    nb = read(next(p for p in NOTEBOOKS if p.name.startswith(number)))
    cells = exercise_cells(nb)
    answer = next(i for i, e in cells.items() if e == after)
    shown = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and widget in c.source]
    assert shown and min(shown) > answer
