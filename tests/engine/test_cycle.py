"""The cycle taken step by step: by hand in order equals step(); out of order is a
clear error; the pure step functions agree with a plain-Python reference."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import batch as engine_batch
from dhlcs_edu.engine import cycle
from dhlcs_edu.engine.classifier_system import STEPS, ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.rules import decode_message, encode_message, message_text
from dhlcs_edu.environments.multiplexer import Multiplexer, make_run
from dhlcs_edu.errors import ParameterError, StepOrderError
from dhlcs_edu.experiments import naive


def by_hand(cs: ClassifierSystem, message, judge):
    cs.detectors(message)
    cs.match()
    cs.admission()
    cs.cover()
    cs.auction()
    cs.taxation()
    cs.clearinghouse()
    action = cs.effector().action
    cs.reinforcement(judge(action))
    cs.advance()
    return cs.trace()


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), approach=st.sampled_from(["baseline", "A", "C", "D"]),
       scheme=st.sampled_from(["paper", "goldberg"]), bb=st.booleans(),
       cover=st.booleans(), noise=st.sampled_from([0.0, 0.4]),
       empty_pool=st.sampled_from(["no_winner", "all_matched"]))
def test_steps_by_hand_in_order_equal_step(seed, approach, scheme, bb, cover, noise,
                                           empty_pool):
    p = Params(n_rules=16, ga_period=7, p_select=0.5, approach=approach, tax_scheme=scheme,
               bucket_brigade=bb, covering=cover, bid_noise=noise, empty_pool=empty_pool,
               punishment=0.5)
    whole, env_a = make_run(p, seed)
    hand, env_b = make_run(p, seed)
    births = 0
    for _ in range(60):
        expected = whole.step(env_a.message(), env_a.judge).to_dict()
        got = by_hand(hand, env_b.message(), env_b.judge).to_dict()
        assert got == expected
        births += len(expected["ga"])
    assert births > 0  # the GA ran, and stepping by hand ran it on the same cycles
    assert hand.state_dict() == whole.state_dict()


def test_bucket_brigade_and_winner_fields_by_hand():
    p = Params(ga_period=0, tax_bid=0.0, tax_life=0.0, reward=0.0)
    cs = ClassifierSystem(p, rules=["0:0", "1:1"], seed=0)
    first = by_hand(cs, "0", lambda a: True)
    assert cs.previous_winner == 0 and first.winner_rule == "0:0"
    assert first.winner_strength == 27.5
    second = by_hand(cs, "1", lambda a: True)
    assert second.payments[0].payee == 0  # the bucket brigade paid the previous winner
    assert cs.store.strength.tolist() == [50.0, 27.5]


def test_steps_out_of_order_name_the_step_to_call_first():
    cs = ClassifierSystem(Params(ga_period=1), rules=["1#:1", "##:0"], seed=0)
    with pytest.raises(StepOrderError, match=r"step = 'advance': call reinforcement\(\) first"):
        cs.advance()  # the GA cannot run on cycle 0
    with pytest.raises(StepOrderError, match=r"'admission': call match\(\) first"):
        cs.admission()
    with pytest.raises(StepOrderError, match=r"'auction': call admission\(\) first"):
        cs.auction()
    with pytest.raises(StepOrderError, match=r"'trace': call reinforcement\(\) first"):
        cs.trace()
    cs.detectors("11")
    with pytest.raises(StepOrderError, match=r"'auction': call admission\(\) first "
                                             r"\(the last step was detectors\(\)\)"):
        cs.auction()  # no winner from a previous message's pool
    with pytest.raises(StepOrderError, match=r"'detectors': call advance\(\) first"):
        cs.detectors("00")
    assert isinstance(StepOrderError("a", "b", "c"), ParameterError)
    cs.match()
    cs.admission()
    covering = ClassifierSystem(Params(ga_period=0, covering=True), rules=["11:1"], seed=0)
    covering.detectors("00")
    covering.match()
    covering.admission()
    with pytest.raises(StepOrderError, match=r"'auction': call cover\(\) first"):
        covering.auction()  # the pool is empty and covering is on
    assert covering.cover().replaced == 0
    assert covering.auction().winner == 0


def test_advance_counts_the_cycle_and_runs_the_ga_when_due():
    cs = ClassifierSystem(Params(ga_period=2, p_select=1.0), seed=1, condition_lengths=[3],
                          action_length=1)
    traces = [by_hand(cs, m, lambda a: True) for m in (1, 2, 3, 4)]
    assert [t.cycle for t in traces] == [1, 2, 3, 4]
    assert [bool(t.ga) for t in traces] == [False, True, False, True]
    assert cs.cycle == 4


def test_pure_steps_from_explicit_inputs_equal_the_methods():
    p = Params(n_rules=30, ga_period=0, bid_noise=0.3, approach="C")
    cs, env = make_run(p, 8)
    cs.run(env, 200)
    store = cs.store.copy()
    previous = cs.previous_winner
    message = env.message()
    trace = cs.step(message, env.judge)
    stats = cycle.compute_statistics(store, cs.approach, p)
    matching = cycle.match(store, message)
    admission = cycle.admission(matching.matched, stats, p.empty_pool)
    assert matching.matched.tolist() == trace.matched_mask.tolist()
    assert admission.admitted.tolist() == trace.admitted_mask.tolist()
    assert admission.threshold == trace.threshold
    bidding = cycle.auction(stats.coefficient, store.strength, admission,
                            cs.noise.block[cs.noise.position - 1], p.bid_noise,
                            cs.tie.block[cs.tie.position - 1])
    assert bidding.winner == trace.winner
    rates = cycle.tax_rates(matching.matched, admission.admitted, p)
    taxes = cycle.taxation(store.strength, rates, bidding.winner, p.tax_scheme)
    assert taxes.amounts.tolist() == trace.taxes.tolist()
    clearing = cycle.clearinghouse(store.strength, bidding.bids, bidding.winner, previous,
                                   p.bucket_brigade)
    action = cycle.effector(store.action_code, bidding.winner).action
    cycle.reinforcement(store.strength, bidding.winner, env.judge(action), p.reward,
                        p.punishment)
    assert clearing.amount == trace.payments[0].amount
    assert store.strength.tolist() == cs.store.strength.tolist()


@settings(max_examples=60, deadline=None)
@given(rules=st.lists(st.tuples(st.text("01#", min_size=4, max_size=4), st.sampled_from("01"),
                                st.floats(1, 100)), min_size=1, max_size=8),
       message=st.text("01", min_size=4, max_size=4), bb=st.booleans())
def test_one_cycle_agrees_with_a_plain_python_reference(rules, message, bb):
    p = Params(ga_period=0, tax_bid=0.1, tax_life=0.01, bucket_brigade=bb, bid_b1=0.5,
               bid_b2=0.5, reward=3.0)
    cs = ClassifierSystem(p, rules=[f"{c}:{a}" for c, a, _ in rules], seed=0)
    cs.store.strength[:] = [s for _, _, s in rules]
    cs.previous_winner = 0 if len(rules) > 1 else -1
    before = cs.store.strength.tolist()
    trace = cs.step(message, judge=lambda a: a == 1)
    matched = [i for i, (c, _, _) in enumerate(rules) if naive.matches(c, message)]
    assert trace.matched.tolist() == matched
    bids = {i: 0.45 * (0.5 + 0.5 * naive.specificity(rules[i][0])) * before[i] for i in matched}
    assert trace.bids.tolist() == pytest.approx([bids[i] for i in matched])
    if not matched:
        assert trace.winner == -1 and cs.store.strength.tolist() == pytest.approx(
            [s * 0.99 for s in before])
        return
    w = trace.winner
    assert bids[w] == pytest.approx(max(bids.values()))
    expected = [s * (0.99 if i not in matched else 1.0 if i == w else 0.9)
                for i, s in enumerate(before)]
    expected[w] -= bids[w]
    if bb and len(rules) > 1:
        expected[0] += bids[w]  # the bucket brigade pays the previous winner, rule 0
    if rules[w][1] == "1":
        expected[w] += 3.0
    assert cs.store.strength.tolist() == pytest.approx(expected)


@given(parts=st.lists(st.text("01", min_size=1, max_size=5), min_size=1, max_size=3))
def test_message_encoder_round_trips_the_c1_c2_form(parts):
    lengths = tuple(map(len, parts))
    text = ";".join(parts)
    code = encode_message(text, lengths)
    assert code == int("".join(parts), 2) == encode_message(parts, lengths)
    assert decode_message(code, lengths) == tuple(parts)
    assert message_text(code, lengths) == text
    assert ClassifierSystem(rules=[";".join("#" * n for n in lengths) + ":1"]).encode(
        text) == code
    with pytest.raises(ParameterError, match="message"):
        encode_message(text + "0", lengths)


def test_store_view_shows_the_last_cycle():
    cs = ClassifierSystem(Params(ga_period=0), rules=["1#:1", "##:0", "0#:1"], seed=0)
    assert not any(row.matched for row in cs.view())
    trace = cs.step("10")
    rows = cs.view()
    assert [r.rule for r in rows] == ["1#:1", "##:0", "0#:1"]
    assert [r.matched for r in rows] == [True, True, False]
    assert [r.admitted for r in rows] == [True, True, False]
    assert [r.fired for r in rows] == [i == trace.winner for i in range(3)]
    assert [r.has_hash for r in rows] == [True, True, True]
    assert rows[1].specificity == 0.0 and rows[0].strength == cs.store.strength[0]


class PlainMultiplexer:
    """A multiplexer without the vectorised view: batched mode calls it per run."""

    def __init__(self, rng):
        self.inner = Multiplexer(rng)

    def message(self):
        return self.inner.message()

    def judge(self, action):
        return self.inner.judge(action)


def test_batch_takes_any_environment():
    p = Params(n_rules=30, ga_period=40, bid_noise=0.2)

    def make(params, seed):
        cs, _ = make_run(params, seed)
        return cs, PlainMultiplexer(cs.rngs["environment"])

    batch = engine_batch.run_batch(p, [1, 2], 300, make=make)
    for k, seed in enumerate([1, 2]):
        cs, env = make(p, seed)
        assert cs.run(env, 300).tolist() == batch.correct[k].tolist()
        assert cs.state_dict() == batch.systems[k].state_dict()


def test_steps_are_listed_in_the_papers_order():
    assert STEPS == ("detectors", "match", "admission", "cover", "auction", "taxation",
                     "clearinghouse", "effector", "reinforcement", "advance")
    assert np.all([callable(getattr(ClassifierSystem, s)) for s in STEPS])
