import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.randomness import generators
from dhlcs_edu.engine.rules import match
from dhlcs_edu.environments.multiplexer import make_run, run_batch
from dhlcs_edu.errors import ParameterError

COVER = Params(ga_period=0, covering=True)


def test_an_unmatched_message_is_covered_and_the_new_rule_bids_at_once():
    cs = ClassifierSystem(COVER, rules=["11:1", "10:0", "10:1"], seed=0)
    cs.store.strength[:] = [50.0, 20.0, 30.0]
    trace = cs.step("01", judge=lambda a: a == 1)
    assert trace.cover is not None and trace.cover.replaced == 1  # the weakest
    assert trace.cover.strength == pytest.approx(100 / 3)            # the store's mean
    assert trace.winner == 1 and trace.matched.tolist() == [1]
    assert trace.winner_rule == trace.cover.rule
    assert trace.cover.rule.split(":")[0] in ("01", "0#", "#1", "##")
    assert trace.to_dict()["cover"]["replaced"] == 1


def test_no_cover_when_the_pool_is_not_empty_or_covering_is_off():
    cs = ClassifierSystem(COVER, rules=["1#:1", "##:0"], seed=0)
    assert cs.step("10").cover is None
    cs = ClassifierSystem(Params(ga_period=0), rules=["11:1"], seed=0)
    trace = cs.step("00")
    assert trace.cover is None and trace.winner == -1


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), approach=st.sampled_from(sorted(APPROACHES)),
       message=st.integers(0, 63), p_hash=st.floats(0, 1))
def test_covered_rule_matches_and_is_admitted_by_every_approach(seed, approach, message,
                                                                p_hash):
    p = Params(n_rules=20, ga_period=0, covering=True, approach=approach, p_cover_hash=p_hash,
               p_hash=0.0)
    cs = ClassifierSystem(p, seed=seed, condition_lengths=[6], action_length=1)
    trace = cs.step(message)
    if trace.cover is None:  # some rule matched and was admitted already
        assert trace.winner >= 0
        return
    c = trace.cover
    if c.replaced < 0:       # refused even as all-'#' (e.g. a NaN threshold)
        assert "refuses" in c.reason and trace.winner == -1
        return
    assert match(cs.store.care, cs.store.value, message)[c.replaced]
    assert trace.admitted_mask[c.replaced]
    assert trace.winner >= 0


def test_approach_a_as_printed_gets_a_fully_general_cover():
    # A admits only σ = 0 rules when the store has a '#' rule: the cover is generalised.
    p = Params(ga_period=0, covering=True, approach="A", p_cover_hash=0.0)
    cs = ClassifierSystem(p, rules=["11:1", "1#:0", "00:1"], seed=1)
    trace = cs.step("01")
    assert trace.cover.rule.startswith("##:") and trace.cover.generalised == 2
    assert trace.winner == trace.cover.replaced


def test_a_refused_cover_says_why():
    # A as printed: σ < Mean_#(σ)/n, and with only all-'#' rules Mean_# = 0: nothing passes.
    p = Params(ga_period=0, covering=True, approach="A")
    cs = ClassifierSystem(p, rules=["##:1", "##:0"], seed=0)
    trace = cs.step("01")
    assert trace.cover.replaced == -1 and "refuses" in trace.cover.reason
    assert trace.winner == -1


def test_cover_stream_leaves_the_other_streams_unchanged():
    old = np.random.SeedSequence(7).spawn(5)
    new = generators(7)
    for name, seq in zip(("init", "environment", "noise", "tie", "ga"), old, strict=True):
        assert new[name].random(3).tolist() == np.random.Generator(
            np.random.PCG64(seq)).random(3).tolist()


def test_covering_off_gives_the_same_run_as_before():
    p = Params(n_rules=30, ga_period=100)
    a, env_a = make_run(p, 5)
    b, env_b = make_run(p.replace(p_cover_hash=0.9), 5)
    assert a.run(env_a, 500).tolist() == b.run(env_b, 500).tolist()


def test_save_load_carries_covering(tmp_path):
    p = Params(n_rules=12, ga_period=50, covering=True, approach="C", p_hash=0.1)
    reference, env = make_run(p, 4)
    flags = reference.run(env, 400)
    cs, env = make_run(p, 4)
    first = cs.run(env, 150)
    path = tmp_path / "cs.json"
    cs.save(path)
    loaded = ClassifierSystem.load(path)
    assert loaded.params.covering and loaded.params.p_cover_hash == p.p_cover_hash
    rest = loaded.run(env, 250)
    assert np.concatenate([first, rest]).tolist() == flags.tolist()
    assert loaded.store.texts() == reference.store.texts()


def test_covering_parameters_are_validated():
    with pytest.raises(ParameterError, match="covering"):
        Params(covering="yes")
    with pytest.raises(ParameterError, match="p_cover_hash"):
        Params(p_cover_hash=1.5)


@pytest.mark.parametrize("phi", [0.0, 0.5])
@pytest.mark.parametrize("approach", ["A", "C", "baseline"])
def test_batched_run_k_with_covering_equals_single_run_k(approach, phi):
    p = Params(n_rules=12, ga_period=60, covering=True, approach=approach, p_hash=0.1,
               bid_noise=0.2, punishment=0.5, cover_below=phi)
    seeds = [2, 9, 13]
    batch = run_batch(p, seeds, 400)
    covers = 0
    for k, seed in enumerate(seeds):
        cs, env = make_run(p, seed)
        flags = []
        for _ in range(400):
            trace = cs.step(env.message(), env.judge)
            flags.append(trace.correct)
            covers += trace.cover is not None and trace.cover.replaced >= 0
        assert flags == batch.correct[k].tolist()
        assert cs.state_dict() == batch.systems[k].state_dict()
    assert covers > 0


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(0, 1e6), min_size=1, max_size=300))
def test_the_mean_covering_uses_is_ndarray_mean(values):
    """covering.cover takes the mean as add.reduce / n, bit for bit ndarray.mean()."""
    a = np.array(values)
    assert float(np.add.reduce(a)) / len(a) == float(a.mean())


@settings(max_examples=200, deadline=None)
@given(length=st.integers(1, 16), data=st.data(), p=st.floats(0, 1), seed=st.integers(0, 999))
def test_condition_for_matches_the_array_formula(length, data, p, seed):
    from dhlcs_edu.engine.covering import condition_for
    from dhlcs_edu.engine.rules import HASH

    message = data.draw(st.integers(0, 2 ** length - 1))
    got = condition_for(message, length, p, np.random.default_rng(seed))
    rng = np.random.default_rng(seed)
    bits = (message >> np.arange(length - 1, -1, -1)) & 1
    expected = np.where(rng.random(length) < p, HASH, bits).astype(np.int8)
    assert got.dtype == np.int8 and got.tolist() == expected.tolist()


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 10_000), phi=st.sampled_from([0.0, 0.2, 0.5, 0.9]),
       negative=st.booleans())
def test_may_need_never_misses_a_run_that_needs_a_cover(seed, phi, negative):
    """covering.may_need, the batched shortcut, marks every run that needed() says needs
    a cover (it may mark more: those then ask needed() itself); with φ = 0 exactly those
    (the empty pools), and with φ > 0 and no negative strength each run whose strongest
    pool member (-inf: none) is below φ times the store's total strength over N."""
    from dhlcs_edu.engine.covering import may_need, needed

    rng = np.random.default_rng(seed)
    strength = rng.random((6, 20)) * rng.choice([1.0, 50.0, 1e-3], size=(6, 1))
    if negative:
        strength[rng.integers(6), rng.integers(20)] = -1.0
    admitted = rng.random((6, 20)) < rng.choice([0.0, 0.05, 0.3], size=(6, 1))
    marked = may_need(admitted, strength, phi)
    for k in range(6):
        if needed(admitted[k].nonzero()[0], strength[k], phi):
            assert marked[k]
    if phi == 0:
        assert marked.tolist() == (~admitted.any(axis=1)).tolist()
    elif not negative:
        strongest = np.where(admitted, strength, -np.inf).max(axis=1)
        assert marked.tolist() == (strongest * 20 < phi * strength.sum(axis=1)).tolist()
