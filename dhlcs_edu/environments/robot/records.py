"""What a controller step and a controller run return, as plain data."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from dhlcs_edu.engine.classifier_system import Trace
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.world import Percept, Snapshot


@dataclass
class StepRecord:
    """One controller step, as plain data: what was sensed, proposed, done and judged."""

    cycle: int
    percept: Percept
    message: str
    inputs: dict[str, tuple[str, ...]]
    outputs: dict[str, str | None]
    action: tuple[int, bool] | None
    correct_move: int
    behaviour: str
    correct: bool
    node_correct: dict[str, bool]
    traces: dict[str, Trace]
    snapshot: Snapshot
    performance: float
    node_performance: dict[str, float] = field(default_factory=dict)
    chosen: dict[str, str | None] = field(default_factory=dict)
    """Selector coordinators: the input each one passed up (None: no winner); empty
    for pass-through coordinators."""
    right_choice: dict[str, str] = field(default_factory=dict)
    """Selector coordinators: the input the trainer wanted passed up."""
    in_control: str | None = None
    """The basic behaviour whose output actually drove the robot (following the
    coordinators' choices down from the top); None when nothing did or the
    coordinators pass through."""
    activity: str = ""
    """The paper's word for the trainer's behaviour: "escaping", "avoiding",
    "chasing" (object visible) or "approaching" (toward the goal)."""
    reason: str = ""
    """Why that behaviour is in control (the trainer's priority)."""
    correct_heading: int = 0
    """The trainer's correct octant (``correct_move >> 1``)."""
    heading_error: int = trainer.NO_MOVE
    """Octants between the move and the correct move, 0..4; -1 when the robot did not move."""
    event: str = ""
    """What ended an episode on this step: "", "caught" or "goal" (counts in ``snapshot``)."""
    targets: dict[str, str] = field(default_factory=dict)
    """The trainer's target per LCS as text: 4 bits, ``###0`` when only the active bit
    is checked, or ``choose <input>`` for a selector coordinator."""
    rewards: dict[str, float] = field(default_factory=dict)
    """Strength paid to (or, if negative, taken from) each LCS's winner this step."""


def run_arrays(final: Sequence[bool], per_node: Mapping[str, Sequence[bool]],
               heading_error: Sequence[int], activity: Sequence[int],
               caught: Sequence[bool]) -> dict[str, np.ndarray]:
    """A run's per-step result (:meth:`Controller.run`): ``"final"`` (the robot's move
    was correct), one correctness array per LCS (by name, bottom-up),
    ``"heading_error"`` (octants, -1: no move), ``"activity"`` (index into
    :data:`~dhlcs_edu.environments.robot.trainer.ACTIVITIES`) and ``"caught"``."""
    out = {"final": np.asarray(final, dtype=bool)}
    out.update({name: np.asarray(flags, dtype=bool) for name, flags in per_node.items()})
    out["heading_error"] = np.asarray(heading_error, dtype=np.int8)
    out["activity"] = np.asarray(activity, dtype=np.int8)
    out["caught"] = np.asarray(caught, dtype=bool)
    return out
