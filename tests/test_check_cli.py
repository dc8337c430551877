"""`dhlcs check`: a notebook with a mix of correct, wrong and untouched answers, one
that raises, one that is not a notebook at all; bad input is one line and exit 2."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import nbformat
import pytest
from notebook_helpers import NOTEBOOK_DIR, inject, read

from dhlcs_edu.experiments.cli import main
from dhlcs_edu.teaching.checking import ExerciseRow, NotebookReport, table

SOURCE = NOTEBOOK_DIR / "01_matching.ipynb"


def write(nb, path: Path) -> Path:
    nbformat.write(nb, path)
    return path


@pytest.fixture
def student_notebooks(tmp_path):
    mixed = inject(read(SOURCE), {
        "01.1": "n_messages = 2 ** 3",            # correct
        "01.2": "condition = '1###'",             # wrong: matches too much
        "01.4": "sigma = 'two thirds'",           # wrong: a str
        "01.5": "rule_set = undefined_name",      # the answer cell raises
    })
    raises = read(SOURCE)
    code = [i for i, c in enumerate(raises.cells) if c.cell_type == "code"]
    raises.cells[code[3]].source = "raise RuntimeError('the student broke a demo cell')"
    inject(raises, {"01.1": "n_messages = 8"})
    broken = tmp_path / "03_broken.ipynb"
    broken.write_text("{ this is not json")
    return write(mixed, tmp_path / "01_mixed.ipynb"), write(raises, tmp_path / "02_raises.ipynb"), broken


def test_check_grades_a_mix_and_survives_errors(student_notebooks, capsys):
    mixed, raises, broken = student_notebooks
    status = main(["check", str(mixed), str(raises), str(broken), "--csv"])
    out = capsys.readouterr().out
    rows = list(csv.DictReader(io.StringIO(out)))
    by = {(Path(r["notebook"]).name, r["exercise"]): r for r in rows}
    assert status == 1  # a notebook errored; the others were still checked
    assert by["01_mixed.ipynb", "01.1"]["status"] == "correct"
    assert by["01_mixed.ipynb", "01.2"]["status"] == "incorrect"
    assert "matches too much" in by["01_mixed.ipynb", "01.2"]["message"]
    assert "expected a number, got a str" in by["01_mixed.ipynb", "01.4"]["message"]
    assert by["01_mixed.ipynb", "01.5"]["message"].startswith("the answer cell raised NameError")
    for untouched in ("01.3", "01.6"):
        assert by["01_mixed.ipynb", untouched]["status"] == "not attempted"
    assert ("01_mixed.ipynb", "-") not in by  # the mixed notebook itself ran fine
    error = by["02_raises.ipynb", "-"]
    assert error["status"] == "error" and "RuntimeError" in error["message"]
    assert by["02_raises.ipynb", "01.1"]["status"] == "correct"  # still graded
    assert by["03_broken.ipynb", "-"]["status"] == "error"
    assert "not a readable notebook" in by["03_broken.ipynb", "-"]["message"]
    assert "Traceback" not in out


def test_table_has_a_row_per_exercise_and_a_total():
    reports = [NotebookReport(Path("a/01_x.ipynb"), [ExerciseRow("01.1", "correct", "ok"),
                                                      ExerciseRow("01.2", "incorrect", "too large")]),
               NotebookReport(Path("b/02_y.ipynb"), error="cell 3 raised KeyError: 'x'")]
    text = table(reports)
    assert "01_x.ipynb: ran to the end; 1 correct, 1 incorrect, 0 not attempted" in text
    assert "  01.2   incorrect      too large" in text
    assert "02_y.ipynb: ERROR: cell 3 raised KeyError" in text
    assert text.splitlines()[-1].startswith("total: 2 notebooks, 1 correct, 1 incorrect")


@pytest.mark.parametrize("args, expected", [
    (["nope.ipynb"], "PATH = 'nope.ipynb': no such file or folder"),
    (["README.md"], "not a notebook"),
    (["EMPTY"], "holds no .ipynb notebooks"),
    (["notebooks", "--timeout", "0"], "--timeout = 0"),
    ([], "the following arguments are required: PATH"),
])
def test_bad_input_is_one_line_and_exit_2(args, expected, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(Path(__file__).resolve().parent.parent)
    args = [str(tmp_path) if a == "EMPTY" else a for a in args]
    try:
        status = main(["check", *args])
    except SystemExit as exit_:  # argparse errors leave through OneLineParser.error
        status = exit_.code
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1 and expected in err[0], err


def test_check_prints_no_kernel_warnings(student_notebooks, capfd):
    """The kernel's own log (ipykernel warns about its local TCP sockets) stays out of
    what a student reads: stderr holds only the progress lines."""
    mixed, _, _ = student_notebooks
    main(["check", str(mixed)])
    err = capfd.readouterr().err
    assert "WARNING" not in err and "IPKernelApp" not in err
    assert err.strip().startswith("checking ")
