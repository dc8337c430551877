"""The robot's batched mode: run k of a batch is exactly controller k run alone."""

import hashlib
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine.performance import Performance
from dhlcs_edu.engine.rules import HASH
from dhlcs_edu.engine.store import random_store
from dhlcs_edu.environments.robot.batch import run_controllers
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.robot import PRINTED_PARAMS, RobotExperiment

FAST_GA = {"ga_period": 97}  # several GA events within a short test run
CONFIGS = {
    "default": RobotExperiment(),
    "printed": RobotExperiment(params=PRINTED_PARAMS, coordinators="pass_through",
                               coordinator_target="input", reward_grades=(1.0,)),
    "exact": RobotExperiment(params=PRINTED_PARAMS, coordinators="pass_through",
                             coordinator_target="exact"),
    "truth": RobotExperiment(coordinator_target="truth"),
    "noisy": RobotExperiment(params=RobotExperiment().params.replace(
        bid_noise=0.5, bucket_brigade=True, tax_scheme="goldberg")),
    "all_matched": RobotExperiment(params=RobotExperiment().params.replace(
        empty_pool="all_matched", covering=False)),
    "no_phi": RobotExperiment(params=RobotExperiment().params.replace(cover_below=0.0)),
}


def state_digest(controller) -> str:
    """Everything a run leaves behind that the next steps read."""
    h = hashlib.sha256()
    for cs in controller.systems.values():
        h.update(json.dumps(cs.state_dict(), sort_keys=True, default=str).encode())
        h.update(repr(cs.record).encode())
        for array in (cs.store.strength, cs.store.symbols, cs.store.actions,
                      np.array(cs.performance.state()["recent"])):
            h.update(np.ascontiguousarray(array).tobytes())
        h.update(repr((cs.cycle, cs.previous_winner, cs.performance.moves,
                       cs.performance.correct, cs.tie.position, cs.noise.position,
                       cs.rngs["ga"].bit_generator.state, cs.rngs["cover"].bit_generator.state,
                       cs.tie.rng.bit_generator.state)).encode())
    perf = controller.performance
    h.update(repr((controller.cycle, perf.moves, perf.correct, perf.state()["recent"],
                   controller.last_correct, controller.last_heading_error,
                   controller.last_activity, controller.world.snapshot())).encode())
    return h.hexdigest()


def assert_same(a: dict, b: dict) -> None:
    assert list(a) == list(b)
    for key in a:
        assert a[key].dtype == b[key].dtype, key
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(config=st.sampled_from(sorted(CONFIGS)),
       variant=st.sampled_from(["baseline", "A", "B", "C", "D", "E-intended"]),
       wiring=st.sampled_from(["hierarchical", "flat", "monolithic"]),
       seeds=st.lists(st.integers(0, 50), min_size=1, max_size=3, unique=True),
       steps=st.integers(1, 300))
def test_a_batch_run_is_exactly_each_run_alone(config, variant, wiring, seeds, steps):
    exp = CONFIGS[config]
    exp = RobotExperiment(**{**exp.__dict__, "params": exp.params.replace(**FAST_GA)})
    alone = [exp.controller(variant, s, wiring) for s in seeds]
    expected = [c.run(steps) for c in alone]
    together = [exp.controller(variant, s, wiring) for s in seeds]
    got = run_controllers(together, steps)
    for e, g, a, t in zip(expected, got, alone, together, strict=True):
        assert_same(e, g)
        assert state_digest(a) == state_digest(t)


GRID = [(config, variant, "hierarchical") for config in sorted(CONFIGS)
        for variant in ("baseline", "A", "B", "C", "D", "E", "A-intended", "B-intended",
                        "E-intended")]
GRID += [("default", variant, wiring) for wiring in ("flat", "monolithic")
         for variant in ("baseline", "A", "C", "E-intended")]


@pytest.mark.slow
@pytest.mark.parametrize("config, variant, wiring", GRID)
def test_every_configuration_and_approach_in_a_batch_is_each_run_alone(config, variant,
                                                                       wiring):
    """A fixed grid beside the property test: every configuration with every approach,
    two seeds, 260 steps (past a tie-stream block and two GA events)."""
    exp = CONFIGS[config]
    exp = RobotExperiment(**{**exp.__dict__, "params": exp.params.replace(**FAST_GA)})
    alone = [exp.controller(variant, s, wiring) for s in (7, 8)]
    expected = [c.run(260) for c in alone]
    together = [exp.controller(variant, s, wiring) for s in (7, 8)]
    for e, g, a, t in zip(expected, run_controllers(together, 260), alone, together,
                          strict=True):
        assert_same(e, g)
        assert state_digest(a) == state_digest(t)


@pytest.mark.parametrize("variant", ["A", "C", "baseline"])
def test_the_tables_after_covering_and_the_ga_are_the_whole_tables(variant):
    """After every cover the batch takes only the changed columns of a system's tables
    again; they must equal the tables taken whole (checked every step for 400 steps)."""
    from dhlcs_edu.engine import cycle
    from dhlcs_edu.engine.rules import match
    from dhlcs_edu.environments.robot.batch import _Batch

    exp = RobotExperiment()
    exp = RobotExperiment(**{**exp.__dict__, "params": exp.params.replace(**FAST_GA)})
    controllers = [exp.controller(variant, s) for s in (2, 3, 4)]
    batch = _Batch(controllers, 400)
    covers = 0
    try:
        for t in range(400):
            before = [cs.store.symbols.copy() for cs in batch.systems]
            batch.step(t)
            covers += sum(not np.array_equal(b, cs.store.symbols)
                          for b, cs in zip(before, batch.systems, strict=True))
            for node in batch.nodes:
                for k, cs in enumerate(node.systems):
                    matched = match(cs.store.care, cs.store.value, node.group.every_message)
                    admitted = cycle.admission_table(matched, cs.compute_statistics(),
                                                     cs.params.empty_pool)
                    table = node.group.table(k)
                    assert np.array_equal(node.group.matched[k], matched)
                    assert np.array_equal(node.group.eligible[k],
                                          cs.compute_statistics().eligible)
                    assert np.array_equal(table[1], admitted)
                    assert np.array_equal(table[2],
                                          cycle.tax_rates(matched, admitted, cs.params))
    finally:
        batch.release()
    assert covers > 0


@pytest.mark.parametrize("variant", ["baseline", "A"])
def test_a_controller_goes_on_alone_after_a_batch(variant):
    exp = RobotExperiment()
    exp = RobotExperiment(**{**exp.__dict__, "params": exp.params.replace(**FAST_GA)})
    alone = exp.controller(variant, 3)
    whole = alone.run(700)
    together = [exp.controller(variant, s) for s in (3, 4)]
    first = run_controllers(together, 300)[0]
    rest = together[0].run(400)
    for key in whole:
        np.testing.assert_array_equal(whole[key], np.concatenate([first[key], rest[key]]))
    assert state_digest(alone) == state_digest(together[0])
    record = together[0].step()  # and steps with records, as the TUI does
    assert record.cycle == 701 and set(record.traces) == set(together[0].systems)


def test_the_batch_catches_a_difference():
    """The comparison above can fail: different seeds give different runs and states."""
    exp = RobotExperiment()
    a, b = exp.controller("baseline", 0), exp.controller("baseline", 1)
    ra, rb = run_controllers([a, b], 200)
    assert not all(np.array_equal(ra[k], rb[k]) for k in ra)
    assert state_digest(a) != state_digest(b)


def test_a_batch_refuses_used_or_unlike_controllers():
    exp = RobotExperiment()
    used = exp.controller("baseline", 0)
    used.run(3)
    with pytest.raises(ParameterError, match="controllers.*fresh"):
        run_controllers([exp.controller("baseline", 1), used], 10)
    other = RobotExperiment(params=exp.params.replace(reward=10.0))
    with pytest.raises(ParameterError, match="controllers.*same parameters"):
        run_controllers([exp.controller("baseline", 1), other.controller("A", 2)], 10)
    with pytest.raises(ParameterError, match="controllers.*same parameters"):
        run_controllers([exp.controller("baseline", 1),
                         RobotExperiment(heading_tolerance=1).controller("baseline", 2)], 10)
    with pytest.raises(ParameterError, match="controllers.*same parameters"):
        run_controllers([exp.controller("baseline", 1),
                         exp.controller("baseline", 2, "flat")], 10)
    assert run_controllers([], 10) == []
    one = exp.controller("baseline", 1)
    with pytest.raises(ParameterError, match="at most once"):
        run_controllers([one, one], 10)
    with pytest.raises(ParameterError, match="steps = -1"):
        run_controllers([one], -1)
    assert one.cycle == 0  # nothing was run


def test_a_batch_that_stops_part_way_marks_its_controllers(monkeypatch):
    from dhlcs_edu.environments.robot import batch

    exp = RobotExperiment()
    controllers = [exp.controller("baseline", s) for s in (0, 1)]
    calls = {"n": 0}
    step = batch._Batch.step

    def interrupted(self, t):
        calls["n"] += 1
        if t == 5:
            raise KeyboardInterrupt
        step(self, t)

    monkeypatch.setattr(batch._Batch, "step", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_controllers(controllers, 20)
    monkeypatch.undo()
    assert [c.cycle for c in controllers] == [batch.STOPPED] * 2
    with pytest.raises(ParameterError, match="stopped part-way"):
        run_controllers(controllers, 20)


@settings(max_examples=60, deadline=None)
@given(window=st.integers(1, 20), before=st.lists(st.booleans(), max_size=40),
       flags=st.lists(st.booleans(), max_size=60))
def test_record_many_is_record_in_order(window, before, flags):
    one, many = Performance(window), Performance(window)
    for f in before:
        one.record(f)
        many.record(f)
    for f in flags:
        one.record(f)
    many.record_many(np.array(flags, dtype=bool))
    assert one.state() == many.state()
    assert (one.proportion, one.recent) == (many.proportion, many.recent)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), row=st.integers(0, 19),
       lengths=st.sampled_from([(4,), (4, 4), (3, 5, 4)]))
def test_refreshing_one_row_is_refreshing_all(seed, row, lengths):
    rng = np.random.default_rng(seed)
    store = random_store(20, lengths, 4, 0.4, 50.0, rng)
    other = store.copy()
    for s in (store, other):
        s.symbols[row] = rng.integers(0, HASH + 1, size=s.symbols.shape[1]) if s is store \
            else store.symbols[row]
        s.actions[row] = 1 - s.actions[row]
    before = store.care
    store.refresh(row)
    other.refresh()
    for name in ("care", "value", "action_code", "specificity", "has_hash"):
        np.testing.assert_array_equal(getattr(store, name), getattr(other, name), err_msg=name)
        assert getattr(store, name).dtype == getattr(other, name).dtype
    assert store.care is not before  # new arrays, as a whole refresh makes


@pytest.mark.parametrize("first, second", [
    ({"tolerance": 1}, {"tolerance": 0}),
    ({"params": RobotExperiment().params}, {"params": RobotExperiment().params.replace(
        reward=10.0)}),
    ({"reward_grades": (1.0, 0.5)}, {"reward_grades": (1.0,)}),
    ({"coordinator_target": "choice"}, {"coordinator_target": "truth"}),
])
def test_shared_verdicts_are_keyed_on_every_setting_they_depend_on(first, second):
    """The trainer's verdict tables are shared by controllers with the same settings; a
    controller with other settings must not reuse them (it would judge and pay wrongly)."""
    from dhlcs_edu.environments.robot.controller import Controller
    from dhlcs_edu.environments.robot.judging import JUDGEMENTS

    def make(settings):
        base = {"params": RobotExperiment().params, "reward_grades": (1.0, 0.5)}
        return Controller(**{**base, **settings}, seed=5)

    JUDGEMENTS.clear()
    make(first).run(300)           # fills the tables of the first settings
    after = make(second).run(300)  # must not read them
    JUDGEMENTS.clear()
    alone = make(second).run(300)
    for key in alone:
        np.testing.assert_array_equal(after[key], alone[key], err_msg=key)


def test_changing_a_trainer_setting_takes_its_own_verdicts():
    from dhlcs_edu.environments.robot.controller import Controller

    c = Controller(RobotExperiment().params, tolerance=1)
    c.run(50)
    percept = c.world.percept()
    at_one = c.judgement(percept)
    c.tolerance = 0
    assert c.settings.tolerance == 0
    assert c.judgement(percept) is Controller(RobotExperiment().params,
                                              tolerance=0).judgement(percept)
    assert c.judgement(percept) is not at_one
    with pytest.raises(ParameterError, match="tolerance = 5"):
        c.tolerance = 5
    with pytest.raises(ParameterError, match="reward_grades"):
        c.reward_grades = [2.0]
    assert c.tolerance == 0


def test_a_cover_that_moves_the_threshold_flips_every_rule_it_makes_eligible():
    """B-intended admits σ < Mean(σ): with every rule at σ = 0.5 none is eligible; one
    rule made fully specific raises the mean, and every other rule becomes eligible.
    The stack takes only the new rule's column of matches again, so its pools must come
    from the new eligibility of all of them, not only the new rule's."""
    from dhlcs_edu.engine import cycle
    from dhlcs_edu.engine.rules import match
    from dhlcs_edu.engine.stack import Stack

    exp = RobotExperiment()
    stack = Stack([[exp.controller("B-intended", s).systems["chase"] for s in (0, 1)]])
    try:
        group, cs = stack.groups[0], stack.systems[0]
        cs.store.symbols[:] = [0, 1, 2, 2]          # σ = 0.5 everywhere: none eligible
        cs.store.refresh()
        cs.rules_changed()
        stack.refresh(0)
        assert not cs.compute_statistics().eligible.any()
        cs.store.symbols[7] = [0, 1, 1, 0]          # as covering would: one rule changes
        cs.store.refresh(7)
        cs.rules_changed()
        stack.refresh_covered([(0, 7, None)])
        assert cs.compute_statistics().eligible.sum() == cs.store.n - 1
        matched = match(cs.store.care, cs.store.value, group.every_message)
        admitted = cycle.admission_table(matched, cs.compute_statistics(), "no_winner")
        table = group.table(0)
        assert np.array_equal(group.matched[0], matched)
        assert np.array_equal(table[1], admitted)
        assert np.array_equal(table[2], cycle.tax_rates(matched, admitted, cs.params))
        admitted_now, rates_now = np.zeros((2, cs.store.n), bool), np.zeros((2, cs.store.n))
        group.take(np.array([5, 5]), admitted_now, rates_now)
        assert np.array_equal(admitted_now[0], admitted[5])
        assert np.array_equal(rates_now[0], table[2][5])
    finally:
        stack.release()


def _mixed_approaches_are_each_run_alone(exp, variants, seeds, steps):
    alone = [exp.controller(v, s) for v in variants for s in seeds]
    expected = [c.run(steps) for c in alone]
    together = [exp.controller(v, s) for v in variants for s in seeds]
    got = run_controllers(together, steps)
    for e, g, a, t in zip(expected, got, alone, together, strict=True):
        assert_same(e, g)
        assert state_digest(a) == state_digest(t)
    return got


@pytest.mark.parametrize("config", ["default", "printed", "all_matched"])
def test_one_batch_of_every_approach_is_each_run_alone(config):
    """Controllers that differ in their approach (the paper's nine variants) share one
    lockstep batch; each run is still exactly the run alone."""
    exp = CONFIGS[config]
    exp = RobotExperiment(**{**exp.__dict__, "params": exp.params.replace(**FAST_GA)})
    variants = ("baseline", "A", "B", "C", "D", "E", "A-intended", "B-intended",
                "E-intended")
    got = _mixed_approaches_are_each_run_alone(exp, variants, (3, 4), 230)
    assert not np.array_equal(got[0]["chase"], got[2]["chase"])  # they do differ


def test_a_dynamic_approach_in_a_batch_is_each_run_alone():
    """A student's approach decides the pool from the strengths in every step: in a
    batch beside table-driven approaches, its runs are still exactly its runs alone."""
    from dhlcs_edu.engine import approaches

    name = "test-strong-specific"
    approaches.register(name, admission=lambda s, h, m, S: m & ((s >= 0.5) | (S > 45.0)))
    try:
        exp = RobotExperiment()
        exp = RobotExperiment(**{**exp.__dict__, "params": exp.params.replace(**FAST_GA)})
        got = _mixed_approaches_are_each_run_alone(exp, ("baseline", name, "C"), (1, 2),
                                                   230)
        assert not all(np.array_equal(got[0][k], got[2][k]) for k in got[0])
    finally:
        approaches.unregister(name)
