"""The simulation behind the TUI, as plain Python (no Textual here).

A :class:`Session` owns one seeded controller and steps it; the app's timer
asks for a fixed number of steps per tick, so a slow machine slows the
animation down but never changes the trajectory. ``--frames`` uses the same
session, so a pipe and the screen show the same run.
"""

from __future__ import annotations

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.environments.robot.hierarchy import Controller, StepRecord
from dhlcs_edu.errors import ParameterError, check_choice
from dhlcs_edu.experiments.robot import RobotExperiment

SPEEDS = (1, 2, 5, 10, 20, 50)
"""Controller steps per timer tick, from slow to fast."""
HISTORY = 4096
"""At most this many performance samples are kept for the plot."""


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

    def resample(self, n: int) -> list[tuple[float, float]]:
        """``n`` evenly spaced samples from the start to now (fewer if there are fewer)."""
        m = len(self.samples)
        if m <= n:
            return list(self.samples)
        return [self.samples[round(i * (m - 1) / (n - 1))] if n > 1 else self.samples[-1]
                for i in range(n)]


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
        self.reset()

    def reset(self) -> None:
        """Start again from cycle 0 with the same approach and seed."""
        self.controller: Controller = self.experiment.controller(self.approach, self.seed)
        self.record: StepRecord | None = None
        self.history = History()

    def next_approach(self) -> str:
        """Switch to the next approach in :data:`APPROACHES` and restart (same seed)."""
        names = list(APPROACHES)
        self.approach = names[(names.index(self.approach) + 1) % len(names)]
        self.reset()
        return self.approach

    def step(self, n: int = 1) -> StepRecord:
        """Advance ``n`` controller steps; only the last one is fully recorded."""
        controller, perf = self.controller, self.controller.performance
        for i in range(n):
            record = controller.step(record=i == n - 1)
            self.history.record(perf.proportion, perf.recent)
        self.record = record
        return record

    @property
    def cycle(self) -> int:
        return self.controller.cycle

    @property
    def snapshot(self):
        """The world as it is now (also before the first step)."""
        return self.record.snapshot if self.record else self.controller.world.snapshot()

    @property
    def node_names(self) -> list[str]:
        """LCS names, bottom-up, as keys 1..5 select them."""
        return [node.name for node in self.controller.wiring.nodes]
