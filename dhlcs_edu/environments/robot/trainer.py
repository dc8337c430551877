"""The trainer: Dorigo & Colombetti's "reinforcement program". One place says
what a correct move is, for the robot and for every one of its classifier systems.

The paper says performance is the proportion of "correct moves" but never
defines one. **This module is our reconstruction** (labelled as such in the
course notes), after Dorigo & Colombetti's robot shaping, where a separate
program watches the robot and rewards each classifier system:

* The correct final move is the move of the highest-priority active
  behaviour: **escaping** (the emergency is heard: head for the lair), then
  **avoiding** (an obstacle is too close: head directly away from it), then
  **chasing** (the moving object is visible: toward it) or **approaching**
  (it is not: toward the goal). The paper names all four; chasing and
  approaching are one LCS, "chase", told apart by the ``visible`` bit.
* Each LCS is judged on its own role (:func:`node_right`). A basic behaviour's
  output is (heading, active): when its behaviour applies, both must be right;
  when it does not, only ``active = 0`` is checked. A coordinator is judged by
  ``coordinator_target``:

  - ``"choice"`` (default, for *selector* coordinators): it must choose the
    input of the behaviour that should be in control (Dorigo & Colombetti's
    suppression). What it passes up is that input unchanged, so nothing is
    added to the heading error on the way up.
  - ``"input"`` (the first configuration's, for *pass-through*
    coordinators): its 4-bit output must equal the input of the behaviour that
    should be in control, heading within ``tolerance`` octants. The tolerance
    adds up level by level: every LCS can be judged right while the final move
    is two or three octants off (course notes, 5.8).
  - ``"exact"``: as ``"input"`` with tolerance 0 for coordinators.
  - ``"truth"``: its output must be the right move of the behaviour in control
    (within ``tolerance``), whatever its inputs say.

Outputs are 4 bits: a 3-bit heading octant then an ``active``/``move`` bit.
A target is a pair ``(value, care)``: with ``care = ACTIVE_ONLY`` only the
active bit must agree; with ``care = ALL`` the active bit must agree and the
heading must lie within ``tolerance`` octants of the target's heading.

``tolerance`` (default :data:`HEADING_TOLERANCE` = 1) is ours: the paper says
"chasing"/"approaching"/"escaping", i.e. moving *toward* something, and a
heading within one octant (45°) of the ideal direction brings the robot
closer, while two octants (90°) off does not. A robot that is always 90° off
therefore scores 0 (tested). Because a robot always 45° off would score 1, the
experiment also reports the share of *exact* headings and the mean heading
error beside eq. (1), and :func:`reward_for` can pay an exact heading more.
"""

from __future__ import annotations

from collections.abc import Sequence

from dhlcs_edu.environments.robot.sensors import target_octant
from dhlcs_edu.environments.robot.world import Percept

PRIORITY = ("escape", "avoid", "chase")
"""Behaviours from the highest priority down; "chase" covers chasing and approaching."""
ACTIVITIES = ("escaping", "avoiding", "chasing", "approaching")
"""The paper's four words for what the robot should be doing (see :func:`activity`)."""
ALL = 0b1111
ACTIVE_ONLY = 0b0001
COORDINATOR_TARGETS = ("choice", "input", "exact", "truth")
"""How a coordinator is judged; see the module docstring."""
HEADING_TOLERANCE = 1
"""Octants a heading may be off and still count as "toward" (ours; see above)."""
NO_MOVE = -1
"""Heading error recorded for a step on which the robot did not move."""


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


def activity(p: Percept) -> str:
    """The paper's word for the correct behaviour: "escaping", "avoiding", "chasing"
    (the object is visible) or "approaching" (it is not: head for the goal)."""
    b = in_control(PRIORITY, p)
    if b == "chase":
        return "chasing" if p.object_visible else "approaching"
    return {"escape": "escaping", "avoid": "avoiding"}[b]


def reason(p: Percept) -> str:
    """Why that behaviour is in control, in the trainer's priority order."""
    if p.emergency:
        return "emergency heard: escaping has priority 1"
    if p.too_close:
        return "obstacle too close: avoiding has priority 2"
    if p.object_visible:
        return "object visible, no danger: chasing (priority 3)"
    return "object out of sight, no danger: approaching the goal (priority 3)"


def situation(p: Percept) -> tuple[bool, bool, int, int, int]:
    """All that the judgements of this module read from a percept: the emergency, the
    too-close bit and the headings of the three behaviours. Two percepts with the same
    situation get the same correct move, targets (unless :func:`target_reads_inputs`) and
    right choices, so a caller may memoise them by it. (:func:`activity` and
    :func:`reason` also read ``object_visible``.)"""
    return (p.emergency, p.too_close, p.lair_octant, p.nearest_obstacle_octant,
            p.object_octant if p.object_visible else p.goal_octant)  # target_octant(p)


def move_code(octant: int, active: bool = True) -> int:
    """A 4-bit output: heading octant then the active bit."""
    return (octant << 1) | int(active)


def correct_move(p: Percept) -> tuple[int, str]:
    """The correct final move as a 4-bit code (heading, move = 1), and its behaviour."""
    key = situation(p)  # all it reads: memoised by it (at most 2,048 situations)
    known = _CORRECT_MOVES.get(key)
    if known is None:
        b = in_control(PRIORITY, p)
        known = move_code(heading(b, p)), b
        if len(_CORRECT_MOVES) < _MAX_SITUATIONS:
            _CORRECT_MOVES[key] = known
    return known


_CORRECT_MOVES: dict[tuple, tuple[int, str]] = {}
_MAX_SITUATIONS = 4096  # 2 x 2 x 8 x 8 x 8 = 2,048 for octants 0..7; a bound for odd input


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


def heading_error(final: int | None, p: Percept | None, correct: int | None = None) -> int:
    """Octants between the robot's move and the correct move (0..4), or
    :data:`NO_MOVE` when the robot did not move. ``correct``: the correct move's
    code when the caller has it already (then ``p`` is not read and may be None)."""
    if final is None or not final & 1:
        return NO_MOVE
    return octant_difference(final >> 1, (correct_move(p)[0] if correct is None else correct) >> 1)


def right_choice(input_behaviours: Sequence[frozenset[str]], p: Percept,
                 among: frozenset[str] | None = None) -> int:
    """Index of the input a selector coordinator should pass up: the one whose
    behaviours hold the behaviour in control among all of them (suppression).
    ``among``: the union of ``input_behaviours``, when the caller has it already."""
    control = in_control(frozenset().union(*input_behaviours) if among is None else among, p)
    for k, below in enumerate(input_behaviours):
        if control in below:
            return k
    return 0


def coordinator_target(mode: str, input_behaviours: Sequence[frozenset[str]], p: Percept,
                       input_values: Sequence[int]) -> tuple[int, int]:
    """What a coordinator judged by ``mode`` ("input", "exact" or "truth") should
    output, as a (value, care) pair."""
    if mode == "truth":
        control = in_control(frozenset().union(*input_behaviours), p)
        return move_code(heading(control, p)), ALL
    return input_values[right_choice(input_behaviours, p)], ALL


def node_target(role: str, mode: str, input_behaviours: Sequence[frozenset[str]],
                p: Percept, input_values: Sequence[int]) -> tuple[int, int] | None:
    """The (value, care) target of one LCS, or None for a coordinator judged by its
    choice ("choice": see :func:`right_choice`)."""
    if role in PRIORITY:
        return behaviour_target(role, p)
    if role == "monolithic":
        return correct_move(p)[0], ALL
    if mode == "choice":
        return None
    return coordinator_target(mode, input_behaviours, p, input_values)


def target_reads_inputs(role: str, mode: str) -> bool:
    """Does :func:`node_target` read the LCS's input values (not only the percept)?"""
    return role == "coordinator" and mode in ("input", "exact")


def node_right(role: str, mode: str, output: int | None, choice: int | None,
               target: tuple[int, int] | None, input_behaviours: Sequence[frozenset[str]],
               p: Percept, tolerance: int = HEADING_TOLERANCE,
               among: frozenset[str] | None = None, right: int | None = None) -> bool:
    """Is one LCS's output right for its role? The single judge of every LCS.

    ``role``: "chase", "avoid", "escape", "coordinator" or "monolithic";
    ``mode``: the coordinator target (ignored for other roles); ``target``: from
    :func:`node_target`; ``choice``: the input a selector coordinator chose (None:
    no winner, or a pass-through coordinator); ``right``: :func:`right_choice`, when the
    caller has it already."""
    if target is None:
        if right is None:
            right = right_choice(input_behaviours, p, among)
        return choice is not None and choice == right
    exact = role == "coordinator" and mode == "exact"
    return is_right(output, target, 0 if exact else tolerance)


def reward_for(output: int | None, target: tuple[int, int], grades: Sequence[float]) -> float:
    """The graded reward's share for a right ``output``: ``grades[k]`` when its heading
    is ``k`` octants off the target's (the last grade beyond the list's end; a target
    that checks only the active bit gets ``grades[0]``).

    ``grades = (1.0,)`` pays every right output in full (the first configuration);
    ``(1.0, 0.5)`` pays an exact heading in full and one an octant off half."""
    value, care = target
    if output is None or care == ACTIVE_ONLY:
        return grades[0]
    off = octant_difference(output >> 1, value >> 1)
    return grades[min(off, len(grades) - 1)]
