"""One name per step: the cycle function, the record, the ClassifierSystem method and the
``cs.last`` attribute share it; batch runs get their own honestly typed records."""

import numpy as np
import pytest

from dhlcs_edu.engine import auction, clearinghouse, cycle, taxes
from dhlcs_edu.engine.classifier_system import ClassifierSystem, StepRecords
from dhlcs_edu.engine.covering import Cover
from dhlcs_edu.engine.params import Params

RECORD = {"detectors": cycle.Detectors, "match": cycle.Match, "admission": cycle.Admission,
          "cover": Cover, "auction": cycle.Auction, "taxation": cycle.Taxation,
          "clearinghouse": cycle.Clearinghouse, "effector": cycle.Effector,
          "reinforcement": cycle.Reinforcement, "advance": cycle.Advance}


def by_name(cs: ClassifierSystem, message, correct: bool) -> dict:
    """Take every step by its name; return what each method returned."""
    got = {}
    for name in cycle.STEPS:
        method = getattr(cs, name)
        got[name] = (method(message) if name == "detectors" else
                     method(correct) if name == "reinforcement" else method())
    return got


def test_each_step_has_one_name_for_function_method_record_and_attribute():
    assert tuple(RECORD) == cycle.STEPS
    cs = ClassifierSystem(Params(ga_period=0, covering=True), rules=["11:1", "0#:0"], seed=0)
    got = by_name(cs, "10", True)  # nothing matches "10": covering writes a rule
    for name in cycle.STEPS:
        assert callable(getattr(cycle, name)), name       # the step function
        assert isinstance(got[name], RECORD[name]), name  # the record it returns
        if name not in ("match", "admission"):  # covering takes these two again
            assert getattr(cs.last, name) is got[name], name  # kept under the same name
        if name != "cover":
            assert RECORD[name].__name__.lower() == name
    assert [n for n, _ in cs.last.items()] == list(cycle.STEPS)
    new = cs.last.cover.replaced
    assert new >= 0 and cs.last.match.matched.tolist() == [i == new for i in range(2)]
    assert cs.last.admission.pool.tolist() == [new]  # taken again over the covered store
    got = by_name(cs, "10", True)  # now "10" matches: no cover, each record as returned
    assert got["cover"] is None is cs.last.cover
    assert all(getattr(cs.last, name) is got[name] for name in cycle.STEPS)


def test_records_of_steps_not_taken_are_none_and_old_names_are_gone():
    cs = ClassifierSystem(Params(ga_period=0), rules=["1#:1", "##:0"], seed=0)
    assert isinstance(cs.last, StepRecords) and cs.last.items() == []
    by_name(cs, "11", True)
    assert cs.last.cover is None  # covering is off
    cs.detectors("00")
    assert cs.last.advance is None and cs.last.auction is not None  # the last auction
    for old in ("read_detectors", "admit", "collect_taxes", "clear", "effect", "reinforce",
                "bidding", "matching", "covered", "taxation_", "clearing", "advanced"):
        assert not hasattr(cs, old), old
    with pytest.raises(AttributeError):
        cs.last.bidding = None  # a record slot exists only under a step's name


def test_a_single_run_records_plain_values_and_a_batch_records_arrays():
    cs = ClassifierSystem(Params(ga_period=0), rules=["1#:1", "##:0"], seed=0)
    got = by_name(cs, "11", True)
    assert type(got["auction"].winner) is int and type(got["effector"].action) is int
    assert type(got["clearinghouse"].payer) is int and type(got["admission"].fallback) is bool
    assert isinstance(got["admission"].pool, np.ndarray)

    rng = np.random.default_rng(0)
    strength, bids = rng.uniform(10, 50, (4, 3)), rng.uniform(1, 5, (4, 3))
    admitted = np.array([[1, 1, 0], [0, 0, 0], [0, 1, 1], [1, 0, 1]], dtype=bool)
    coefficient = np.full((4, 3), 0.1)
    batch = cycle.auction_batch(coefficient, strength, admitted, None, 0.0, rng.random(4))
    assert isinstance(batch, cycle.BatchAuction) and isinstance(batch.winners, cycle.Winners)
    assert batch.winners.of_run[1] == -1 and 1 not in batch.winners.rows.tolist()
    taxation = cycle.taxation_batch(strength, np.full((4, 3), 0.01), batch.winners, "paper")
    assert isinstance(taxation, cycle.BatchTaxation) and taxation.amounts.shape == (4, 3)
    assert [taxation.rates[r, w] for r, w in zip(batch.winners.rows, batch.winners.rules,
                                                 strict=True)] == [0.0] * 3  # winners exempt
    clearing = cycle.clearinghouse_batch(strength, bids, batch.winners, np.array([2, -1, 0, -1]),
                                         True)
    assert isinstance(clearing, cycle.BatchClearinghouse)
    assert clearing.payees.tolist() == [2, 0, -1]  # runs 0, 2, 3 have a winner
    effector = cycle.effector_batch(np.arange(12).reshape(4, 3), batch.winners)
    assert isinstance(effector, cycle.BatchEffector) and effector.action[1] == -1
    reinforcement = cycle.reinforcement_batch(strength, batch.winners,
                                              np.array([True, True, False, True]), 1.0, 0.5)
    assert isinstance(reinforcement, cycle.BatchReinforcement)
    assert reinforcement.change.tolist() == [1.0, -0.5, 1.0]


@pytest.mark.parametrize("bucket_brigade", [False, True])
@pytest.mark.parametrize("punishment", [0.0, 0.3, 100.0])
def test_each_mechanisms_batch_form_is_its_single_form_run_by_run(bucket_brigade, punishment):
    """clearinghouse.clear_batch / reinforce_batch and taxes.exempt_winners, run by run,
    are clearinghouse.clear / reinforce and taxes.exempt_winner (bit for bit)."""
    rng = np.random.default_rng(1)
    b, n = 6, 5
    strength = rng.uniform(0, 2, (b, n))
    winner = rng.integers(-1, n, b)
    winner[0] = -1
    previous = rng.integers(-1, n, b)
    correct = rng.random(b) < 0.5
    payment = rng.uniform(0, 1, b)
    winners = cycle.winners(winner)
    rows, rules = winners.rows, winners.rules
    single = strength.copy()
    payees = [clearinghouse.clear(single[k], int(winner[k]), float(payment[k]),
                                  int(previous[k]), bucket_brigade) for k in rows.tolist()]
    changes = [clearinghouse.reinforce(single[k], int(winner[k]), bool(correct[k]), 1.5,
                                       punishment) for k in rows.tolist()]
    assert clearinghouse.clear_batch(strength, rows, rules, payment[rows], previous,
                                     bucket_brigade).tolist() == payees
    assert clearinghouse.reinforce_batch(strength, rows, rules, correct, 1.5,
                                         punishment).tolist() == changes
    assert np.array_equal(strength, single)
    rates = rng.uniform(0, 0.1, (b, n))
    exempt = taxes.exempt_winners(rates, rows, rules)
    for k in range(b):
        assert np.array_equal(exempt[k], taxes.exempt_winner(rates[k], int(winner[k])))
    assert auction.select_winners(np.zeros((2, 3)), np.zeros((2, 3), dtype=bool),
                                  np.zeros(2)).tolist() == [-1, -1]


def test_the_batch_refuses_a_strength_array_it_could_only_copy():
    strength = np.ones((4, 6))[:, :3]  # rows 6 apart, 3 long: no flat view can exist
    winners = cycle.winners(np.array([0, 1, -1, 2]))
    with pytest.raises(AttributeError):
        clearinghouse.clear_batch(strength, winners.rows, winners.rules, np.ones(3),
                                  np.full(4, -1), False)


def test_a_batch_that_stops_part_way_marks_its_systems():
    """A multiplexer batch interrupted part-way leaves systems in no single run's
    state: they are marked, and a new batch refuses them, naming why."""
    import pytest

    from dhlcs_edu.engine import batch
    from dhlcs_edu.engine.params import Params
    from dhlcs_edu.environments.multiplexer import make_run
    from dhlcs_edu.errors import ParameterError

    class Stop:  # one multiplexer per run, interrupted at its fifth judgement
        def __init__(self, mux):
            self.mux, self.calls = mux, 0

        def message(self):
            return self.mux.message()

        def judge(self, action):
            self.calls += 1
            if self.calls == 5:
                raise KeyboardInterrupt
            return self.mux.judge(action)

    runs = [make_run(Params(n_rules=20), s) for s in (0, 1)]
    systems, envs = [cs for cs, _ in runs], [Stop(m) for _, m in runs]
    with pytest.raises(KeyboardInterrupt):
        batch.run_systems(systems, envs, 10)
    assert all(cs.cycle == batch.STOPPED for cs in systems)
    with pytest.raises(ParameterError, match="stopped part-way"):
        batch.run_systems(systems, [m for _, m in runs], 10)


def test_both_batch_modes_refuse_a_system_given_twice_in_one_line():
    """One check for both batch modes (engine.stack.check_fresh): a run given twice
    would share its strengths with itself; the error names the parameter and seeds."""
    from dhlcs_edu.engine.batch import run_systems
    from dhlcs_edu.environments.multiplexer import make_run
    from dhlcs_edu.errors import ParameterError

    cs, env = make_run(Params(n_rules=20), 4)
    with pytest.raises(ParameterError, match=r"systems = \[4, 4\].*at most once"):
        run_systems([cs, cs], [env, env], 5)
    assert cs.cycle == 0  # refused before anything ran
