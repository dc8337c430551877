"""Layers: the core never imports a UI or plotting library; results are identical across
processes.

The boundary is read from the source's import statements (also those inside functions), not
only from ``sys.modules`` after an import, so a lazy ``import matplotlib`` inside a core
function is caught too.
"""

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "dhlcs_edu"
UI = {"textual", "ipywidgets", "IPython", "rich", "tui", "dhlcs_tui"}
PLOTTING = {"matplotlib", "tqdm"}
WIDGETS = {"ipywidgets", "IPython"}
TERMINAL_UI = {"textual", "rich", "tui", "dhlcs_tui"}
LAYERS = {
    # layer: (its files, the top-level libraries it must not import, our layers it must not
    # import); engine < environments < experiments < teaching, and the command line on top
    "engine": (["engine/**/*.py", "errors.py", "files.py"], UI | PLOTTING,
               {"environments", "experiments", "teaching", "cli"}),
    "environments": (["environments/**/*.py"], UI | PLOTTING,
                     {"experiments", "teaching", "cli"}),
    "experiments": (["experiments/**/*.py"], UI, {"teaching", "cli"}),
    "teaching": (["teaching/**/*.py"], TERMINAL_UI, {"cli"}),
    # what judges and what a lesson computes: no widget library (only widgets/ has one)
    "teaching without widgets": (
        ["teaching/exercises/**/*.py", "teaching/lessons/**/*.py", "teaching/grading/*.py",
         "teaching/checking.py", "teaching/sweeps.py"], WIDGETS | TERMINAL_UI,
        {"cli", "teaching.widgets"}),
}

# Known crossings (an entry here needs a reason). None is left: keep it so.
ALLOWED: set[str] = set()


def imported_modules(path: Path) -> set[str]:
    """Every module an ``import``/``from ... import`` in the file names, at any depth."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.add(node.module)
        elif isinstance(node, ast.ImportFrom) and node.level:
            found.add("." * node.level + (node.module or ""))
    return found


def layer_files(patterns) -> list[Path]:
    return sorted({f for pattern in patterns for f in PACKAGE.glob(pattern)})


@pytest.mark.parametrize("layer", list(LAYERS))
def test_layer_imports_stay_inside_its_boundary(layer):
    patterns, libraries, our_layers = LAYERS[layer]
    files = layer_files(patterns)
    assert files, f"no files for layer {layer}"
    bad = []
    for path in files:
        for module in imported_modules(path):
            top = module.split(".")[0]
            ours = module.split(".")[1:] if module.startswith("dhlcs_edu.") else []
            inner = {".".join(ours[:k]) for k in (1, 2)} if ours else set()
            where = f"{path.relative_to(PACKAGE)}: {module}"
            if (top in libraries or inner & our_layers or module.startswith(".")) \
                    and where not in ALLOWED:
                bad.append(where)
    assert not bad, f"{layer} imports across its boundary: {bad}"


def test_the_command_line_sits_on_top():
    """Nothing in the package imports the command line (the TUI, above it, may)."""
    importers = [f"{path.relative_to(PACKAGE)}: {module}"
                 for path in layer_files(["**/*.py"]) if path.name != "__main__.py"
                 for module in imported_modules(path) if module.startswith("dhlcs_edu.cli")]
    assert not importers, importers


def test_boundary_scan_sees_lazy_imports(tmp_path):
    source = tmp_path / "lazy.py"
    source.write_text("def plot():\n    import matplotlib.pyplot as plt\n    from tqdm import tqdm\n")
    assert {"matplotlib.pyplot", "tqdm"} <= imported_modules(source)


CORE = ["dhlcs_edu", "dhlcs_edu.engine.classifier_system", "dhlcs_edu.engine.batch",
        "dhlcs_edu.environments.robot.hierarchy", "dhlcs_edu.environments.robot.world",
        "dhlcs_edu.experiments.robot", "dhlcs_edu.experiments.compare",
        "dhlcs_edu.experiments.jobs", "dhlcs_edu.experiments.comparison",
        "dhlcs_edu.experiments.statistics", "dhlcs_edu.experiments.reports",
        "dhlcs_edu.experiments.experiment", "dhlcs_edu.cli"]


def test_core_imports_no_ui_library_at_run_time():
    code = ("import sys\n" + "".join(f"import {m}\n" for m in CORE) +
            "print(sorted(m for m in ('textual', 'ipywidgets', 'matplotlib', 'rich', "
            "'IPython', 'tqdm') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_same_seed_same_output_across_processes():
    def once():
        out = subprocess.run([sys.executable, "-m", "dhlcs_edu", "run",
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
