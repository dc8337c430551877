"""Benchmarks: ``uv run python -m dhlcs_edu.experiments.bench`` prints a table.

Workload (Goldberg's Fig. 6.22 setting, ``experiments/goldberg_random_ga.toml``):
the 6-multiplexer, 100 random rules, GA every 5,000 cycles, 45,000 cycles.
Speeds are wall-clock figures of this machine; tests never depend on them.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from dhlcs_edu.engine.params import Params
from dhlcs_edu.environments.multiplexer import make_run, run_batch
from dhlcs_edu.experiments.naive import NaiveClassifierSystem

WORKLOAD = Params(
    n_rules=100, p_hash=0.5, c_bid=0.1, bid_b1=0.25, bid_b2=0.75, bid_noise=0.075,
    tax_scheme="goldberg", tax_bid=0.01, tax_life=0.0, initial_strength=10.0, reward=1.0,
    bucket_brigade=False, ga_period=5000, p_select=0.2, p_crossover=1.0, p_mutation=0.02)
"""Goldberg's SCS settings on the 6-multiplexer (class100.dta, ga.dta)."""


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def bench_single(steps: int, trace: bool) -> float:
    """Cycles/s of one run; with ``trace`` every cycle builds its Trace record."""
    cs, env = make_run(WORKLOAD, seed=0)
    if not trace:
        return steps / _timed(lambda: cs.run(env, steps))

    def loop():
        for _ in range(steps):
            cs.step(env.message(), env.judge)
    return steps / _timed(loop)


def bench_batch(steps: int, runs: int) -> float:
    """Run-cycles/s of ``runs`` seeds advanced together."""
    return runs * steps / _timed(lambda: run_batch(WORKLOAD, range(runs), steps))


def bench_naive(steps: int) -> float:
    cs = NaiveClassifierSystem(seed=0)
    return steps / _timed(lambda: [cs.step() for _ in range(steps)])


def engine_rows(steps: int, batch_steps: int) -> list[tuple[str, float, str, str]]:
    naive = bench_naive(steps)
    rows = [("naive pure-Python reference (strings, loops)", naive, "cycles/s", "")]
    for label, value, target in (
        ("single run, no trace", bench_single(steps, False), ""),
        ("single run, trace record every cycle", bench_single(steps, True),
         ">= 10x naive (issue 18)"),
        ("batched, 32 seeds", bench_batch(batch_steps, 32), ""),
        ("batched, 64 seeds", bench_batch(batch_steps, 64), ">= 45x naive (issue 18)"),
        ("batched, 128 seeds", bench_batch(batch_steps, 128), ""),
    ):
        unit = "run-cycles/s" if "batched" in label else "cycles/s"
        rows.append((label, value, unit, target))
    rows.append(("naive reference again, after these rows", bench_naive(steps), "cycles/s",
                 "(the host's drift within the run)"))
    return [(label, v, unit, target, v / naive) for label, v, unit, target in rows]


def bench_controller(steps: int, record: bool, repeats: int = 3) -> float:
    """Full steps/s (world + five LCSs + trainer) in one process: the best of
    ``repeats`` fresh runs (as ``timeit`` does), so a busy moment does not count."""
    from dhlcs_edu.experiments.robot import RobotExperiment

    best = 0.0
    for _ in range(repeats):
        controller = RobotExperiment().controller("baseline", 0)
        if record:
            seconds = _timed(lambda c=controller: [c.step() for _ in range(steps)])
        else:
            seconds = _timed(lambda c=controller: c.run(steps))
        best = max(best, steps / seconds)
    return best


def bench_lockstep(steps: int, seeds: int = 10, repeats: int = 3) -> float:
    """Full steps/s per robot when ``seeds`` controllers run in lockstep, as the paper
    experiment runs them (:func:`~dhlcs_edu.environments.robot.batch.run_controllers`):
    the best of ``repeats`` fresh batches."""
    from dhlcs_edu.environments.robot.batch import run_controllers
    from dhlcs_edu.experiments.robot import RobotExperiment

    best = 0.0
    for _ in range(repeats):
        controllers = [RobotExperiment().controller("baseline", s) for s in range(seeds)]
        seconds = _timed(lambda c=controllers: run_controllers(c, steps))
        best = max(best, seeds * steps / seconds)
    return best


def bench_lockstep_variants(steps: int, seeds: int = 5, repeats: int = 2,
                            arrays_only: bool = False) -> float:
    """Full steps/s per robot when every variant of the paper experiment runs with
    ``seeds`` seeds in one lockstep batch (9 variants x 5 seeds = 45 robots: one worker
    process's share of the experiment on two cores): the best of ``repeats``.
    ``arrays_only``: as the experiment runs them
    (:func:`~dhlcs_edu.environments.robot.batch.run_results`: B and E as printed are
    checked, not run), so the speed counts the runs' results, not the robots simulated."""
    from dhlcs_edu.environments.robot.batch import run_controllers, run_results
    from dhlcs_edu.experiments.robot import DEFAULT_VARIANTS, RobotExperiment

    best = 0.0
    run = run_results if arrays_only else run_controllers
    for _ in range(repeats):
        exp = RobotExperiment()
        controllers = [exp.controller(v, s) for v in DEFAULT_VARIANTS for s in range(seeds)]
        seconds = _timed(lambda c=controllers: run(c, steps))
        best = max(best, len(controllers) * steps / seconds)
    return best


def bench_paper_experiment(path: str = "experiments/paper.toml"
                           ) -> tuple[float, float, float, int, int, int]:
    """Wall time of the default paper experiment on this machine's cores, as ``dhlcs run``
    does it: every run and reference, then the figures and tables it writes (into a
    temporary directory); that time's share spent writing them; the peak memory (the
    largest of this process and its worker processes); the runs, steps and references."""
    import resource
    import tempfile

    from dhlcs_edu.experiments.jobs import compare
    from dhlcs_edu.experiments.reports import write_outputs
    from dhlcs_edu.experiments.robot import load_robot_experiment

    exp = load_robot_experiment(path)
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        comparison = compare(exp, progress=False)
        ran = time.perf_counter()
        write_outputs(comparison, out)
        end = time.perf_counter()
    peak_kib = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                   resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
    return (end - start, end - ran, peak_kib / 1024, len(exp.labels) * len(exp.seeds),
            exp.steps, len(exp.references) * len(exp.seeds))


def bench_naive_together(steps: int, copies: int) -> float:
    """The slowest of ``copies`` naive references run at once in separate processes, one
    per core, as the experiment's workers run: a host whose cores are shared can give one
    process its full speed and two much less, which a single reference does not show."""
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(copies) as pool:
        return min(pool.map(bench_naive, [steps] * copies))


NAIVE_AFTER = 20000
"""Cycles of the naive reference taken again after the paper experiment: a host's speed
can drift within one bench run, so the experiment's work is stated against both."""


def robot_rows(steps: int, naive: float) -> list[tuple]:
    """The robot's rows; ``naive``: the naive reference's cycles/s of the same run, so
    each speed is also stated as a multiple of it (hosts of one kind differ by up to 2x;
    it is measured again just before these rows, since a host drifts within a run)."""
    rows = [("naive pure-Python reference, just before these rows", naive, "cycles/s", "",
             1.0)]
    rows += [(label, v, "steps/s", target, v / naive) for label, v, target in (
        ("full step (world + 5 LCSs), no records, best of 3",
         bench_controller(steps, False), ">= 1.0x naive"),
        ("full step (world + 5 LCSs), StepRecord each, best of 3",
         bench_controller(steps // 2, True), ""),
        ("full step, 10 robots in lockstep, per robot",
         bench_lockstep(steps), ">= 2.5x naive"),
        ("full step, 9 variants x 5 seeds in lockstep, per robot",
         bench_lockstep_variants(steps // 4), ""),
        ("the same 45 runs' arrays as the experiment takes them, per run",
         bench_lockstep_variants(steps // 4, arrays_only=True),
         "B and E as printed checked, not run"))]
    seconds, writing, peak_mib, runs, steps, refs = bench_paper_experiment()
    after = bench_naive(NAIVE_AFTER)
    cores = os.cpu_count() or 1
    together = bench_naive_together(NAIVE_AFTER, cores)
    rows += [(f"paper experiment ({runs} runs + {refs} references x {steps:,} steps)",
              seconds, "s wall", "figures and tables included, as dhlcs run"),
             ("... of which writing the figures and tables", writing, "s wall", ""),
             ("paper experiment: wall time x naive cycles/s", seconds * naive, "(work)",
              "<= 1,000,000 (issue 15); <= 540,000 (issue 18)"),
             ("naive reference again, right after the experiment", after, "cycles/s", ""),
             ("paper experiment: wall time x that naive", seconds * after, "(work)",
              "(the same targets; hosts drift within a run)"),
             (f"naive reference, {cores} at once (one per core), the slowest", together,
              "cycles/s", "what the host gave each of the experiment's workers"),
             ("paper experiment peak memory (largest process)", peak_mib, "MiB", "<= 1,024")]
    return rows


def print_table(rows) -> None:
    print(f"{'benchmark':<54} {'value':>12} {'unit':<13} {'x naive':>8}  target")
    for label, value, unit, target, *ratio in rows:
        r = f"{ratio[0]:8.2f}" if ratio else " " * 8  # 0.99 must not read as 1.0
        number = f"{value:12,.1f}" if unit.startswith("s ") else f"{value:12,.0f}"
        print(f"{label:<54} {number} {unit:<13} {r}  {target}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m dhlcs_edu.experiments.bench",
        description="Speed of the engine and the robot, each beside the naive pure-Python "
                    "reference of the same run (wall clock; tests never depend on it).")
    parser.add_argument("--steps", type=int, default=45000,
                        help="cycles per run (default 45,000, Goldberg's Fig. 6.22)")
    parser.add_argument("--batch-steps", type=int, default=None,
                        help="cycles per run in batched mode (default: --steps)")
    parser.add_argument("--skip-robot", action="store_true",
                        help="only the classifier-system benchmarks")
    args = parser.parse_args(argv)
    print(f"dhlcs-edu benchmark on {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}")
    print("workload: 6-multiplexer, 100 random rules, GA every 5,000 cycles, "
          f"{args.steps:,} cycles")
    rows = engine_rows(args.steps, args.batch_steps or args.steps)
    print_table(rows)
    if not args.skip_robot:
        print()
        print("robot: the paper's hierarchical controller on the default layout "
              "(experiments/paper.toml)")
        print_table(robot_rows(10000, bench_naive(args.steps)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
