import math
import statistics

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.engine.approaches import APPROACHES, INTENDED, PRINTED


def direct_reading(name, spec, has_hash, matched):
    """The printed conditions, read directly with plain Python."""
    n = len(spec)
    hash_spec = [s for s, h in zip(spec, has_hash, strict=True) if h]
    mean_hash = statistics.fmean(hash_spec) if hash_spec else math.nan
    mean_all = statistics.fmean(spec)
    sd = statistics.stdev(spec) if n > 1 else 0.0
    tests = {
        "baseline": lambda s: True,
        "A": lambda s: s < mean_hash / n,
        "B": lambda s: s < mean_all / n,
        "C": lambda s: s < mean_hash * 1.25,
        "D": lambda s: s <= mean_all * 1.25,
        "E": lambda s: s <= ((mean_all + sd) / (mean_all + sd) if mean_all + sd else math.nan),
        "A-intended": lambda s: s < mean_hash,
        "B-intended": lambda s: s < mean_all,
        "E-intended": lambda s: s <= mean_all + sd,
    }
    return [bool(m) and tests[name](s) for s, m in zip(spec, matched, strict=True)]


store_st = st.lists(st.tuples(st.integers(0, 6), st.booleans()), min_size=1, max_size=40)


@pytest.mark.parametrize("name", list(APPROACHES))
@given(rows=store_st)
def test_approach_equals_direct_reading_of_printed_formula(name, rows):
    spec = np.array([k / 6 for k, _ in rows])
    has_hash = spec < 1
    matched = np.array([m for _, m in rows])
    got = APPROACHES[name](spec, has_hash, matched)
    assert got.dtype == bool
    assert got.tolist() == direct_reading(name, spec.tolist(), has_hash.tolist(),
                                          matched.tolist())


def test_registry_names():
    assert set(PRINTED) | set(INTENDED) == set(APPROACHES)
    assert set(PRINTED) == {"baseline", "A", "B", "C", "D", "E"}


def _store(n=164, seed=0):
    rng = np.random.default_rng(seed)
    spec = rng.integers(0, 7, n) / 6
    return spec, spec < 1, np.ones(n, dtype=bool)


def test_A_and_B_as_printed_admit_only_fully_general_rules():
    spec, has_hash, matched = _store()
    for name in ("A", "B"):
        admitted = APPROACHES[name](spec, has_hash, matched)
        assert admitted.any()
        assert (spec[admitted] == 0).all()
        assert admitted.sum() == (spec == 0).sum()


def test_E_as_printed_is_the_baseline():
    spec, has_hash, matched = _store()
    matched = np.random.default_rng(1).random(len(spec)) < 0.5
    assert np.array_equal(APPROACHES["E"](spec, has_hash, matched), matched)


def test_E_as_printed_admits_nothing_when_all_rules_are_all_hash():
    spec = np.zeros(10)
    assert not APPROACHES["E"](spec, spec < 1, np.ones(10, dtype=bool)).any()


def test_intended_readings_are_real_filters():
    spec, has_hash, matched = _store()
    for name in INTENDED:
        admitted = APPROACHES[name](spec, has_hash, matched)
        assert 0 < admitted.sum() < len(spec)


def test_C_is_strict_and_D_inclusive_at_the_threshold():
    # mean over all = 0.4, so D's threshold is exactly 0.5, which is σ of some rules
    spec = np.array([0.5, 0.5, 0.0, 0.5, 0.5])
    has_hash = np.ones(5, dtype=bool)
    matched = np.ones(5, dtype=bool)
    assert APPROACHES["D"](spec, has_hash, matched).all()
    assert not APPROACHES["C"](spec, has_hash, matched)[0]


@pytest.mark.parametrize("name", ["A", "A-intended", "C"])
def test_means_over_hash_rules_are_undefined_without_hash_rules(name):
    spec = np.ones(5)  # every rule fully specific
    assert not APPROACHES[name](spec, spec < 1, np.ones(5, dtype=bool)).any()
    assert "NaN" in APPROACHES[name].summary


def test_each_threshold_function_quotes_or_names_the_paper():
    for approach in APPROACHES.values():
        doc = approach.threshold.__doc__
        assert doc and ("printed" in doc or "reading" in doc or "Baseline" in doc)


def test_course_note_3_3_thresholds_on_the_8_bit_store():
    """course_notes/03 §3.3 quotes these numbers for the 8-bit random store."""
    import numpy as np

    from dhlcs_edu.engine import store
    from dhlcs_edu.engine.approaches import APPROACHES as ALL

    s = store.random_store(164, (8,), 4, 0.5, 50.0, np.random.default_rng(0))
    admitted = {n: int(a.eligible(s.specificity, s.has_hash).sum()) for n, a in ALL.items()}
    assert admitted["A"] == admitted["B"] == 1
    assert admitted["C"] == admitted["D"] == 137 and admitted["A-intended"] == 104
    assert round(float(s.specificity.mean()), 4) == 0.5114
