"""``dhlcs check PATH...``: the command line, and in-kernel grading for the kit's tests.

``dhlcs check`` (:func:`cmd_check`) grades with :mod:`dhlcs_edu.teaching.grading`: each
notebook runs in a bubblewrap sandbox, its kernel only exports the answers as plain
data, and the verdicts are computed outside it, one row per exercise of the
instructor's list (``docs/grading.md``).

The older functions below (:func:`grade`, :func:`grade_variants`, :func:`report_line`)
grade *inside* the kernel, as a student's own ``check()`` does: the notebook tests use
them to run the shipped notebooks with injected answers quickly. They trust the
notebook, so they are not for grading other people's work.

Exit status of ``dhlcs check``: 0 when every notebook ran, 1 when one or more errored,
2 for bad input (a path that does not exist, a file that is not ``.ipynb``, a folder
with no notebooks), reported in one line by ``dhlcs``; 130 on Ctrl-C.

This module imports only the standard library at import time, so the ``dhlcs``
command line stays light; nbclient is imported when a notebook runs.
"""

from __future__ import annotations

import csv
import io
import json
import re
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from dhlcs_edu.errors import ParameterError

MARKER = "DHLCS-CHECK-RESULTS "
EXERCISE_TAG = "exercise"
ID_TAG = re.compile(r"^\d\d\.\d+$")
STATUSES = ("correct", "incorrect", "not attempted", "for review")
"""``for review``: an answer in words (a person reads it; never counted as correct)."""
DEFAULT_TIMEOUT = 120
"""Seconds a single cell may run before the notebook counts as errored."""

_REPORT_CELL = """\
from dhlcs_edu.teaching.checking import report_line as _dhlcs_report_line
print(_dhlcs_report_line(globals(), {ids!r}))
"""


@dataclass
class ExerciseRow:
    exercise: str
    status: str
    message: str


@dataclass
class NotebookReport:
    """The outcome for one notebook: ``error`` is None when it ran to the end."""

    path: Path
    rows: list[ExerciseRow] = field(default_factory=list)
    error: str | None = None

    def count(self, status: str) -> int:
        return sum(r.status == status for r in self.rows)


def exercise_cells(nb) -> dict[int, str]:
    """Cell index -> exercise id, for cells tagged ``exercise`` and an id like ``03.2``."""
    found = {}
    for i, cell in enumerate(nb.cells):
        tags = cell.get("metadata", {}).get("tags", [])
        if EXERCISE_TAG in tags:
            ids = [t for t in tags if ID_TAG.match(t)]
            if ids:
                found[i] = ids[0]
    return found


def report_line(namespace: dict, ids: list[str]) -> str:
    """Run inside the kernel: grade every exercise id against ``namespace``."""
    from dhlcs_edu.teaching.exercises import exercise, notebook_exercises

    wanted = list(dict.fromkeys(ids))
    for number in sorted({i.split(".")[0] for i in ids}):
        wanted += [e.id for e in notebook_exercises(number) if e.id not in wanted]
    results = []
    for exercise_id in wanted:
        try:
            r = exercise(exercise_id).evaluate(namespace)
            results.append([exercise_id, r.status, r.message])
        except LookupError as err:
            results.append([exercise_id, "incorrect", str(err)])
    return MARKER + json.dumps(results)


def _first_error(cell) -> str | None:
    for out in cell.get("outputs", []):
        if out.get("output_type") == "error":
            value = str(out.get("evalue", "")).strip().splitlines()
            return f"{out.get('ename', 'Error')}: {value[0]}" if value else out.get("ename")
    return None


def _read_results(cell) -> list[list[str]] | None:
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream":
            for line in out.get("text", "").splitlines():
                if line.startswith(MARKER):
                    return json.loads(line[len(MARKER):])
    return None


def check_notebook(path: str | Path, timeout: int = DEFAULT_TIMEOUT) -> NotebookReport:
    """Execute one notebook file and grade its exercises (never raises for a bad notebook)."""
    import nbformat

    path = Path(path)
    try:
        nb = nbformat.read(path, as_version=4)
    except Exception as err:
        text = str(err).strip().splitlines()
        return NotebookReport(path, error=f"not a readable notebook ({type(err).__name__}"
                              + (f": {text[0]})" if text else ")"))
    return grade(nb, path, timeout)


def grade(nb, path: Path, timeout: int = DEFAULT_TIMEOUT) -> NotebookReport:
    """Execute the notebook object ``nb`` (in ``path``'s folder) in a fresh kernel and
    grade it; ``nb`` keeps its outputs afterwards."""
    return grade_variants([nb], path, timeout)[0]


def grade_variants(nbs: list, path: Path, timeout: int = DEFAULT_TIMEOUT
                   ) -> list[NotebookReport]:
    """Execute several versions of one notebook (e.g. untouched, and with answers
    injected) one after the other in *one* kernel, clearing its namespace between
    them (``%reset -f``), and grade each. Saves a kernel start per version; the
    tests use it, ``dhlcs check`` gives every student notebook its own kernel."""
    import nbformat
    from nbclient import NotebookClient

    directory = str(Path(path).parent.resolve())
    # The kernel logs only errors: ipykernel warns on stderr about its local TCP sockets,
    # which a student would read as a problem with the notebook.
    client = NotebookClient(nbs[0], timeout=timeout, kernel_name="python3", allow_errors=True,
                            resources={"metadata": {"path": directory}},
                            extra_arguments=["--log-level=ERROR"])
    reports = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            with client.setup_kernel():
                for k, nb in enumerate(nbs):
                    report = NotebookReport(Path(path))
                    reports.append(report)
                    cells = exercise_cells(nb)
                    nb.cells.append(nbformat.v4.new_code_cell(
                        _REPORT_CELL.format(ids=list(cells.values()))))
                    client.nb = nb
                    if k:
                        client.execute_cell(nbformat.v4.new_code_cell("%reset -f"), 0)
                    for i, cell in enumerate(nb.cells):
                        client.execute_cell(cell, i)
                    _collect(nb, cells, report)
        except Exception as err:
            text = str(err).strip().splitlines()
            error = f"did not finish: {type(err).__name__}" + (f": {text[0]}" if text else "")
            reports += [NotebookReport(Path(path)) for _ in range(len(nbs) - len(reports))]
            for report in reports:
                if not report.rows and report.error is None:
                    report.error = error
    return reports


def _collect(nb, cells: dict[int, str], report: NotebookReport) -> None:
    results = _read_results(nb.cells[-1])
    if results is None:
        report.error = "the grading cell produced no results: " + (
            _first_error(nb.cells[-1]) or "no output")
        return
    raised = {cells[i]: _first_error(nb.cells[i]) for i in cells if _first_error(nb.cells[i])}
    for exercise_id, status, message in results:
        if exercise_id in raised:
            status, message = "incorrect", f"the answer cell raised {raised[exercise_id]}"
        report.rows.append(ExerciseRow(exercise_id, status, message))
    for i, cell in enumerate(nb.cells[:-1]):
        if i not in cells and cell.get("cell_type") == "code" and _first_error(cell):
            report.error = f"cell {i + 1} raised {_first_error(cell)}"
            break


def notebook_paths(paths: list[str]) -> list[Path]:
    """Files and folders (their ``*.ipynb``, sorted) -> notebooks; ParameterError if bad."""
    if not paths:
        raise ParameterError("PATH", None, "give at least one notebook or folder")
    found: list[Path] = []
    for text in paths:
        p = Path(text)
        if p.is_dir():
            inside = sorted(q for q in p.glob("*.ipynb") if q.is_file())
            if not inside:
                raise ParameterError("PATH", text, "this folder holds no .ipynb notebooks")
            found += inside
        elif p.is_file():
            if p.suffix != ".ipynb":
                raise ParameterError("PATH", text, "not a notebook: expected a .ipynb file "
                                     "or a folder of them")
            found.append(p)
        else:
            raise ParameterError("PATH", text, "no such file or folder")
    return list(dict.fromkeys(found))


def table(reports: list[NotebookReport]) -> str:
    """A plain-text table: one row per exercise, one summary line per notebook."""
    lines = []
    for rep in reports:
        name = rep.path.name
        counts = ", ".join(f"{rep.count(s)} {s}" for s in STATUSES)
        status = f"ERROR: {rep.error}" if rep.error else "ran to the end"
        lines.append(f"{name}: {status}; {counts}")
        for r in rep.rows:
            lines.append(f"  {r.exercise:<6} {r.status:<14} {r.message}")
    total = [r for rep in reports for r in rep.rows]
    errors = sum(rep.error is not None for rep in reports)
    lines.append(f"total: {_count(len(reports), 'notebook')}, "
                 + ", ".join(f"{sum(r.status == s for r in total)} {s}" for s in STATUSES)
                 + f", {_count(errors, 'notebook')} with errors")
    return "\n".join(lines)


def csv_text(reports: list[NotebookReport]) -> str:
    """A gradebook: ``notebook,exercise,status,message``; a notebook that errored gets
    a row with exercise ``-`` and status ``error``."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["notebook", "exercise", "status", "message"])
    for rep in reports:
        if rep.error:
            writer.writerow([str(rep.path), "-", "error", rep.error])
        for r in rep.rows:
            writer.writerow([str(rep.path), r.exercise, r.status, r.message])
    return buf.getvalue()


def add_check_command(subparsers) -> None:
    """Add ``dhlcs check`` to the ``dhlcs`` command line (cli.py calls this)."""
    import os

    check = subparsers.add_parser("check", help="grade notebooks: each runs in a sandbox, "
                                  "its answers are judged outside it")
    check.add_argument("paths", nargs="+", metavar="PATH", help="notebooks or folders")
    check.add_argument("--csv", action="store_true", help="write a CSV gradebook")
    check.add_argument("--out", metavar="FILE", help="write the gradebook to FILE "
                       "('-' or no --out: standard output)")
    check.add_argument("--timeout", type=int, default=DEFAULT_TIMEOUT,
                       help=f"seconds per cell (default {DEFAULT_TIMEOUT})")
    check.add_argument("--notebook-timeout", type=int, default=NOTEBOOK_TIMEOUT,
                       help=f"seconds per notebook (default {NOTEBOOK_TIMEOUT})")
    check.add_argument("--function-timeout", type=int, default=FUNCTION_TIMEOUT,
                       help="seconds for one function answer on all its test cases "
                       f"(default {FUNCTION_TIMEOUT})")
    check.add_argument("--memory-mb", type=int, default=MEMORY_MB,
                       help=f"address space per process, MB (default {MEMORY_MB})")
    check.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                       help="notebooks graded at once (default: the number of cores)")
    check.add_argument("--notebook", metavar="NN", help="grade every PATH as notebook NN "
                       "(default: from the file name, NN_...)")
    check.add_argument("--full-sizes", action="store_true", help="run with the notebooks' "
                       "own sizes instead of their '# tests:' sizes")
    check.add_argument("--unsafe-no-sandbox", action="store_true", help="grade without "
                       "bubblewrap (limits and a private copy only; student code runs as you)")


NOTEBOOK_TIMEOUT = 600
FUNCTION_TIMEOUT = 60
MEMORY_MB = 4096


def cmd_check(args) -> int:
    """``dhlcs check``: 0 when every notebook ran, 1 when one errored, 2 for bad input
    (through ParameterError), 130 when interrupted (Ctrl-C: every sandbox is killed)."""
    from dhlcs_edu.teaching.grading import sandbox

    try:
        return _check(args)
    except (KeyboardInterrupt, sandbox.Interrupted) as stop:
        n = stop.args[0] if isinstance(stop, sandbox.Interrupted) else sandbox.kill_all()
        print(f"interrupted: stopped {n} running sandbox{'' if n == 1 else 'es'}; "
              "no gradebook written", file=sys.stderr)
        return 130


def _check(args) -> int:
    from dhlcs_edu.teaching.grading import gradebook, grader, sandbox

    for name, value, low in (("--timeout", args.timeout, 1),
                             ("--notebook-timeout", args.notebook_timeout, 1),
                             ("--function-timeout", args.function_timeout, 1),
                             ("--memory-mb", args.memory_mb, 256), ("--jobs", args.jobs, 1)):
        if value < low:
            raise ParameterError(name, value, f"must be an integer >= {low}")
    if args.jobs > sandbox.MAX_SLOTS:
        raise ParameterError("--jobs", args.jobs, f"must be at most {sandbox.MAX_SLOTS}")
    if args.notebook is not None:
        from dhlcs_edu.teaching.exercises import all_exercises, notebook_exercises

        if not ID_NUMBER.match(args.notebook):
            raise ParameterError("--notebook", args.notebook, "must be two digits, e.g. 03")
        if not notebook_exercises(args.notebook):
            known = sorted({e.id.split(".")[0] for e in all_exercises()})
            raise ParameterError("--notebook", args.notebook, "the kit has no exercises for "
                                 f"this notebook; known: {', '.join(known)}")
    paths = notebook_paths(args.paths)
    if args.out not in (None, "-") and not Path(args.out).resolve().parent.is_dir():
        raise ParameterError("--out", args.out, "its folder does not exist")
    gradebook_wanted = args.csv or args.out is not None
    problem = None if args.unsafe_no_sandbox else sandbox.bwrap_problem()
    if problem:
        if gradebook_wanted:
            raise ParameterError("--unsafe-no-sandbox", None, f"{problem}; refusing to grade "
                                 "other people's notebooks without a sandbox (pass "
                                 "--unsafe-no-sandbox to run them as you, with limits only)")
        print(f"no sandbox: {problem}; checking your own notebook with limits only",
              file=sys.stderr)
    options = grader.Options(
        cell_timeout=args.timeout, notebook=args.notebook,
        function_seconds=args.function_timeout,
        unsafe=bool(problem) or args.unsafe_no_sandbox, test_sizes=not args.full_sizes,
        limits=sandbox.Limits(wall_seconds=args.notebook_timeout, memory_mb=args.memory_mb))
    if not gradebook_wanted:
        for p in paths:
            print(f"checking {p} ...", file=sys.stderr, flush=True)
    subs = grader.grade_all(paths, options, min(args.jobs, len(paths)))
    text = gradebook.csv_text(subs) if args.csv else gradebook.table(subs) + "\n"
    if args.out is None or args.out == "-":
        sys.stdout.write(text)
    else:
        Path(args.out).write_text(text, encoding="utf-8")
        print(f"gradebook written to {args.out}: {len(subs)} notebooks", file=sys.stderr)
    return 1 if any(s.problems for s in subs) else 0


ID_NUMBER = re.compile(r"^\d\d$")


def _count(n: int, noun: str) -> str:
    """``1 notebook``, ``2 notebooks``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"
