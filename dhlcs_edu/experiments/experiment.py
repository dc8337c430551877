"""Experiments as data: a TOML file of flat keys named after the paper's symbols.

Schema (every key optional; defaults are :class:`~dhlcs_edu.engine.params.Params`'s):

=================  ==========================================================
key                meaning
=================  ==========================================================
c_bid ...          every field of :class:`~dhlcs_edu.engine.params.Params`
                   (c_bid, tax_bid, tax_life, tax_scheme, initial_strength,
                   n_rules, p_hash, p_select, p_crossover, p_mutation,
                   ga_period, approach, bid_b1, bid_b2, bid_noise,
                   bucket_brigade, reward, punishment, replacement,
                   crowding_factor, crowding_subpop, x, empty_pool)
seed               the one seed of all randomness (default 0)
steps              cycles to run (default 10000)
environment        "multiplexer6" (default) or "multiplexer11"
rules              a list of rule strings, or one string of whitespace-separated
                   rules; absent: ``n_rules`` random rules
window             moving-window length of the performance report (default 50)
=================  ==========================================================

An unknown key is an error that suggests the nearest known key.
"""

from __future__ import annotations

import csv
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import PARAM_NAMES, Params
from dhlcs_edu.engine.performance import WINDOW, moving_window, proportion_correct
from dhlcs_edu.engine.rules import parse_rules
from dhlcs_edu.environments.multiplexer import Multiplexer
from dhlcs_edu.errors import ParameterError, RuleSyntaxError, check_choice, check_int, check_keys
from dhlcs_edu.files import read_json, read_toml

ENVIRONMENTS = {"multiplexer6": 2, "multiplexer11": 3}
RUN_KEYS = ("seed", "steps", "environment", "rules", "window")
KEYS = PARAM_NAMES + RUN_KEYS


@dataclass(frozen=True)
class Experiment:
    """A validated experiment: the classifier-system parameters plus the run keys."""

    params: Params = Params()
    seed: int = 0
    steps: int = 10000
    environment: str = "multiplexer6"
    rules: tuple[str, ...] | None = None
    window: int = WINDOW

    def to_dict(self) -> dict:
        d = self.params.to_dict()
        d.update({k: getattr(self, k) for k in RUN_KEYS})
        d["rules"] = list(self.rules) if self.rules is not None else None
        return d


def _int_key(name: str, value, lo: int) -> int:
    return check_int(name, value, lo)


def experiment_from_dict(data: dict, source: str = "experiment") -> Experiment:
    """Validate a flat dict of keys (see the module docstring) into an Experiment."""
    check_keys(data, KEYS, source)
    params = Params(**{k: v for k, v in data.items() if k in PARAM_NAMES})
    env = data.get("environment", "multiplexer6")
    check_choice("environment", env, list(ENVIRONMENTS))
    rules = data.get("rules")
    if isinstance(rules, str | list):
        _check_lengths(rules, env)
    if isinstance(rules, str):
        parse_rules(rules)  # errors give the line and column within the string
        rules = tuple(rules.split())
    elif rules is not None:
        if not isinstance(rules, list) or not all(isinstance(r, str) for r in rules):
            raise ParameterError("rules", rules, "must be a list of rule strings or one string")
        parse_rules(rules)  # errors give the list item as the "line"
        rules = tuple(rules)
    return Experiment(params, _int_key("seed", data.get("seed", 0), 0),
                      _int_key("steps", data.get("steps", 10000), 1), env, rules,
                      _int_key("window", data.get("window", WINDOW), 1))


def _check_lengths(rules: str | list, environment: str) -> None:
    """Blame the first rule whose condition length is not the environment's (rather
    than a right rule that differs from a wrong first one); RuleSyntaxError with the
    line and column of the rule in the string, or its item number in the list."""
    bits = ENVIRONMENTS[environment]
    length = 2 ** bits + bits
    if isinstance(rules, str):
        places = [(k, m.start() + 1, m.group()) for k, line in
                  enumerate(rules.splitlines(), start=1) for m in re.finditer(r"\S+", line)]
        where = "rule line"
    else:
        places = [(k, 1, r) for k, r in enumerate(rules, start=1) if isinstance(r, str)]
        where = "rules item"
    for line, column, rule in places:
        condition = rule.split(":")[0]
        if ":" in rule and ";" not in condition and len(condition) != length:
            raise RuleSyntaxError(f"the condition of {rule!r} has {len(condition)} symbols; "
                                  f"{environment} needs {length}", line, column, rule,
                                  where=where)


def load_experiment(path: str | Path, overrides: dict | None = None,
                    data: dict | None = None) -> Experiment:
    """Read a TOML experiment; ``overrides`` (e.g. from ``--set``) win. ``data``: the file's
    content when the caller has already read it (the file is then not read again)."""
    data = dict(read_toml(path) if data is None else data)
    data.update(overrides or {})
    try:
        return experiment_from_dict(data, source=Path(path).name)
    except RuleSyntaxError as err:
        if "rules" in (overrides or {}):
            raise
        raise _in_file(err, Path(path), data["rules"]) from None


def _in_file(err: RuleSyntaxError, path: Path, rules) -> RuleSyntaxError:
    """Translate a position inside the ``rules`` value into a position in the file."""
    if not isinstance(rules, str):
        return RuleSyntaxError(err.reason, err.line, err.column, err.text,
                               where=f"{path.name}: rules item")
    lines = path.read_text().splitlines()
    for k, line in enumerate(lines, start=1):
        m = re.match(r"\s*rules\s*=\s*(\"\"\"|\'\'\'|\"|\')", line)
        if m:
            quote, rest = m.group(1), line[m.end():]
            if len(quote) == 3 and not rest.strip():   # content starts on the next line
                return RuleSyntaxError(err.reason, k + err.line, err.column, err.text,
                                       where=f"{path.name}: line")
            if err.line == 1:
                return RuleSyntaxError(err.reason, k, m.end() + err.column, err.text,
                                       where=f"{path.name}: line")
            return RuleSyntaxError(err.reason, k + err.line - 1, err.column, err.text,
                                   where=f"{path.name}: line")
    return err


def build(exp: Experiment) -> tuple[ClassifierSystem, Multiplexer]:
    """The classifier system and its environment, both seeded from ``exp.seed``."""
    bits = ENVIRONMENTS[exp.environment]
    length = 2 ** bits + bits
    cs = ClassifierSystem(exp.params, rules=exp.rules, seed=exp.seed,
                          condition_lengths=[length], action_length=1)
    if cs.message_length != length:
        raise ParameterError("rules", f"conditions of length {cs.message_length}",
                             f"{exp.environment} needs conditions of length {length}")
    return cs, Multiplexer(cs.rngs["environment"], bits)


@dataclass(frozen=True)
class Result:
    """What a run produced: the move flags and the two performance curves."""

    experiment: Experiment
    correct: np.ndarray
    proportion: np.ndarray
    window: np.ndarray
    system: ClassifierSystem

    def summary(self) -> dict:
        """JSON-able summary; ``proportion_correct`` is eq. (1) at the end."""
        strongest = np.argsort(-self.system.store.strength, kind="stable")[:10]
        return {
            "proportion_correct": float(self.proportion[-1]),
            "moving_window": float(self.window[-1]),
            "window": self.experiment.window,
            "steps": int(len(self.correct)),
            "seed": self.experiment.seed,
            "approach": self.experiment.params.approach,
            "environment": self.experiment.environment,
            "strongest_rules": [
                {"rule": self.system.store.rule_text(int(i)),
                 "strength": float(self.system.store.strength[i])} for i in strongest],
        }

    def write_csv(self, directory: str | Path) -> Path:
        """Write ``performance.csv`` (cycle, correct, eq. (1), moving window)."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / "performance.csv"
        with path.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["cycle", "correct", "proportion_correct", "moving_window"])
            for t, (c, p, m) in enumerate(zip(self.correct, self.proportion, self.window,
                                              strict=True), start=1):
                w.writerow([t, int(c), f"{p:.6f}", f"{m:.6f}"])
        return path


PROGRESS_EVERY = 1000
"""A run with a progress callback reports every 1,000 cycles."""


def run_experiment(exp: Experiment, progress: Callable[[int], None] | None = None) -> Result:
    """Run ``exp.steps`` cycles and compute eq. (1) and the moving window.

    ``progress(t)``, if given, is called with the cycles done after every
    :data:`PROGRESS_EVERY` cycles (the run is the same: it is one loop, cut in blocks)."""
    cs, env = build(exp)
    if progress is None:
        correct = cs.run(env, exp.steps)
    else:
        correct = np.empty(exp.steps, dtype=bool)
        for start in range(0, exp.steps, PROGRESS_EVERY):
            stop = min(start + PROGRESS_EVERY, exp.steps)
            correct[start:stop] = cs.run(env, stop - start)
            progress(stop)
    return Result(exp, correct, proportion_correct(correct),
                  moving_window(correct, exp.window), cs)


def write_sweep_csv(directory: str | Path, seeds, correct: np.ndarray, window: int) -> Path:
    """Write ``sweep.csv``: per cycle, the mean over seeds of eq. (1) and of the
    moving window, plus eq. (1) of every seed."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "sweep.csv"
    curves = np.stack([proportion_correct(c) for c in correct])
    windows = np.stack([moving_window(c, window) for c in correct])
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["cycle", "mean_proportion_correct", "mean_moving_window",
                    *(f"seed_{s}" for s in seeds)])
        for t in range(correct.shape[1]):
            w.writerow([t + 1, f"{curves[:, t].mean():.6f}", f"{windows[:, t].mean():.6f}",
                        *(f"{v:.6f}" for v in curves[:, t])])
    return path


RUN_FORMAT = "dhlcs-edu/multiplexer-run"


def save_run(path: str | Path, system: ClassifierSystem, environment: Multiplexer) -> None:
    """Save a classifier system *and* its environment, so that :func:`load_run`
    continues exactly as the uninterrupted run would."""
    Path(path).write_text(json.dumps({"format": RUN_FORMAT, "system": system.state_dict(),
                                      "environment": environment.state()}))


def load_run(path: str | Path) -> tuple[ClassifierSystem, Multiplexer]:
    """Read a file written by :func:`save_run` (validated; ParameterError if bad)."""
    data = read_json(path)
    if not isinstance(data, dict) or data.get("format") != RUN_FORMAT:
        raise ParameterError("state.format", data.get("format") if isinstance(data, dict)
                             else type(data).__name__, f"expected {RUN_FORMAT}")
    system = ClassifierSystem.from_state(data["system"])
    env_state = data.get("environment")
    if not isinstance(env_state, dict) or set(env_state) != {"stream", "signal",
                                                             "address_bits"}:
        raise ParameterError("state.environment", env_state,
                             "must hold stream, signal and address_bits")
    env = Multiplexer(system.rngs["environment"], env_state["address_bits"])
    if env.length != system.message_length:
        raise ParameterError("state.environment.address_bits", env_state["address_bits"],
                             f"do not fit conditions of length {system.message_length}")
    try:
        env.set_state(env_state)
    except (TypeError, ValueError, KeyError) as err:
        raise ParameterError("state.environment.stream", "…", f"is not valid ({err})") from None
    return system, env


def replace(exp: Experiment, **changes) -> Experiment:
    """A copy with run keys and/or parameters changed (validated again)."""
    return experiment_from_dict({**exp.to_dict(), **changes})


__all__ = ["Experiment", "KEYS", "Result", "build", "experiment_from_dict",
           "load_experiment", "load_run", "replace", "run_experiment", "save_run"]
