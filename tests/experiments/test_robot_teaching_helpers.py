"""Library helpers the robot notebooks use: registering an approach, the message in
words, named situations, paired comparisons, reading a finished run's CSV."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import approaches
from dhlcs_edu.engine.approaches import APPROACHES, BUILT_IN
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.sensors import describe_message, encode
from dhlcs_edu.environments.robot.world.situations import PLACEMENTS, situation
from dhlcs_edu.experiments.paired import (
    compare_paired,
    measure,
    paired_difference,
    run_variants,
)
from dhlcs_edu.experiments.results import read_curves


@pytest.fixture
def only_general():
    """A registered approach admitting only rules with σ <= 0.25; removed afterwards."""
    approaches.register("test-general", lambda spec, has_hash, x: 0.25, inclusive=True)
    yield "test-general"
    if "test-general" in APPROACHES:
        approaches.unregister("test-general")


def test_register_makes_a_usable_approach(only_general):
    assert Params(approach=only_general).approach == only_general
    rules = ["0000:1", "00##:0", "####:1"]
    cs = ClassifierSystem(Params(approach=only_general, ga_period=0), rules=rules, seed=0)
    trace = cs.step("0000")
    assert sorted(trace.matched.tolist()) == [0, 1, 2]
    assert trace.admitted.tolist() == [2]     # σ = 1 and 0.5 refused, σ = 0 admitted


def test_unregister_removes_it_and_params_refuse_it_again(only_general):
    approaches.unregister(only_general)
    assert only_general not in APPROACHES
    with pytest.raises(ValueError, match="approach"):
        Params(approach=only_general)


@pytest.mark.parametrize("name", ["baseline", "E", "A-intended"])
def test_built_in_approaches_cannot_be_replaced_or_removed(name):
    with pytest.raises(ValueError, match="built in"):
        approaches.register(name, lambda s, h, x: 0.5)
    with pytest.raises(ValueError, match="built in"):
        approaches.unregister(name)
    assert set(BUILT_IN) <= set(APPROACHES)


@pytest.mark.parametrize("bad, message", [
    (lambda s, h, x: 1 / 0, "ZeroDivisionError"),
    (lambda s: 0.5, "TypeError"),
    (lambda s, h, x: "high", "ValueError"),
    (lambda s, h, x: -math.inf, "-inf"),
    (0.5, "give a function"),
])
def test_a_bad_threshold_is_refused_in_one_line(bad, message):
    with pytest.raises(ValueError, match=message) as info:
        approaches.register("bad", bad)
    assert "\n" not in str(info.value)
    assert "bad" not in APPROACHES


def keep_specific(spec, has_hash, matched, strength):
    """Notebook 07's idea: admit only the specific exceptions (σ >= 0.75)."""
    return spec >= 0.75


@pytest.fixture
def dynamic():
    yield "test-dynamic"
    if "test-dynamic" in APPROACHES:
        approaches.unregister("test-dynamic")


def test_an_admission_function_of_sigma_hash_matched_and_strength(dynamic):
    approaches.register(dynamic, admission=keep_specific)
    rules = ["0000:1", "00##:0", "####:1"]
    cs = ClassifierSystem(Params(approach=dynamic, ga_period=0), rules=rules, seed=0)
    assert cs.step("0000").admitted.tolist() == [0]   # only σ = 1 admitted
    strongest = lambda s, h, m, S: S >= S[m].max() if m.any() else m  # noqa: E731
    approaches.register(dynamic, admission=strongest)
    cs = ClassifierSystem(Params(approach=dynamic, ga_period=0), rules=rules, seed=0)
    cs.store.strength[:] = [10.0, 30.0, 20.0]
    assert cs.step("0000").admitted.tolist() == [1]
    cs.store.strength[:] = [40.0, 1.0, 20.0]
    assert cs.step("0000").admitted.tolist() == [0]  # chosen again every cycle, no memo


def test_a_dynamic_approach_reading_only_sigma_runs_like_the_same_threshold(dynamic):
    """Same pools, same runs: the admission function of C-like "σ < 0.5" gives the
    multiplexer run of the threshold approach bit for bit (GA and covering on)."""
    from dhlcs_edu.environments.multiplexer import make_run

    approaches.register(dynamic, admission=lambda s, h, m, S: s < 0.5)
    approaches.register("test-threshold", lambda s, h, x: 0.5)
    try:
        runs = []
        for name in (dynamic, "test-threshold"):
            p = Params(approach=name, ga_period=50, covering=True)
            cs, env = make_run(p, 3)
            runs.append(cs.run(env, 600).tolist())
            runs.append(cs.store.strength.tolist())
        assert runs[0] == runs[2] and runs[1] == runs[3]
    finally:
        approaches.unregister("test-threshold")


@pytest.mark.parametrize("bad, message", [
    (lambda s, h, m, S: 0.5, "must return a bool array"),
    (lambda s, h, m, S: s, "float64 array"),
    (lambda s, h, m, S: m[:1], "one bool per rule"),
    (lambda s, h, m, S: 1 / 0, "raised ZeroDivisionError"),
    (lambda s, h, x: s < x, "raised TypeError"),
    (lambda s, h, m, S: S.sort() or m, "changed its arguments"),
    (3, "give a function"),
])
def test_a_bad_admission_function_is_refused_in_one_line(dynamic, bad, message):
    with pytest.raises(ValueError, match=message) as info:
        approaches.register(dynamic, admission=bad)
    assert "\n" not in str(info.value) and dynamic in str(info.value) or message == \
        "give a function"
    assert dynamic not in APPROACHES


def test_a_failed_re_registration_removes_the_old_one(dynamic):
    approaches.register(dynamic, admission=keep_specific)
    with pytest.raises(ValueError, match="the earlier 'test-dynamic' was removed"):
        approaches.register(dynamic, admission=lambda s, h, m, S: None)
    assert dynamic not in APPROACHES
    with pytest.raises(ValueError, match="approach"):
        Params(approach=dynamic)
    approaches.register(dynamic, lambda s, h, x: 0.5)
    with pytest.raises(ValueError, match="removed"):
        approaches.register(dynamic, lambda s, h, x: 1 / 0)
    assert dynamic not in APPROACHES
    with pytest.raises(ValueError, match="not both"):
        approaches.register(dynamic, lambda s, h, x: 0.5, admission=keep_specific)


def test_a_dynamic_approach_runs_batched_on_the_multiplexer_and_with_robots(dynamic):
    from dhlcs_edu.environments.multiplexer import make_run, run_batch

    approaches.register(dynamic, admission=lambda s, h, m, S: s <= 0.5)
    batch = run_batch(Params(approach=dynamic, n_rules=30), [0, 1], 40)
    for k in (0, 1):
        cs, env = make_run(Params(approach=dynamic, n_rules=30), k)
        assert cs.run(env, 40).tolist() == batch.correct[k].tolist()
    out = run_variants([dynamic], [0, 1], 30)
    assert out[dynamic]["final"].shape == (2, 30)


def test_unregister_unknown_name_lists_what_is_registered():
    with pytest.raises(ValueError, match="not registered"):
        approaches.unregister("never-registered")


@given(st.integers(0, 2 ** 12 - 1))
def test_describe_message_reads_back_every_bit(message):
    rows = describe_message(message)
    assert "".join(r["value"] for r in rows) == format(message, "012b")
    assert [r["slice"] for r in rows] == [0, 0, 1, 1, 2, 2]
    assert describe_message(format(message, "012b")) == rows


@pytest.mark.parametrize("bad", ["0101", "01010101010x", 2 ** 12, -1, 1.5])
def test_describe_message_bad_input_names_the_parameter(bad):
    with pytest.raises(ValueError, match="message"):
        describe_message(bad)


@pytest.mark.parametrize("name", list(PLACEMENTS))
def test_named_situations_show_their_behaviour(name):
    p = situation(name).percept()
    assert trainer.activity(p) == name.split()[0]
    assert describe_message(encode(p))[5]["number"] == int(p.emergency)


def test_situation_places_robot_and_object_and_refuses_overlaps():
    world = situation((50.0, 30.0), (60.0, 28.0))
    assert world.robot_position == (50.0, 30.0)
    assert world.object_position == (60.0, 28.0)
    with pytest.raises(ValueError, match="overlap"):
        situation((34.0, 15.0))
    with pytest.raises(ValueError, match="known"):
        situation("dancing")


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0, 1), min_size=2, max_size=12), st.floats(-0.2, 0.2))
def test_paired_difference_matches_a_direct_t_interval(values, shift):
    from scipy import stats

    a = np.array(values)
    b = a - shift + np.linspace(0, 0.01, len(a))
    d = a - b
    result = paired_difference(a, b)
    assert math.isclose(result.mean, d.mean(), abs_tol=1e-12)
    if d.std() > 1e-12:
        half = stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / math.sqrt(len(d))
        assert math.isclose(result.low, d.mean() - half, abs_tol=1e-9)
        assert math.isclose(result.high, d.mean() + half, abs_tol=1e-9)
    assert result.n == len(a)


def test_paired_difference_refuses_unpaired_lists():
    with pytest.raises(ValueError, match="equally long"):
        paired_difference([0.5, 0.6], [0.5])


def test_compare_paired_of_a_variant_with_itself_is_exactly_zero():
    result = compare_paired("E", "baseline", seeds=[0, 1], steps=150, last=50)
    assert result.difference.differences == (0.0, 0.0)   # E as printed is the baseline
    assert result.correct_a.shape == (2, 150)
    assert not result.difference.excludes_zero


def test_run_variants_is_deterministic_and_uses_a_registered_approach(only_general):
    one = run_variants([only_general], [3], 120)
    two = run_variants([only_general], [3], 120)
    assert np.array_equal(one[only_general]["final"], two[only_general]["final"])
    base = run_variants(["baseline"], [3], 120)
    assert not np.array_equal(one[only_general]["chase"], base["baseline"]["chase"])


def test_measure_last_and_final():
    flags = np.array([[0, 0, 1, 1], [1, 1, 1, 1]], dtype=bool)
    assert measure(flags, "last", 2).tolist() == [1.0, 1.0]
    assert measure(flags, "final").tolist() == [0.5, 1.0]
    with pytest.raises(ValueError, match="measure"):
        measure(flags, "best")


def test_read_curves(tmp_path):
    path = tmp_path / "performance.csv"
    path.write_text("variant,seed,cycle,performance,windowed,exact_windowed\n"
                    "baseline,0,100,0.5,0.6,0.1\nbaseline,0,200,0.7,0.8,0.2\n"
                    "baseline,1,100,0.4,0.4,0.1\nbaseline,1,200,0.6,0.9,0.3\n"
                    "random,0,100,0.2,0.2,0.0\nrandom,0,200,0.19,0.18,0.0\n")
    curves = read_curves(path)
    assert list(curves) == ["baseline", "random"]
    assert curves["baseline"].cycles.tolist() == [100, 200]
    assert curves["baseline"].windowed.tolist() == [[0.6, 0.8], [0.4, 0.9]]
    bad = tmp_path / "other.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="missing columns"):
        read_curves(bad)
