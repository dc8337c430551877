"""The robot experiment as data: the paper's section VII in one TOML file.

Schema (flat keys; every key optional):

==================  ==========================================================
key                 meaning
==================  ==========================================================
environment         must be "robot" (this is how ``dhlcs run`` tells the kinds)
wiring              "hierarchical" (default, the paper's), "flat" or "monolithic",
                    or a list of them to compare architectures on the same seeds
layout              "default" or a path to a layout TOML (relative to the file)
variants            approaches to compare (default: baseline, A–E, and the
                    "-intended" readings)
seeds               number of seeds (seeds 0..n-1) or a list of seeds (default 10)
steps               controller steps per run (default 20,000)
window              length of the windowed performance curve (default 500)
final_window        the summary's "last N steps" performance (default 1,000;
                    a run shorter than that uses all its steps)
references          reference policies run on the same seeds: any of "random",
                    "perfect", "lookup", "octant-off", "wrong" (default all five;
                    [] for none)
workers             worker processes for the local executor (default: all cores)
batch               seeds per job, run in lockstep (default 10; the same results as 1)
coordinators        "selector" (default: a coordinator chooses which input to
                    pass up) or "pass_through" (the first configuration's)
coordinator_target  how the trainer judges coordinators: "choice" (default,
                    selector only), "input", "exact" or "truth"
heading_tolerance   octants a heading may be off and still be a correct move (default 0:
                    the trainer's own heading; 1 admits 45° off, as "toward")
reward_grades       the reward's share for a right heading 0, 1, ... octants off
                    (default [1.0]: every right move paid in full; [1.0, 0.5] pays
                    one an octant off half, when heading_tolerance = 1)
c_bid ...           every field of :class:`~dhlcs_edu.engine.params.Params`, applied to
                    all five LCSs (``approach`` is set per variant)
==================  ==========================================================

The trainer's keys are explained in :mod:`dhlcs_edu.environments.robot.trainer`,
the coordinators in :mod:`dhlcs_edu.environments.robot.controller`.
``experiments/paper_printed.toml`` keeps the configuration before any of our
learning choices (pass-through coordinators, ``coordinator_target = "input"``,
no covering, a flat reward); ``experiments/paper_half_reward.toml`` the default before
the robot learned the exact heading (tolerance 1, an octant off paid half: the robot
settles 45° off on half of its moves, course notes 5.10).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dhlcs_edu.engine.approaches import APPROACHES, INTENDED, PRINTED
from dhlcs_edu.engine.params import PARAM_NAMES, Params
from dhlcs_edu.environments.robot.controller import Controller
from dhlcs_edu.environments.robot.judging import check_grades
from dhlcs_edu.environments.robot.references import REFERENCES
from dhlcs_edu.environments.robot.trainer import COORDINATOR_TARGETS
from dhlcs_edu.environments.robot.wiring import COORDINATORS, WIRINGS
from dhlcs_edu.environments.robot.world import Layout, load_layout
from dhlcs_edu.errors import ParameterError, check_choice, check_int, check_keys
from dhlcs_edu.files import read_toml

ROBOT_KEYS = ("environment", "wiring", "layout", "variants", "seeds", "steps", "window",
              "final_window", "references", "workers", "batch", "heading_tolerance",
              "coordinator_target", "coordinators", "reward_grades")
KEYS = ROBOT_KEYS + PARAM_NAMES
DEFAULT_VARIANTS = PRINTED + INTENDED
DEFAULT_STEPS = 20000
DEFAULT_WINDOW = 500
"""The windowed curve's length: long enough for a smooth mean curve, short next to
20,000 steps, so a collapse shows within a few hundred steps."""
DEFAULT_BATCH = 10
"""Seeds per job, at most: every variant of a wiring runs in one lockstep batch
(:mod:`dhlcs_edu.environments.robot.batch`) on a chunk of seeds, the seeds split over
the worker processes (:func:`dhlcs_edu.experiments.jobs.batch_jobs`); the results are
those of one run per seed (``batch = 1``), bit for bit, faster."""
FINAL_WINDOW = 1000
"""The summary's "last 1,000 steps" performance: what the robot does *now*."""
DEFAULT_HEADING_TOLERANCE = 0
"""The experiment's default ``heading_tolerance``: a correct move is the trainer's own
heading, exactly. The paper never defines a "correct move". The trainer allows up to
one octant (:data:`~dhlcs_edu.environments.robot.trainer.HEADING_TOLERANCE`, "toward"),
but at tolerance 1 a robot that is always 45° off scores 1.0 on eq. (1), and the
learned robot settled there on half of its moves (``experiments/paper_half_reward.toml``):
a measure that a wrong policy passes. At 0, eq. (1) counts only the trainer's move, the
"octant-off" reference scores 0, and a rule one octant off is punished, not paid, so it
is no resting point (course notes, 5.10)."""
REWARD_GRADES = (1.0,)
"""Default reward: every right move is paid the full reward (22.5). At the default
tolerance 0 only an exact heading is right, so a graded reward has nothing to grade.
The paper gives no reward scheme. ``[1.0, 0.5]`` with ``heading_tolerance = 1`` (the
default before, ``experiments/paper_half_reward.toml``) pays an octant off half: a
winner's strength S goes to 0.55 S + 22.5 g per win, which rests at 50 for an exact rule
and 25 for one an octant off, and the cheaper exact rule, taxed to 0, never outbids it
(course notes, 5.10)."""

PRINTED_PARAMS = Params(bucket_brigade=False, punishment=5.0, ga_period=5000)
"""The robot's five LCSs before our learning choices (``experiments/paper_printed.toml``):
the paper's values (164 rules, strength 50, C_bid 0.45, GA 0.5 / 0.5 / 0.008) plus
three choices of ours, none given by the paper:

* ``bucket_brigade = False``: an LCS's output is not its own next input, so there is
  no chain of messages to pass credit along; and with it on, a rule that wins
  consecutive cycles pays its bid to itself. Under the paper's taxes (the winner is
  exempt from Tax_bid) such a rule then loses nothing when it is wrong and can never
  be displaced (see course_notes). Set it to true to see this happen.
* ``punishment = 5.0``: the paper mentions "penalties"; a small one (under a quarter
  of the reward of 22.5) speeds up the removal of wrong winners without driving every
  rule to 0.
* ``ga_period = 5000``: each GA event replaces half of the store (p_select 0.5), so it
  runs four times in a 20,000-cycle run; more often, the store collapses into clones.
"""

ROBOT_PARAMS = PRINTED_PARAMS.replace(covering=True, cover_below=0.2, p_hash=0.33,
                                      p_cover_hash=0.0, tax_life=0.0005)
"""Defaults for the robot's five LCSs: :data:`PRINTED_PARAMS` plus five choices our
measurements justify (the paper gives none of them; course notes, 4 and 5.10):

* ``covering = True``: an input no admitted rule matches gets a rule made from it
  (:mod:`dhlcs_edu.engine.covering`). Without it an LCS with an empty pool proposes
  nothing, learns nothing from that input, and after a GA event a coordinator can
  stay empty and freeze the robot.
* ``cover_below = 0.2`` (Wilson's ZCS φ; ZCS uses 0.5): covering also fires when the
  pool's total strength is below 0.2 × the store's mean. Without it a pool whose rules
  all propose the wrong choice loses its strength and still wins: measured, a seed's
  robot stood still for 205 steps, the top coordinator passing up a silent escape LCS.
  Seeds 0-9, 20,000 steps, in the configuration before 5.10: φ = 0 gives 0.958 (worst seed 0.873) over the last 1,000
  steps, φ = 0.5 gives 0.983 (0.953), φ = 0.2 gives 0.993 (0.984) and the most catches.
* ``p_hash = 0.33`` (initial rules '#' with probability 0.33, Wilson's P#) instead
  of Goldberg's 0.5: a lower LCS needs one rule per octant with all three octant bits
  specified to give an *exact* heading; at 0.5 only one rule in eight is that
  specific, at 0.33 one in three.
* ``p_cover_hash = 0.0``: a covered rule's condition is the message itself (the
  engine's default, 0.33, puts a '#' in a third of the positions). A rule made for one
  input then says nothing about another input whose right heading differs.
* ``tax_life = 0.0005`` (the engine's default 0.001): Tax_life takes a share of the
  strength of every rule that does not match, every cycle, so it halves a rule's
  strength in ln 2 / Tax_life cycles: 693 at 0.001, 1,386 at 0.0005. An exact rule for a
  rare situation (an emergency from one side) then keeps strength between its uses.

Seeds 0-9, 20,000 steps, exact headings over the last 1,000 steps, heading tolerance 0:
with neither of the last two 0.973 (worst seed 0.930); with ``p_cover_hash = 0`` only
0.977 (0.937); with both 0.996 (0.992). Chosen on those seeds, then checked once on
seeds 20-29 (course notes, 5.10).
"""


@dataclass(frozen=True, kw_only=True)
class RobotExperiment:
    """A validated robot experiment, built with keywords
    (``RobotExperiment(steps=3000, seeds=(0, 1))``; every field has the shipped
    default). ``wiring`` is the first of ``wirings``."""

    params: Params = ROBOT_PARAMS
    wiring: str = "hierarchical"
    layout: str = "default"
    variants: tuple[str, ...] = DEFAULT_VARIANTS
    seeds: tuple[int, ...] = tuple(range(10))
    steps: int = DEFAULT_STEPS
    window: int = DEFAULT_WINDOW
    workers: int | None = None
    base_dir: str = "."
    heading_tolerance: int = DEFAULT_HEADING_TOLERANCE
    coordinator_target: str = "choice"
    coordinators: str = "selector"
    reward_grades: tuple[float, ...] = REWARD_GRADES
    wirings: tuple[str, ...] = ("hierarchical",)
    final_window: int = FINAL_WINDOW
    references: tuple[str, ...] = REFERENCES
    batch: int = DEFAULT_BATCH

    def __post_init__(self) -> None:
        """``wiring`` and ``wirings`` agree: a wiring named alone (``wiring="flat"``)
        is the one wiring run; otherwise it must be the first of ``wirings``. Counts
        and the heading tolerance are checked as the experiment file's keys are."""
        if self.wirings == ("hierarchical",) and self.wiring != "hierarchical":
            object.__setattr__(self, "wirings", (self.wiring,))
        for w in self.wirings:
            check_choice("wiring", w, list(WIRINGS))
        if self.wiring != self.wirings[0]:
            raise ParameterError("wiring", self.wiring, f"must be the first of wirings "
                                 f"{list(self.wirings)} (the wiring the references imitate)")
        for name in ("steps", "window", "final_window", "batch"):
            _positive_int(name, getattr(self, name))
        if self.heading_tolerance not in (0, 1) or isinstance(self.heading_tolerance, bool):
            raise ParameterError("heading_tolerance", self.heading_tolerance,
                                 "octants: 0 (exact) or 1 (45° off still counts)")

    def load_layout(self) -> Layout:
        """The layout named by ``layout`` (a path is relative to the experiment file)."""
        if self.layout == "default":
            return load_layout()
        path = Path(self.layout)
        path = path if path.is_absolute() else Path(self.base_dir) / path
        if not path.is_file():
            raise ParameterError("layout", self.layout, "allowed: 'default' (the shipped "
                                 "layout) or the path of a layout TOML file, relative to the "
                                 f"experiment file; there is no file {path}")
        try:
            return load_layout(path)
        except OSError as err:
            raise ParameterError("layout", self.layout,
                                 f"cannot read {path} ({err.strerror})") from None
        except ValueError as err:
            raise ParameterError("layout", self.layout, str(err)) from None

    def runs(self) -> list[tuple[str, str, str]]:
        """``(label, wiring, variant)`` of every compared configuration. The label is
        the variant; with several wirings it is the wiring (one variant) or
        ``wiring/variant``."""
        out = []
        for w in self.wirings:
            for v in self.variants:
                if len(self.wirings) == 1:
                    label = v
                else:
                    label = w if len(self.variants) == 1 else f"{w}/{v}"
                out.append((label, w, v))
        return out

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(label for label, _, _ in self.runs())

    @property
    def reference_label(self) -> str:
        """What the others are compared with: "baseline" if run, else the first label."""
        return "baseline" if "baseline" in self.labels else self.labels[0]

    def controller(self, approach: str | None = None, seed: int | None = None,
                   wiring: str | None = None) -> Controller:
        """The controller of one run (defaults: the first variant, seed and wiring)."""
        params = self.params.replace(approach=approach or self.variants[0])
        wiring = wiring or self.wiring
        coordinators, target = self.coordinators, self.coordinator_target
        return Controller(params, wiring, self.seeds[0] if seed is None else seed,
                          self.load_layout(), tolerance=self.heading_tolerance,
                          coordinator_target=target, coordinators=coordinators,
                          reward_grades=self.reward_grades)


def _positive_int(name, value, lo=1):
    return check_int(name, value, lo)


def _names(key: str, value, allowed, default, empty_ok: bool = False) -> tuple[str, ...]:
    """A string or a list of strings, each one of ``allowed``."""
    value = default if value is None else value
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list | tuple) or (not value and not empty_ok):
        raise ParameterError(key, value, "name at least one of " + ", ".join(allowed)
                             if not empty_ok else "a list of " + ", ".join(allowed))
    for v in value:
        check_choice(key, v, list(allowed))
    if len(set(value)) != len(value):
        raise ParameterError(key, list(value), "each name at most once")
    return tuple(value)


def robot_experiment_from_dict(data: dict, source: str = "experiment",
                               base_dir: str = ".") -> RobotExperiment:
    """Validate flat keys into a :class:`RobotExperiment`."""
    if data.get("environment", "robot") != "robot":
        raise ParameterError(f"{source}: environment", data["environment"],
                             "this is not a robot experiment (environment = \"robot\")")
    check_keys(data, KEYS, source)
    wirings = _names("wiring", data.get("wiring"), list(WIRINGS), ["hierarchical"])
    variants = _names("variants", data.get("variants"), list(APPROACHES),
                      list(DEFAULT_VARIANTS))
    references = _names("references", data.get("references"), REFERENCES,
                        list(REFERENCES), empty_ok=True)
    seeds = data.get("seeds", 10)
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        seeds = list(range(_positive_int("seeds", seeds)))
    if not isinstance(seeds, list) or not seeds or not all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds):
        raise ParameterError("seeds", seeds, "a count >= 1 or a list of integers >= 0")
    if len(set(seeds)) != len(seeds):
        raise ParameterError("seeds", seeds, "each seed at most once (the seeds are paired)")
    workers = data.get("workers")
    if workers is not None:
        _positive_int("workers", workers)
    params = ROBOT_PARAMS.replace(**{k: v for k, v in data.items() if k in PARAM_NAMES})
    layout = data.get("layout", "default")
    if not isinstance(layout, str):
        raise ParameterError("layout", layout, "'default' or a path to a layout TOML")
    steps = _positive_int("steps", data.get("steps", DEFAULT_STEPS))
    final_window = min(steps, _positive_int("final_window",
                                            data.get("final_window", FINAL_WINDOW)))
    coordinators = data.get("coordinators", "selector")
    check_choice("coordinators", coordinators, COORDINATORS)
    target = data.get("coordinator_target", "choice")
    check_choice("coordinator_target", target, COORDINATOR_TARGETS)
    exp = RobotExperiment(
        params=params, wiring=wirings[0], wirings=wirings, layout=layout, variants=variants,
        seeds=tuple(seeds), steps=steps,
        window=_positive_int("window", data.get("window", DEFAULT_WINDOW)),
        final_window=final_window, workers=workers, base_dir=base_dir,
        heading_tolerance=data.get("heading_tolerance", DEFAULT_HEADING_TOLERANCE),
        coordinator_target=target, coordinators=coordinators,
        reward_grades=check_grades(data.get("reward_grades", list(REWARD_GRADES))),
        references=references,
        batch=_positive_int("batch", data.get("batch", DEFAULT_BATCH)))
    for w in wirings:
        exp.controller(wiring=w)  # bad values (e.g. heading_tolerance) are reported now
    return exp


def load_robot_experiment(path: str | Path, overrides: dict | None = None,
                          data: dict | None = None) -> RobotExperiment:
    """Read a robot experiment TOML; ``overrides`` win. ``data``: the file's content when
    the caller has already read it (the file is then not read again)."""
    data = dict(read_toml(path) if data is None else data)
    data.update(overrides or {})
    return robot_experiment_from_dict(data, Path(path).name, str(Path(path).parent))
