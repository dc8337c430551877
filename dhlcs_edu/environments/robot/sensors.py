"""Detectors: from the robot's percept to the 12-bit environmental message.

Paper, section V: "The environmental message is with 12 bits length. While the
length of input messages for all LCSs in the lower level is 4-bits." The
paper fixes only these sizes. **The content of the bits is our
reconstruction**, not the paper's; it is configurable. The default:

=====  ===============================  =========================================
bits   lower LCS                        contents
=====  ===============================  =========================================
0–3    LCS 1, chasing/approaching       3-bit octant toward the moving object when
                                        it is visible, else toward the goal;
                                        then a ``visible`` bit
4–7    LCS 2, avoiding                  3-bit octant of the nearest obstacle or
                                        wall; then a ``too close`` bit
8–11   LCS 3, escaping                  3-bit octant toward the lair; then an
                                        ``emergency`` bit
=====  ===============================  =========================================

Bit 0 is the leftmost bit of the message; an octant is written most
significant bit first (octant 5 = ``101``).
"""

from __future__ import annotations

from collections.abc import Sequence

from dhlcs_edu.environments.robot.world import Percept
from dhlcs_edu.errors import ParameterError


def target_octant(p: Percept) -> int:
    """Toward the moving object when it is visible (chasing), else toward the goal
    (approaching)."""
    return p.object_octant if p.object_visible else p.goal_octant


FEATURES = {
    "target_octant": (3, target_octant),
    "object_visible": (1, lambda p: int(p.object_visible)),
    "obstacle_octant": (3, lambda p: p.nearest_obstacle_octant),
    "too_close": (1, lambda p: int(p.too_close)),
    "lair_octant": (3, lambda p: p.lair_octant),
    "emergency": (1, lambda p: int(p.emergency)),
    "object_octant": (3, lambda p: p.object_octant),
    "goal_octant": (3, lambda p: p.goal_octant),
}
"""Detector features: name -> (number of bits, function of the percept)."""

DEFAULT_ENCODING: tuple[tuple[str, ...], ...] = (
    ("target_octant", "object_visible"),
    ("obstacle_octant", "too_close"),
    ("lair_octant", "emergency"),
)
"""The default 12-bit message: one 4-bit slice per lower-level LCS (a reconstruction)."""


def check_encoding(encoding: Sequence[Sequence[str]]) -> None:
    """Raise unless every feature is known."""
    for i, group in enumerate(encoding):
        for name in group:
            if name not in FEATURES:
                raise ParameterError(f"encoding[{i}]", name,
                                     f"known features: {', '.join(FEATURES)}")


def slice_lengths(encoding: Sequence[Sequence[str]] = DEFAULT_ENCODING) -> tuple[int, ...]:
    """Bits per slice, e.g. (4, 4, 4)."""
    return tuple(sum(FEATURES[name][0] for name in group) for group in encoding)


def encode(percept: Percept, encoding: Sequence[Sequence[str]] = DEFAULT_ENCODING) -> int:
    """The environmental message as an integer (bit 0 of the message is the MSB)."""
    message = 0
    for group in encoding:
        for name in group:
            bits, fn = FEATURES[name]
            message = (message << bits) | fn(percept)
    return message
