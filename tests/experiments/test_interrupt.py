"""One Ctrl-C stops a run: queued jobs cancelled, no worker process left, one line, 130.

The command line runs as a subprocess in its own process group (its own session), so
that after it exits the test can look in /proc for any process of that group still
alive: a worker left behind would be one.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dhlcs_edu.cli import main
from dhlcs_edu.experiments import progress as progress_module


def _stat(pid: str) -> tuple[int, int] | None:
    """(parent pid, process group) of a live process, or None."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text.rsplit(")", 1)[1].split()
    if fields[0] == "Z":  # a zombie has ended; it only waits to be reaped
        return None
    return int(fields[1]), int(fields[2])


def _processes() -> list[tuple[int, int, int]]:
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            stat = _stat(name)
            if stat is not None:
                out.append((int(name), *stat))
    return out


def children(pid: int) -> list[int]:
    return [p for p, ppid, _ in _processes() if ppid == pid]


def group(pgid: int) -> list[int]:
    return [p for p, _, g in _processes() if g == pgid]


def start(*args: str, cwd=None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "dhlcs_edu", "run", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, cwd=cwd)


def wait_for(predicate, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError("timed out")


pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")


@pytest.mark.parametrize("to_group", [False, True], ids=["to-the-cli", "to-the-group"])
def test_one_ctrl_c_stops_the_robot_experiment_and_its_workers(tmp_path, to_group):
    """SIGINT to the command line alone, and to its whole process group (what a
    terminal's Ctrl-C does): both stop it after one press."""
    out = tmp_path / "out"
    proc = start("experiments/paper.toml", "--steps", "20000", "--seeds", "4",
                 "--workers", "2", "--out", str(out))
    try:
        wait_for(lambda: len(children(proc.pid)) >= 2 or proc.poll() is not None)
        assert proc.poll() is None
        time.sleep(1.0)  # the workers are inside their first jobs
        sent = time.monotonic()
        if to_group:
            os.killpg(proc.pid, signal.SIGINT)
        else:
            proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    print(f"stopped {took:.2f} s after SIGINT (a shared, loaded machine)")
    assert proc.returncode == 130
    wait_for(lambda: not group(proc.pid), timeout=5)
    lines = stderr.strip().splitlines()
    assert lines and lines[-1].startswith("dhlcs: interrupted after ")
    assert lines[-1].endswith("runs; nothing written")
    assert "Traceback" not in stderr and stdout == ""
    assert not out.exists()


@pytest.mark.parametrize("args, unit", [
    (["experiments/goldberg_perfect.toml", "--steps", "100000000"], "steps"),
    (["experiments/goldberg_perfect.toml", "--steps", "5000000", "--seeds", "20"], "seeds"),
])
def test_one_ctrl_c_stops_a_multiplexer_run(args, unit, tmp_path):
    proc = start(*args, "--out", str(tmp_path / "out"))
    try:
        time.sleep(2.5)  # well inside the run
        assert proc.poll() is None
        sent = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    print(f"stopped {took:.2f} s after SIGINT (a shared, loaded machine)")
    assert proc.returncode == 130
    lines = [line for line in stderr.strip().splitlines() if "will take about" not in line]
    assert len(lines) == 1 and lines[0].startswith("dhlcs: interrupted after ")
    assert lines[0].endswith(f" {unit}; nothing written"), lines[0]
    assert "Traceback" not in stderr and stdout == ""
    assert not (tmp_path / "out").exists()


def test_interrupt_while_writing_says_the_files_are_partial(tmp_path, monkeypatch, capsys):
    from dhlcs_edu.experiments import reports

    def stop(*args):
        (tmp_path / "o").mkdir()
        raise KeyboardInterrupt

    monkeypatch.setattr(reports, "write_outputs", stop)
    code = main(["run", "experiments/paper.toml", "--steps", "30", "--seeds", "1",
                 "--set", 'variants=["baseline"]', "--set", "references=[]",
                 "--workers", "1", "--no-progress", "--out", str(tmp_path / "o")])
    assert code == 130
    err = capsys.readouterr().err.strip()
    assert err == f"dhlcs: interrupted after 1 of 1 runs; the files in {tmp_path / 'o'} are partial"


@pytest.mark.parametrize("extra", [[], ["--no-progress"], ["--seeds", "16"]])
def test_a_long_run_gets_an_estimate_line(monkeypatch, capsys, extra):
    monkeypatch.setattr(progress_module, "TIMING", 0.0)
    monkeypatch.setattr(progress_module, "ESTIMATE_ABOVE", 0.0)
    assert main(["run", "experiments/goldberg_perfect.toml", "--steps", "3000", *extra]) == 0
    err = capsys.readouterr().err
    assert err.count("dhlcs: this run will take about ") == 1 and "Ctrl-C stops it" in err


def test_json_output_gets_no_estimate_line(monkeypatch, capsys):
    monkeypatch.setattr(progress_module, "TIMING", 0.0)
    monkeypatch.setattr(progress_module, "ESTIMATE_ABOVE", 0.0)
    assert main(["run", "experiments/goldberg_perfect.toml", "--steps", "3000", "--json"]) == 0
    assert capsys.readouterr().err == ""


def test_a_short_run_gets_no_estimate_line(capsys):
    assert main(["run", "experiments/goldberg_perfect.toml", "--steps", "3000"]) == 0
    assert "will take about" not in capsys.readouterr().err


@pytest.mark.parametrize("args", [
    ["experiments/goldberg_perfect.toml", "--steps", str(10 ** 12)],
    ["experiments/goldberg_perfect.toml", "--steps", str(10 ** 11), "--seeds", "50"],
    ["experiments/paper.toml", "--steps", str(10 ** 11)],
])
def test_runs_that_cannot_fit_in_memory_are_refused_before_they_start(args, capsys):
    start_time = time.monotonic()
    assert main(["run", *args]) == 2
    assert time.monotonic() - start_time < 30
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"dhlcs: error: steps = {args[2]}: needs about ")
    assert "of memory for its results and" in err[0] and "steps fit" in err[0]


def test_check_memory_names_the_size_it_needs():
    from dhlcs_edu.errors import ParameterError
    with pytest.raises(ParameterError, match=r"steps = 1000: needs about 24.0 KB .* "
                                             r"1.0 KB is available \(a run may use 80% of "
                                             r"it\); at most about 33 steps fit"):
        progress_module.check_memory("steps", 1000, 24, 1, available=1000)
    progress_module.check_memory("steps", 1000, 24, 1, available=30000)  # fits: no error
    with pytest.raises(ParameterError):
        progress_module.check_memory("steps", 1000, 24, 1, available=29000)


def test_progress_blocks_do_not_change_a_multiplexer_run():
    from dhlcs_edu.experiments.experiment import load_experiment, run_experiment
    exp = load_experiment("experiments/goldberg_random_ga.toml", {"steps": 2500,
                                                                  "ga_period": 400})
    seen = []
    with_bar = run_experiment(exp, progress=seen.append)
    assert seen == [1000, 2000, 2500]
    assert (with_bar.correct == run_experiment(exp).correct).all()


def test_the_robot_bar_moves_from_inside_the_jobs(monkeypatch):
    """The local pool's jobs report every PROGRESS_EVERY lockstep steps, so the bar
    moves by a block of steps x seeds before a job ends; the results are the same."""
    from concurrent.futures import ThreadPoolExecutor

    from dhlcs_edu.experiments import jobs
    from dhlcs_edu.experiments.robot import load_robot_experiment

    advances = []

    class Recording(progress_module.Progress):
        def advance(self, units):
            advances.append(units)
            super().advance(units)

    monkeypatch.setattr(jobs, "Progress", Recording)
    exp = load_robot_experiment("experiments/paper.toml", {
        "steps": 400, "seeds": [0, 1], "variants": ["baseline"], "references": [],
        "workers": 1})
    result = jobs.compare(exp, progress=False)
    assert sum(a for a in advances if a > 0) == 2 * 400
    assert 2 * jobs.PROGRESS_EVERY in advances  # one block of a running job
    with ThreadPoolExecutor(1) as threads:  # no progress queue: one advance per job
        alone = jobs.compare(exp, threads, progress=False)
    assert (alone.runs["baseline"]["final"] == result.runs["baseline"]["final"]).all()


def test_interrupt_while_writing_a_multiplexer_csv_says_it_is_partial(tmp_path, monkeypatch,
                                                                       capsys):
    from dhlcs_edu.experiments import experiment

    def stop(self, directory):
        raise KeyboardInterrupt

    monkeypatch.setattr(experiment.Result, "write_csv", stop)
    out = tmp_path / "o"
    assert main(["run", "goldberg_perfect", "--steps", "200", "--out", str(out)]) == 130
    assert capsys.readouterr().err.strip() == (
        f"dhlcs: interrupted after 200 of 200 steps; the files in {out} are partial")
