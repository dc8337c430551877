"""The core never imports a UI library; results are identical across processes."""

import json
import subprocess
import sys

CORE = ["dhlcs_edu", "dhlcs_edu.engine.classifier_system", "dhlcs_edu.engine.batch", "dhlcs_edu.environments.robot.hierarchy",
        "dhlcs_edu.experiments.robot", "dhlcs_edu.experiments.compare", "dhlcs_edu.experiments.experiment", "dhlcs_edu.environments.robot.world",
        "dhlcs_edu.experiments.cli"]


def test_core_imports_no_ui_library():
    code = ("import sys\n" + "".join(f"import {m}\n" for m in CORE) +
            "print(sorted(m for m in ('textual', 'ipywidgets', 'matplotlib', 'rich', "
            "'IPython') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_same_seed_same_output_across_processes():
    def once():
        out = subprocess.run([sys.executable, "-m", "dhlcs_edu.experiments.cli", "run",
                              "experiments/goldberg_random_ga.toml", "--steps", "6000",
                              "--set", "ga_period=1000", "--seed", "7", "--json"],
                             capture_output=True, text=True, check=True)
        return json.loads(out.stdout)
    first, second = once(), once()
    assert first == second
    assert first["steps"] == 6000 and first["seed"] == 7


def test_robot_run_is_identical_across_processes():
    code = ("from dhlcs_edu.experiments.robot import RobotExperiment\n"
            "c = RobotExperiment().controller('C', 3)\n"
            "f = c.run(1500)\n"
            "s = c.world.snapshot()\n"
            "print(repr((s.robot, s.object, s.episode, f['final'].tobytes().hex()[:200],"
            " c.systems['coordinator3'].store.strength.tobytes().hex())))")
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True).stdout for _ in range(2)}
    assert len(outs) == 1
