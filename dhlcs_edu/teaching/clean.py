"""Strip a notebook for committing: outputs, execution counts and the saved widget
state go; cell tags (``parameters``, ``exercise``, ids) and cell ids stay.

    uv run python -m dhlcs_edu.teaching.clean notebooks/05_*.ipynb
"""

from __future__ import annotations

import sys

import nbformat


def clean(nb) -> bool:
    """Strip ``nb`` in place; True if anything changed."""
    changed = nb.metadata.pop("widgets", None) is not None
    for cell in nb.cells:
        if cell.cell_type == "code":
            if cell.outputs or cell.execution_count is not None:
                changed = True
            cell.outputs, cell.execution_count = [], None
        for key in ("execution", "collapsed", "scrolled"):
            changed |= cell.metadata.pop(key, None) is not None
    return changed


def main(argv: list[str] | None = None) -> int:
    paths = sys.argv[1:] if argv is None else argv
    if not paths:
        print("usage: python -m dhlcs_edu.teaching.clean NOTEBOOK.ipynb ...", file=sys.stderr)
        return 2
    for path in paths:
        try:
            nb = nbformat.read(path, as_version=4)
        except (OSError, ValueError) as err:
            print(f"clean: error: {path}: {str(err).splitlines()[0]}", file=sys.stderr)
            return 2
        if clean(nb):
            nbformat.write(nb, path)
            print(f"cleaned {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
