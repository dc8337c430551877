"""Stand-ins: a run whose approach decides as another's is checked, not run, and its
arrays are still exactly its own single run's."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import covering
from dhlcs_edu.engine.approaches import APPROACHES, Approach
from dhlcs_edu.engine.stack import STOPPED
from dhlcs_edu.engine.store import random_store
from dhlcs_edu.environments.robot.batch import run_results
from dhlcs_edu.experiments.robot import DEFAULT_VARIANTS, RobotExperiment

from .test_robot_batch import FAST_GA, assert_same


def _fresh(exp, variants, seeds):
    return [exp.controller(v, s) for v in variants for s in seeds]


@pytest.mark.parametrize("ga", [{}, FAST_GA])
def test_every_variant_of_the_experiment_is_its_own_run(ga):
    exp = RobotExperiment(params=RobotExperiment().params.replace(**ga))
    steps = 400
    controllers = _fresh(exp, DEFAULT_VARIANTS, (0, 3))
    got = run_results(controllers, steps)
    for c, arrays in zip(_fresh(exp, DEFAULT_VARIANTS, (0, 3)), got, strict=True):
        assert_same(arrays, c.run(steps))
    not_run = {(c.params.approach, c.seed) for c in controllers if c.cycle == STOPPED}
    assert not_run == {(v, s) for v in ("B", "E") for s in (0, 3)}  # stood in for
    assert all(c.cycle == steps for c in controllers if c.cycle != STOPPED)


def test_a_twin_that_would_decide_otherwise_is_run(monkeypatch):
    """An approach that decides as the baseline only on the fresh stores (its threshold
    drops once the GA changes a rule) must be caught and run on its own."""
    first: dict[int, float] = {}

    def threshold(spec, has_hash, x):
        key = len(spec)
        total = math.fsum(spec.tolist())
        first.setdefault(key, total)
        return math.inf if total == first[key] else 0.5

    odd = Approach("odd-twin", "test", threshold, True, "test", decides_as="baseline")
    monkeypatch.setitem(APPROACHES, "odd-twin", odd)
    exp = RobotExperiment(params=RobotExperiment().params.replace(**FAST_GA),
                          variants=("baseline", "odd-twin"))
    steps = 300
    controllers = _fresh(exp, ("baseline", "odd-twin"), (1,))
    got = run_results(controllers, steps)
    assert [c.cycle for c in controllers] == [steps, steps]  # both were run
    first.clear()
    for c, arrays in zip(_fresh(exp, ("baseline", "odd-twin"), (1,)), got, strict=True):
        assert_same(arrays, c.run(steps))
    assert not np.array_equal(got[0]["final"], got[1]["final"])  # it did differ


def test_a_twin_of_another_seed_or_without_decides_as_is_run():
    exp = RobotExperiment()
    controllers = [exp.controller("baseline", 0), exp.controller("E", 1),
                   exp.controller("D", 0)]
    run_results(controllers, 50)
    assert [c.cycle for c in controllers] == [50, 50, 50]


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), name=st.sampled_from(sorted(APPROACHES)),
       other=st.sampled_from(sorted(APPROACHES)), message=st.integers(0, 15),
       p_hash=st.floats(0, 1), zeros=st.integers(0, 40))
def test_decides_alike_is_asking_the_other_approach_itself(seed, name, other, message,
                                                           p_hash, zeros):
    """The reference: the same cover made with the other approach on a copy, from the
    same draws, gives the same rule exactly when decides_alike says so (or, where it
    says no, some admission test answered otherwise)."""
    rng = np.random.default_rng(seed)
    store = random_store(60, (2, 2), 2, 0.5, 50.0, rng)
    store.symbols[:zeros] = 2  # some all-'#' rules: A and B then admit something
    store.refresh()
    store.strength[:] = rng.random(60) * 100
    twin = store.copy()
    a, b = APPROACHES[name], APPROACHES[other]
    record = covering.cover(store, message, a, 1.25, p_hash, np.random.default_rng(seed))
    again = covering.cover(twin, message, b, 1.25, p_hash, np.random.default_rng(seed))
    alike = covering.decides_alike(record, store, b, 1.25)
    same = (record.replaced, record.rule, record.generalised) == (
        again.replaced, again.rule, again.generalised)
    assert alike == same
    assert covering.decides_alike(record, store, a, 1.25)  # an approach agrees with itself
