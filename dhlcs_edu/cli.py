"""The ``dhlcs`` command line (also ``python -m dhlcs_edu``), above every layer: it
runs the experiments and hands ``check`` to the teaching layer.

    dhlcs run FILE [--seed N | --seeds N|LIST] [--steps N] [--set key=value ...]
                   [--json] [--out DIR]
                   [--no-progress]
                   [--executor process|dask] [--dask-address ADDR] [--workers N]
                                                         (the last three: robot files only)
    dhlcs check PATH... [--csv] [--out FILE] [--jobs N] [--notebook NN] [--timeout S]
                [--notebook-timeout S] [--function-timeout S] [--memory-mb MB]
                [--full-sizes] [--unsafe-no-sandbox]  (dhlcs_edu/teaching/checking.py)
    dhlcs notebooks DIR                 copy the notebooks into DIR
    dhlcs lab [DIR] [--dry-run] [-- JUPYTER-ARGS...]   JupyterLab on DIR (--allow-root as root)
    dhlcs --version

FILE is a path or the name of a shipped experiment (``dhlcs run paper``).

Bad input prints one line (``dhlcs: error: ...``) and exits with status 2.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tomllib

from dhlcs_edu import __version__
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.progress import Interrupted, Progress, check_memory
from dhlcs_edu.kit import experiment_names, find_experiment

MULTIPLEXER_BYTES = 24
"""Bytes per cycle of a multiplexer run's results (the move flags, eq. (1) and the
moving window, 17 bytes, and some room)."""
SWEEP_BYTES = 24
"""Bytes per cycle and seed of a sweep (the flags twice, and the CSV's two curves)."""
ROBOT_BYTES = 24
"""Bytes per cycle and run of a robot experiment (9 per-step arrays of one byte, kept
twice while they are stacked, and some room)."""
ROBOT_OUTPUT_BYTES = 64
"""Bytes per cycle and seed while the outputs are drawn (float curves of one
configuration at a time)."""


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2
    (no usage dump); the ``dhlcs-tui`` command line uses it too."""

    def error(self, message: str):
        raise SystemExit(fail(message, self.prog.split()[0]))


def fail(message: str, prog: str = "dhlcs") -> int:
    """Print ``prog: error: message``; returns the exit status for bad input, 2."""
    print(f"{prog}: error: {message}", file=sys.stderr)
    return 2


def parse_assignment(text: str) -> tuple[str, object]:
    """``key=value`` with the value read as TOML (``0.5``, ``true``, ``"C"``) or, failing
    that, as a plain string (``approach=C``)."""
    if "=" not in text:
        raise ParameterError("--set", text, "expected key=value")
    key, raw = (s.strip() for s in text.split("=", 1))
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def _parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="dhlcs", description="Run dhlcs-edu experiments.",
                           epilog="Example: dhlcs run experiments/goldberg_perfect.toml")
    parser.add_argument("--version", action="version", version=f"dhlcs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    run = sub.add_parser("run", help="run an experiment TOML file",
                         description="Run an experiment file: a multiplexer experiment "
                                     "(experiments/goldberg_*.toml) or a robot experiment "
                                     "(experiments/paper.toml).")
    run.add_argument("file", metavar="FILE",
                     help="an experiment TOML file, e.g. experiments/goldberg_perfect.toml, "
                          "or the name of a shipped one: " + ", ".join(experiment_names()))
    run.add_argument("--seed", type=int, metavar="N",
                     help="the seed (overrides the file's seed); a robot file then runs "
                          "this one seed")
    run.add_argument("--seeds", metavar="N|LIST",
                     help="many seeds: a count N (seeds 0..N-1) or a list like 3,5,8; "
                          "multiplexer experiments then run in batched mode")
    run.add_argument("--steps", type=int, metavar="N",
                     help="cycles per run (overrides the file's steps)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override any key of the file (repeatable)")
    run.add_argument("--json", action="store_true", help="print one JSON object")
    run.add_argument("--out", metavar="DIR",
                     help="write performance.csv to DIR (robot experiments: also the PNG "
                          "and the summary; default out/<file name>)")
    run.add_argument("--executor", choices=("process", "dask"), default="process",
                     help="robot experiments: local processes (default) or dask.distributed")
    run.add_argument("--dask-address", metavar="ADDR",
                     help="scheduler address for --executor dask (default: a LocalCluster)")
    run.add_argument("--workers", type=int, metavar="N",
                     help="robot experiments: worker processes")
    run.add_argument("--no-progress", action="store_true",
                     help="hide the progress bar (it shows only on a terminal, and never "
                          "with --json)")
    from dhlcs_edu.teaching.checking import add_check_command  # stdlib-only at import
    add_check_command(sub)
    books = sub.add_parser("notebooks", help="copy the notebooks into a folder",
                           description="Copy the kit's Jupyter notebooks into DIR (created if "
                                       "need be; a notebook already there is never "
                                       "overwritten), e.g. to work on them from an installed "
                                       "kit.")
    books.add_argument("dir", metavar="DIR", help="the folder to copy them into")
    lab = sub.add_parser("lab", help="open JupyterLab on the notebooks",
                         description="Start JupyterLab on DIR. As root (uid 0: containers, CI, "
                                     "cloud shells) Jupyter refuses to start unless given "
                                     "--allow-root; this adds it and says so.")
    lab.add_argument("dir", metavar="DIR", nargs="?",
                     help="the notebooks' folder (default: notebooks/ of this checkout)")
    lab.add_argument("--dry-run", action="store_true",
                     help="print the jupyter command instead of running it")
    lab.set_defaults(jupyter_args=[])
    lab.epilog = "Arguments after -- go to jupyter lab: dhlcs lab DIR -- --no-browser"
    return parser


ROBOT_ONLY = ("--executor", "--dask-address", "--workers")
COMMANDS_HINT = ("give a command: 'run FILE' runs an experiment file "
                 "(e.g. dhlcs run paper), 'check PATH...' grades notebooks, 'notebooks DIR' "
                 "copies them, 'lab' opens JupyterLab; see dhlcs --help")


def _robot_only_flags(args) -> list[str]:
    """The robot-only flags given on the command line (the defaults don't count)."""
    given = {"--executor": args.executor != "process", "--dask-address": args.dask_address,
             "--workers": args.workers is not None}
    return [flag for flag in ROBOT_ONLY if given[flag]]


def _summary_text(s: dict, out: str | None) -> str:
    lines = [
        f"environment {s['environment']}, approach {s['approach']}, seed {s['seed']}, "
        f"{s['steps']} steps",
        f"performance (eq. 1, since the start): {s['proportion_correct']:.4f}",
        f"performance (last {s['window']} moves):  {s['moving_window']:.4f}",
        "strongest rules:",
    ]
    lines += [f"  {r['rule']:<16} {r['strength']:10.4f}" for r in s["strongest_rules"][:5]]
    if out:
        lines.append(f"wrote {out}")
    return "\n".join(lines)


def cmd_run(args) -> int:
    from dhlcs_edu.experiments.experiment import load_experiment, run_experiment
    from dhlcs_edu.files import read_toml

    overrides = dict(parse_assignment(a) for a in args.set)
    if args.seed is not None and args.seeds is not None:
        raise ParameterError("--seed/--seeds", f"{args.seed} and {args.seeds}",
                             "give one of them, not both")
    args.file = find_experiment(args.file)
    data = read_toml(args.file)  # the file is read once; everything below uses ``data``
    robot = {**data, **overrides}.get("environment") == "robot"
    _check_set_keys(overrides, robot)
    _check_out(args.out)
    if robot:
        return cmd_robot(args, overrides, data)
    flags = _robot_only_flags(args)
    if flags:
        raise ParameterError(flags[0], getattr(args, flags[0][2:].replace("-", "_")),
                             f"applies to robot experiments only; {args.file} is a "
                             f"{data.get('environment', 'multiplexer6')} experiment")
    if args.seeds is not None:
        return cmd_sweep(args, overrides, data)
    if args.seed is not None:
        overrides["seed"] = args.seed
    if args.steps is not None:
        overrides["steps"] = args.steps
    exp = load_experiment(args.file, overrides, data=data)
    check_memory("steps", exp.steps, MULTIPLEXER_BYTES, 1)
    bar = Progress(exp.steps, "step", "steps", bar=not args.no_progress and not args.json,
                   estimate=not args.json)
    try:
        result = run_experiment(exp, progress=lambda t: bar.advance(t - bar.done))
    except KeyboardInterrupt:
        raise Interrupted(bar.done, exp.steps, "steps") from None
    finally:
        bar.close()
    summary = result.summary()
    out = _write(lambda: str(result.write_csv(args.out)), args.out, exp.steps, "steps")
    if args.json:
        if out:
            summary["csv"] = out
        print(json.dumps(summary))
    else:
        print(_summary_text(summary, out))
    return 0


def _write(write, out: str | None, total: int, unit: str) -> str | None:
    """``write()`` if ``--out`` was given; a Ctrl-C meanwhile says the file is partial."""
    if out is None:
        return None
    try:
        return write()
    except KeyboardInterrupt:
        raise Interrupted(total, total, unit, f"the files in {out} are partial") from None


def _check_set_keys(overrides: dict, robot: bool) -> None:
    """A ``--set`` key the experiment does not know is --set's error, not the file's."""
    from dhlcs_edu.errors import check_keys

    if robot:
        from dhlcs_edu.experiments.robot import KEYS
    else:
        from dhlcs_edu.experiments.experiment import KEYS
    check_keys(overrides, KEYS, "--set")


def _check_out(out: str | None) -> None:
    """``--out`` names a folder: refuse an existing file before any work is done."""
    from pathlib import Path

    if out is not None and Path(out).exists() and not Path(out).is_dir():
        raise ParameterError("--out", out, "is an existing file; --out names a folder "
                             "(created if need be) for the output files")


def parse_seeds(text: str) -> list[int]:
    """``--seeds``: a count ``N`` (seeds 0..N-1) or a comma-separated list."""
    try:
        if "," not in text:
            n = int(text)
            if n < 1:
                raise ValueError
            return list(range(n))
        seeds = [int(s) for s in text.split(",")]
        if any(s < 0 for s in seeds):
            raise ValueError
    except ValueError:
        raise ParameterError("--seeds", text, "a count >= 1 or a list of integers >= 0 "
                             "like 3,5,8") from None
    twice = next((s for k, s in enumerate(seeds) if s in seeds[:k]), None)
    if twice is not None:
        raise ParameterError("--seeds", text, f"seed {twice} is given twice; give each seed "
                             "once (a repeated seed is the same run counted again)")
    return seeds


def cmd_sweep(args, overrides: dict, data: dict) -> int:
    """``dhlcs run FILE --seeds N`` on a multiplexer experiment: batched mode, where
    run k equals the single run with seed k."""
    from dhlcs_edu.experiments.experiment import load_experiment, write_sweep_csv
    from dhlcs_edu.experiments.sweep import run_sweep

    seeds = parse_seeds(args.seeds)
    if args.steps is not None:
        overrides["steps"] = args.steps
    exp = load_experiment(args.file, overrides, data=data)
    check_memory("steps", exp.steps, SWEEP_BYTES, len(seeds))
    bar = Progress(len(seeds) * exp.steps, "step", "seeds x steps",
                   bar=not args.no_progress and not args.json, estimate=not args.json)
    try:  # chunks of seeds, so the bar moves; the results do not depend on the chunks
        result = run_sweep(exp, seeds, chunk=max(1, min(16, -(-len(seeds) // 8))),
                           progress=lambda k, n: bar.advance(k * exp.steps - bar.done))
    except KeyboardInterrupt:
        raise Interrupted(bar.done // exp.steps, len(seeds), "seeds") from None
    finally:
        bar.close()
    final, (lo, hi) = result.final, result.ci
    out = _write(lambda: str(write_sweep_csv(args.out, seeds, result.correct, exp.window)),
                 args.out, len(seeds), "seeds")
    summary = {"proportion_correct": float(final.mean()), "ci_low": lo, "ci_high": hi,
               "steps": exp.steps, "seeds": seeds, "approach": exp.params.approach,
               "environment": exp.environment,
               "per_seed": {str(s): float(f) for s, f in zip(seeds, final, strict=True)}}
    if args.json:
        if out:
            summary["csv"] = out
        print(json.dumps(summary))
        return 0
    print(f"environment {exp.environment}, approach {exp.params.approach}, "
          f"{len(seeds)} seed{'s' if len(seeds) != 1 else ''} in batched mode, "
          f"{exp.steps} steps each")
    if len(seeds) < 2:
        print(f"performance (eq. 1 at the end): {final.mean():.4f} "
              "(one seed: a confidence interval needs two or more seeds)")
    else:
        print(f"performance (eq. 1 at the end): mean {final.mean():.4f}, "
              f"95% CI [{lo:.4f}, {hi:.4f}], min {final.min():.4f}, max {final.max():.4f}")
    if out:
        print(f"wrote {out}")
    return 0


def _dask_executor(address: str | None):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ParameterError("--executor", "dask", "needs the optional extra: "
                             "uv sync --extra dask (or pip install 'dhlcs-edu[dask]')") from None
    client = Client(address) if address else Client(LocalCluster(processes=True))
    return client, client.get_executor()


def cmd_robot(args, overrides: dict, data: dict) -> int:
    """``dhlcs run`` on a robot experiment: every variant and seed, then the outputs."""
    from pathlib import Path

    from dhlcs_edu.experiments.jobs import compare
    from dhlcs_edu.experiments.reports import (
        LEGEND,
        judged_text,
        summary_markdown,
        write_outputs,
    )
    from dhlcs_edu.experiments.robot import load_robot_experiment

    if args.seed is not None:
        overrides["seeds"] = [args.seed]
    if args.seeds is not None:
        overrides["seeds"] = parse_seeds(args.seeds)
    if args.steps is not None:
        overrides["steps"] = args.steps
    if args.workers is not None:
        overrides["workers"] = args.workers
    exp = load_robot_experiment(args.file, overrides, data=data)
    _check_out(str(Path("out") / Path(args.file).stem) if args.out is None else None)
    runs = len(exp.seeds) * (len(exp.runs()) + len(exp.references))
    check_memory("steps", exp.steps, 1, ROBOT_BYTES * runs + ROBOT_OUTPUT_BYTES * len(exp.seeds))
    out = Path(args.out or Path("out") / Path(args.file).stem)
    client = None
    executor = None
    if args.executor == "dask":
        client, executor = _dask_executor(args.dask_address)
    try:
        comparison = compare(exp, executor, progress=not args.no_progress and not args.json,
                             estimate=not args.json)
    finally:
        if client is not None:
            cluster = None if args.dask_address else client.cluster  # ours: close it too
            import logging  # closing a cluster mid-job (Ctrl-C) logs cancelled tasks
            logging.getLogger("distributed").setLevel(logging.ERROR)
            client.close()
            if cluster is not None:
                cluster.close()
    try:
        paths = write_outputs(comparison, out)
    except KeyboardInterrupt:
        raise Interrupted(runs, runs, "runs", f"the files in {out} are partial") from None
    rows = comparison.summary()
    if args.json:
        print(json.dumps({"steps": exp.steps, "seeds": list(exp.seeds), "wiring": exp.wiring,
                          "wirings": list(exp.wirings), "variants": rows,
                          "files": {k: str(v) for k, v in paths.items()},
                          "proportion_correct": {r["variant"]: r["mean"] for r in rows
                                                 if r["kind"] == "run"},
                          "references": {r["variant"]: r["mean"] for r in rows
                                         if r["kind"] == "reference"}}))
    else:
        print(f"{' vs '.join(exp.wirings)} controller, {len(exp.seeds)} seeds x {exp.steps} "
              f"steps, {len(exp.labels)} configurations, references: "
              f"{', '.join(exp.references) or 'none'}")
        print(summary_markdown(rows, exp.final_window))
        print(f"\n{judged_text(exp)} {LEGEND}")
        print(f"wrote {', '.join(str(p) for p in paths.values())}")
    return 0


def interruptible(command, args) -> int:
    """Run ``command(args)``; a Ctrl-C prints one line (what was done, what was
    written) and gives exit status 130, the shell's for SIGINT."""
    try:
        return command(args)
    except Interrupted as err:
        print(f"dhlcs: {err.line()}", file=sys.stderr)
    except KeyboardInterrupt:
        print("dhlcs: interrupted; nothing written", file=sys.stderr)
    return 130


def cmd_notebooks(args) -> int:
    from dhlcs_edu.kit import copy_notebooks

    copied = copy_notebooks(args.dir)
    print(f"copied {len(copied)} notebooks to {args.dir}; open them with: dhlcs lab {args.dir}")
    return 0


def lab_command(directory: str, extra: list[str], uid: int | None = None) -> list[str]:
    """The ``jupyter lab`` command line for ``directory``; as root (``uid`` 0) it holds
    ``--allow-root``, without which Jupyter refuses to start."""
    uid = os.geteuid() if uid is None and hasattr(os, "geteuid") else uid
    command = [sys.executable, "-m", "jupyterlab", directory, *extra]
    if uid == 0 and "--allow-root" not in extra:
        command.append("--allow-root")
    return command


def cmd_lab(args) -> int:
    from pathlib import Path

    from dhlcs_edu.kit import CHECKOUT

    directory = args.dir
    if directory is None:
        if not (CHECKOUT / "notebooks").is_dir():
            raise ParameterError("DIR", None, "give the notebooks' folder (an installed kit: "
                                 "dhlcs notebooks DIR copies them there first)")
        directory = str(CHECKOUT / "notebooks")
    if not Path(directory).is_dir():
        raise ParameterError("DIR", directory, "is not a folder (dhlcs notebooks DIR makes one)")
    extra = args.jupyter_args
    command = lab_command(directory, extra)
    if "--allow-root" in command and "--allow-root" not in extra:
        print("dhlcs: running as root (uid 0), so adding --allow-root: Jupyter refuses to "
              "start as root without it", file=sys.stderr)
    if args.dry_run:
        print(" ".join(command))
        return 0
    sys.stdout.flush()
    os.execv(command[0], command)  # Jupyter takes over this process (and its Ctrl-C)
    return 0  # pragma: no cover


def cmd_check(args) -> int:
    from dhlcs_edu.teaching.checking import cmd_check as check
    return check(args)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    extra: list[str] = []
    if argv[:1] == ["lab"] and "--" in argv:  # dhlcs lab DIR -- JUPYTER-ARGS
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    args = _parser().parse_args(argv)
    if args.command == "lab":
        args.jupyter_args = extra
    if args.command is None:
        return fail(COMMANDS_HINT)
    try:
        if args.command == "run":
            return interruptible(cmd_run, args)
        return {"check": cmd_check, "notebooks": cmd_notebooks,
                "lab": cmd_lab}[args.command](args)
    except BrokenPipeError:  # e.g. `dhlcs run paper | head -1`: the reader has gone
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (ValueError, OSError) as err:
        return fail(str(err).splitlines()[0] if str(err) else type(err).__name__)
    except MemoryError:
        return fail("out of memory: try fewer rules, runs or steps")


if __name__ == "__main__":
    sys.exit(main())
