"""The class the grading benchmark builds: answers filled in, right and wrong, and its
verdict count (the timing itself is a benchmark: no test depends on it)."""

from __future__ import annotations

from pathlib import Path

import nbformat

from dhlcs_edu.teaching.checking import exercise_cells
from dhlcs_edu.teaching.exercises import exercise, notebook_exercises
from dhlcs_edu.teaching.grading import bench
from dhlcs_edu.teaching.grading.gradebook import Row, Submission


def test_the_class_holds_right_and_wrong_answers_as_planned(tmp_path):
    notebooks = bench.select(["01", "03"])
    paths, plans = bench.build_class(tmp_path, notebooks, 3, untouched=False)
    assert len(paths) == 6 and {p.parent.name for p in paths} == {
        "student00", "student01", "student02"}
    kinds = set()
    for path, plan in zip(paths, plans, strict=True):
        nb = nbformat.read(path, as_version=4)
        cells = exercise_cells(nb)
        assert set(plan) == set(cells.values()) and plan
        for index, eid in cells.items():
            source = nb.cells[index].source
            if plan[eid] == "right":
                assert source == exercise(eid).solution_code
            else:
                assert source in exercise(eid).wrong_answers
            kinds.add(plan[eid])
    assert kinds == {"right", "wrong"}
    assert plans[0] != plans[3]  # students differ: the pattern shifts by student


def test_untouched_copies_are_the_shipped_notebooks(tmp_path):
    notebooks = bench.select(["02"])
    paths, plans = bench.build_class(tmp_path, notebooks, 1, untouched=True)
    assert paths[0].read_bytes() == notebooks[0].read_bytes() and plans == [{}]


def test_verdicts_off_names_a_wrong_verdict_either_way():
    value = next(e for e in notebook_exercises("01") if e.kind != "explain")
    sub = Submission(Path("student00/01_matching.ipynb"), rows=[
        Row(value.id, "correct", ""), Row("01.99", "correct", "")])
    assert bench.verdicts_off(sub, {value.id: "right"}) == []
    assert bench.verdicts_off(sub, {value.id: "wrong"}) == [
        f"student00/01_matching.ipynb {value.id}: wrong answer graded 'correct'"]
    sub.rows[0].status = "incorrect"
    assert bench.verdicts_off(sub, {value.id: "wrong"}) == []
    assert len(bench.verdicts_off(sub, {value.id: "right"})) == 1


def test_an_unknown_notebook_is_one_line():
    import pytest

    with pytest.raises(SystemExit, match="no notebook 42"):
        bench.select(["42"])
