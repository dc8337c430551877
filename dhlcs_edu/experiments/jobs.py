"""The paper's experiment as jobs: every configuration and seed, run on any executor.

Each (configuration, seed) run is an independent job: a fresh controller, the
same seed for every configuration (so the comparison is paired: the same world
starts and the same initial rules), ``steps`` controller steps; a configuration's
seeds run in lockstep, every variant of a wiring in one batch (:func:`batch_job`). The reference
policies (:mod:`dhlcs_edu.environments.robot.references`: random = the floor,
perfect = the ceiling, always-45°-off = the sloppy robot, always-90°-off = a
consistently wrong policy) run on the same layout and seeds (:func:`reference_job`).
:func:`plan_jobs` lists the jobs; :func:`compare` runs them on any
:class:`concurrent.futures.Executor` — local processes by default, or a
``dask.distributed`` cluster (``Client.get_executor()``) — with a progress bar and a
clean Ctrl-C, and returns a :class:`~dhlcs_edu.experiments.comparison.Comparison`.
Results do not depend on the executor or on job order.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import queue
import signal
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, ProcessPoolExecutor, wait
from contextlib import contextmanager

import numpy as np

from dhlcs_edu.environments.robot.batch import run_results
from dhlcs_edu.environments.robot.references import run_references
from dhlcs_edu.environments.robot.wiring import WIRINGS
from dhlcs_edu.experiments.comparison import Comparison
from dhlcs_edu.experiments.progress import Interrupted, Progress
from dhlcs_edu.experiments.robot import RobotExperiment

PROGRESS_EVERY = 100
"""A worker of the local pool reports its job's progress every 100 lockstep steps."""
TABLE_BUDGET = 384 * 2**20
"""A lockstep job's tables of every message (:mod:`~dhlcs_edu.environments.robot.batch`)
stay within 384 MiB: a wiring whose LCSs read 12 bits (flat, monolithic) runs fewer
seeds per job."""
TABLE_BYTES = 1
"""Bytes per (message, rule) entry of those tables: one mask (which rules match)."""
_REPORTS = None
"""In a worker of :func:`compare`'s own pool: the queue its jobs report progress to."""


def _worker_init(reports) -> None:
    """A worker of :func:`compare`'s pool: Ctrl-C is the parent's to handle (it cancels
    the queued jobs and ends the workers), and progress goes to ``reports``."""
    global _REPORTS
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _REPORTS = reports


def batch_job(exp: RobotExperiment, wiring: str, runs: Sequence[tuple[str, str]],
              seeds: Sequence[int], job: int = -1
              ) -> list[tuple[str, int, dict[str, np.ndarray]]]:
    """The runs of every ``(label, variant)`` of ``runs`` with every seed, all in one
    lockstep batch (:func:`run_results`: the approaches may differ, and a variant whose
    approach decides as another's is checked rather than run): for each, exactly
    ``exp.controller(variant, seed, wiring).run(exp.steps)``, computed faster (a
    top-level function, so process pools and dask workers can import it). In a worker
    of :func:`compare`'s pool, ``(job, steps done)`` goes to its progress queue every
    :data:`PROGRESS_EVERY` steps."""
    keys = [(label, s) for label, _ in runs for s in seeds]
    controllers = [exp.controller(variant, s, wiring) for _, variant in runs for s in seeds]
    reports = _REPORTS
    progress = None if reports is None else (lambda t: reports.put((job, t)))
    return [(label, s, arrays) for (label, s), arrays in zip(
        keys, run_results(controllers, exp.steps, progress, PROGRESS_EVERY),
        strict=True)]


def batch_jobs(exp: RobotExperiment, workers: int) -> list[tuple[tuple, int]]:
    """The lockstep jobs of ``exp``: per wiring, every variant in one batch, the seeds
    split into at most ``exp.batch`` per job, into at least ``workers`` jobs where there
    are seeds enough (so every worker process has one), and into batches whose tables
    fit :data:`TABLE_BUDGET`. Each as ``(arguments of :func:`batch_job`, runs)``; the
    results do not depend on the split."""
    size = max(1, min(exp.batch, math.ceil(len(exp.seeds) / max(1, workers))))
    jobs = []
    for w in exp.wirings:
        runs = tuple((label, v) for label, wiring, v in exp.runs() if wiring == w)
        per_seed = len(runs) * sum((1 << cs.store.condition_length) * cs.store.n
                                   for cs in exp.controller(wiring=w).systems.values())
        fits = max(1, TABLE_BUDGET // (TABLE_BYTES * per_seed))
        for chunk in _chunks(exp.seeds, min(size, fits)):
            jobs.append(((exp, w, runs, chunk), len(runs) * len(chunk)))
    return jobs


def reference_job(exp: RobotExperiment, policies: Sequence[str],
                  seed: int) -> list[tuple[str, int, dict[str, np.ndarray]]]:
    """The runs of the reference ``policies`` on the experiment's layout and ``seed``
    (:func:`~dhlcs_edu.environments.robot.references.run_references`: "lookup"
    tabulates on, and where it provably can, reuses, the perfect robot's path), in
    the order of ``policies``, like :func:`batch_job`'s."""
    runs = run_references(policies, seed, exp.steps, exp.load_layout(),
                          exp.heading_tolerance, WIRINGS[exp.wiring])
    return [(policy, seed, runs[policy]) for policy in policies]


def plan_jobs(exp: RobotExperiment, workers: int = 1) -> list[tuple[Callable, tuple, int]]:
    """Every job of ``exp`` as ``(function, arguments, runs)``: per wiring, every
    variant in lockstep on chunks of seeds (:func:`batch_jobs`, :func:`batch_job`), then
    one :func:`reference_job` per seed with every reference policy."""
    jobs = [(batch_job, fargs, n) for fargs, n in batch_jobs(exp, workers)]
    if exp.references:
        jobs += [(reference_job, (exp, exp.references, s), len(exp.references))
                 for s in exp.seeds]
    return jobs


def compare(exp: RobotExperiment, executor: Executor | None = None,
            progress: bool = True, estimate: bool | None = None) -> Comparison:
    """Run every (configuration, seed) job of ``exp`` and its references on
    ``executor`` (default: a local process pool with ``exp.workers`` or all cores).

    ``progress``: a bar of the steps done (per block of lockstep steps inside each
    job on the local pool; per finished job elsewhere) with an ETA, and one line with
    the estimated duration of a long run (``estimate``, default: as ``progress``). A Ctrl-C (KeyboardInterrupt) cancels the
    queued jobs, ends the local pool's worker processes and raises :class:`Interrupted`
    with the number of runs finished."""
    own = executor is None
    reports = None
    others = frozenset(multiprocessing.active_children())  # not the pool's workers
    workers = exp.workers or os.cpu_count() or 1
    if own:
        context = multiprocessing.get_context()
        reports = context.Queue()
        executor = ProcessPoolExecutor(max_workers=workers,
                                       mp_context=context, initializer=_worker_init,
                                       initargs=(reports,))
    results: dict[tuple[str, int], dict[str, np.ndarray]] = {}
    refs: dict[tuple[str, int], dict[str, np.ndarray]] = {}
    jobs = plan_jobs(exp, workers)
    total = sum(n for _, _, n in jobs)
    bar = Progress(total * exp.steps, "step", "runs", bar=progress,
                   estimate=progress if estimate is None else estimate)
    bar.note(f"0/{total} runs")
    steps_done = [0] * len(jobs)  # per job, in steps x seeds
    futures: dict = {}
    try:
        for k, (fn, fargs, _) in enumerate(jobs):
            extra = (k,) if fn is batch_job else ()
            futures[executor.submit(fn, *fargs, *extra)] = k
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            for job, t in _drain(reports):
                n = jobs[job][2] * t
                bar.advance(n - steps_done[job])
                steps_done[job] = max(steps_done[job], n)
            for future in done:
                k = futures[future]
                for label, seed, arrays in future.result():
                    (refs if label in exp.references and label not in exp.labels
                     else results)[(label, seed)] = arrays
                bar.advance(jobs[k][2] * exp.steps - steps_done[k])
                steps_done[k] = jobs[k][2] * exp.steps
                bar.note(f"{len(results) + len(refs)}/{total} runs")
    except BaseException as err:  # a Ctrl-C, or a job that failed: the rest would be waste
        bar.close()
        for future in futures:
            future.cancel()
        if own:
            with _no_interrupts():  # a second Ctrl-C must not leave workers behind
                _end_pool(executor, others)
            own = False
        if isinstance(err, KeyboardInterrupt):
            raise Interrupted(len(results) + len(refs), total, "runs") from None
        raise
    finally:
        bar.close()
        if own:
            executor.shutdown()
    return Comparison(exp, _stack(results, exp.labels, exp.seeds),
                      _stack(refs, exp.references, exp.seeds))


def _drain(reports) -> list[tuple[int, int]]:
    """Every progress report waiting in the queue (none without a queue)."""
    out = []
    while reports is not None:
        try:
            out.append(reports.get_nowait())
        except queue.Empty:
            break
    return out


@contextmanager
def _no_interrupts():
    """SIGINT ignored inside the block (only the main thread can set handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _end_pool(executor: ProcessPoolExecutor, others: frozenset = frozenset()) -> None:
    """Cancel the pool's queued jobs and end its worker processes now (SIGTERM, then
    SIGKILL after a second), without waiting for the running jobs. The workers are
    this process's live :mod:`multiprocessing` children
    (:func:`multiprocessing.active_children`) other than ``others``, those alive before
    the pool was made."""
    executor.shutdown(wait=False, cancel_futures=True)
    processes = [p for p in multiprocessing.active_children() if p not in others]
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=1)
        if p.is_alive():
            p.kill()
            p.join(timeout=1)


def _chunks(seeds: Sequence[int], size: int) -> list[tuple[int, ...]]:
    """``seeds`` in consecutive groups of ``size`` (the last may be shorter)."""
    return [tuple(seeds[i:i + size]) for i in range(0, len(seeds), size)]


def _stack(results, labels, seeds) -> dict[str, dict[str, np.ndarray]]:
    out = {}
    for label in labels:
        per_seed = [results[(label, s)] for s in seeds]
        out[label] = {k: np.stack([r[k] for r in per_seed]) for k in per_seed[0]}
    return out
