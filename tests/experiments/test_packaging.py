"""Python's packaging conventions, and the kit as a pip-installed newcomer meets it."""

import filecmp
import importlib.metadata
import os
import shutil
import subprocess
import sys
import tomllib
import zipfile

import pytest

import dhlcs_edu
from dhlcs_edu.cli import lab_command, main

from ..paths import ROOT


def test_version_is_the_installed_distribution_version():
    assert dhlcs_edu.__version__ == importlib.metadata.version("dhlcs-edu")
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert pyproject["project"]["version"] == dhlcs_edu.__version__


@pytest.mark.parametrize("command, name", [
    ([sys.executable, "-m", "dhlcs_edu", "--version"], "dhlcs"),
    ([sys.executable, "-m", "dhlcs_tui", "--version"], "dhlcs-tui"),
])
def test_version_and_python_dash_m(command, name):
    out = subprocess.run(command, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == f"{name} {dhlcs_edu.__version__}"


def test_python_dash_m_dhlcs_edu_is_the_cli():
    out = subprocess.run([sys.executable, "-m", "dhlcs_edu", "run", "goldberg_perfect",
                          "--steps", "200", "--json"], capture_output=True, text=True,
                         timeout=60, cwd="/")
    assert out.returncode == 0, out.stderr
    assert '"steps": 200' in out.stdout


def test_changelog_license_and_py_typed_exist():
    assert "MIT License" in (ROOT / "LICENSE").read_text()
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert f"## {dhlcs_edu.__version__}" in changelog
    assert (ROOT / "dhlcs_edu" / "py.typed").exists()
    assert (ROOT / "tui" / "dhlcs_tui" / "py.typed").exists()


def test_shipped_experiment_runs_by_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # not the checkout: the name alone must be enough
    assert main(["run", "goldberg_perfect", "--steps", "300"]) == 0
    assert "environment multiplexer6" in capsys.readouterr().out


def test_unknown_experiment_name_lists_the_shipped_ones(capsys):
    assert main(["run", "papr"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("dhlcs: error: FILE = 'papr': cannot be read")
    assert "paper, paper_half_reward, paper_long" in err and "did you mean 'paper'" in err


def test_notebooks_command_copies_them_and_never_overwrites(tmp_path, capsys):
    dest = tmp_path / "mine"
    assert main(["notebooks", str(dest)]) == 0
    names = sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb"))
    assert sorted(p.name for p in dest.glob("*.ipynb")) == names
    assert f"copied {len(names)} notebooks to {dest}" in capsys.readouterr().out
    (dest / names[0]).write_text("my work")
    assert main(["notebooks", str(dest)]) == 2
    err = capsys.readouterr().err
    assert f"already holds {names[0]}" in err and len(err.strip().splitlines()) == 1
    assert (dest / names[0]).read_text() == "my work"


@pytest.mark.parametrize("uid, root", [(0, True), (1000, False)])
def test_lab_adds_allow_root_only_for_root(uid, root):
    command = lab_command("nb", ["--no-browser"], uid=uid)
    assert command[:4] == [sys.executable, "-m", "jupyterlab", "nb"]
    assert ("--allow-root" in command) is root
    assert command.count("--allow-root") <= 1


def test_lab_dry_run_says_why_it_adds_allow_root(capsys):
    assert main(["lab", "--dry-run", "--", "--no-browser"]) == 0
    captured = capsys.readouterr()
    assert "jupyterlab" in captured.out and "--no-browser" in captured.out
    if os.geteuid() == 0:
        assert "--allow-root" in captured.out
        assert "running as root (uid 0), so adding --allow-root" in captured.err


def test_readme_quick_start_is_uv_then_the_main_job_and_the_tests():
    """On a fresh machine: get uv (if missing), then `uv run dhlcs-tui` and `uv run pytest`;
    the CI script runs exactly that test command."""
    readme = (ROOT / "README.md").read_text()
    quick = readme.split("## Quick start", 1)[1].split("```bash\n", 1)[1].split("```", 1)[0]
    commands = [line.split("#")[0].strip() for line in quick.splitlines()]
    assert commands == ["pipx install uv", "uv run dhlcs-tui", "uv run pytest"]
    assert "Python 3.11+" in readme.split("## Quick start", 1)[1].split("```", 1)[0]
    assert "curl -LsSf https://astral.sh/uv/install.sh | sh" in readme  # uv without pipx
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert ci[-1] == "uv run pytest"


@pytest.mark.slow
def test_readme_jupyterlab_line_starts_the_server(tmp_path):
    """The README's notebook line, `uv run dhlcs lab`, as the user running the tests
    (root in .ci/run): the server must come up, not refuse."""
    readme = (ROOT / "README.md").read_text()
    assert "uv run dhlcs lab" in readme
    env = {**os.environ, "JUPYTER_RUNTIME_DIR": str(tmp_path / "rt"),
           "JUPYTER_CONFIG_DIR": str(tmp_path / "cfg")}
    proc = subprocess.Popen([sys.executable, "-m", "dhlcs_edu", "lab", "--", "--no-browser",
                             "--port=0", "--ServerApp.token=t"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env, start_new_session=True)
    lines = []
    try:
        for line in proc.stdout:
            lines.append(line)
            if "http://" in line and "/lab" in line:
                break
    finally:
        os.killpg(proc.pid, 15)
        proc.wait(timeout=30)
    text = "".join(lines)
    assert "Running as root is not recommended" not in text
    assert any("http://" in line for line in lines), text[-2000:]


@pytest.mark.slow
def test_readme_install_line_works_under_pep_668(tmp_path):
    """The README's uv install line for Debian/Ubuntu (PEP 668 refuses a plain
    `pip install uv` there): pipx, into a scratch home."""
    readme = (ROOT / "README.md").read_text()
    assert "pipx install uv" in readme
    if shutil.which("pipx") is None:
        if os.environ.get("CI"):
            pytest.fail("pipx is missing (.ci/run installs it)")
        pytest.skip("pipx is not installed")
    env = {**os.environ, "PIPX_HOME": str(tmp_path / "pipx"),
           "PIPX_BIN_DIR": str(tmp_path / "bin"), "PIPX_MAN_DIR": str(tmp_path / "man")}
    out = subprocess.run(["pipx", "install", "uv"], env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    version = subprocess.run([str(tmp_path / "bin" / "uv"), "--version"], capture_output=True,
                             text=True, timeout=60)
    assert version.returncode == 0 and version.stdout.startswith("uv ")


@pytest.mark.slow
def test_the_wheel_runs_the_paper_experiment_in_a_fresh_environment(tmp_path):
    """Build the wheel, install it offline (uv's cache holds the locked dependencies)
    into a new venv, and run the first 100 steps of the paper experiment by name from a folder
    outside the checkout: the same summary as the checkout gives."""
    uv = shutil.which("uv")
    if uv is None:
        pytest.skip("needs uv")
    dist = tmp_path / "dist"
    subprocess.run([uv, "build", "--wheel", "--out-dir", str(dist)], cwd=ROOT, check=True,
                   capture_output=True, timeout=600)
    (wheel,) = dist.glob("dhlcs_edu-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    for name in ("dhlcs_edu/_kit/experiments/paper.toml", "dhlcs_edu/py.typed",
                 "dhlcs_tui/py.typed", "dhlcs_edu/_kit/notebooks/00_start_here.ipynb"):
        assert name in names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    venv = tmp_path / "venv"
    subprocess.run([uv, "venv", "--python", sys.executable, str(venv)], check=True,
                   capture_output=True, timeout=300)
    python = venv / "bin" / "python"
    # The dependencies as uv.lock pins them (uv sync filled the cache from its URLs, so
    # no index is needed), then the wheel itself.
    lock = tmp_path / "lock" / "pylock.toml"
    lock.parent.mkdir()
    subprocess.run([uv, "export", "--no-dev", "--format", "pylock.toml", "--no-emit-project",
                    "--frozen", "-o", str(lock)], cwd=ROOT, check=True, capture_output=True,
                   timeout=300)
    for args in (["-r", str(lock)], ["--no-deps", str(wheel)]):
        out = subprocess.run([uv, "pip", "install", "--offline", "--python", str(python), *args],
                             capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, out.stderr[-2000:]
    work = tmp_path / "work"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    run = subprocess.run([str(venv / "bin" / "dhlcs"), "run", "paper", "--steps", "100",
                          "--no-progress", "--out", "wheel"], cwd=work, env=env,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    where = subprocess.run([str(python), "-c", "import dhlcs_edu; print(dhlcs_edu.__file__)"],
                           cwd=work, env=env, capture_output=True, text=True, check=True)
    assert str(venv) in where.stdout  # the wheel's copy, not the checkout
    assert main(["run", str(ROOT / "experiments" / "paper.toml"), "--steps", "100",
                 "--no-progress", "--out", str(tmp_path / "checkout")]) == 0
    assert filecmp.cmp(work / "wheel" / "summary.md", tmp_path / "checkout" / "summary.md",
                       shallow=False)
    books = subprocess.run([str(venv / "bin" / "dhlcs"), "notebooks", "nb"], cwd=work, env=env,
                           capture_output=True, text=True, timeout=60)
    assert books.returncode == 0, books.stderr
    assert len(list((work / "nb").glob("*.ipynb"))) == len(list((ROOT / "notebooks").glob(
        "*.ipynb")))
    tui = subprocess.run([str(venv / "bin" / "python"), "-m", "dhlcs_tui", "--version"],
                         cwd=work, env=env, capture_output=True, text=True, timeout=60)
    assert tui.stdout.strip() == f"dhlcs-tui {dhlcs_edu.__version__}"
