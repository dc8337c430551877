"""Words for bits: what a message, an output, an approach and a behaviour mean.

Plain functions over plain values, shared by the panels and the cycle view, so
every place says the same thing. The trainer's and the detectors' choices are
our reconstruction (see dhlcs_edu.environments.robot.trainer and .sensors);
these words follow them.
"""

from __future__ import annotations

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.environments.robot.sensors import FEATURES

COMPASS = ("E", "NE", "N", "NW", "W", "SW", "S", "SE")
"""Heading octants 0..7 as compass points (0 = east, counter-clockwise)."""

FEATURE_WORDS = {
    "target_octant": "target",
    "object_visible": "object visible",
    "obstacle_octant": "obstacle",
    "too_close": "too close",
    "lair_octant": "lair",
    "emergency": "emergency",
    "object_octant": "object",
    "goal_octant": "goal",
}
"""Detector feature -> the word shown beside its bits."""

APPROACH_MEANING = {
    "baseline": "no condition: every matching rule enters the pool",
    "A": "as printed Mean#(σ)/n ≈ 0.003: only all-# rules (σ=0) enter",
    "B": "as printed Mean(σ)/n: only all-# rules (σ=0) enter",
    "C": "rules up to 25% more specific than the average #-rule enter",
    "D": "like C with ≤, and the mean over the whole store",
    "E": "as printed the threshold is 1: every matching rule enters",
    "A-intended": "our reading of A: rules more general than the average #-rule",
    "B-intended": "our reading of B: rules more general than the average rule",
    "E-intended": "our reading of E: rules up to one STDEV above the mean σ",
}
"""One line per matching-pool approach: what its printed condition does."""

APPROACH_FORMULA = {
    "baseline": "σ ≤ ∞",
    "A": "σ < Mean#(σ) / n",
    "B": "σ < Mean(σ) / n",
    "C": "σ < Mean#(σ) · X",
    "D": "σ ≤ Mean(σ) · X",
    "E": "σ ≤ (Mean+STDEV)/(Mean+STDEV)",
    "A-intended": "σ < Mean#(σ)",
    "B-intended": "σ < Mean(σ)",
    "E-intended": "σ ≤ Mean(σ) + STDEV(σ)",
}
"""The admission condition in short (Mean#: over rules with '#'; n: rules; X = 1.25)."""

BEHAVIOUR_WHY = {
    "escape": "the emergency is heard (highest priority)",
    "avoid": "an obstacle is too close (beats chasing)",
    "chase": "nothing more urgent: chase the object",
    "approach": "nothing more urgent, object out of sight: approach the goal",
}


def approach_line(name: str) -> str:
    """"C: σ < Mean#(σ) · X — rules up to 25% more specific ..." for the screen."""
    return f"{name}: {APPROACH_FORMULA.get(name, APPROACHES[name].printed)} — " \
           f"{APPROACH_MEANING.get(name, APPROACHES[name].summary)}"


def describe_output(bits: str | None) -> str:
    """A 4-bit output as words: heading octant and the active/move bit ("move" or
    "stay", the words the ACTION line uses too)."""
    if bits is None:
        return "none (empty pool)"
    heading, active = COMPASS[int(bits[:3], 2)], bits[3] == "1"
    return f"{heading} {'move' if active else 'stay'}"


def describe_features(group: tuple[str, ...], bits: str) -> str:
    """The bits of one detector slice in words, e.g. "target NE, object visible: no"."""
    words, start = [], 0
    for name in group:
        width = FEATURES[name][0]
        value = int(bits[start:start + width], 2)
        start += width
        if name.endswith("_octant"):
            words.append(f"{FEATURE_WORDS.get(name, name)} {COMPASS[value]}")
        else:
            words.append(f"{FEATURE_WORDS.get(name, name)}: {'YES' if value else 'no'}")
    return ", ".join(words)


def tolerance_words(tolerance: int) -> str:
    """What the trainer accepts, e.g. "heading within ±1 octant (45°) of the trainer's"."""
    if tolerance == 0:
        return "exactly the trainer's heading"
    return f"heading within ±{tolerance} octant{'s' if tolerance > 1 else ''} " \
           f"({45 * tolerance}°) of the trainer's"
