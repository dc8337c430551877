"""What runs *inside* the sandbox (``python -m dhlcs_edu.teaching.grading.inside``).

``notebook JOB``: execute the private copy of one submission with nbclient (client
and kernel both in the sandbox; they talk over its private loopback), then run one
export cell that writes the answers as plain data (:func:`.plain.export_answers`).
Writes ``cells.json`` (which cells raised) next to the job. Nothing here judges: every
file this process writes may have been rewritten by the student's code, and the
grader treats it as data.

``function JOB``: read a job (a function answer's source, the names it uses
and the test cases' arguments), call the function on each case, write one JSON line
per case to the stdout it was started with (the function's own prints go nowhere).
The reference outputs are not in this process.
"""

from __future__ import annotations

import builtins
import importlib
import json
import os
import signal
import sys
import warnings
from pathlib import Path

EXPORT_CELL = """\
from dhlcs_edu.teaching.grading.plain import export_answers as _dhlcs_export_answers
_dhlcs_export_answers(globals(), {wanted!r}, {path!r})
"""


def _first_error(cell) -> str | None:
    for out in cell.get("outputs", []):
        if out.get("output_type") == "error":
            value = str(out.get("evalue", "")).strip().splitlines()
            return f"{out.get('ename', 'Error')}: {value[0]}" if value else out.get("ename")
    return None


def _one_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return f"{type(err).__name__}: {text[0]}" if text else type(err).__name__


def run_notebook(job_path: str) -> None:
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, signal.SIG_IGN)  # the grader stops us with SIGKILL only
    job = json.loads(Path(job_path).read_text())
    here = Path(job_path).parent
    nb = nbformat.read(here / job["notebook"], as_version=4)
    client = NotebookClient(nb, timeout=job["cell_timeout"], kernel_name="python3",
                            allow_errors=True, interrupt_on_timeout=True,
                            resources={"metadata": {"path": str(here)}},
                            extra_arguments=["--log-level=CRITICAL"])
    errors: dict[str, str] = {}
    fatal = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            with client.setup_kernel():
                for i, cell in enumerate(nb.cells):
                    if cell.get("cell_type") != "code":
                        continue
                    try:
                        client.execute_cell(cell, i)
                    except CellTimeoutError:
                        errors[str(i)] = f"ran past the {job['cell_timeout']} s cell limit"
                        continue
                    except DeadKernelError:
                        fatal = f"the kernel died in cell {i + 1}"
                        break
                    err = _first_error(cell)
                    if err and err.startswith("KeyboardInterrupt"):  # interrupt_on_timeout
                        err = f"ran past the {job['cell_timeout']} s cell limit (interrupted)"
                    if err:
                        errors[str(i)] = err
                    cell.outputs = []  # only errors are needed: keep the runner small
                if fatal is None:
                    export = nbformat.v4.new_code_cell(EXPORT_CELL.format(
                        wanted=job["wanted"], path=str(here / "answers.json")))
                    nb.cells.append(export)
                    client.execute_cell(export, len(nb.cells) - 1)
                    if _first_error(export):
                        fatal = f"the grader's export cell raised {_first_error(export)}"
        except Exception as err:  # a kernel that would not start, a dead kernel
            fatal = fatal or f"did not finish: {_one_line(err)}"
    (here / "cells.json").write_text(json.dumps({"errors": errors, "fatal": fatal}))


def _environment(env: dict, namespace: dict) -> None:
    """Rebuild the globals a function answer uses (modules, imports, helpers, constants)."""
    from dhlcs_edu.teaching.grading.plain import decode

    for name, spec in env.items():
        try:
            if "module" in spec:
                namespace[name] = importlib.import_module(spec["module"])
            elif "from" in spec:
                obj = importlib.import_module(spec["from"])
                for part in spec["name"].split("."):
                    obj = getattr(obj, part)
                namespace[name] = obj
            elif "value" in spec:
                namespace[name] = decode(spec["value"], arrays=True)
            elif spec.get("t") == "function" and spec.get("source"):
                _environment(spec.get("env", {}), namespace)
                exec(compile(spec["source"], f"<helper {name}>", "exec"), namespace)
        except Exception:  # a name we cannot rebuild: the call will raise NameError
            continue


def run_function(job_path: str) -> None:
    from dhlcs_edu.teaching.exercises.core import CALL_SECONDS, TooSlow, is_stub, time_limit
    from dhlcs_edu.teaching.grading.plain import decode, encode

    job = json.loads(Path(job_path).read_text())
    out = os.fdopen(os.dup(1), "w")
    null = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):
        os.dup2(null, fd)

    def emit(obj) -> None:
        out.write(json.dumps(obj) + "\n")
        out.flush()

    namespace: dict = {"__name__": "__main__", "__builtins__": builtins}
    try:
        _environment(job.get("env", {}), namespace)
        exec(compile(job["source"], "<answer>", "exec"), namespace)
        func = namespace[job["var"]]
    except BaseException as err:
        emit({"setup_error": _one_line(err)})
        return
    if not callable(func):
        emit({"setup_error": f"`{job['var']}` is not a function"})
        return
    emit({"stub": bool(is_stub(func))})
    for args in job["cases"]:
        args = decode(args, arrays=True)
        try:
            with time_limit(CALL_SECONDS):
                got = func(*args)
        except TooSlow:
            emit({"too_slow": True})
            return
        except BaseException as err:
            emit({"raised": _one_line(err)})
            return
        emit({"returned": encode(got)})


if __name__ == "__main__":
    {"notebook": lambda: run_notebook(sys.argv[2]), "function": lambda: run_function(sys.argv[2])}[sys.argv[1]]()
