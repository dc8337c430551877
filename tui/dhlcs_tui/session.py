"""The simulation behind the TUI, as plain Python (no Textual here).

A :class:`Session` owns one seeded controller and steps it; the app's timer
asks for a fixed number of steps per tick, so a slow machine slows the
animation down but never changes the trajectory. ``--frames`` uses the same
session, so a pipe and the screen show the same run.
"""

from __future__ import annotations

from collections import deque

from dhlcs_edu.approaches import APPROACHES
from dhlcs_edu.errors import ParameterError, check_choice
from dhlcs_edu.hierarchy import Controller, StepRecord
from dhlcs_edu.robot import RobotExperiment

SPEEDS = (1, 2, 5, 10, 20, 50)
"""Controller steps per timer tick, from slow to fast."""
HISTORY = 2000
"""Performance samples kept for the plot (one per step)."""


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
        self.history: deque[tuple[float, float]] = deque(maxlen=HISTORY)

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
            self.history.append((perf.proportion, perf.recent))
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
