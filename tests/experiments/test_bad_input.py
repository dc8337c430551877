import subprocess
import sys

import pytest

from dhlcs_edu.cli import main
from dhlcs_edu.engine.params import Params
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.experiment import experiment_from_dict


@pytest.mark.parametrize("changes, name, allowed", [
    ({"p_mutation": 1.5}, "p_mutation", "[0, 1]"),
    ({"p_select": -0.1}, "p_select", "[0, 1]"),
    ({"p_hash": 2}, "p_hash", "[0, 1]"),
    ({"tax_bid": -0.01}, "tax_bid", "[0, 1]"),
    ({"tax_life": -1}, "tax_life", "[0, 1]"),
    ({"c_bid": 0}, "c_bid", "(0, 1]"),
    ({"c_bid": 1.5}, "c_bid", "(0, 1]"),
    ({"n_rules": 0}, "n_rules", ">= 1"),
    ({"approach": "F"}, "approach", "baseline"),
    ({"tax_scheme": "golberg"}, "tax_scheme", "did you mean 'goldberg'"),
    ({"ga_period": -5}, "ga_period", ">= 0"),
])
def test_bad_parameters_name_parameter_value_and_range(changes, name, allowed):
    with pytest.raises(ParameterError) as err:
        Params(**changes)
    message = str(err.value)
    assert message.startswith(f"{name} = {next(iter(changes.values()))!r}")
    assert allowed in message


def test_unknown_config_key_suggests_nearest():
    with pytest.raises(ValueError, match="did you mean 'tax_life'"):
        experiment_from_dict({"tax_lfe": 0.1})


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "dhlcs_edu", *args],
                          capture_output=True, text=True, cwd=cwd)


def test_cli_without_a_command_says_what_to_type(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "give a command: 'run FILE'" in err[0]


def test_run_help_explains_every_argument(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    text = capsys.readouterr().out
    for fragment in ("an experiment TOML file", "--seed N", "the seed", "cycles per run",
                     "worker processes"):
        assert fragment in text


def test_sweep_over_one_seed_says_an_interval_needs_two(capsys):
    assert main(["run", "experiments/goldberg_perfect.toml", "--seeds", "1",
                 "--steps", "50"]) == 0
    out = capsys.readouterr().out
    assert "1 seed in batched mode" in out
    assert "needs two or more seeds" in out and "CI [" not in out


PERFECT = "experiments/goldberg_perfect.toml"


@pytest.mark.parametrize("args, fragment", [
    ([PERFECT, "--set", "c_bud=0.3"], "did you mean 'c_bid'"),
    ([PERFECT, "--set", "p_crossover=7"], "p_crossover = 7"),
    ([PERFECT, "--set", 'rules=["###00x:0"]'], "column 6"),
    ([PERFECT, "--steps", "0"], "steps = 0"),
    ([PERFECT, "--seed", "x"], "--seed"),
    (["missing.toml"], "cannot be read"),
    ([PERFECT, "--set", "c_bid=abc"], "must be a number, not str"),
    ([PERFECT, "--workers", "4"], "--workers = 4: applies to robot experiments only"),
    ([PERFECT, "--executor", "dask"], "--executor = 'dask': applies to robot experiments only"),
    ([PERFECT, "--dask-address", "x"], "--dask-address"),
])
def test_cli_bad_input_is_one_line_and_status_2(args, fragment):
    out = run_cli("run", *args)
    assert out.returncode == 2
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dhlcs: error:")
    assert fragment in lines[0]
    assert "Traceback" not in out.stderr


def test_cli_json_and_csv(tmp_path, capsys):
    import json
    assert main(["run", PERFECT, "--steps", "300", "--seed", "4", "--json",
                 "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] == 300 and data["seed"] == 4
    assert 0.9 < data["proportion_correct"] <= 1
    rows = (tmp_path / "performance.csv").read_text().splitlines()
    assert rows[0] == "cycle,correct,proportion_correct,moving_window"
    assert len(rows) == 301
    assert float(rows[-1].split(",")[2]) == pytest.approx(data["proportion_correct"], abs=1e-6)


def test_cli_summary_is_reproducible(capsys):
    main(["run", PERFECT, "--steps", "500", "--set", "approach=C"])
    first = capsys.readouterr().out
    main(["run", PERFECT, "--steps", "500", "--set", "approach=C"])
    assert capsys.readouterr().out == first
    assert "approach C" in first and "eq. 1" in first


def test_bad_toml_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("c_bid = = 3")
    out = run_cli("run", str(bad))
    assert out.returncode == 2 and "not valid TOML" in out.stderr


@pytest.mark.parametrize("text, position", [
    ('# comment\nrules = """\n###000:0 ###100:1\n##0#01:0 ####x#:0\n"""\n', "line 4, column 14"),
    ('steps = 10\nrules = "###000:0 ##2000:1"\n', "line 2, column 21"),
    ('steps = 10\nrules = ["###000:0", "##2000:1"]\n', "rules item 2, column 3"),
])
def test_rule_errors_point_into_the_toml_file(tmp_path, text, position):
    path = tmp_path / "exp.toml"
    path.write_text(text)
    out = run_cli("run", str(path))
    assert out.returncode == 2
    assert f"exp.toml: {position}: invalid condition symbol" in out.stderr


def test_cli_seed_sweep_equals_single_runs(tmp_path, capsys):
    import json

    from dhlcs_edu.experiments.experiment import load_experiment, replace, run_experiment
    args = ["run", "experiments/goldberg_random_ga.toml", "--steps", "1200",
            "--set", "ga_period=400", "--seeds", "4,9", "--json", "--out", str(tmp_path)]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    exp = load_experiment("experiments/goldberg_random_ga.toml", {"ga_period": 400})
    for seed in (4, 9):
        single = run_experiment(replace(exp, seed=seed, steps=1200)).proportion[-1]
        assert data["per_seed"][str(seed)] == pytest.approx(single, abs=1e-12)
    assert data["ci_low"] <= data["proportion_correct"] <= data["ci_high"]
    rows = (tmp_path / "sweep.csv").read_text().splitlines()
    assert rows[0].endswith("seed_4,seed_9") and len(rows) == 1201


@pytest.mark.parametrize("args, fragment", [
    (["--seeds", "0"], "--seeds"), (["--seeds", "1,-2"], "--seeds"),
    (["--seeds", "3", "--seed", "1"], "not both")])
def test_cli_bad_seeds(args, fragment):
    out = run_cli("run", PERFECT, *args)
    assert out.returncode == 2 and fragment in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


# -- the message nits a newcomer met (issue 20) ------------------------------------------

def one_error_line(*args, cwd=None) -> str:
    out = run_cli("run", *args, cwd=cwd)
    assert out.returncode == 2 and out.stdout == "", out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dhlcs: error: "), out.stderr
    assert "Traceback" not in out.stderr
    return lines[0]


def test_a_binary_file_is_named_and_called_not_text(tmp_path):
    path = tmp_path / "picture.toml"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\xf0\x00\xff")
    line = one_error_line(str(path))
    assert f"FILE = '{path}': is not a text file" in line
    assert "codec" not in line


def test_an_unknown_layout_lists_default(tmp_path):
    path = tmp_path / "exp.toml"
    path.write_text('environment = "robot"\nlayout = "maze"\nsteps = 10\nseeds = 1\n')
    line = one_error_line(str(path))
    assert line.startswith("dhlcs: error: layout = 'maze': allowed: 'default'")
    assert "FILE =" not in line and str(tmp_path / "maze") in line


@pytest.mark.parametrize("file", [PERFECT, "experiments/paper.toml"])
def test_an_unknown_set_key_blames_set_not_the_file(file):
    line = one_error_line(file, "--set", "colour=red")
    assert line.startswith("dhlcs: error: --set: key 'colour' = 'red': unknown key")
    assert ".toml" not in line.split("known keys")[0]


@pytest.mark.parametrize("file", [PERFECT, "experiments/paper.toml"])
def test_no_did_you_mean_for_an_unrelated_key(file):
    line = one_error_line(file, "--set", "colour=red")
    assert "did you mean" not in line and "known keys: " in line


def test_a_near_miss_key_still_gets_did_you_mean():
    assert "did you mean 'layout'" in one_error_line("experiments/paper.toml", "--set",
                                                     "layot=x")


@pytest.mark.parametrize("file", [PERFECT, "experiments/paper.toml"])
def test_duplicate_seeds_are_refused(file):
    line = one_error_line(file, "--seeds", "3,5,3", "--steps", "10")
    assert line.startswith("dhlcs: error: --seeds = '3,5,3': seed 3 is given twice")


def test_an_existing_file_as_out_is_refused_before_the_run(tmp_path):
    taken = tmp_path / "results.txt"
    taken.write_text("keep me")
    line = one_error_line(PERFECT, "--steps", "10", "--out", str(taken))
    assert line == (f"dhlcs: error: --out = '{taken}': is an existing file; --out names a "
                    "folder (created if need be) for the output files")
    assert "Errno" not in line and taken.read_text() == "keep me"


@pytest.mark.parametrize("text, blamed", [
    ('rules = ["##00:0", "###000:1", "1#1000:1"]\n', "rules item 1, column 1: the condition "
     "of '##00:0' has 4 symbols; multiplexer6 needs 6"),
    ('rules = ["###000:1", "##00:0", "1#1000:1"]\n', "rules item 2, column 1: the condition "
     "of '##00:0' has 4 symbols"),
    ('rules = """\n###000:0\n111000:1 1#10:1\n"""\n', "line 4, column 10: the condition of "
     "'1#10:1' has 4 symbols"),
])
def test_mixed_length_rules_blame_the_wrong_rule(tmp_path, text, blamed):
    path = tmp_path / "exp.toml"
    path.write_text("steps = 10\n" + text)
    assert f"exp.toml: {blamed}" in one_error_line(str(path))


@pytest.mark.parametrize("text, where", [
    ("steps = 10\nc_bid = = 3\n", "line 2, column 9: invalid value"),
    ("steps = 10\nsteps = 20\n", "line 2, column 11: cannot overwrite a value"),
    ("steps = 10\nrules = [\n", "line 2 (the end of the file)"),
])
def test_invalid_toml_gives_the_line(tmp_path, text, where):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    line = one_error_line(str(path))
    assert line.startswith(f"dhlcs: error: FILE = '{path}': is not valid TOML: line ")
    assert where in line
