"""Covering's threshold memo (by the σ histogram) gives exactly the plain calls."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import covering, cycle
from dhlcs_edu.engine.approaches import APPROACHES, BUILT_IN
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.store import random_store


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), length=st.sampled_from([1, 4, 8]),
       n=st.integers(1, 40), p_hash=st.floats(0, 1), name=st.sampled_from(BUILT_IN))
def test_a_built_in_threshold_depends_on_the_multiset_of_sigma_only(seed, length, n,
                                                                     p_hash, name):
    rng = np.random.default_rng(seed)
    store = random_store(n, (length,), 1, p_hash, 50.0, rng)
    spec, has_hash = store.specificity, store.has_hash
    order = rng.permutation(n)
    threshold = APPROACHES[name].threshold
    assert _same(threshold(spec, has_hash, 1.25),
                 threshold(spec[order], has_hash[order], 1.25))
    assert np.array_equal(has_hash, spec < 1)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), length=st.sampled_from([2, 4, 8]),
       p_hash=st.floats(0, 1), name=st.sampled_from(BUILT_IN))
def test_the_remembered_admission_test_is_the_plain_one(seed, length, p_hash, name):
    rng = np.random.default_rng(seed)
    store = random_store(12, (length,), 1, p_hash, 50.0, rng)
    approach, victim = APPROACHES[name], int(rng.integers(12))
    covering._MEMO.clear()
    for _ in range(2):  # the second time from the memo
        test = covering.Admission(store, victim, 50.0, approach, 1.25)
        for specified in range(length + 1):
            spec, has_hash = store.specificity.copy(), store.has_hash.copy()
            spec[victim], has_hash[victim] = specified / length, specified < length
            ok, t = covering.admits(approach, spec, has_hash, 1.25, victim)
            got_ok, got_t = test(specified)
            assert got_ok == ok and _same(got_t, t)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), name=st.sampled_from(BUILT_IN))
def test_remembered_statistics_are_the_plain_threshold(seed, name):
    """Step 2 through the memo (and given a threshold covering found) is step 2 taken
    plainly: the approach's threshold over the store, then eligible and coefficients."""
    p = Params(n_rules=30, approach=name, p_hash=0.4)
    cs = ClassifierSystem(p, seed=seed, condition_lengths=[6], action_length=1)
    spec, approach = cs.store.specificity, cs.approach
    t = approach.threshold(spec, cs.store.has_hash, p.x)
    eligible = spec <= t if approach.inclusive else spec < t
    for _ in range(2):  # the second time from the memo
        for found in (None, t):  # as covering found it
            got = cycle.compute_statistics(cs.store, approach, p, found)
            assert _same(got.threshold, float(t))
            assert np.array_equal(got.eligible, eligible)
            assert np.array_equal(got.coefficient, p.c_bid * (p.bid_b1 + p.bid_b2 * spec))
