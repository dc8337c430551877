"""One submission -> one row per exercise of the instructor's list.

The order of work for each notebook file: read it once and hash it (before any code
runs); decide which exercises it has from its *file name* (``01_...``) or
``--notebook NN``, never from its tags; apply the ``# tests:`` sizes of its
``parameters`` cell; write a private copy into a scratch folder; execute that copy
in the sandbox; read back the exported answers as data; judge every exercise here,
with the registry's ``judge`` and references computed here; a function answer is
called in a second, fresh sandbox that gets only the arguments.
"""

from __future__ import annotations

import hashlib
import json
import os
import queue
import re
import shutil
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from dhlcs_edu.teaching.exercises import notebook_exercises
from dhlcs_edu.teaching.exercises.core import (
    Exercise,
    ForReview,
    FunctionExercise,
    Result,
    Wrong,
    is_placeholder,
    one_line,
)
from dhlcs_edu.teaching.grading import plain, sandbox
from dhlcs_edu.teaching.grading.gradebook import (
    CORRECT,
    ERROR,
    FOR_REVIEW,
    INCORRECT,
    MISSING,
    NOT_ATTEMPTED,
    STATUSES,
    Row,
    Submission,
)

NUMBER = re.compile(r"^(\d\d)_")
ID_TAG = re.compile(r"^\d\d\.\d+$")
TEST_VALUE = re.compile(r"^(\s*\w+\s*=\s*)[^#\n]*#\s*tests:\s*(\S+).*$", re.MULTILINE)
"""``STEPS = 2000  # tests: 50 (...)`` in the ``parameters`` cell runs with 50."""
MAX_NOTEBOOK_BYTES = 50 * 2 ** 20
KIT = Path(__file__).resolve().parents[3]



@dataclass(frozen=True)
class Options:
    """``function_seconds``: wall time for one function answer on all its cases (each
    case also has the kit's ``CALL_SECONDS``); a function that swallows that per-case
    stop is killed then, and only its own row says so."""

    cell_timeout: int = 120
    limits: sandbox.Limits = sandbox.Limits()
    notebook: str | None = None
    unsafe: bool = False
    test_sizes: bool = True
    function_seconds: float = 60.0


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def test_sizes(nb) -> list[str]:
    """Replace every ``# tests: X`` value of the ``parameters`` cell; the changes made."""
    changed = []
    for cell in nb.cells:
        if "parameters" in cell.get("metadata", {}).get("tags", []):
            for m in TEST_VALUE.finditer(cell.source):
                changed.append(f"{m.group(1).strip()} {m.group(2)}")
            cell.source = TEST_VALUE.sub(r"\1\2", cell.source)
    return changed


def tagged_cells(nb, number: str, known: set[str]) -> tuple[dict[str, list[int]], list[str]]:
    """Exercise id -> indices of the cells tagged with it; problems (unknown, duplicate)."""
    found: dict[str, list[int]] = {}
    problems = []
    for i, c in enumerate(nb.cells):
        tags = c.get("metadata", {}).get("tags", [])
        if not isinstance(tags, list) or "exercise" not in tags:
            continue
        for tag in (t for t in tags if isinstance(t, str) and ID_TAG.match(t)):
            if tag in known:
                found.setdefault(tag, []).append(i)
            else:
                problems.append(f"cell {i + 1} is tagged {tag!r}, which is not an exercise "
                                f"of notebook {number}: ignored")
    for exercise_id, cells in found.items():
        if len(cells) > 1:
            problems.append(f"{len(cells)} cells are tagged {exercise_id} (cells "
                            f"{', '.join(str(i + 1) for i in cells)}): the last value of "
                            "its variable was graded")
    return found, problems


def _read_json(path: Path, limit: int) -> dict | None:
    """A JSON object from a file the sandbox wrote (no symlinks, no fifos, size-capped)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError:
        return None
    try:
        import stat
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(limit + 1)
        if len(data) > limit:
            return None
        value = json.loads(data.decode("utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    finally:
        os.close(fd)
    return value if type(value) is dict else None


def verdict(ex: Exercise, value) -> Row:
    """Judge a decoded, built-in ``value`` with the registry's ``judge``."""
    if is_placeholder(value):
        return Row(ex.id, NOT_ATTEMPTED, f"`{ex.var}` is still the starter placeholder")
    if ex.kind == "explain":
        return explain_verdict(ex, value)
    try:
        out = ex.judge(value)
    except Wrong as wrong:
        return Row(ex.id, INCORRECT, str(wrong))
    except Exception as err:
        return Row(ex.id, ERROR, f"the grader could not judge this answer ({one_line(err)}): "
                   "review it by hand")
    if isinstance(out, Result):
        return Row(ex.id, out.status if out.status in STATUSES else ERROR, out.message)
    return Row(ex.id, CORRECT, str(out or "well done"))


def explain_verdict(ex: Exercise, value) -> Row:
    """An answer in words: its statements part (if any) is judged exactly; its text is
    always *for review*, with the text itself in the row. Never correct."""
    try:
        ex.judge(value)
    except ForReview as review:
        return Row(ex.id, FOR_REVIEW, str(review))
    except Wrong as wrong:
        return Row(ex.id, INCORRECT, str(wrong))
    except Exception as err:
        return Row(ex.id, ERROR, f"the grader could not judge this answer ({one_line(err)}): "
                   "review it by hand")
    return Row(ex.id, ERROR, "an answer in words was not marked for review: review it by hand")


def _unsupported(ex: Exercise, name: str) -> Row:
    return Row(ex.id, INCORRECT, f"`{ex.var}` is a {name} object; the gradebook judges only "
               "plain values (int, float, str, bool, None, list, tuple, dict, a numpy array "
               "of numbers)")


def judge_function(ex: FunctionExercise, data: dict, fallback_source: str, work: Path,
                   options: Options, slot: int) -> Row:
    """Call the student's function in a fresh sandbox on the cases; judge here."""
    source = data.get("source") if type(data.get("source")) is str else fallback_source
    env = data.get("env") if type(data.get("env")) is dict else {}
    cases = ex.cases()
    scratch = work / f"{ex.id}-call"
    scratch.mkdir()
    job = {"source": source, "env": env, "var": ex.var,
           "cases": [plain.encode(tuple(args)) for args in cases]}
    (scratch / "job.json").write_text(json.dumps(job))
    limits = sandbox.Limits(wall_seconds=options.function_seconds,
                            memory_mb=options.limits.memory_mb,
                            processes=options.limits.processes, output_mb=4)
    run = sandbox.run([sys.executable, "-m", "dhlcs_edu.teaching.grading.inside", "function",
                       str(scratch / "job.json")], scratch, limits, slot=slot,
                      capture=work / f"{ex.id}-call.out", hide=_hidden(work),
                      unsafe=options.unsafe)
    lines = []
    for text in run.output.decode("utf-8", errors="replace").splitlines():
        try:
            item = json.loads(text)
        except ValueError:
            break
        if type(item) is not dict:
            break
        lines.append(item)
    if not lines:
        return Row(ex.id, ERROR, "the sandboxed call of the function gave no result "
                   + ("(it ran past its time limit)" if run.timed_out else
                      f"(exit {run.returncode})"))
    head, outcomes = lines[0], []
    if "setup_error" in head:
        return Row(ex.id, ERROR, "the grader could not rebuild the function outside the "
                   f"notebook ({plain_text(head['setup_error'])}): review it by hand")
    if head.get("stub") is True:
        return Row(ex.id, NOT_ATTEMPTED, f"`{ex.var}` is still the starter stub")
    for item in lines[1:]:
        if "returned" in item:
            try:
                outcomes.append({"returned": plain.decode(item["returned"])})
            except plain.Unsupported as err:
                outcomes.append({"invalid": f"returned a {err} object, not a plain value"})
            except (plain.BadExport, TypeError, ValueError):
                outcomes.append({"invalid": "returned nothing the grader could read"})
        elif "raised" in item:
            outcomes.append({"raised": plain_text(item["raised"])})
        else:
            outcomes.append({"too_slow": True})
    last = outcomes[-1] if outcomes else {}
    if len(outcomes) < len(cases) and "raised" not in last and "too_slow" not in last:
        outcomes.append({"invalid": f"did not finish: the calls on all {len(cases)} cases ran "
                         f"past the grader's {options.function_seconds:g} s limit"}
                        if run.timed_out else
                        {"invalid": f"ended its process (exit {run.returncode}) instead of "
                         "returning"})
    try:
        return Row(ex.id, CORRECT, ex.judge_outcomes(cases, outcomes))
    except Wrong as wrong:
        return Row(ex.id, INCORRECT, str(wrong))
    except Exception as err:
        return Row(ex.id, ERROR, f"the grader could not judge this answer ({one_line(err)})")


def plain_text(value, limit: int = 300) -> str:
    return str(value)[:limit] if type(value) is str else "?"


def _hidden(work: Path) -> tuple[Path, ...]:
    return tuple(p for p in _HIDE if p != Path("/")) + (work.parent,)


_HIDE: list[Path] = []


def hide_folders(paths: list[Path]) -> None:
    """The submissions' folders are empty inside every sandbox (classmates' work),
    unless a folder holds the kit or its Python (which the sandbox must read)."""
    keep = [KIT, Path(sys.prefix).resolve(), Path(sys.base_prefix).resolve()]
    _HIDE.clear()
    for folder in sorted({p.resolve().parent for p in paths}):
        if not any(k == folder or folder in k.parents for k in keep):
            _HIDE.append(folder)


def grade_file(path: Path, options: Options, slot: int, root: Path) -> Submission:
    """Grade one notebook file (never raises for a bad or hostile notebook)."""
    import nbformat

    sub = Submission(Path(path))
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
        with os.fdopen(fd, "rb") as f:
            import stat
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
                raise OSError("not a regular file")
            data = f.read(MAX_NOTEBOOK_BYTES + 1)
    except OSError as err:
        if os.path.islink(path):
            sub.problems.append("the file is a symbolic link: not graded")
            return sub
        sub.problems.append(f"could not read the file ({one_line(err)})")
        return sub
    sub.sha256 = sha256(data)
    number = options.notebook or (NUMBER.match(sub.path.name) or [None, None])[1]
    if number is None:
        sub.problems.append("cannot tell which notebook this is: its name does not start "
                            "with NN_ (e.g. 03_taxes.ipynb); pass --notebook NN")
        return sub
    exercises = notebook_exercises(number)
    if not exercises:
        sub.problems.append(f"the kit has no exercises for notebook {number}")
        return sub
    if len(data) > MAX_NOTEBOOK_BYTES:
        return _all(sub, exercises, ERROR, "the file is larger than 50 MB: not run")
    try:
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
        if nb.get("nbformat") != 4:
            raise ValueError(f"nbformat {nb.get('nbformat')}")
    except Exception as err:
        text = str(err).strip().splitlines()
        sub.problems.append(f"not a readable notebook ({type(err).__name__}"
                            + (f": {text[0][:200]})" if text else ")"))
        return _all(sub, exercises, ERROR, "the notebook could not be read")
    known = {e.id for e in exercises}
    tagged, problems = tagged_cells(nb, number, known)
    sub.problems += problems
    sizes = test_sizes(nb) if options.test_sizes else []
    sub.run = ("UNSAFE, no sandbox" if options.unsafe else "sandboxed") + (
        "; # tests: sizes " + ", ".join(sizes) if sizes else "; its own sizes")
    work = Path(tempfile.mkdtemp(prefix=f"{number}-", dir=root))
    try:
        return _run_and_judge(sub, nb, exercises, tagged, options, slot, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _all(sub: Submission, exercises: list[Exercise], status: str, message: str) -> Submission:
    sub.rows = [Row(e.id, status, message) for e in exercises]
    return sub


def _run_and_judge(sub, nb, exercises, tagged, options, slot, work) -> Submission:
    import nbformat

    scratch = work / "nb"
    scratch.mkdir()
    nbformat.write(nb, scratch / "submission.ipynb")
    job = {"notebook": "submission.ipynb", "cell_timeout": options.cell_timeout,
           "wanted": {e.id: e.var for e in exercises}}
    (scratch / "job.json").write_text(json.dumps(job))
    run = sandbox.run([sys.executable, "-m", "dhlcs_edu.teaching.grading.inside", "notebook",
                       str(scratch / "job.json")], scratch, options.limits, slot=slot,
                      hide=_hidden(work), unsafe=options.unsafe)
    # Files left by a run that did not end normally may have been written early by the
    # student's code: they are not read at all.
    finished = not run.timed_out and run.returncode == 0
    cells = (_read_json(scratch / "cells.json", 2 ** 20) if finished else None) or {}
    errors = cells.get("errors") if type(cells.get("errors")) is dict else {}
    errors = {int(k): plain_text(v) for k, v in errors.items() if type(k) is str and k.isdigit()}
    answers = _read_json(scratch / "answers.json", 64 * 2 ** 20) if cells else None
    if run.timed_out:
        sub.problems.append(f"stopped after the {options.limits.wall_seconds:g} s limit per "
                            "notebook")
    elif not cells:
        sub.problems.append(f"the sandboxed run ended without a report (exit "
                            f"{run.returncode}): the notebook may have used too much memory "
                            "or killed its runner")
    if type(cells.get("fatal")) is str:
        sub.problems.append(plain_text(cells["fatal"]))
    tagged_set = {i for ids in tagged.values() for i in ids}
    others = [i for i in sorted(errors) if i not in tagged_set and 0 <= i < len(nb.cells)]
    for i in others[:5]:
        verb = "" if errors[i].startswith("ran past") else "raised "
        sub.problems.append(f"cell {i + 1} {verb}{errors[i]}")
    for ex in exercises:
        sub.rows.append(_row(ex, nb, tagged, errors, answers, options, slot, work))
    return sub


def _row(ex, nb, tagged, errors, answers, options, slot, work) -> Row:
    if ex.id not in tagged:
        return Row(ex.id, MISSING, f"no cell is tagged {ex.id} (tag removed or cell deleted)")
    raised = [errors[i] for i in tagged[ex.id] if i in errors]
    if raised:
        verb = "" if raised[-1].startswith("ran past") else "raised "
        return Row(ex.id, INCORRECT, f"the answer cell {verb}{raised[-1]}")
    if answers is None:
        return Row(ex.id, ERROR, "no answers came back from the notebook's run")
    data = answers.get(ex.id)
    if type(data) is not dict:
        return Row(ex.id, ERROR, "the notebook's export has no answer for this exercise")
    if data.get("t") == "undefined":
        return Row(ex.id, NOT_ATTEMPTED, f"`{ex.var}` is not defined: fill in and run the "
                   "exercise cell")
    if isinstance(ex, FunctionExercise) and data.get("t") == "function":
        source = nb.cells[tagged[ex.id][-1]].source
        return judge_function(ex, data, source, work, options, slot)
    try:
        value = plain.decode(data)
    except plain.Unsupported as err:
        return _unsupported(ex, str(err))
    except (plain.BadExport, TypeError, ValueError) as err:
        return Row(ex.id, ERROR, f"the exported answer could not be read ({err})")
    return verdict(ex, value)


def grade_all(paths: list[Path], options: Options, jobs: int) -> list[Submission]:
    """Grade every file, ``jobs`` at a time, each in its own sandbox; input order kept."""
    hide_folders(paths)
    slots: queue.Queue[int] = queue.Queue()
    for k in range(jobs):
        slots.put(k)
    root = Path(tempfile.mkdtemp(prefix="dhlcs-grade-"))
    os.chmod(root, 0o711)

    def one(path: Path) -> Submission:
        slot = slots.get()
        try:
            return grade_file(path, options, slot, root)
        except sandbox.Stopped:
            raise
        except Exception as err:  # a bug in the grader must not lose the notebook
            return Submission(Path(path), problems=[
                f"the grader failed on this notebook ({one_line(err)}): this is a bug in "
                "dhlcs-edu, please report it"])
        finally:
            slots.put(slot)

    pool = ThreadPoolExecutor(max_workers=jobs)
    try:
        futures = [pool.submit(one, p) for p in paths]
        out = []
        for f in futures:
            while True:  # a timeout keeps Ctrl-C responsive
                try:
                    out.append(f.result(timeout=0.2))
                    break
                except TimeoutError:
                    continue
        return out
    except KeyboardInterrupt:
        raise sandbox.Interrupted(sandbox.kill_all()) from None
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
        shutil.rmtree(root, ignore_errors=True)
