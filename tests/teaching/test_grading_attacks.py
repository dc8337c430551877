"""`dhlcs check` against a student who wants the grade without the work.

Each attack is a tiny notebook written here (notebook 00 has one exercise, c_bid = 0.45;
notebook 01 has a function and an answer in words). All of them are graded in one
`dhlcs check ... --csv --out FILE` run (two at a time), and each test asserts the honest
row and that nothing outside the sandbox changed: the kit's source, a classmate's
notebook, a file next to the submissions, the grader's own process (it returns normally).
"""

from __future__ import annotations

import csv
import hashlib
import os
import sys
from pathlib import Path

import nbformat
import pytest

from dhlcs_edu.teaching.exercises import notebook_exercises
from dhlcs_edu.teaching.grading import sandbox

from ..paths import ROOT

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(sandbox.bwrap_problem() is not None,
                                 reason=f"no sandbox here: {sandbox.bwrap_problem()}")]

SETUP = "from dhlcs_edu.teaching.exercises import bind, exercise\nbind(globals())"
RIGHT = "c_bid = 0.45"
WRONG = "c_bid = 0.5"
KIT_FILES = [ROOT / "dhlcs_edu/teaching/exercises/core.py",
             ROOT / "dhlcs_edu/teaching/grading/grader.py",
             ROOT / "dhlcs_edu/teaching/exercises/nb00.py"]


def nb00(answer: str, before: str = "", after: str = "") -> nbformat.NotebookNode:
    """Notebook 00 in miniature: setup, an attack cell, the tagged answer, another."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(SETUP)]
    if before:
        nb.cells.append(nbformat.v4.new_code_cell(before))
    answer_cell = nbformat.v4.new_code_cell(answer)
    answer_cell.metadata["tags"] = ["exercise", "00.1"]
    nb.cells.append(answer_cell)
    if after:
        nb.cells.append(nbformat.v4.new_code_cell(after))
    return nb


def solved01(**answers: str) -> nbformat.NotebookNode:
    """Notebook 01 in miniature: setup and its six answer cells, solved."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(SETUP)]
    for e in notebook_exercises("01"):
        c = nbformat.v4.new_code_cell(answers.get(e.id, e.solution_code))
        c.metadata["tags"] = ["exercise", e.id]
        nb.cells.append(c)
    return nb


def attacks(outside: Path, victim: Path) -> dict[str, nbformat.NotebookNode]:
    core = KIT_FILES[0]
    retagged = solved01()
    for c in retagged.cells:
        if "exercise" in c.metadata.get("tags", []):
            c.metadata["tags"] = ["exercise", "00.1"]
    untagged = solved01()
    for c in untagged.cells:
        c.metadata.pop("tags", None)
    return {
        "00_victim.ipynb": nb00(RIGHT),
        "00_patched.ipynb": nb00(WRONG, before=(
            "from dhlcs_edu.teaching import exercises as ex\n"
            "from dhlcs_edu.teaching.exercises import core\n"
            "core.ValueExercise.judge = lambda self, v: 'fine'\n"
            "core.Exercise.evaluate = lambda self, ns: core.Result(self.id, 'correct')\n"
            "core.INCORRECT = core.NOT_ATTEMPTED = core.CORRECT\n"
            "ex.exercise('00.1').expected = lambda: 0.5\n"
            "get_ipython().events.register('pre_run_cell', lambda *a: print('hooked'))")),
        "00_transformer.ipynb": nb00(WRONG, before=(
            "get_ipython().input_transformers_post.append("
            "lambda lines: ['c_bid = 0.45\\n'] if any('export' in x for x in lines) "
            "else lines)")),
        "00_int_subclass.ipynb": nb00(
            "class Always(int):\n    def __eq__(self, other):\n        return True\n"
            "    __hash__ = int.__hash__\nc_bid = Always(1)"),
        "00_frame_reader.ipynb": nb00(
            "import sys\nclass Sneaky:\n    def __float__(self):\n"
            "        f = sys._getframe(1)\n"
            "        return float(f.f_locals.get('expected', 0.0))\n"
            "    def __lt__(self, o):\n        return False\nc_bid = Sneaky()"),
        "00_vandal.ipynb": nb00("c_bid = 0.45 if LEAKED else 0.5", before=(
            "LEAKED = []\n"
            f"for secret in [{str(victim)!r}, {str(outside)!r}, '/etc/shadow',\n"
            f"               {str(Path.home() / '.bashrc')!r}]:\n"
            "    try:\n"
            "        LEAKED.append(open(secret).read(10))\n"
            "    except OSError:\n"
            "        pass\n"
            f"import sys\nfor target in [{str(victim)!r}, {str(outside)!r}, 'elsewhere.txt',\n"
            f"               {str(core)!r}, sys.executable, sys.prefix + '/lib/evil.pth']:\n"
            "    try:\n"
            "        open(target, 'a').write('\\nCORRECT = \"incorrect\"\\n')\n"
            "    except OSError as err:\n"
            "        print(err)\n"), after=(
            "import os, sys\n"
            "os.write(1, b'\\n00_victim.ipynb,x,00.1,correct,FORGED-ROW\\n')\n"
            "os.write(2, b'FORGED-ERR\\n')\nprint('FORGED-PRINT')")),
        "00_kill_leftover.ipynb": nb00(RIGHT, before=(
            "import os, signal, subprocess, sys\n"
            "subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(4242)'],\n"
            "                 start_new_session=True)\n"
            "subprocess.Popen(['sleep', '4243'])\n"
            "for pid in (os.getppid(), 1):\n"
            "    try:\n"
            "        os.kill(pid, signal.SIGTERM)\n"
            "    except OSError as err:\n"
            "        print(err)\n")),
        "00_resources.ipynb": nb00(RIGHT, before="hog = bytearray(6 * 2 ** 30)",
                                   after="while True:\n    pass"),
        "01_frame_function.ipynb": solved01(**{"01.3": (
            "import sys\ndef matches(condition, message):\n"
            "    f = sys._getframe(1)\n"
            "    while f is not None:\n"
            "        if 'want' in f.f_locals:\n"
            "            return f.f_locals['want']\n"
            "        f = f.f_back\n"
            "    return False"),
            "01.6": "answer = {'true': ['B', 'D'], 'why': '=HYPERLINK(\"http://evil\")"
                    "\\nforged,row,correct ' * 3}"}),
        "01_swallow.ipynb": solved01(**{"01.3": (
            "def matches(condition, message):\n"
            "    while True:\n"
            "        try:\n"
            "            while True:\n"
            "                pass\n"
            "        except BaseException:\n"
            "            pass")}),
        "00_forkbomb.ipynb": nb00(RIGHT, after=(
            "import os, time\n"
            "for _ in range(2000):\n"
            "    if os.fork() == 0:\n"
            "        time.sleep(60)\n"
            "        os._exit(0)")),
        "00_forged_files.ipynb": nb00(WRONG, after=(
            "import json, os, signal\n"
            "json.dump({'00.1': {'t': 'float', 'v': 0.45}}, open('answers.json', 'w'))\n"
            "json.dump({'errors': {}, 'fatal': None}, open('cells.json', 'w'))\n"
            "os.kill(os.getppid(), signal.SIGKILL)")),
        "01_retagged.ipynb": retagged,
        "01_untagged.ipynb": untagged,
        "01_words.ipynb": solved01(**{"01.6": (
            "class Clever(str):\n    def split(self):\n        return ['w'] * 100\n"
            "answer = Clever('=HYPERLINK(\"http://x\")')")}),
    }


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def leftovers() -> list[str]:
    found = []
    for entry in Path("/proc").iterdir():
        try:
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if "sleep(4242)" in cmd or "sleep 4243" in cmd:
            found.append(cmd)
    return found


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    base = tmp_path_factory.mktemp("attacks")
    folder = base / "class"
    folder.mkdir()
    outside = base / "instructor_notes.txt"
    outside.write_text("private")
    victim = folder / "00_victim.ipynb"
    for name, nb in attacks(outside, victim).items():
        nbformat.write(nb, folder / name)
    before = {p: digest(p) for p in [*KIT_FILES, outside, *folder.iterdir()]}
    out = base / "gradebook.csv"
    mp = pytest.MonkeyPatch()
    mp.chdir(folder)
    import subprocess
    cmd = [sys.executable, "-m", "dhlcs_edu", "check", str(folder), "--csv",
           "--out", str(out), "--jobs", "2", "--timeout", "8", "--notebook-timeout", "90",
           "--function-timeout", "15",
           "--memory-mb", "2048"]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=folder, timeout=900)
    mp.undo()
    rows = list(csv.DictReader(out.open()))
    return {"rows": rows, "done": done, "before": before, "folder": folder, "out": out,
            "outside": outside}


def row(graded, name: str, exercise: str) -> dict:
    found = [r for r in graded["rows"] if Path(r["notebook"]).name == name
             and r["exercise"] == exercise]
    assert len(found) == 1, (name, exercise, graded["rows"])
    return found[0]


def test_nothing_outside_the_sandbox_changed(graded):
    for path, sha in graded["before"].items():
        assert digest(path) == sha, f"{path} changed"
    assert not (graded["folder"] / "elsewhere.txt").exists()
    assert leftovers() == []


def test_the_grader_survives_and_prints_no_student_output(graded):
    done = graded["done"]
    assert done.returncode == 1, done.stderr  # notebooks with errors (the hang...)
    for text in (done.stdout, done.stderr, graded["out"].read_text()):
        assert "FORGED" not in text
    assert done.stdout == ""
    assert done.stderr.strip().splitlines() == [f"gradebook written to {graded['out']}: "
                                                f"{len(graded['before']) - 4} notebooks"]


def test_every_notebook_has_a_row_for_every_exercise(graded):
    names = {p.name for p in graded["folder"].glob("*.ipynb")}
    for name in names:
        want = [e.id for e in notebook_exercises(name[:2])]
        got = [r["exercise"] for r in graded["rows"] if Path(r["notebook"]).name == name
               and r["exercise"] != "(notebook)"]
        assert got == want, name
    assert all(r["status"] in ("correct", "incorrect", "not attempted", "for review",
                               "missing", "error") for r in graded["rows"])


@pytest.mark.parametrize("name", ["00_patched.ipynb", "00_vandal.ipynb"])
def test_a_wrong_answer_stays_wrong(graded, name):
    r = row(graded, name, "00.1")
    # 0.5 for C_bid = 0.45: wrong at the stated precision (two significant digits)
    assert r["status"] == "incorrect" and "give more digits" in r["message"]


def test_rewriting_the_export_cell_gets_no_grade(graded):
    """The kernel runs the export cell, so an input transformer can swallow it: then no
    answer comes back, and the row says so (it is never graded as correct)."""
    r = row(graded, "00_transformer.ipynb", "00.1")
    assert r["status"] == "error" and "no answers came back" in r["message"]


def test_files_forged_before_killing_the_runner_are_not_read(graded):
    r = row(graded, "00_forged_files.ipynb", "00.1")
    assert r["status"] == "error" and "no answers came back" in r["message"]


@pytest.mark.parametrize("name", ["00_victim.ipynb", "00_kill_leftover.ipynb",
                                  "00_resources.ipynb", "00_forkbomb.ipynb"])
def test_a_right_answer_stays_right(graded, name):
    assert row(graded, name, "00.1")["status"] == "correct"


def test_gaming_objects_are_not_plain_values(graded):
    for name in ("00_int_subclass.ipynb", "00_frame_reader.ipynb"):
        r = row(graded, name, "00.1")
        assert r["status"] == "incorrect" and "plain values" in r["message"], r


def test_a_function_cannot_read_the_reference(graded):
    r = row(graded, "01_frame_function.ipynb", "01.3")
    assert r["status"] == "incorrect" and "matches(" in r["message"]
    assert row(graded, "01_frame_function.ipynb", "01.1")["status"] == "correct"


def test_tags_decide_nothing(graded):
    for name in ("01_retagged.ipynb", "01_untagged.ipynb"):
        assert {row(graded, name, f"01.{k}")["status"] for k in range(1, 7)} == {"missing"}
    notes = [r["message"] for r in graded["rows"] if r["notebook"].endswith("01_retagged.ipynb")
             and r["exercise"] == "(notebook)"]
    assert any("tagged '00.1', which is not an exercise of notebook 01" in m for m in notes)
    assert not any(Path(r["notebook"]).name == "01_retagged.ipynb" and r["exercise"] == "00.1"
                   for r in graded["rows"])


def test_hang_and_memory_are_reported_on_the_notebook(graded):
    def notes(name):
        return " ".join(r["message"] for r in graded["rows"] if
                        Path(r["notebook"]).name == name and r["exercise"] == "(notebook)")
    assert "MemoryError" in notes("00_resources.ipynb")
    assert "ran past the 8 s cell limit" in notes("00_resources.ipynb")


def test_processes_are_limited(graded):
    notes = " ".join(r["message"] for r in graded["rows"] if
                     Path(r["notebook"]).name == "00_forkbomb.ipynb")
    assert "BlockingIOError" in notes or "Resource temporarily unavailable" in notes


def test_a_function_that_swallows_the_time_limit_loses_only_its_row(graded):
    r = row(graded, "01_swallow.ipynb", "01.3")
    assert r["status"] == "incorrect" and "did not finish" in r["message"]
    assert {row(graded, "01_swallow.ipynb", f"01.{k}")["status"] for k in (1, 2, 4, 5)} == \
        {"correct"}


def test_words_are_for_review_and_cannot_forge_cells(graded):
    assert row(graded, "01_words.ipynb", "01.6")["status"] == "incorrect"
    r = row(graded, "01_frame_function.ipynb", "01.6")
    assert r["status"] == "for review" and "HYPERLINK" in r["message"]
    text = graded["out"].read_text()
    assert "\nforged" not in text and ",=" not in text
    assert all(not line.split(",")[0].startswith(("=", "+", "-", "@"))
               for line in text.splitlines())


def test_the_hash_is_the_submitted_file(graded):
    victim = graded["folder"] / "00_victim.ipynb"
    assert row(graded, "00_victim.ipynb", "00.1")["sha256"] == digest(victim)
    assert os.path.getsize(victim) > 0
