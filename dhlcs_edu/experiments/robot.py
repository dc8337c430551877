"""The robot experiment as data: the paper's section VII in one TOML file.

Schema (flat keys; every key optional):

=================  ==========================================================
key                meaning
=================  ==========================================================
environment        must be "robot" (this is how ``dhlcs run`` tells the kinds)
wiring             "hierarchical" (default, the paper's), "flat" or "monolithic"
layout             "default" or a path to a layout TOML (relative to the file)
variants           approaches to compare (default: baseline, A–E, and the
                   "-intended" readings)
seeds              number of seeds (seeds 0..n-1) or a list of seeds (default 10)
steps              controller steps per run (default 10,000)
window             moving-window length (default 50)
workers            worker processes for the local executor (default: all cores)
heading_tolerance  octants a heading may be off and still be "toward" (default 1;
                   see :mod:`dhlcs_edu.environments.robot.trainer`)
coordinator_target how the trainer judges coordinators: "input" (default),
                   "exact" or "truth" (see :mod:`dhlcs_edu.environments.robot.trainer`)
c_bid ...          every field of :class:`~dhlcs_edu.engine.params.Params`, applied to
                   all five LCSs (``approach`` is set per variant)
=================  ==========================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dhlcs_edu.engine.approaches import APPROACHES, INTENDED, PRINTED
from dhlcs_edu.engine.params import PARAM_NAMES, Params
from dhlcs_edu.engine.performance import WINDOW
from dhlcs_edu.environments.robot.hierarchy import WIRINGS, Controller
from dhlcs_edu.environments.robot.trainer import HEADING_TOLERANCE
from dhlcs_edu.environments.robot.world import Layout, load_layout
from dhlcs_edu.errors import ParameterError, check_choice, check_int, check_keys
from dhlcs_edu.files import read_toml

ROBOT_KEYS = ("environment", "wiring", "layout", "variants", "seeds", "steps", "window",
              "workers", "heading_tolerance", "coordinator_target")
KEYS = ROBOT_KEYS + PARAM_NAMES
DEFAULT_VARIANTS = PRINTED + INTENDED

ROBOT_PARAMS = Params(bucket_brigade=False, punishment=5.0, ga_period=5000)
"""Defaults for the robot's five LCSs: the paper's values (164 rules, strength 50,
C_bid 0.45, GA 0.5 / 0.5 / 0.008) plus three choices of ours, none given by the paper:

* ``bucket_brigade = False``: an LCS's output is not its own next input, so there is
  no chain of messages to pass credit along; and with it on, a rule that wins
  consecutive cycles pays its bid to itself. Under the paper's taxes (the winner is
  exempt from Tax_bid) such a rule then loses nothing when it is wrong and can never
  be displaced (see course_notes). Set it to true to see this happen.
* ``punishment = 5.0``: the paper mentions "penalties"; a small one (under a quarter
  of the reward of 22.5) speeds up the removal of wrong winners without driving every rule to 0.
* ``ga_period = 5000``: each GA event replaces half of the store (p_select 0.5), so it
  runs twice in a 10,000-cycle run; more often, the store collapses into clones.
"""


@dataclass(frozen=True)
class RobotExperiment:
    """A validated robot experiment."""

    params: Params = ROBOT_PARAMS
    wiring: str = "hierarchical"
    layout: str = "default"
    variants: tuple[str, ...] = DEFAULT_VARIANTS
    seeds: tuple[int, ...] = tuple(range(10))
    steps: int = 10000
    window: int = WINDOW
    workers: int | None = None
    base_dir: str = "."
    heading_tolerance: int = HEADING_TOLERANCE
    coordinator_target: str = "input"

    def load_layout(self) -> Layout:
        """The layout named by ``layout`` (a path is relative to the experiment file)."""
        if self.layout == "default":
            return load_layout()
        path = Path(self.layout)
        path = path if path.is_absolute() else Path(self.base_dir) / path
        try:
            return load_layout(path)
        except OSError as err:
            raise ParameterError("layout", self.layout,
                                 f"cannot read {path} ({err.strerror})") from None
        except ValueError as err:
            raise ParameterError("layout", self.layout, str(err)) from None

    def controller(self, approach: str | None = None, seed: int | None = None) -> Controller:
        """The controller of one run (``approach`` defaults to the first variant)."""
        params = self.params.replace(approach=approach or self.variants[0])
        return Controller(params, self.wiring, self.seeds[0] if seed is None else seed,
                          self.load_layout(), tolerance=self.heading_tolerance,
                          coordinator_target=self.coordinator_target)


def _positive_int(name, value, lo=1):
    return check_int(name, value, lo)


def robot_experiment_from_dict(data: dict, source: str = "experiment",
                               base_dir: str = ".") -> RobotExperiment:
    """Validate flat keys into a :class:`RobotExperiment`."""
    if data.get("environment", "robot") != "robot":
        raise ParameterError(f"{source}: environment", data["environment"],
                             "this is not a robot experiment (environment = \"robot\")")
    check_keys(data, KEYS, source)
    wiring = data.get("wiring", "hierarchical")
    check_choice("wiring", wiring, list(WIRINGS))
    variants = data.get("variants", list(DEFAULT_VARIANTS))
    if isinstance(variants, str):
        variants = [variants]
    if not variants:
        raise ParameterError("variants", variants, "name at least one approach")
    for v in variants:
        check_choice("variants", v, list(APPROACHES))
    seeds = data.get("seeds", 10)
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        seeds = list(range(_positive_int("seeds", seeds)))
    if not isinstance(seeds, list) or not seeds or not all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds):
        raise ParameterError("seeds", seeds, "a count >= 1 or a list of integers >= 0")
    workers = data.get("workers")
    if workers is not None:
        _positive_int("workers", workers)
    params = ROBOT_PARAMS.replace(**{k: v for k, v in data.items() if k in PARAM_NAMES})
    layout = data.get("layout", "default")
    if not isinstance(layout, str):
        raise ParameterError("layout", layout, "'default' or a path to a layout TOML")
    exp = RobotExperiment(params, wiring, layout, tuple(variants), tuple(seeds),
                          _positive_int("steps", data.get("steps", 10000)),
                          _positive_int("window", data.get("window", WINDOW)), workers,
                          base_dir, data.get("heading_tolerance", HEADING_TOLERANCE),
                          data.get("coordinator_target", "input"))
    exp.controller()  # bad values (e.g. heading_tolerance) are reported now
    return exp


def load_robot_experiment(path: str | Path, overrides: dict | None = None,
                          data: dict | None = None) -> RobotExperiment:
    """Read a robot experiment TOML; ``overrides`` win. ``data``: the file's content when
    the caller has already read it (the file is then not read again)."""
    data = dict(read_toml(path) if data is None else data)
    data.update(overrides or {})
    return robot_experiment_from_dict(data, Path(path).name, str(Path(path).parent))
