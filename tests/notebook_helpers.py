"""Shared helpers for the notebook tests: read, parametrise, inject answers."""

from __future__ import annotations

from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.ipynb"))

TEST_PARAMETERS: dict[str, str] = {
    # file name -> source that replaces the cell tagged `parameters` in the tests
    "03_taxes.ipynb": "SEED = 0\nCYCLES = 300",
    "04_clearinghouse_bucket_brigade.ipynb": "SEED = 0\nEPISODES = 30",
    "08_robot_world.ipynb": "SEED = 0\nTICKS = 200",
    "09_distributed_controller.ipynb": "SEED = 0\nSEEDS = 2\nSTEPS = 300\nWINDOW = 50",
    "10_paper_experiment.ipynb": ("SEED = 0\nSEEDS = 2\nSTEPS = 200\nLAST = 100\nWINDOW = 50\n"
                                  "FULL_RUN = ''"),
}
"""Small sizes for the tests. A notebook without an entry runs its own parameters."""


def read(path: Path):
    return nbformat.read(path, as_version=4)


def with_test_parameters(nb, name: str):
    """Replace the `parameters` cell's source with TEST_PARAMETERS[name], if any."""
    if name in TEST_PARAMETERS:
        for cell in nb.cells:
            if "parameters" in cell.get("metadata", {}).get("tags", []):
                cell.source = TEST_PARAMETERS[name]
                break
    return nb


def inject(nb, answers: dict[str, str]):
    """Replace the source of each answer cell (tag `exercise` + id) by answers[id]."""
    from dhlcs_edu.teaching.checking import exercise_cells

    for index, exercise_id in exercise_cells(nb).items():
        if exercise_id in answers:
            nb.cells[index].source = answers[exercise_id]
    return nb
