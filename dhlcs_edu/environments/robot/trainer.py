"""The trainer: Dorigo & Colombetti's "reinforcement program".

The paper says performance is the proportion of "correct moves" but never
defines one. **This module is our reconstruction** (labelled as such in the
course notes), after Dorigo & Colombetti's robot shaping, where a separate
program watches the robot and rewards each classifier system:

* The correct final move is the move of the highest-priority active
  behaviour: **escaping** (the emergency is heard: head for the lair), then
  **avoiding** (an obstacle is too close: head directly away from it), then
  **chasing/approaching** (always active: toward the object if visible, else
  toward the goal).
* Each LCS is rewarded when its own output is right for its own role. A basic
  behaviour's output is (heading, active): when its behaviour applies, both
  must be right; when it does not, only ``active = 0`` is checked. A
  coordinator is judged by ``coordinator_target``:

  - ``"input"`` (default): it must pass through the input of the behaviour
    that should be in control, its heading within ``tolerance`` octants of that
    input's heading. Easy enough to learn in 10,000 cycles, but the tolerance
    adds up level by level: every LCS can be judged right while the final
    move is two or three octants off (the course notes measure how often).
  - ``"exact"``: the same input, copied exactly (tolerance 0 for coordinators).
    Nothing accumulates, but copying 4 bits needs a specific rule per value and
    the coordinators learn it poorly.
  - ``"truth"``: its output must be the right move of the behaviour in control
    (within ``tolerance``), whatever its inputs say.

Outputs are 4 bits: a 3-bit heading octant then an ``active``/``move`` bit.
A target is a pair ``(value, care)``: with ``care = ACTIVE_ONLY`` only the
active bit must agree; with ``care = ALL`` the active bit must agree and the
heading must lie within ``tolerance`` octants of the target's heading.

``tolerance`` (default :data:`HEADING_TOLERANCE` = 1) is ours: the paper says
"chasing"/"approaching"/"escaping", i.e. moving *toward* something, and a
heading within one octant (45°) of the ideal direction brings the robot
closer, while two octants (90°) off does not. ``tolerance = 0`` demands the
exact octant.
"""

from __future__ import annotations

from dhlcs_edu.environments.robot.sensors import target_octant
from dhlcs_edu.environments.robot.world import Percept

PRIORITY = ("escape", "avoid", "chase")
"""Behaviours from the highest priority down; "chase" covers chasing and approaching."""
ALL = 0b1111
ACTIVE_ONLY = 0b0001
COORDINATOR_TARGETS = ("input", "exact", "truth")
"""How a coordinator is judged; see the module docstring."""
HEADING_TOLERANCE = 1
"""Octants a heading may be off and still count as "toward" (ours; see above)."""


def is_active(behaviour: str, p: Percept) -> bool:
    """Does the behaviour apply in this situation?"""
    if behaviour == "escape":
        return p.emergency
    if behaviour == "avoid":
        return p.too_close
    return True


def heading(behaviour: str, p: Percept) -> int:
    """The heading the behaviour asks for."""
    if behaviour == "escape":
        return p.lair_octant
    if behaviour == "avoid":
        return (p.nearest_obstacle_octant + 4) % 8
    return target_octant(p)


def in_control(behaviours, p: Percept) -> str:
    """The highest-priority active behaviour among ``behaviours``."""
    for b in PRIORITY:
        if b in behaviours and is_active(b, p):
            return b
    return "chase"


def move_code(octant: int, active: bool = True) -> int:
    """A 4-bit output: heading octant then the active bit."""
    return (octant << 1) | int(active)


def correct_move(p: Percept) -> tuple[int, str]:
    """The correct final move as a 4-bit code (heading, move = 1), and its behaviour."""
    b = in_control(PRIORITY, p)
    return move_code(heading(b, p)), b


def behaviour_target(behaviour: str, p: Percept) -> tuple[int, int]:
    """Target of a basic-behaviour LCS: (heading, 1) when active, else only active = 0."""
    if is_active(behaviour, p):
        return move_code(heading(behaviour, p)), ALL
    return 0, ACTIVE_ONLY


def octant_difference(a: int, b: int) -> int:
    """Circular distance between two octants, 0..4."""
    d = (a - b) % 8
    return min(d, 8 - d)


def is_right(output: int | None, target: tuple[int, int],
             tolerance: int = HEADING_TOLERANCE) -> bool:
    """``output`` (None = no winner) meets ``target``: the active bit always, and the
    heading within ``tolerance`` octants when ``care`` covers it."""
    value, care = target
    if output is None or (output ^ value) & 1:
        return False
    return care == ACTIVE_ONLY or octant_difference(output >> 1, value >> 1) <= tolerance
