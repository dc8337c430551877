"""The kit's shipped files: the experiment TOMLs and the notebooks.

In a checkout they are the repository's ``experiments/`` and ``notebooks/``; an
installed wheel carries copies of both under ``dhlcs_edu/_kit/`` (hatch's
``force-include`` in pyproject.toml), so ``dhlcs run paper`` and ``dhlcs notebooks
DIR`` work from a ``pip install`` too.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from dhlcs_edu.errors import ParameterError, suggestion

PACKAGE = Path(__file__).resolve().parent
CHECKOUT = PACKAGE.parent


def shipped(kind: str) -> Path | None:
    """The folder of shipped ``kind`` (``"experiments"`` or ``"notebooks"``): the
    wheel's copy, else the checkout's folder; None if neither exists."""
    for folder in (PACKAGE / "_kit" / kind, CHECKOUT / kind):
        if folder.is_dir():
            return folder
    return None


def experiment_names() -> list[str]:
    """The shipped experiments' names (file names without ``.toml``), sorted."""
    folder = shipped("experiments")
    return sorted(p.stem for p in folder.glob("*.toml")) if folder else []


def find_experiment(file: str) -> str:
    """``file`` itself if it exists, else the shipped experiment of that name
    (``paper`` or ``paper.toml``); else ParameterError listing the shipped names."""
    path = Path(file)
    if path.exists():
        return file
    name = path.name.removesuffix(".toml")
    folder = shipped("experiments")
    if folder is not None and path.parent == Path(".") and (folder / f"{name}.toml").is_file():
        return str(folder / f"{name}.toml")
    names = experiment_names()
    raise ParameterError("FILE", file, "cannot be read (no such file), and it is not the name "
                         f"of a shipped experiment ({', '.join(names) or 'none found'})"
                         + suggestion(name, names))


def copy_notebooks(directory: str | Path) -> list[Path]:
    """Copy the shipped notebooks into ``directory`` (created if need be); refuses,
    before copying anything, to overwrite a file already there."""
    source = shipped("notebooks")
    if source is None:
        raise ParameterError("notebooks", None, "this installation has no notebooks")
    directory = Path(directory)
    notebooks = sorted(source.glob("*.ipynb"))
    if directory.exists() and not directory.is_dir():
        raise ParameterError("DIR", str(directory), "is a file, not a folder")
    taken = [p.name for p in notebooks if (directory / p.name).exists()]
    if taken:
        raise ParameterError("DIR", str(directory), f"already holds {taken[0]}"
                             + (f" and {len(taken) - 1} more notebooks" if len(taken) > 1 else "")
                             + "; give a new or empty folder (your work there is kept)")
    directory.mkdir(parents=True, exist_ok=True)
    return [Path(shutil.copy2(p, directory / p.name)) for p in notebooks]
