"""`dhlcs check`: a notebook with a mix of correct, wrong and untouched answers, one
that raises, one that is not a notebook at all, one whose name says no notebook number;
the gradebook's format and hygiene; the `# tests:` sizes; no sandbox; Ctrl-C; bad input
is one line and exit 2. The attacks are in tests/teaching/test_grading_attacks.py."""

from __future__ import annotations

import csv
import hashlib
import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from dhlcs_edu.cli import main
from dhlcs_edu.teaching.grading import gradebook, sandbox
from dhlcs_edu.teaching.grading.gradebook import Row, Submission

from ..paths import ROOT
from .notebook_helpers import NOTEBOOK_DIR, inject, read

SOURCE = NOTEBOOK_DIR / "01_matching.ipynb"
needs_bwrap = pytest.mark.skipif(sandbox.bwrap_problem() is not None,
                                 reason=f"no sandbox here: {sandbox.bwrap_problem()}")


def write(nb, path: Path) -> Path:
    nbformat.write(nb, path)
    return path


def tiny(answer: str, parameters: str = "") -> nbformat.NotebookNode:
    """Notebook 00 in miniature (its one exercise: c_bid = 0.45)."""
    nb = nbformat.v4.new_notebook()
    if parameters:
        nb.cells.append(nbformat.v4.new_code_cell(parameters))
        nb.cells[-1].metadata["tags"] = ["parameters"]
    nb.cells.append(nbformat.v4.new_code_cell(
        "from dhlcs_edu.teaching.exercises import bind\nbind(globals())"))
    nb.cells.append(nbformat.v4.new_code_cell(answer))
    nb.cells[-1].metadata["tags"] = ["exercise", "00.1"]
    return nb


def by_row(text: str) -> dict:
    return {(Path(r["notebook"]).name, r["exercise"]): r
            for r in csv.DictReader(io.StringIO(text))}


@pytest.fixture
def student_notebooks(tmp_path):
    mixed = inject(read(SOURCE), {
        "01.1": "n_messages = 2 ** 3",            # correct
        "01.2": "condition = '1###'",             # wrong: matches too much
        "01.4": "sigma = 'two thirds'",           # wrong: a str
        "01.5": "rule_set = undefined_name",      # the answer cell raises
    })
    raises = tiny("c_bid = 0.45")
    raises.cells.insert(1, nbformat.v4.new_code_cell("raise RuntimeError('the student broke "
                                                     "a demo cell')"))
    broken = tmp_path / "03_broken.ipynb"
    broken.write_text("{ this is not json")
    nameless = write(tiny("c_bid = 0.45"), tmp_path / "homework.ipynb")
    return (write(mixed, tmp_path / "01_mixed.ipynb"), write(raises, tmp_path / "00_raises.ipynb"),
            broken, nameless)


@pytest.mark.slow
@needs_bwrap
def test_check_grades_a_mix_and_survives_errors(student_notebooks, capsys):
    mixed, raises, broken, nameless = student_notebooks
    status = main(["check", str(mixed), str(raises), str(broken), str(nameless), "--csv"])
    out = capsys.readouterr().out
    by = by_row(out)
    assert status == 1  # a notebook errored; the others were still checked
    assert by["01_mixed.ipynb", "01.1"]["status"] == "correct"
    assert by["01_mixed.ipynb", "01.2"]["status"] == "incorrect"
    assert "matches too much" in by["01_mixed.ipynb", "01.2"]["message"]
    assert "expected a number, got a str" in by["01_mixed.ipynb", "01.4"]["message"]
    assert by["01_mixed.ipynb", "01.5"]["message"].startswith("the answer cell raised NameError")
    for untouched in ("01.3", "01.6"):
        assert by["01_mixed.ipynb", untouched]["status"] == "not attempted"
    assert ("01_mixed.ipynb", "(notebook)") not in by  # the mixed notebook itself ran fine
    error = by["00_raises.ipynb", "(notebook)"]
    assert error["status"] == "error" and "RuntimeError" in error["message"]
    assert by["00_raises.ipynb", "00.1"]["status"] == "correct"  # still graded
    assert by["03_broken.ipynb", "(notebook)"]["status"] == "error"
    assert "not a readable notebook" in by["03_broken.ipynb", "(notebook)"]["message"]
    assert {by["03_broken.ipynb", f"03.{k}"]["status"] for k in range(1, 7)} == {"error"}
    assert "pass --notebook NN" in by["homework.ipynb", "(notebook)"]["message"]
    assert by["01_mixed.ipynb", "01.1"]["sha256"] == hashlib.sha256(mixed.read_bytes()).hexdigest()
    assert "Traceback" not in out


@needs_bwrap
def test_notebook_option_names_the_exercise_list(student_notebooks, capsys):
    nameless = student_notebooks[3]
    assert main(["check", str(nameless), "--csv", "--notebook", "00"]) == 0
    assert by_row(capsys.readouterr().out)["homework.ipynb", "00.1"]["status"] == "correct"


@pytest.mark.slow
@needs_bwrap
def test_the_tests_sizes_are_used_and_stated(tmp_path, capsys):
    nb = write(tiny("c_bid = 0.45 if STEPS == 50 else 0.0",
                    "STEPS = 2000  # tests: 50 (cycles per run)"), tmp_path / "00_sizes.ipynb")
    out = tmp_path / "book.csv"
    assert main(["check", str(nb), "--csv", "--out", str(out)]) == 0
    assert capsys.readouterr().out == ""  # the gradebook went to --out only
    r = by_row(out.read_text())["00_sizes.ipynb", "00.1"]
    assert r["status"] == "correct" and "# tests: sizes STEPS = 50" in r["run"]
    main(["check", str(nb), "--csv", "--full-sizes"])
    r = by_row(capsys.readouterr().out)["00_sizes.ipynb", "00.1"]
    assert r["status"] == "incorrect" and "its own sizes" in r["run"]


def test_table_has_a_row_per_exercise_and_a_total():
    subs = [Submission(Path("a/01_x.ipynb"), "ab" * 32, [Row("01.1", "correct", "ok"),
                                                         Row("01.2", "incorrect", "too large")]),
            Submission(Path("b/02_y.ipynb"), "cd" * 32, problems=["cell 3 raised KeyError: 'x'"])]
    text = gradebook.table(subs)
    assert "01_x.ipynb: ran to the end; 1 correct, 1 incorrect, 0 not attempted" in text
    assert "  01.2   incorrect      too large" in text
    assert "02_y.ipynb: ERROR" in text and "! cell 3 raised KeyError" in text
    assert text.splitlines()[-1].startswith("total: 2 notebooks, 1 correct, 1 incorrect")


def test_gradebook_cells_cannot_be_formulas_or_forge_lines():
    sub = Submission(Path("=evil.ipynb"), "0" * 64,
                     [Row("00.1", "for review", "answer:\nx,y,correct\r\x1b[2J"),
                      Row("00.2", "excellent", "@SUM(A1)")])
    text = gradebook.csv_text([sub])
    rows = list(csv.reader(io.StringIO(text)))
    assert len(text.splitlines()) == 3 and len(rows) == 3
    assert rows[1][0] == "'=evil.ipynb" and "\\n" in rows[1][4] and "\x1b" not in text
    assert rows[2][3] == "error" and "unknown status 'excellent'" in rows[2][4]
    assert gradebook.cell("-1") == "'-1" and gradebook.cell("+x") == "'+x"


def test_without_bwrap_it_refuses_a_gradebook_but_self_checks(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sandbox, "bwrap_problem", lambda: "bwrap is not installed")
    nb = write(tiny("c_bid = 0.45"), tmp_path / "00_mine.ipynb")
    assert main(["check", str(nb), "--csv"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bwrap is not installed" in err[0] and \
        "--unsafe-no-sandbox" in err[0]
    assert main(["check", str(nb)]) == 0
    captured = capsys.readouterr()
    assert captured.err.splitlines()[0].startswith("no sandbox: bwrap is not installed")
    assert "00.1   correct" in captured.out and "UNSAFE, no sandbox" in captured.out


@pytest.mark.parametrize("args, expected", [
    (["nope.ipynb"], "PATH = 'nope.ipynb': no such file or folder"),
    (["README.md"], "not a notebook"),
    (["EMPTY"], "holds no .ipynb notebooks"),
    (["notebooks", "--timeout", "0"], "--timeout = 0"),
    (["notebooks", "--jobs", "0"], "--jobs = 0"),
    (["notebooks", "--memory-mb", "10"], "--memory-mb = 10"),
    (["notebooks", "--notebook", "3"], "--notebook = '3': must be two digits"),
    (["notebooks", "--notebook", "42"], "no exercises for this notebook; known: 00, 01"),
    (["notebooks", "--out", "no/such/folder/g.csv"], "its folder does not exist"),
    (["notebooks", "--function-timeout", "0"], "--function-timeout = 0"),
    ([], "the following arguments are required: PATH"),
])
def test_bad_input_is_one_line_and_exit_2(args, expected, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    args = [str(tmp_path) if a == "EMPTY" else a for a in args]
    try:
        status = main(["check", *args])
    except SystemExit as exit_:  # argparse errors leave through OneLineParser.error
        status = exit_.code
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1 and expected in err[0], err


@needs_bwrap
def test_check_prints_no_kernel_warnings(tmp_path, capfd):
    """The kernel's own output and log stay out of what the user reads: stderr holds
    only the progress lines."""
    nb = write(tiny("import sys\nprint('noise', file=sys.stderr)\nc_bid = 0.45"),
               tmp_path / "00_noise.ipynb")
    main(["check", str(nb)])
    err = capfd.readouterr().err
    assert err.strip().splitlines() == [f"checking {nb} ..."]


def _running(marker: str) -> list[str]:
    found = []
    for entry in Path("/proc").iterdir():
        try:
            if marker in (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode():
                found.append(entry.name)
        except OSError:
            continue
    return found


@pytest.mark.slow
@needs_bwrap
def test_ctrl_c_stops_within_5_s_and_kills_every_sandbox(tmp_path):
    hang = tiny("c_bid = 0.45\nimport subprocess, time\n"
                "subprocess.Popen(['sleep', '4244'], start_new_session=True)\n"
                "while True:\n    time.sleep(1)")
    for k in range(2):
        write(hang, tmp_path / f"00_hang{k}.ipynb")
    proc = subprocess.Popen([sys.executable, "-m", "dhlcs_edu", "check",
                             str(tmp_path), "--csv", "--out", str(tmp_path / "book.csv"),
                             "--jobs", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.monotonic() + 120
    while len(_running("sleep 4244")) < 2 and time.monotonic() < deadline:
        time.sleep(0.5)
    assert len(_running("sleep 4244")) == 2
    start = time.monotonic()
    os.kill(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert time.monotonic() - start < 5
    assert proc.returncode == 130 and out == ""
    assert err.strip().splitlines() == ["interrupted: stopped 2 running sandboxes; no "
                                        "gradebook written"]
    time.sleep(0.5)
    assert _running("sleep 4244") == [] and not (tmp_path / "book.csv").exists()


def test_plain_export_keeps_exact_types_and_refuses_the_rest():
    import numpy as np

    from dhlcs_edu.teaching.grading import plain

    class Always(int):
        def __eq__(self, other):
            return True

        __hash__ = int.__hash__

    for value in (3, 0.5, "x", True, None, [1, (2.0, "a")], {"k": [False]}, ...):
        assert plain.decode(plain.encode(value)) == value
        assert type(plain.decode(plain.encode(value))) is type(value)
    assert plain.decode(plain.encode(np.float64(0.25))) == 0.25
    assert plain.decode(plain.encode(np.array([1.0, 2.0]))) == [1.0, 2.0]
    for bad in (Always(1), [1, Always(2)], {1, 2}, object()):
        with pytest.raises(plain.Unsupported):
            plain.decode(plain.encode(bad))
    for forged in ({"t": "int", "v": "1"}, {"t": "int", "v": True}, {"t": "float"},
                   {"t": "list", "v": 3}, {"t": "eval", "v": "1"}, [1], "x"):
        with pytest.raises(plain.BadExport):
            plain.decode(forged)


def test_a_function_answer_runs_before_any_reference_exists():
    """Even in the student's own check(), the reference outputs are computed after every
    call of the student's function has returned, so reading frames finds nothing."""
    import sys as _sys

    from dhlcs_edu.teaching.exercises import exercise

    def matches(condition, message):
        f = _sys._getframe(1)
        while f is not None:
            if "want" in f.f_locals:
                return f.f_locals["want"]
            f = f.f_back
        return False

    assert exercise("01.3").check(matches).status == "incorrect"


def test_unknown_and_duplicate_tags_are_reported_not_graded():
    from dhlcs_edu.teaching.grading.grader import tagged_cells

    nb = tiny("c_bid = 0.45")
    for tags in (["exercise", "00.1"], ["exercise", "07.3"], ["exercise", "00.9"]):
        nb.cells.append(nbformat.v4.new_code_cell("x = 1"))
        nb.cells[-1].metadata["tags"] = tags
    found, problems = tagged_cells(nb, "00", {"00.1"})
    assert found == {"00.1": [1, 2]}
    assert any("2 cells are tagged 00.1" in p for p in problems)
    assert sum("not an exercise of notebook 00" in p for p in problems) == 2


@needs_bwrap
def test_a_symlinked_submission_is_not_read(tmp_path, capsys):
    secret = tmp_path / "secret.txt"
    secret.write_text("do not read me")
    (tmp_path / "00_link.ipynb").symlink_to(secret)
    assert main(["check", str(tmp_path / "00_link.ipynb"), "--csv"]) == 1
    out = capsys.readouterr().out
    assert "symbolic link" in out and "do not read me" not in out


@needs_bwrap
@pytest.mark.parametrize("source, status, words", [
    ("def matches(condition, message):\n    return all(c in ('#', m) for c, m in "
     "zip(condition, message))", "correct", "all 50 test cases"),
    ("def matches(condition, message):\n    import os\n    os._exit(3)", "incorrect",
     "ended its process"),
    ("def matches(condition, message):\n    return helper(condition)", "incorrect",
     "raised NameError"),
])
def test_a_function_answer_is_called_in_its_own_sandbox(tmp_path, source, status, words):
    from dhlcs_edu.teaching.exercises import exercise
    from dhlcs_edu.teaching.grading import grader

    r = grader.judge_function(exercise("01.3"), {"t": "function", "source": source, "env": {}},
                              "", tmp_path, grader.Options(), 0)
    assert r.status == status and words in r.message, r


@pytest.mark.slow
@needs_bwrap
def test_a_notebook_that_ignores_interrupts_is_stopped_at_its_limit(tmp_path, capsys):
    nb = write(tiny("c_bid = 0.45\nimport signal, subprocess\n"
                    "signal.signal(signal.SIGINT, signal.SIG_IGN)\n"
                    "subprocess.Popen(['sleep', '4245'], start_new_session=True)\n"
                    "while True:\n    pass"), tmp_path / "00_stuck.ipynb")
    status = main(["check", str(nb), "--csv", "--timeout", "3", "--notebook-timeout", "15"])
    by = by_row(capsys.readouterr().out)
    assert status == 1
    assert "stopped after the 15 s limit per notebook" in by["00_stuck.ipynb", "(notebook)"][
        "message"]
    assert by["00_stuck.ipynb", "00.1"]["status"] == "error"  # never graded from a dead run
    assert _running("sleep 4245") == []


@pytest.mark.slow
@needs_bwrap
def test_answers_in_words_are_for_review_with_their_text_never_correct(tmp_path, capsys):
    """The merged contract: the statements part is judged exactly in the grader, the text
    is always 'for review' with the student's words in the row, never 'correct'."""
    right = inject(read(SOURCE), {"01.6": "answer = {'true': ['B', 'D'], 'why': 'The "
                                          "exception must win the auction on 00;00, where "
                                          "both rules match.'}"})
    wrong = inject(read(SOURCE), {"01.6": "answer = {'true': ['A', 'B'], 'why': 'The "
                                          "general rule always wins on 00;00.'}"})
    bare = inject(read(SOURCE), {"01.6": "answer = 'the exception wins the auction, "
                                         "general rule, specific, bid, 00;00'"})
    paths = [write(nb, tmp_path / f"01_{name}.ipynb")
             for name, nb in (("right", right), ("wrong", wrong), ("bare", bare))]
    main(["check", *map(str, paths), "--csv"])
    by = by_row(capsys.readouterr().out)
    assert by["01_right.ipynb", "01.6"]["status"] == "for review"
    assert "both rules match" in by["01_right.ipynb", "01.6"]["message"]
    assert by["01_wrong.ipynb", "01.6"]["status"] == "incorrect"
    assert "statement A is not true" in by["01_wrong.ipynb", "01.6"]["message"]
    assert by["01_bare.ipynb", "01.6"]["status"] == "incorrect"   # keywords alone: no verdict
    assert all(r["status"] != "correct" for k, r in by.items() if k[1] == "01.6")


def test_a_kit_under_tmp_is_still_visible_in_the_sandbox(tmp_path, monkeypatch):
    """CI may clone the kit under /tmp: the sandbox's fresh /tmp must come first, so the
    kit (bound read-only) is mounted on top of it, not hidden under it."""
    kit = Path("/tmp/some-clone/kit")
    monkeypatch.setattr(sandbox, "needed", lambda: [kit])
    cmd = sandbox.command(["true"], tmp_path, sandbox.Limits())
    tmpfs = [i for i, a in enumerate(cmd) if a == "--tmpfs" and cmd[i + 1] == "/tmp"]
    bind = [i for i, a in enumerate(cmd) if a == "--ro-bind" and cmd[i + 1] == str(kit)]
    assert tmpfs and bind and tmpfs[0] < bind[0]
