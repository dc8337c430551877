"""The experiment's modules (jobs, comparison, statistics, reports), keyword-built
experiments, and the paired helpers' wiring and parameter errors."""

import ast
from pathlib import Path

import numpy as np
import pytest

from dhlcs_edu.environments.robot import references
from dhlcs_edu.environments.robot.hierarchy import WIRINGS
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments import compare, comparison, jobs, paired, reports, statistics
from dhlcs_edu.experiments.robot import RobotExperiment, robot_experiment_from_dict

PACKAGE = Path(__file__).resolve().parents[2] / "dhlcs_edu"


def test_compare_re_exports_the_new_modules_names():
    for name in compare.__all__:
        homes = [m for m in (jobs, comparison, statistics, reports) if name in vars(m)]
        assert homes, f"{name} is in no module of the experiment"
        assert getattr(compare, name) is getattr(homes[0], name)
    assert compare.compare is jobs.compare and compare.mean_ci is statistics.mean_ci


def test_the_kit_imports_the_new_modules_not_compare():
    importers = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module == "dhlcs_edu.experiments.compare":
                importers.append(str(path.relative_to(PACKAGE)))
    assert importers == []


def test_statistics_needs_no_robot():
    tree = ast.parse((PACKAGE / "experiments" / "statistics.py").read_text())
    modules = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert not any(m and m.startswith("dhlcs_edu.environments") for m in modules)


def test_plan_jobs_lists_every_run_once():
    exp = robot_experiment_from_dict({"variants": ["baseline", "A"], "seeds": 5, "batch": 2,
                                      "references": ["random", "perfect"], "steps": 10})
    plan = jobs.plan_jobs(exp)  # every variant of a wiring in one lockstep job
    batches = [(args[1], args[2], args[3]) for fn, args, _ in plan if fn is jobs.batch_job]
    runs = (("baseline", "baseline"), ("A", "A"))
    assert batches == [("hierarchical", runs, (0, 1)), ("hierarchical", runs, (2, 3)),
                       ("hierarchical", runs, (4,))]
    refs = [args[1:] for fn, args, _ in plan if fn is jobs.reference_job]
    assert refs == [(("random", "perfect"), s) for s in range(5)]  # a seed's policies
    assert sum(n for _, _, n in plan) == 2 * 5 + 2 * 5


def test_robot_experiment_is_built_with_keywords():
    with pytest.raises(TypeError):
        RobotExperiment(RobotExperiment().params)  # the positional form is gone
    exp = robot_experiment_from_dict({"wiring": ["flat", "hierarchical"], "seeds": [3, 1],
                                      "steps": 700, "window": 50, "final_window": 900,
                                      "batch": 2, "references": ["wrong"],
                                      "heading_tolerance": 1, "reward_grades": [1.0, 0.5],
                                      "coordinators": "pass_through",
                                      "coordinator_target": "input", "workers": 1},
                                     base_dir="somewhere")
    assert (exp.wiring, exp.wirings) == ("flat", ("flat", "hierarchical"))
    assert (exp.seeds, exp.steps, exp.window, exp.final_window, exp.batch) == (
        (3, 1), 700, 50, 700, 2)
    assert (exp.references, exp.heading_tolerance, exp.reward_grades) == (
        ("wrong",), 1, (1.0, 0.5))
    assert (exp.coordinators, exp.coordinator_target, exp.workers, exp.base_dir) == (
        "pass_through", "input", 1, "somewhere")


def test_run_references_runs_the_wiring_it_is_given(monkeypatch):
    seen = []
    real = references.run_reference

    def recording(policies, seed, steps, layout, tolerance, wiring):
        seen.append(wiring)
        return references.run_references(policies, seed, steps, layout, tolerance, wiring)

    monkeypatch.setattr(jobs, "run_references", recording)
    flat = paired.run_references(["lookup"], [0], 40, wiring="flat")
    assert seen == [WIRINGS["flat"]]
    exp = RobotExperiment(wiring="monolithic", wirings=("monolithic",))
    paired.run_references(["lookup"], [0], 40, exp)
    assert seen[-1] is WIRINGS["monolithic"]
    paired.run_references(["lookup"], [0], 40, exp, wiring="flat")  # the argument wins
    assert seen[-1] is WIRINGS["flat"]
    direct = real("lookup", 0, 40, None, exp.heading_tolerance, WIRINGS["flat"])
    assert all(np.array_equal(flat["lookup"][k][0], direct[k]) for k in direct)


@pytest.mark.parametrize("call, name, allowed", [
    (lambda: paired.run_references(["random"], [0], 10, wiring="flatt"), "wiring",
     "did you mean 'flat'"),
    (lambda: paired.run_variants(["baseline"], [0], 10, wiring="tree"), "wiring",
     "hierarchical"),
    (lambda: paired.run_variants(["baseline"], [], 10), "seeds", "non-empty"),
    (lambda: paired.run_references(["random"], [0, -1], 10), "seeds", ">= 0"),
    (lambda: paired.run_variants(["baseline"], [0], 0), "steps", ">= 1"),
    (lambda: paired.measure(np.ones((2, 5)), "mean"), "how", "last, final"),
    (lambda: paired.measure(np.ones((2, 5)), "last", 0), "last", ">= 1"),
    (lambda: paired.compare_paired("A", how="best"), "how", "last, final"),
    (lambda: paired.compare_paired("A", last=-5), "last", ">= 1"),
    (lambda: paired.paired_difference([0.5, 0.6], [0.5]), "a, b (shapes)", "equally long"),
    (lambda: statistics.mean_ci(np.array([0.1, 0.2]), 95), "confidence", "(0, 1)"),
    (lambda: statistics.mean_ci(np.array([])), "values (shape)", "at least one"),
    (lambda: statistics.band(np.ones((3, 4)), 0.0), "confidence", "(0, 1)"),
])
def test_bad_input_names_parameter_value_and_what_is_allowed(call, name, allowed):
    with pytest.raises(ParameterError) as err:
        call()
    assert err.value.name == name
    assert allowed in str(err.value)


def test_compare_paired_checks_its_measure_before_running(monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("ran the variants before checking the measure")

    monkeypatch.setattr(paired, "run_variants", never)
    with pytest.raises(ParameterError):
        paired.compare_paired("A", how="median")


def test_a_robot_experiment_built_with_keywords_is_checked():
    """``wiring`` named alone is the wiring run (and the one the references imitate);
    one that is not the first of ``wirings``, or a bad count or tolerance, is refused."""
    exp = RobotExperiment(wiring="flat")
    assert exp.wirings == ("flat",) and exp.runs()[0][1] == "flat"
    assert RobotExperiment(wiring="flat", wirings=("flat", "hierarchical")).wiring == "flat"
    for bad, match in (({"wiring": "flat", "wirings": ("hierarchical", "flat")}, "wiring"),
                       ({"wiring": "ring"}, "wiring"), ({"steps": -5}, "steps"),
                       ({"heading_tolerance": 7}, "heading_tolerance")):
        with pytest.raises(ParameterError, match=match):
            RobotExperiment(**bad)
