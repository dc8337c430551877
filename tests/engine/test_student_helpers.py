"""Library helpers the notebooks 05-07 call: the GA's mating records, an approach's
threshold and pool over a store, the specificity statistics, and seed sweeps."""

from __future__ import annotations

import math
import statistics

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import ga
from dhlcs_edu.engine.approaches import (
    APPROACHES,
    specificity_statistics,
    threshold_table,
)
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.rules import match
from dhlcs_edu.engine.store import random_store, store_from_rules
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.experiment import load_experiment, run_experiment
from dhlcs_edu.experiments.sweep import run_sweep


# -- the GA's mating records --------------------------------------------------------------
def test_matings_describe_exactly_what_run_ga_did():
    store = random_store(20, (6,), 1, 0.5, 10.0, np.random.default_rng(3))
    store.strength[:] = np.random.default_rng(4).uniform(1, 20, 20)
    twin = store.copy()
    matings: list[ga.Mating] = []
    births = ga.run_ga(store, np.random.default_rng(5), 0.5, 1.0, 0.05, matings=matings)
    plain = ga.run_ga(twin, np.random.default_rng(5), 0.5, 1.0, 0.05)
    assert births == plain, "recording the matings must not change the GA"
    assert store.texts() == twin.texts()
    assert len(matings) == 5 and len(births) == 10
    last_child = {}
    for m in matings:
        for child, victim, found in zip(m.children, m.replaced, m.candidates, strict=True):
            assert victim in [i for i, _ in found], "crowding replaces one of its candidates"
            last_child[victim] = ga.genome_text(child, 6)
        if m.site:
            a, b = m.parent_genomes
            assert m.crossed[0].tolist() == a[:m.site].tolist() + b[m.site:].tolist()
    for victim, text in last_child.items():
        assert store.rule_text(victim) == text


def test_weakest_replacement_has_no_candidates():
    store = store_from_rules(["000:0", "111:1", "0#1:0", "###:1"], 10.0)
    store.strength[:] = [5.0, 9.0, 1.0, 7.0]
    matings: list[ga.Mating] = []
    ga.run_ga(store, np.random.default_rng(0), 0.5, 0.0, 0.0, "weakest", matings=matings)
    (m,) = matings
    assert m.candidates == ((), ()) and m.replaced[0] == 2


def test_genome_text():
    assert ga.genome_text(np.array([1, 2, 0, 1]), 3) == "1#0:1"


# -- approaches over a store --------------------------------------------------------------
def test_thresholds_over_a_random_store_are_the_course_notes_numbers():
    store = random_store(164, (4,), 4, 0.5, 50.0, np.random.default_rng(0))
    rows = {r["name"]: r for r in threshold_table(store)}
    assert round(rows["A"]["threshold"], 4) == 0.0030 and rows["A"]["eligible"] == 8
    assert round(rows["C"]["threshold"], 4) == 0.6126 and rows["C"]["eligible"] == 105
    assert rows["E"]["threshold"] == 1.0 and rows["E"]["eligible"] == 164
    assert rows["baseline"]["threshold"] == math.inf
    assert rows["D"]["comparison"] == "≤" and rows["C"]["comparison"] == "<"


conditions = st.lists(st.text("01#", min_size=4, max_size=4), min_size=2, max_size=30)


@given(conditions)
@settings(max_examples=60, deadline=None)
def test_statistics_and_thresholds_match_a_simple_reference(conds):
    store = store_from_rules([c + ":0" for c in conds], 50.0)
    sigma = [(4 - c.count("#")) / 4 for c in conds]
    hashed = [s for s, c in zip(sigma, conds, strict=True) if "#" in c]
    stats = specificity_statistics(store)
    assert stats.n == len(conds) and stats.n_with_hash == len(hashed)
    assert stats.n_all_hash == conds.count("####")
    assert math.isclose(stats.mean, sum(sigma) / len(sigma), abs_tol=1e-12)
    assert math.isclose(stats.stdev, statistics.stdev(sigma), abs_tol=1e-12)
    assert math.isclose(stats.var, statistics.variance(sigma), abs_tol=1e-12)
    c = APPROACHES["C"].threshold_over(store)
    if hashed:
        assert math.isclose(c, 1.25 * sum(hashed) / len(hashed), abs_tol=1e-12)
        a = APPROACHES["A"].threshold_over(store)
        assert math.isclose(a, sum(hashed) / len(hashed) / len(conds), abs_tol=1e-12)
    else:
        assert math.isnan(c)


@given(conditions, st.integers(0, 15), st.sampled_from(sorted(APPROACHES)))
@settings(max_examples=60, deadline=None)
def test_pool_is_the_engine_admission(conds, message, name):
    store = store_from_rules([c + ":0" for c in conds], 50.0)
    cs = ClassifierSystem(Params(approach=name, ga_period=0, n_rules=len(conds)),
                          rules=[c + ":0" for c in conds])
    trace = cs.step(message)
    assert APPROACHES[name].pool(store, message).tolist() == trace.admitted.tolist()
    matched = match(store.care, store.value, message)
    assert set(APPROACHES[name].pool(store, message)) <= set(np.flatnonzero(matched))


# -- seed sweeps --------------------------------------------------------------------------
def test_sweep_is_the_single_runs_and_does_not_depend_on_chunks():
    exp = load_experiment("experiments/goldberg_default_hierarchy_plain.toml")
    sweep = run_sweep(exp, 3, steps=300, chunk=2)
    assert sweep.correct.shape == (3, 300) and sweep.seeds == (0, 1, 2)
    assert np.array_equal(sweep.correct, run_sweep(exp, [0, 1, 2], steps=300).correct)
    single = run_experiment(load_experiment(
        "experiments/goldberg_default_hierarchy_plain.toml", {"seed": 1, "steps": 300}))
    assert np.array_equal(sweep.correct[1], single.correct)
    assert sweep.ci[0] <= sweep.mean <= sweep.ci[1]
    assert math.isclose(sweep.mean, sweep.final.mean())
    mean, lo, hi = sweep.band()
    assert mean.shape == (300,) and (lo <= mean + 1e-12).all()
    top = sweep.strongest(0)
    assert top[0][1] >= top[1][1] and top[0][0] in sweep.stores[0].texts()
    assert 1 <= sweep.distinct_rules()[0] <= 7


def test_sweep_overrides_and_progress():
    exp = load_experiment("experiments/goldberg_default_hierarchy.toml")
    calls = []
    s = run_sweep(exp, 4, steps=50, chunk=3, progress=lambda d, t: calls.append((d, t)),
                  bid_b1=1.0, bid_b2=0.0)
    assert calls == [(3, 4), (4, 4)]
    assert s.experiment.params.bid_b2 == 0.0 and s.summary()["steps"] == 50


@pytest.mark.parametrize("seeds", [0, [], "3"])
def test_sweep_bad_seeds(seeds):
    exp = load_experiment("experiments/goldberg_perfect.toml")
    with pytest.raises(ParameterError, match="seeds"):
        run_sweep(exp, seeds, steps=10)
