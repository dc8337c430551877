"""Shared helpers for the notebook tests: read, parametrise, inject answers."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat

from ..paths import ROOT

NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.ipynb"))

TEST_VALUE = re.compile(r"^(\s*\w+\s*=\s*)[^#\n]*#\s*tests:\s*(\S+).*$", re.MULTILINE)
"""In the cell tagged `parameters`, ``STEPS = 2000  # tests: 50 (...)`` runs with 50 in the
tests: the value after ``tests:`` is one token, the rest of the comment is for readers."""


def read(path: Path):
    return nbformat.read(path, as_version=4)


def with_test_parameters(nb, name: str = ""):
    """In the `parameters` cell, replace every value marked ``# tests: X`` by X."""
    for cell in nb.cells:
        if "parameters" in cell.get("metadata", {}).get("tags", []):
            cell.source = TEST_VALUE.sub(r"\1\2", cell.source)
    return nb


def inject(nb, answers: dict[str, str]):
    """Replace the source of each answer cell (tag `exercise` + id) by answers[id]."""
    from dhlcs_edu.teaching.checking import exercise_cells

    for index, exercise_id in exercise_cells(nb).items():
        if exercise_id in answers:
            nb.cells[index].source = answers[exercise_id]
    return nb
