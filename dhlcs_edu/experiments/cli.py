"""The ``dhlcs`` command line.

    dhlcs run FILE [--seed N | --seeds N|LIST] [--steps N] [--set key=value ...]
                   [--json] [--out DIR]
                   [--executor process|dask] [--dask-address ADDR] [--workers N]
                   [--no-progress]                       (the last four: robot files only)
    dhlcs check PATH... [--csv] [--out FILE] [--jobs N] [--notebook NN] [--timeout S]
                [--notebook-timeout S] [--function-timeout S] [--memory-mb MB]
                [--full-sizes] [--unsafe-no-sandbox]  (dhlcs_edu/teaching/checking.py)

Bad input prints one line (``dhlcs: error: ...``) and exits with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import tomllib

from dhlcs_edu.errors import ParameterError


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
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    run = sub.add_parser("run", help="run an experiment TOML file",
                         description="Run an experiment file: a multiplexer experiment "
                                     "(experiments/goldberg_*.toml) or a robot experiment "
                                     "(experiments/paper.toml).")
    run.add_argument("file", metavar="FILE",
                     help="an experiment TOML file, e.g. experiments/goldberg_perfect.toml")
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
                     help="robot experiments: hide the progress bar")
    from dhlcs_edu.teaching.checking import add_check_command  # stdlib-only at import
    add_check_command(sub)
    return parser


ROBOT_ONLY = ("--executor", "--dask-address", "--workers", "--no-progress")
COMMANDS_HINT = ("give a command: 'run FILE' runs an experiment file "
                 "(e.g. dhlcs run experiments/goldberg_perfect.toml), 'check PATH...' grades "
                 "notebooks; see dhlcs --help")


def _robot_only_flags(args) -> list[str]:
    """The robot-only flags given on the command line (the defaults don't count)."""
    given = {"--executor": args.executor != "process", "--dask-address": args.dask_address,
             "--workers": args.workers is not None, "--no-progress": args.no_progress}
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
    data = read_toml(args.file)  # the file is read once; everything below uses ``data``
    if {**data, **overrides}.get("environment") == "robot":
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
    result = run_experiment(load_experiment(args.file, overrides, data=data))
    summary = result.summary()
    out = str(result.write_csv(args.out)) if args.out else None
    if args.json:
        if out:
            summary["csv"] = out
        print(json.dumps(summary))
    else:
        print(_summary_text(summary, out))
    return 0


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
        return seeds
    except ValueError:
        raise ParameterError("--seeds", text, "a count >= 1 or a list of integers >= 0 "
                             "like 3,5,8") from None


def cmd_sweep(args, overrides: dict, data: dict) -> int:
    """``dhlcs run FILE --seeds N`` on a multiplexer experiment: batched mode, where
    run k equals the single run with seed k."""
    from dhlcs_edu.environments.multiplexer import run_batch
    from dhlcs_edu.experiments.compare import mean_ci
    from dhlcs_edu.experiments.experiment import ENVIRONMENTS, load_experiment, write_sweep_csv

    seeds = parse_seeds(args.seeds)
    if args.steps is not None:
        overrides["steps"] = args.steps
    exp = load_experiment(args.file, overrides, data=data)
    result = run_batch(exp.params, seeds, exp.steps, rules=exp.rules,
                       address_bits=ENVIRONMENTS[exp.environment])
    final = result.correct.mean(axis=1)
    lo, hi = mean_ci(final)
    out = str(write_sweep_csv(args.out, seeds, result.correct, exp.window)) if args.out else None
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

    from dhlcs_edu.experiments.compare import compare, summary_markdown, write_outputs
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
    out = Path(args.out or Path("out") / Path(args.file).stem)
    client = None
    executor = None
    if args.executor == "dask":
        client, executor = _dask_executor(args.dask_address)
    try:
        comparison = compare(exp, executor, progress=not args.no_progress and not args.json)
    finally:
        if client is not None:
            client.close()
    paths = write_outputs(comparison, out)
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
        print(f"wrote {', '.join(str(p) for p in paths.values())}")
    return 0


def cmd_check(args) -> int:
    from dhlcs_edu.teaching.checking import cmd_check as check
    return check(args)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.command is None:
        return fail(COMMANDS_HINT)
    try:
        return {"run": cmd_run, "check": cmd_check}[args.command](args)
    except (ValueError, OSError) as err:
        return fail(str(err).splitlines()[0] if str(err) else type(err).__name__)
    except MemoryError:
        return fail("out of memory: try fewer rules, runs or steps")


if __name__ == "__main__":
    sys.exit(main())
