"""The simulation behind the TUI, as plain Python (no Textual here).

A :class:`Session` owns one seeded controller and steps it; the app's timer
asks for a fixed number of steps per tick, so a slow machine slows the
animation down but never changes the trajectory. ``--frames`` uses the same
session, so a pipe and the screen show the same run.

Every step is watched for events (a GA event, a catch, the object reaching the
goal), also the steps of a fast tick that are not fully recorded, so nothing
happens between two pictures unannounced. For the cycle view the last step of
each tick also keeps what the records alone do not hold: every rule's strength
and text before the cycle.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.environments.robot.controller import Controller
from dhlcs_edu.environments.robot.records import StepRecord
from dhlcs_edu.environments.robot.world import situations
from dhlcs_edu.errors import ParameterError, check_choice
from dhlcs_edu.experiments.robot import RobotExperiment

SPEEDS = (1, 2, 5, 10, 20, 50)
"""Controller steps per timer tick, from slow to fast."""
HISTORY = 4096
"""At most this many performance samples are kept for the plot."""
EVENTS = 50
"""The most recent events kept."""


class History:
    """Eq. (1) and the moving window over the whole run, at a coarsening stride.

    Every ``stride``-th step is kept; when the buffer is full every other sample
    is dropped and the stride doubles, so memory stays bounded and the plot
    always spans cycle 0 to now. Deterministic: it depends only on the steps.
    """

    def __init__(self, limit: int = HISTORY):
        self.limit = limit
        self.stride = 1
        self.samples: list[tuple[float, float]] = []
        self.steps = 0

    def record(self, proportion: float, recent: float) -> None:
        """One step's numbers."""
        self.steps += 1
        if self.steps % self.stride == 0:
            self.samples.append((proportion, recent))
            if len(self.samples) >= self.limit:
                self.samples = self.samples[1::2]
                self.stride *= 2

    def at(self, step: int) -> tuple[float, float] | None:
        """The kept sample nearest to step ``step`` (1-based; None: the run ended before)."""
        if step < 1 or step > self.steps or not self.samples:
            return None
        return self.samples[min(len(self.samples) - 1, max(0, step // self.stride - 1))]

    def resample(self, n: int) -> list[tuple[float, float]]:
        """``n`` evenly spaced samples from the start to now (fewer if there are fewer)."""
        m = len(self.samples)
        if m <= n:
            return list(self.samples)
        return [self.samples[round(i * (m - 1) / (n - 1))] if n > 1 else self.samples[-1]
                for i in range(n)]


@dataclass(frozen=True)
class Event:
    """Something worth announcing: ``kind`` is "ga", "caught", "goal" or "situation"."""

    cycle: int
    kind: str
    text: str
    short: str = ""
    """The same in fewer words, for a narrow event line (empty: ``text``)."""


@dataclass(frozen=True)
class Before:
    """One LCS as it was before the last recorded cycle (for the cycle view)."""

    strength: np.ndarray
    specificity: np.ndarray
    texts: tuple[str, ...] | None
    """Rule texts, kept only when a GA event was due (it may replace rules)."""


def random_policy_floor(tolerance: int) -> float:
    """The share of correct moves of a uniformly random 4-bit output, computed.

    The correct move always has the move bit 1 (probability 1/2) and a heading;
    a random heading lies within ``tolerance`` octants of it with probability
    (2·tolerance + 1)/8 (8/8 from 4 on). The layout does not enter: the trainer
    judges only the output against its correct move.
    """
    return 0.5 * min(8, 2 * tolerance + 1) / 8


class Session:
    """One seeded run of a robot experiment, stepped on demand."""

    def __init__(self, experiment: RobotExperiment | None = None,
                 approach: str | None = None, seed: int | None = None):
        self.experiment = experiment or RobotExperiment()
        self.approach = approach or self.experiment.variants[0]
        check_choice("approach", self.approach, list(APPROACHES))
        self.seed = self.experiment.seeds[0] if seed is None else seed
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError("seed", self.seed, "must be an integer >= 0")
        self.previous: tuple[str, History] | None = None
        """The approach before the last switch (``a``) and its curve, kept for the plot."""
        self.reset()

    def reset(self) -> None:
        """Start again from cycle 0 with the same approach and seed."""
        self.controller: Controller = self.experiment.controller(self.approach, self.seed)
        self.record: StepRecord | None = None
        self.history = History()
        self.events: deque[Event] = deque(maxlen=EVENTS)
        self.before: dict[str, Before] = {}
        self.situation: str | None = None

    def next_approach(self) -> str:
        """Switch to the next approach in :data:`APPROACHES` and restart (same seed)."""
        names = list(APPROACHES)
        if self.history.steps:
            self.previous = (self.approach, self.history)
        self.approach = names[(names.index(self.approach) + 1) % len(names)]
        self.reset()
        return self.approach

    def prepare(self, name: str) -> situations.Situation:
        """Restart the world in a prepared situation; the rule stores and the run's
        caught/lost counts stay as they are."""
        old = self.controller.world
        world = situations.prepared_world(name, old.layout, seed=self.seed)
        world.catches, world.goals_reached = old.catches, old.goals_reached  # the run's tally
        self.controller.world = world
        self.record = None
        self.situation = name
        found = situations.SITUATIONS[name]
        self.events.append(Event(self.cycle, "situation", f"situation: {found.title}"))
        return found

    def step(self, n: int = 1) -> StepRecord:
        """Advance ``n`` controller steps; only the last one is fully recorded,
        but every one is watched for events."""
        controller, perf = self.controller, self.controller.performance
        for i in range(n):
            last = i == n - 1
            if last:
                self._keep_before()
            world = controller.world
            catches, goals = world.catches, world.goals_reached
            record = controller.step(record=last)
            self.history.record(perf.proportion, perf.recent)
            self._watch(world, catches, goals)
        self.record = record
        return record

    def _keep_before(self) -> None:
        ga_due = self.ga_in == 1
        self.before = {
            name: Before(cs.store.strength.copy(), cs.store.specificity.copy(),
                         tuple(cs.rule_text(i) for i in range(cs.store.n)) if ga_due else None)
            for name, cs in self.controller.systems.items()}

    def _watch(self, world, catches: int, goals: int) -> None:
        """Note the events of the step just taken."""
        cycle = self.controller.cycle
        if world.catches > catches:
            self.events.append(Event(cycle, "caught", f"CAUGHT the object (catch {world.catches})",
                                     f"CAUGHT ({world.catches})"))
        if world.goals_reached > goals:
            self.events.append(Event(cycle, "goal", "LOST: the object reached the goal first "
                                     f"(loss {world.goals_reached})",
                                     f"LOST: goal first ({world.goals_reached})"))
        ga = {name: cs.last.advance.births for name, cs in self.controller.systems.items()
              if cs.last.advance is not None and cs.last.advance.births}
        if ga:
            replaced = sum(len({b.replaced for b in bs}) for bs in ga.values())
            self.events.append(Event(cycle, "ga", f"GA event: {replaced} rules replaced in "
                                     f"{len(ga)} LCSs"))

    @property
    def cycle(self) -> int:
        return self.controller.cycle

    @property
    def ga_period(self) -> int:
        return self.controller.params.ga_period

    @property
    def ga_in(self) -> int | None:
        """Cycles until the next GA event (1: the next step runs it); None: GA off."""
        period = self.ga_period
        if not period:
            return None
        return period - self.cycle % period

    @property
    def floor(self) -> float:
        """The random-policy floor of eq. (1) under this run's trainer (computed)."""
        return random_policy_floor(self.controller.tolerance)

    @property
    def snapshot(self):
        """The world as it is now (also before the first step)."""
        return self.record.snapshot if self.record else self.controller.world.snapshot()

    @property
    def node_names(self) -> list[str]:
        """LCS names, bottom-up, as keys 1..5 select them."""
        return [node.name for node in self.controller.wiring.nodes]
