"""The paper experiment's lockstep jobs: every variant of a wiring in one batch."""

import dataclasses

import numpy as np

from dhlcs_edu.experiments import jobs as job_plans
from dhlcs_edu.experiments.jobs import batch_job, batch_jobs
from dhlcs_edu.experiments.robot import load_robot_experiment


def runs_of(jobs):
    return [(label, s) for (_, _, runs, seeds), _ in jobs for label, _ in runs for s in seeds]


def test_every_run_is_in_exactly_one_job_and_the_workers_share_them():
    exp = load_robot_experiment("experiments/paper.toml")
    for workers in (1, 2, 3, 4):
        jobs = batch_jobs(exp, workers)
        got = runs_of(jobs)
        assert sorted(got) == sorted((label, s) for label in exp.labels for s in exp.seeds)
        assert len(got) == len(set(got))
        assert len(jobs) >= min(workers, len(exp.seeds))
        for (_, wiring, runs, seeds), n in jobs:
            assert wiring == "hierarchical" and len(runs) == len(exp.variants)
            assert n == len(runs) * len(seeds) and len(seeds) <= exp.batch
    assert len(batch_jobs(exp, 2)) == 2  # the paper's 90 runs: two jobs of 45


def test_a_wiring_whose_tables_are_large_runs_fewer_seeds_per_job(monkeypatch):
    exp = load_robot_experiment("experiments/paper.toml")
    exp = dataclasses.replace(exp, wirings=("hierarchical", "flat"))
    monkeypatch.setattr(job_plans, "TABLE_BUDGET", 10 * 2**20)
    sizes = {}
    for (_, wiring, _, seeds), _ in batch_jobs(exp, 1):
        sizes.setdefault(wiring, set()).add(len(seeds))
    assert max(sizes["flat"]) < max(sizes["hierarchical"]) == 10


def test_a_job_of_every_variant_gives_each_run_alone():
    exp = load_robot_experiment("experiments/paper.toml", {
        "seeds": 2, "steps": 120, "variants": ["baseline", "A", "E-intended"]})
    (args, n), = batch_jobs(exp, 1)
    got = batch_job(*args)
    assert len(got) == n == 6
    for label, seed, arrays in got:
        alone = exp.controller(label, seed).run(exp.steps)
        assert list(alone) == list(arrays)
        for key in alone:
            np.testing.assert_array_equal(alone[key], arrays[key], err_msg=f"{label} {key}")
