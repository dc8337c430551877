"""How long ``dhlcs check`` takes to grade a class (a benchmark: it prints numbers and
asserts nothing).

    uv run python -m dhlcs_edu.teaching.grading.bench [--jobs N] [--students K]
                                                      [--notebook NN ...] [--untouched]

It builds a class of K students in a temporary folder, each with a copy of the shipped
notebooks (all 11, or the ``--notebook`` ones) whose answer cells hold answers: the
reference solution for most exercises and one of the exercise's known wrong answers for
every third (by a fixed pattern over student and exercise), so the grader meets right
and wrong answers as in a real class. ``--untouched`` grades the notebooks as shipped
(every exercise "not attempted"). Each notebook runs in its own sandbox with its
``# tests:`` sizes, ``--jobs`` at a time (default: the number of cores). Besides the
time, it counts the verdicts: every right answer should be "correct" (or "for review"
for an answer in words) and no wrong one "correct".

The target (issue 17, on a 2-core machine whose naive reference reads about 9,000
cycles/s; scale by it on another host): one student's 11 notebooks <= 90 s, 30 students
<= 40 min. The line says which host and load the time was taken under: a number taken
while other work loads the machine is labelled so, not a claim.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import tempfile
import time
from pathlib import Path

NOTEBOOKS = Path(__file__).resolve().parents[3] / "notebooks"
WRONG_EVERY = 3
"""Exercise j of student k gets a wrong answer when (k + j) % WRONG_EVERY == 0."""


def answer_plan(exercise_ids: list[str], student: int) -> dict[str, str]:
    """Per exercise id, "right" or "wrong" (wrong only where the exercise has a wrong
    answer to give)."""
    from dhlcs_edu.teaching.exercises import exercise

    plan = {}
    for j, eid in enumerate(exercise_ids):
        wrong = (student + j) % WRONG_EVERY == 0 and exercise(eid).wrong_answers
        plan[eid] = "wrong" if wrong else "right"
    return plan


def answered_copy(notebook: Path, folder: Path, student: int) -> tuple[Path, dict[str, str]]:
    """A copy of ``notebook`` in ``folder`` with every answer cell filled by
    :func:`answer_plan`; returns its path and the plan."""
    import nbformat

    from dhlcs_edu.teaching.checking import exercise_cells
    from dhlcs_edu.teaching.exercises import exercise

    nb = nbformat.read(notebook, as_version=4)
    cells = exercise_cells(nb)
    plan = answer_plan(list(cells.values()), student)
    for index, eid in cells.items():
        ex = exercise(eid)
        wrong = ex.wrong_answers
        nb.cells[index].source = (wrong[student % len(wrong)] if plan[eid] == "wrong"
                                  else ex.solution_code)
    path = folder / notebook.name
    nbformat.write(nb, path)
    return path, plan


def verdicts_off(sub, plan: dict[str, str]) -> list[str]:
    """The rows whose verdict is not what the answer deserves: a right answer not
    "correct" (nor "for review" in words), a wrong one "correct"."""
    from dhlcs_edu.teaching.exercises import exercise

    off = []
    for row in sub.rows:
        want = plan.get(row.exercise)
        if want == "right":
            ok = row.status == ("for review" if exercise(row.exercise).kind == "explain"
                                else "correct")
        else:
            ok = want is None or row.status != "correct"
        if not ok:
            off.append(f"{sub.path.parent.name}/{sub.path.name} {row.exercise}: {want} "
                       f"answer graded {row.status!r}")
    return off


def build_class(tmp: Path, notebooks: list[Path], students: int, untouched: bool
                ) -> tuple[list[Path], list[dict[str, str]]]:
    """K student folders under ``tmp``; the paths to grade and each one's answer plan."""
    paths, plans = [], []
    for k in range(students):
        folder = tmp / f"student{k:02d}"
        folder.mkdir()
        for nb in notebooks:
            if untouched:
                paths.append(Path(shutil.copy(nb, folder / nb.name)))
                plans.append({})
            else:
                path, plan = answered_copy(nb, folder, k)
                paths.append(path)
                plans.append(plan)
    return paths, plans


def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m dhlcs_edu.teaching.grading.bench",
                                     description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="notebooks graded at a time (default: the number of cores)")
    parser.add_argument("--students", "--copies", dest="students", type=int, default=1,
                        help="grade a class of this many students (default 1)")
    parser.add_argument("--notebook", action="append", metavar="NN",
                        help="grade only notebook NN (repeat for more; default: all 11)")
    parser.add_argument("--untouched", action="store_true",
                        help="grade the notebooks as shipped, no answers filled in")
    args = parser.parse_args(argv)
    if args.students < 1 or args.jobs < 1:
        parser.error(f"--students and --jobs must be >= 1, got {args.students} and {args.jobs}")
    return args


def select(wanted: list[str] | None) -> list[Path]:
    notebooks = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    if not wanted:
        return notebooks
    chosen = [nb for nb in notebooks if nb.name[:2] in wanted]
    known = {nb.name[:2] for nb in notebooks}
    unknown = sorted(set(wanted) - known)
    if unknown:
        raise SystemExit(f"--notebook: no notebook {', '.join(unknown)}; "
                         f"known: {', '.join(sorted(known))}")
    return chosen


def main(argv: list[str] | None = None) -> int:
    from dhlcs_edu.experiments.bench import bench_naive
    from dhlcs_edu.teaching.grading import grader, sandbox

    args = parse(argv)
    notebooks = select(args.notebook)
    problem = sandbox.bwrap_problem()
    naive = bench_naive(3000)
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        paths, plans = build_class(Path(tmp), notebooks, args.students, args.untouched)
        options = grader.Options(unsafe=problem is not None)
        start = time.perf_counter()
        subs = grader.grade_all(paths, options, args.jobs)
        seconds = time.perf_counter() - start
    load = max(load_before, os.getloadavg()[0])
    report(args, notebooks, subs, plans, problem, naive, load, seconds)
    return 0


def report(args, notebooks, subs, plans, problem, naive, load, seconds) -> None:
    """The benchmark's lines: host and load, the time, the verdicts."""
    errors = [s for s in subs if s.problems]
    off = [line for sub, plan in zip(subs, plans, strict=True) for line in verdicts_off(sub, plan)]
    rights = sum(list(p.values()).count("right") for p in plans)
    wrongs = sum(list(p.values()).count("wrong") for p in plans)
    shared = load > (os.cpu_count() or 1) * 0.5
    per = len(notebooks)
    print(f"dhlcs check benchmark on {platform.machine()}, {os.cpu_count()} cores, "
          f"naive reference {naive:,.0f} cycles/s, load average {load:.1f}"
          + (" (SHARED, LOADED MACHINE: not a claim)" if shared else ""))
    target = ("; targets at 9,000 cycles/s naive: 11 notebooks <= 90 s a student, "
              "30 students <= 40 min" if per == 11 else "")
    students = f"{args.students} student{'s' if args.students > 1 else ''}"
    print(f"{len(subs)} notebooks ({students} x {per}), --jobs {args.jobs}, "
          f"{'sandboxed' if problem is None else 'NO SANDBOX: ' + problem}: {seconds:.1f} s "
          f"wall, {seconds / args.students:.1f} s per student{target}; "
          f"{len(errors)} notebooks with errors")
    if not args.untouched:
        print(f"answers: {rights} right, {wrongs} wrong; verdicts not as deserved: {len(off)}")
    for line in off[:20]:
        print(f"  {line}")
    for sub in errors:
        print(f"  {sub.path.parent.name}/{sub.path.name}: {sub.problems[0]}")


if __name__ == "__main__":
    raise SystemExit(main())
