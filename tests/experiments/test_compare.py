"""The paper's experiment runner: executors, outputs, and the CLI."""

import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.cli import main
from dhlcs_edu.experiments.compare import compare, identical_to, mean_ci, write_outputs
from dhlcs_edu.experiments.robot import load_robot_experiment

SMALL = {"seeds": 3, "steps": 400, "variants": ["baseline", "A", "C", "E"]}


@pytest.fixture(scope="module")
def small():
    exp = load_robot_experiment("experiments/paper.toml", SMALL)
    return compare(exp, ThreadPoolExecutor(2), progress=False)


def test_small_comparison_shapes_and_findings(small):
    assert set(small.correct) == {"baseline", "A", "C", "E"}
    assert small.correct["C"].shape == (3, 400)
    assert set(small.references) == {"random", "perfect", "lookup", "octant-off", "wrong"}
    assert identical_to(small) == {"E": "baseline"}  # E as printed is the baseline
    rows = {r["variant"]: r for r in small.summary()}
    assert rows["E"]["diff"] == 0.0 and rows["E"]["last_diff"] == 0.0
    assert rows["A"]["mean"] < rows["baseline"]["mean"]
    for r in rows.values():
        assert r["ci_low"] <= r["mean"] <= r["ci_high"]
        assert r["last_low"] <= r["last"] <= r["last_high"]
    assert rows["perfect"]["mean"] == 1.0 and rows["perfect"]["exact"] == 1.0
    assert rows["perfect"]["catch_share"] == 1.0
    assert rows["wrong"]["mean"] == 0.0 and rows["wrong"]["heading_error"] == 2.0
    # the sloppy robot, always 45 degrees off: no exact heading, and (judged exactly, the
    # default) no correct move either, though every heading is within one octant
    off = rows["octant-off"]
    assert off["exact"] == 0.0 and off["mean"] == 0.0 and off["last"] == 0.0
    assert off["within_one"] == 1.0 and off["heading_error"] == 1.0
    assert rows["perfect"]["within_one"] == 1.0
    # the best policy on the LCSs' inputs: the perfect robot's score and catches
    assert rows["lookup"]["exact"] == 1.0 and rows["lookup"]["mean"] == 1.0
    assert rows["lookup"]["catches"] == rows["perfect"]["catches"]
    assert rows["baseline"]["mean"] > rows["random"]["mean"]
    assert set(rows["baseline"]["lcs"]) == {"chase", "avoid", "escape", "coordinator2",
                                            "coordinator3"}
    shares = [rows["baseline"][f"share_{a}"] for a in ("escaping", "avoiding", "chasing",
                                                       "approaching")]
    assert sum(shares) == pytest.approx(1.0)


def test_the_summary_counts_what_the_runs_did(small):
    exp = small.experiment
    base = small.runs["baseline"]
    rows = {r["variant"]: r for r in small.summary()}
    assert rows["baseline"]["catches"] == base["caught"].sum(axis=1).mean()
    recent = base["heading_error"][:, -exp.final_window:]
    assert rows["baseline"]["exact"] == (recent == 0).mean()
    assert rows["baseline"]["last"] == pytest.approx(base["final"][:, -exp.final_window:].mean())


def test_architectures_share_seeds_and_labels():
    exp = load_robot_experiment("experiments/architectures.toml",
                                {"seeds": 2, "steps": 300, "references": []})
    assert exp.labels == ("hierarchical", "flat", "monolithic")
    result = compare(exp, ThreadPoolExecutor(2), progress=False)
    assert set(result.runs["flat"]) >= {"coordinator", "final"}
    assert set(result.runs["monolithic"]) >= {"monolithic", "final"}
    rows = {r["variant"]: r for r in result.summary()}
    assert "diff" in rows["flat"] and "diff" not in rows["hierarchical"]


def test_process_pool_gives_the_same_results(small):
    exp = load_robot_experiment("experiments/paper.toml", {**SMALL, "workers": 2})
    again = compare(exp, progress=False)  # the default local process pool
    for v in small.correct:
        assert np.array_equal(again.correct[v], small.correct[v])


def test_seeds_in_lockstep_give_the_results_of_one_job_per_seed(small):
    exp = load_robot_experiment("experiments/paper.toml", {**SMALL, "batch": 1,
                                                           "references": []})
    assert exp.batch == 1 and small.experiment.batch == 10
    alone = compare(exp, ThreadPoolExecutor(2), progress=False)
    for v in small.runs:
        assert list(alone.runs[v]) == list(small.runs[v])
        for key, array in small.runs[v].items():
            np.testing.assert_array_equal(alone.runs[v][key], array, err_msg=f"{v} {key}")


def test_dask_local_cluster_gives_the_same_results(small):
    distributed = pytest.importorskip("dask.distributed")
    exp = load_robot_experiment("experiments/paper.toml", {**SMALL, "variants": ["C"]})
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        result = compare(exp, client.get_executor(), progress=False)
    assert np.array_equal(result.correct["C"], small.correct["C"])


def test_outputs(small, tmp_path):
    paths = write_outputs(small, tmp_path)
    rows = paths["performance.csv"].read_text().splitlines()
    assert rows[0].startswith("variant,seed,cycle,performance,windowed,exact_windowed,lcs_")
    assert len(rows) == 1 + (4 + 5) * 3 * (400 // 100)
    for name in ("performance.png", "lcs-accuracy.png"):
        assert paths[name].read_bytes()[:4] == b"\x89PNG"
    md = paths["summary.md"].read_text()
    assert "| baseline |" in md and "| E |" in md and "*reference: perfect*" in md
    assert "variant,kind,seeds,mean" in paths["summary.csv"].read_text()
    assert "| within one octant |" in md and "*reference: octant-off*" in md
    assert "the trainer's own heading, exactly" in md
    assert "the object reached the goal first" in md


def test_mean_ci():
    lo, hi = mean_ci(np.array([1.0, 2.0, 3.0]))
    assert lo == pytest.approx(2 - 4.302653 * (1 / 3 ** 0.5), rel=1e-5)
    assert hi == pytest.approx(2 + 4.302653 * (1 / 3 ** 0.5), rel=1e-5)
    assert mean_ci(np.array([0.5])) == (0.5, 0.5)


def test_cli_robot_run_json(tmp_path, capsys):
    assert main(["run", "experiments/paper.toml", "--steps", "200", "--seed", "2",
                 "--set", 'variants=["baseline","D"]', "--workers", "1", "--json",
                 "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] == 200 and data["seeds"] == [2]
    assert set(data["proportion_correct"]) == {"baseline", "D"}
    assert (tmp_path / "performance.png").exists()


@pytest.mark.parametrize("args, fragment", [
    (["--set", "variants=['F']"], "variants"),
    (["--set", "wiring=round"], "wiring"),
    (["--set", "layot=x"], "did you mean 'layout'"),
    (["--executor", "spark"], "--executor"),
    (["--set", "coordinators=vote"], "coordinators"),
    (["--set", "reward_grades=[3]"], "reward_grades"),
    (["--set", "cover_below=-1"], "cover_below"),
    (["--set", "references=['floor']"], "references"),
])
def test_cli_robot_bad_input(args, fragment):
    out = subprocess.run([sys.executable, "-m", "dhlcs_edu", "run",
                          "experiments/paper.toml", "--steps", "10", *args],
                         capture_output=True, text=True)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0] and "Traceback" not in out.stderr


def test_cli_rejects_a_bad_layout_in_one_line(tmp_path):
    import re
    from pathlib import Path

    text = Path("dhlcs_edu/environments/robot/world/layouts/default.toml").read_text()
    # move the lair onto the goal
    bad = re.sub(r"(\[lair\][^\[]*?)x = [0-9.]+", r"\1x = 92.0", text, count=1)
    bad = re.sub(r"(\[lair\][^\[]*?)y = [0-9.]+", r"\1y = 30.0", bad, count=1)
    assert bad != text
    layout = tmp_path / "bad_layout.toml"
    layout.write_text(bad)
    config = tmp_path / "exp.toml"
    config.write_text(f'environment = "robot"\nlayout = "{layout.name}"\nsteps = 10\n')
    out = subprocess.run([sys.executable, "-m", "dhlcs_edu", "run", str(config),
                          "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert out.returncode == 2, out.stdout
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "lair" in lines[0]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0, 1, allow_nan=False), min_size=2, max_size=40))
def test_mean_ci_equals_scipy_stats_t_interval(values):
    from scipy import stats

    v = np.asarray(values)
    lo, hi = mean_ci(v)
    if v.std() == 0:
        assert lo == hi == v.mean()
    else:
        half = stats.t.ppf(0.975, len(v) - 1) * stats.sem(v)
        assert lo == pytest.approx(v.mean() - half, abs=1e-12)
        assert hi == pytest.approx(v.mean() + half, abs=1e-12)


def test_cli_robot_run_prints_exactness_and_what_a_loss_is(tmp_path, capsys):
    assert main(["run", "experiments/paper.toml", "--steps", "150", "--seed", "1",
                 "--set", 'variants=["baseline"]', "--workers", "1", "--no-progress",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "exact headings" in out and "within one octant" in out
    assert "the trainer's own heading, exactly" in out
    assert "the object reached the goal first" in out
