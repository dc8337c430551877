"""The gradebook: one row per exercise of the instructor's list, written safely.

Statuses are the grader's own (:data:`STATUSES`); every text that may come from a
student (a message quoting an answer, an explanation in words, a file name) is
escaped: newlines and other control characters become ``\\n``/``\\xNN``, and a CSV cell
that starts with ``= + - @`` (a spreadsheet formula) gets a leading ``'``.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass, field
from pathlib import Path

from dhlcs_edu.teaching.exercises import core

CORRECT, INCORRECT, NOT_ATTEMPTED = core.CORRECT, core.INCORRECT, core.NOT_ATTEMPTED
FOR_REVIEW = getattr(core, "FOR_REVIEW", "for review")
MISSING = "missing"
ERROR = "error"
STATUSES = (CORRECT, INCORRECT, NOT_ATTEMPTED, FOR_REVIEW, MISSING, ERROR)
NOTEBOOK_ROW = "(notebook)"
"""The ``exercise`` cell of a row about the whole notebook (not ``-``: a formula start)."""
COLUMNS = ["notebook", "sha256", "exercise", "status", "message", "run"]
MAX_MESSAGE = 2000

_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")


@dataclass
class Row:
    exercise: str
    status: str
    message: str

    def __post_init__(self) -> None:
        if self.status not in STATUSES:  # never copy a status the grader did not make
            self.message = f"unknown status {self.status!r} replaced: {self.message}"
            self.status = ERROR


@dataclass
class Submission:
    """One graded notebook file: its hash (taken before any code ran), its rows, the
    problems with the notebook as a whole, and how it was run."""

    path: Path
    sha256: str = ""
    rows: list[Row] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    run: str = ""

    def count(self, status: str) -> int:
        return sum(r.status == status for r in self.rows)


def escape(text: object) -> str:
    """One line: control characters escaped, at most :data:`MAX_MESSAGE` characters."""
    text = str(text)
    text = _CONTROL.sub(lambda m: {"\n": "\\n", "\r": "\\r", "\t": "\\t"}.get(
        m.group(), f"\\x{ord(m.group()):02x}"), text)
    return text if len(text) <= MAX_MESSAGE else text[:MAX_MESSAGE] + "… (cut)"


def cell(text: object) -> str:
    """A CSV cell a spreadsheet will not run as a formula."""
    text = escape(text)
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def csv_text(subs: list[Submission]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(COLUMNS)
    for sub in subs:
        for problem in sub.problems:
            writer.writerow([cell(x) for x in (sub.path, sub.sha256, NOTEBOOK_ROW, ERROR,
                                               problem, sub.run)])
        for r in sub.rows:
            writer.writerow([cell(x) for x in (sub.path, sub.sha256, r.exercise, r.status,
                                               r.message, sub.run)])
    return buf.getvalue()


def table(subs: list[Submission]) -> str:
    lines = []
    for sub in subs:
        counts = ", ".join(f"{sub.count(s)} {s}" for s in STATUSES[:4])
        state = "ERROR" if sub.problems else "ran to the end"
        lines.append(f"{escape(sub.path.name)}: {state}; {counts} "
                     f"(sha256 {sub.sha256[:12]}; {sub.run})")
        for problem in sub.problems:
            lines.append(f"  ! {escape(problem)}")
        for r in sub.rows:
            lines.append(f"  {escape(r.exercise):<6} {r.status:<14} {escape(r.message)}")
    rows = [r for sub in subs for r in sub.rows]
    errors = sum(bool(sub.problems) for sub in subs)
    lines.append(f"total: {len(subs)} notebook{'' if len(subs) == 1 else 's'}, "
                 + ", ".join(f"{sum(r.status == s for r in rows)} {s}" for s in STATUSES)
                 + f", {errors} notebook{'' if errors == 1 else 's'} with errors")
    return "\n".join(lines)
