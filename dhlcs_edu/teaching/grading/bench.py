"""How long ``dhlcs check`` takes to grade the 11 shipped notebooks (a benchmark: it
prints numbers and asserts nothing).

    uv run python -m dhlcs_edu.teaching.grading.bench [--jobs N] [--copies K]

Each notebook runs in its own sandbox with its ``# tests:`` sizes, ``--jobs`` at a time
(default: the number of cores); ``--copies K`` grades K copies of each (a class of K
students). The target (issue 17, on a 2-core machine whose naive reference reads about
9,000 cycles/s; scale by it on another host): one student's 11 notebooks <= 90 s, 30
students <= 40 min. The line says which host and load the time was taken under: a
number taken while other work loads the machine is labelled so, not a claim.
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


def main(argv: list[str] | None = None) -> int:
    from dhlcs_edu.experiments.bench import bench_naive
    from dhlcs_edu.teaching.grading import grader, sandbox

    parser = argparse.ArgumentParser(prog="python -m dhlcs_edu.teaching.grading.bench",
                                     description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="notebooks graded at a time (default: the number of cores)")
    parser.add_argument("--copies", type=int, default=1,
                        help="grade this many copies of the 11 notebooks, as a class of that "
                             "many students (default 1)")
    args = parser.parse_args(argv)
    problem = sandbox.bwrap_problem()
    notebooks = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    naive = bench_naive(3000)
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for k in range(args.copies):
            folder = Path(tmp) / f"student{k:02d}"
            folder.mkdir()
            for nb in notebooks:
                paths.append(Path(shutil.copy(nb, folder / nb.name)))
        options = grader.Options(unsafe=problem is not None)
        start = time.perf_counter()
        subs = grader.grade_all(paths, options, args.jobs)
        seconds = time.perf_counter() - start
    load = max(load_before, os.getloadavg()[0])
    errors = sum(bool(s.problems) for s in subs)
    shared = load > (os.cpu_count() or 1) * 0.5
    print(f"dhlcs check benchmark on {platform.machine()}, {os.cpu_count()} cores, "
          f"naive reference {naive:,.0f} cycles/s, load average {load:.1f}"
          + (" (SHARED, LOADED MACHINE: not a claim)" if shared else ""))
    print(f"{len(paths)} notebooks ({args.copies} x {len(notebooks)}), --jobs {args.jobs}, "
          f"{'sandboxed' if problem is None else 'NO SANDBOX: ' + problem}: {seconds:.1f} s "
          f"wall ({seconds / args.copies:.1f} s per student; target <= 90 s at 9,000 "
          f"cycles/s naive); {errors} notebooks with errors")
    for sub in subs:
        if sub.problems:
            print(f"  {sub.path.name}: {sub.problems[0]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
