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

from collections.abc import Callable, Sequence

import numpy as np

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
    if encoding is DEFAULT_ENCODING:
        return _encode_default(percept)
    return encoder(encoding)(percept)


def encode_features(percept: Percept, encoding: Sequence[Sequence[str]]) -> int:
    """:func:`encode` feature by feature: each feature's bits, in order, from
    :data:`FEATURES` (the definition the fast encoders are tested against)."""
    message = 0
    for group in encoding:
        for name in group:
            bits, fn = FEATURES[name]
            message = (message << bits) | fn(percept)
    return message


def _encode_default(p: Percept) -> int:
    """:func:`encode_features` for :data:`DEFAULT_ENCODING`, written out (the robot
    encodes one percept per tick): target octant, visible, obstacle octant, too
    close, lair octant, emergency (the same integer; tested)."""
    visible = p.object_visible
    target = p.object_octant if visible else p.goal_octant
    message = (target << 1 | visible) << 3 | p.nearest_obstacle_octant
    message = (message << 1 | p.too_close) << 3 | p.lair_octant
    return message << 1 | p.emergency


_ENCODERS: dict[tuple[tuple[str, ...], ...], Callable[[Percept], int]] = {
    DEFAULT_ENCODING: _encode_default}


def encoder(encoding: Sequence[Sequence[str]] = DEFAULT_ENCODING) -> Callable[[Percept], int]:
    """The function ``percept -> encode(percept, encoding)``, made once per encoding
    (the written-out one for the default), for callers that encode many percepts."""
    key = tuple(tuple(group) for group in encoding)
    found = _ENCODERS.get(key)
    if found is None:
        check_encoding(key)
        plan = tuple(FEATURES[name] for group in key for name in group)

        def found(percept: Percept) -> int:
            message = 0
            for bits, fn in plan:
                message = (message << bits) | fn(percept)
            return message

        _ENCODERS[key] = found
    return found


def encode_all(percepts: Sequence[Percept],
               encoding: Sequence[Sequence[str]] = DEFAULT_ENCODING) -> np.ndarray:
    """``np.array([encode(p, encoding) for p in percepts], dtype=np.int64)``: the
    messages of many robots at once (the same integers)."""
    fn = encoder(encoding)
    return np.fromiter(map(fn, percepts), dtype=np.int64, count=len(percepts))


COMPASS = ("east", "north-east", "north", "north-west", "west", "south-west", "south",
           "south-east")
"""The name of each compass octant 0..7 (0 = east, counter-clockwise)."""

MEANINGS = {
    "target_octant": "direction of the object if visible, else of the goal",
    "object_visible": "the moving object is visible",
    "obstacle_octant": "direction of the nearest obstacle or wall",
    "too_close": "an obstacle is too close",
    "lair_octant": "direction of the lair",
    "emergency": "the emergency is heard",
    "object_octant": "direction of the moving object",
    "goal_octant": "direction of the goal",
}
"""What each detector feature says, in words."""


def describe_message(message: int | str,
                     encoding: Sequence[Sequence[str]] = DEFAULT_ENCODING) -> list[dict]:
    """The environmental message spelled out, one row per feature: ``slice`` (which
    lower LCS reads it, from 0), ``bits`` (positions, bit 0 leftmost), ``feature``,
    ``value`` (its bits), ``number`` and ``words`` (e.g. "octant 5, south-west")."""
    total = sum(slice_lengths(encoding))
    if isinstance(message, str):
        if len(message) != total or set(message) - {"0", "1"}:
            raise ParameterError("message", message, f"{total} bits of 0 and 1")
        message = int(message, 2)
    if hasattr(message, "__index__") and not isinstance(message, bool):
        message = message.__index__()
    if not isinstance(message, int) or not 0 <= message < 2 ** total:
        raise ParameterError("message", message, f"an integer in 0..{2 ** total - 1}")
    text = format(message, f"0{total}b")
    rows, start = [], 0
    for k, group in enumerate(encoding):
        for name in group:
            width = FEATURES[name][0]
            value = text[start:start + width]
            number = int(value, 2)
            words = (f"octant {number}, {COMPASS[number]}" if width == 3
                     else ("yes" if number else "no"))
            rows.append({"slice": k, "bits": f"{start}-{start + width - 1}" if width > 1
                         else str(start), "feature": name, "value": value,
                         "number": number, "words": f"{MEANINGS[name]}: {words}"})
            start += width
    return rows
