import json

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.environments.multiplexer import make_run, run_batch
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.experiment import (
    load_experiment,
    load_run,
    replace,
    run_experiment,
    save_run,
)

HOMOMORPHIC = ["00;00:00", "01;01:11", "10;10:11", "11;11:11"]
QUASI_HOMOMORPHIC = ["00;00:00", "##;##:11"]
WEIGHTED = Params(bid_b1=0.25, bid_b2=0.75, ga_period=0)


def test_one_cycle_by_hand():
    """Paper settings: bid = 0.45 * 50 = 22.5; the paper's taxes; reward 22.5."""
    p = Params(ga_period=0, tax_bid=0.1, tax_life=0.01, reward=22.5)
    cs = ClassifierSystem(p, rules=["1#:1", "##:0", "0#:1"], seed=0)
    trace = cs.step("10", judge=lambda action: action == 1)
    assert trace.messages == ("10",)
    assert trace.matched.tolist() == [0, 1] and trace.admitted.tolist() == [0, 1]
    assert trace.bids.tolist() == [22.5, 22.5]
    assert trace.winner in (0, 1)
    loser = 1 - trace.winner
    assert trace.taxes.tolist()[loser] == pytest.approx(5.0)  # Tax_bid on the pool's loser
    assert trace.taxes[trace.winner] == 0.0                    # the winner is exempt
    assert trace.taxes[2] == pytest.approx(0.5)                # Tax_life on non-matching
    assert cs.store.strength[loser] == pytest.approx(45.0)
    assert cs.store.strength[2] == pytest.approx(49.5)
    expected = 50 - 22.5 + (22.5 if trace.winner == 0 else 0.0)
    assert cs.store.strength[trace.winner] == pytest.approx(expected)
    assert trace.correct == (trace.winner == 0)
    json.dumps(trace.to_dict())


def test_steps_are_callable_one_by_one():
    cs = ClassifierSystem(Params(ga_period=0), rules=["1#:1", "##:0"], seed=0)
    assert cs.detectors("11").message == 3
    assert cs.match().matched.tolist() == [True, True]
    admission = cs.admission()
    assert admission.admitted.tolist() == [True, True] and admission.threshold == float("inf")
    assert cs.cover() is None  # covering is off
    bidding = cs.auction()
    assert bidding.bids.tolist() == [22.5, 22.5]
    assert cs.taxation().amounts[bidding.winner] == 0.0
    assert cs.clearinghouse().payer == bidding.winner
    assert cs.effector().action == int(cs.store.rule(bidding.winner).action, 2)
    assert cs.reinforcement(True).correct
    assert cs.advance() == (1, bidding.winner, ())


def test_bucket_brigade_pays_previous_winner():
    p = Params(ga_period=0, tax_bid=0.0, tax_life=0.0, reward=0.0)
    cs = ClassifierSystem(p, rules=["0:0", "1:1"], seed=0)
    cs.step("0")            # rule 0 wins, pays 22.5 to nobody
    t = cs.step("1")        # rule 1 wins, pays 22.5 to rule 0
    assert t.winner == 1
    assert t.payments[0].payee == 0
    assert cs.store.strength.tolist() == [50.0, 27.5]


def test_fig2_default_hierarchy_agrees_with_homomorphic_set():
    """Paper Fig. 2: on the four messages the homomorphic set covers, the two-rule
    hierarchy answers the same, with its exception winning where it matches
    (this needs specificity-weighted bids: with plain bids the two rules tie)."""
    for message in ("00;00", "01;01", "10;10", "11;11"):
        homo = ClassifierSystem(WEIGHTED, rules=HOMOMORPHIC).step(message)
        quasi = ClassifierSystem(WEIGHTED, rules=QUASI_HOMOMORPHIC).step(message)
        assert quasi.action == homo.action
        if message == "00;00":
            assert quasi.winner_rule == "00;00:00" and len(quasi.matched) == 2
    covered = 0
    for m in range(16):
        quasi = ClassifierSystem(WEIGHTED, rules=QUASI_HOMOMORPHIC).step(m)
        homo = ClassifierSystem(WEIGHTED, rules=HOMOMORPHIC).step(m)
        covered += quasi.winner >= 0
        assert len(homo.matched) == (1 if m in (0, 5, 10, 15) else 0)
    assert covered == 16


def test_wrong_message_length_is_rejected():
    cs = ClassifierSystem(rules=HOMOMORPHIC)
    for bad in ("00;0", "000000", 16, "0a00"):
        with pytest.raises(ParameterError, match="message"):
            cs.step(bad)


def test_empty_pool_policies():
    rules = ["11:1", "10:0"]
    spec_a = Params(approach="A", ga_period=0)  # admits only σ = 0 rules: none here
    cs = ClassifierSystem(spec_a, rules=rules)
    t = cs.step("11", judge=lambda a: a == 1)
    assert t.winner == -1 and t.action is None and t.correct is False
    assert cs.performance.proportion == 0.0
    cs = ClassifierSystem(spec_a.replace(empty_pool="all_matched"), rules=rules)
    assert cs.step("11").winner == 0


GOLDBERG_DH = "experiments/goldberg_default_hierarchy.toml"


def test_specificity_weighted_bids_let_default_hierarchy_beat_plain_bids():
    """Goldberg Figs. 6.19/6.20, with the 'monkey wrenches', over several seeds."""
    exp = load_experiment(GOLDBERG_DH)
    for seed in range(4):
        weighted = run_experiment(replace(exp, seed=seed, steps=3000)).proportion[-1]
        plain = run_experiment(replace(exp, seed=seed, steps=3000, bid_b1=1.0,
                                       bid_b2=0.0)).proportion[-1]
        assert weighted > 0.98
        assert weighted > plain + 0.03


def test_perfect_rules_are_near_perfect():
    exp = load_experiment("experiments/goldberg_perfect.toml")
    assert run_experiment(replace(exp, steps=2000)).proportion[-1] > 0.98


def test_same_seed_same_trace_different_seed_different():
    def traces(seed):
        cs, env = make_run(Params(n_rules=50, ga_period=100, bid_noise=0.5), seed)
        return [cs.step(env.message(), env.judge).to_dict() for _ in range(300)]
    assert traces(1) == traces(1)
    assert traces(1) != traces(2)


@given(seed=st.integers(0, 10_000), split=st.integers(1, 400),
       noise=st.sampled_from([0.0, 0.3]), approach=st.sampled_from(["baseline", "C", "E-intended"]))
def test_save_load_continue_equals_uninterrupted(seed, split, noise, approach, tmp_path_factory):
    p = Params(n_rules=40, ga_period=97, bid_noise=noise, approach=approach, punishment=1.0)
    cs, env = make_run(p, seed)
    reference = cs.run(env, 600)
    final = cs.store.strength.copy(), cs.store.texts()

    cs, env = make_run(p, seed)
    first = cs.run(env, split)
    path = tmp_path_factory.mktemp("state") / "run.json"
    save_run(path, cs, env)
    loaded, env = load_run(path)
    rest = loaded.run(env, 600 - split)
    assert np.concatenate([first, rest]).tolist() == reference.tolist()
    assert loaded.store.strength.tolist() == final[0].tolist()
    assert loaded.store.texts() == final[1]
    assert loaded.performance.proportion == pytest.approx(reference.mean())


def test_load_rejects_bad_state():
    cs = ClassifierSystem(rules=HOMOMORPHIC)
    state = cs.state_dict()
    for key, value, match in (("strength", [1.0], "strength"),
                              ("format", "other", "format"),
                              ("cycle", -3, "cycle")):
        bad = dict(state, **{key: value})
        with pytest.raises(ValueError, match=match):
            ClassifierSystem.from_state(bad)
    bad = dict(state, params=dict(state["params"], c_bid=2.0))
    with pytest.raises(ValueError, match="c_bid"):
        ClassifierSystem.from_state(bad)
    bad = {k: v for k, v in state.items() if k != "rng"}
    with pytest.raises(ValueError, match="missing keys: rng"):
        ClassifierSystem.from_state(bad)
    for key, value, name in (
            ("rng", {}, "state.rng"),
            ("rng", dict(state["rng"], noise={"position": 999}), "state.rng.noise"),
            ("rng", dict(state["rng"], ga={"bit_generator": "MT19937"}), "state.rng.ga"),
            ("performance", {}, "state.performance"),
            ("performance", dict(state["performance"], recent=[True]), "performance.recent"),
            ("params", {}, "state.params"),
            ("params", 3, "state.params"),
            ("seed", "a", "state.seed"),
            ("cycle", True, "state.cycle"),
            ("rules", [], "state.rules")):
        with pytest.raises(ParameterError, match=name.replace(".", r"\.")):
            ClassifierSystem.from_state(dict(state, **{key: value}))


def test_load_run_rejects_a_bad_file(tmp_path):
    (tmp_path / "x.json").write_text("{not json")
    with pytest.raises(ParameterError, match="not valid JSON"):
        load_run(tmp_path / "x.json")
    (tmp_path / "y.json").write_text('{"format": "other"}')
    with pytest.raises(ParameterError, match="state.format"):
        load_run(tmp_path / "y.json")


def test_trace_names_the_rule_that_fired_even_when_the_ga_replaces_it():
    p = Params(n_rules=20, ga_period=1, p_select=1.0, p_mutation=0.3, bid_noise=0.5)
    cs, env = make_run(p, 3)
    for _ in range(200):
        cs.detectors(env.message())
        before = cs.store.copy()
        cs.match()
        cs.admission()
        winner = cs.auction().winner
        cs.taxation()
        cs.clearinghouse()
        action = cs.effector().action
        trace = cs.finish(env.judge(action))
        if winner >= 0:
            assert trace.winner_rule == before.rule_text(winner)


def test_bucket_brigade_does_not_pay_a_rule_the_ga_replaced():
    p = Params(n_rules=10, ga_period=1, p_select=1.0, replacement="weakest", tax_bid=0,
               tax_life=0)
    cs = ClassifierSystem(p, seed=0, condition_lengths=[2], action_length=1)
    for _ in range(50):
        trace = cs.step(int(cs.rngs["init"].integers(0, 4)))
        replaced = {b.replaced for b in trace.ga}
        if trace.winner in replaced:
            assert cs.previous_winner == -1
        else:
            assert cs.previous_winner == trace.winner


@settings(max_examples=12)
@given(seed=st.integers(0, 10_000), scheme=st.sampled_from(["paper", "goldberg"]),
       bb=st.booleans(), tax=st.floats(0, 0.3), punishment=st.floats(0, 100),
       b2=st.floats(0, 1.2))
def test_strengths_stay_finite_and_non_negative(seed, scheme, bb, tax, punishment, b2):
    try:
        p = Params(n_rules=30, ga_period=50, tax_scheme=scheme, bucket_brigade=bb,
                   tax_bid=tax, tax_life=tax / 3, punishment=punishment, bid_b2=b2,
                   bid_noise=0.2, reward=5.0)
    except ParameterError:
        assume(False)
    cs, env = make_run(p, seed)
    cs.run(env, 3000)
    s = cs.store.strength
    assert np.isfinite(s).all() and (s >= 0).all()


@pytest.mark.parametrize("changes", [
    {},
    {"tax_scheme": "paper", "bucket_brigade": True, "punishment": 0.5, "bid_noise": 0.0,
     "empty_pool": "all_matched", "approach": "C", "ga_period": 300},
    {"approach": "A", "ga_period": 250, "replacement": "weakest"},
])
def test_batched_run_k_equals_single_run_k(changes):
    from dhlcs_edu.experiments.bench import WORKLOAD
    p = WORKLOAD.replace(**changes)
    seeds = [3, 11, 12]
    batch = run_batch(p, seeds, 1300)
    for k, seed in enumerate(seeds):
        cs, env = make_run(p, seed)
        correct = cs.run(env, 1300)
        assert correct.tolist() == batch.correct[k].tolist()
        assert cs.store.strength.tolist() == batch.systems[k].store.strength.tolist()
        assert cs.store.texts() == batch.systems[k].store.texts()
        assert cs.state_dict() == batch.systems[k].state_dict()


def test_bucket_brigade_self_payment_makes_a_wrong_winner_immortal():
    """Documented finding: with the paper's taxes (the winner is exempt from Tax_bid)
    and the bucket brigade on, a rule that keeps winning pays its bid to itself and
    loses nothing even though it is always wrong. Goldberg's taxes wear it down."""
    paper = ClassifierSystem(Params(ga_period=0), rules=["#:1", "0:0"], seed=0)
    paper.store.strength[:] = [50.0, 10.0]
    for _ in range(500):
        paper.step("0", judge=False)
    assert paper.store.strength[0] == pytest.approx(50.0 - 22.5)  # only the first bid
    goldberg = ClassifierSystem(Params(ga_period=0, tax_scheme="goldberg"),
                                rules=["#:1", "0:0"], seed=0)
    goldberg.store.strength[:] = [50.0, 10.0]
    for _ in range(500):
        goldberg.step("0", judge=False)
    assert goldberg.store.strength[0] < 5.0


def test_trace_winner_strength_is_the_winners_strength_at_the_end_of_the_cycle():
    p = Params(ga_period=0, tax_bid=0.1, tax_life=0.01)
    cs = ClassifierSystem(p, rules=["1#:1", "##:0", "0#:1"], seed=0)
    trace = cs.step("10", judge=lambda action: action == 1)
    assert trace.winner_strength == cs.store.strength[trace.winner]
    assert ClassifierSystem(p, rules=["1#:1"]).step("01").winner_strength is None


def test_build_trace_of_the_last_records_is_the_trace_a_cycle_returns():
    from dhlcs_edu.engine.trace import build_trace

    cs, env = make_run(Params(n_rules=20, ga_period=3, bid_noise=0.1), seed=2)
    for _ in range(7):  # cycles 3 and 6 run the GA
        trace = cs.step(env.message(), env.judge)
        last = cs.last
        built = build_trace(last.detectors, cs.store.split, cs.store.action_length,
                            last.match, last.admission, last.cover, last.auction,
                            last.taxation, last.clearinghouse, last.effector,
                            last.reinforcement, last.advance.births, trace.winner_rule)
        assert built == trace and type(built) is type(trace)


@pytest.mark.parametrize("empty_pool", ["no_winner", "all_matched"])
def test_a_dynamic_approach_in_a_multiplexer_batch_is_each_run_alone(empty_pool):
    """A student's admission function reads the strengths in every cycle: a batch asks it
    run by run, so run k of the batch is still exactly the single run k."""
    from dhlcs_edu.engine import approaches
    from dhlcs_edu.experiments.bench import WORKLOAD

    name = "test-strong-or-specific"
    approaches.register(name, admission=lambda s, h, m, S: m & ((s >= 0.5) | (S > 10.5)))
    try:
        p = WORKLOAD.replace(approach=name, empty_pool=empty_pool, ga_period=400,
                             covering=True)
        seeds = [2, 5]
        batch = run_batch(p, seeds, 1200)
        for k, seed in enumerate(seeds):
            cs, env = make_run(p, seed)
            assert cs.run(env, 1200).tolist() == batch.correct[k].tolist()
            assert cs.state_dict() == batch.systems[k].state_dict()
        plain = run_batch(WORKLOAD.replace(empty_pool=empty_pool, ga_period=400,
                                           covering=True), seeds, 1200)
        assert plain.correct.tolist() != batch.correct.tolist()  # the function mattered
    finally:
        approaches.unregister(name)
