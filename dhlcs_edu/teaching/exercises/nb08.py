"""Exercises of notebooks/08_robot_world.ipynb: the message, the trainer's priorities."""

from __future__ import annotations

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.sensors import describe_message
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    RuleExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)

MESSAGE_081 = "110100010111"
"""The message of exercise 08.1: object visible toward octant 6, obstacle too close in
octant 0, the lair in octant 3 and the emergency heard."""


def _field(message: str, feature: str) -> int:
    return next(r["number"] for r in describe_message(message) if r["feature"] == feature)


def _escape_heading() -> int:
    """The correct heading for MESSAGE_081: the emergency is heard, so escape to the lair."""
    return _field(MESSAGE_081, "lair_octant")


def _avoid_target(bits: str) -> str:
    """What the avoid LCS must answer on its 4-bit input (obstacle octant, too close):
    inactive 0000 unless too close, else head directly away and be active."""
    value, care = trainer.behaviour_target("avoid", _percept_for_avoid(bits))
    return format(value, "04b") if care == trainer.ALL else "0000"


def _percept_for_avoid(bits: str):
    from dhlcs_edu.environments.robot.world import Percept

    return Percept(object_octant=0, object_distance=99.0, object_visible=False,
                   goal_octant=0, goal_distance=50.0, nearest_obstacle_octant=int(bits[:3], 2),
                   obstacle_distance=0.0 if bits[3] == "1" else 10.0,
                   too_close=bits[3] == "1", lair_octant=0, lair_distance=50.0,
                   emergency=False)


AVOID_SOLUTION = ["###0:0000"] + [f"{k:03b}1:{(k + 4) % 8:03b}1" for k in range(8)]

EXERCISES = [
    ValueExercise(
        id="08.1", title="read the message: where must the robot go?", var="heading",
        starter=f'heading = ...  # the correct heading octant (0..7) for message "{MESSAGE_081}"',
        expected=_escape_heading, integer=True,
        mistakes=[(lambda e: _field(MESSAGE_081, "target_octant"),
                   "that is where the object is; is anything more urgent in this message?"),
                  (lambda e: (_field(MESSAGE_081, "obstacle_octant") + 4) % 8,
                   "avoiding the obstacle is urgent, but is it the most urgent here?"),
                  (lambda e: _field(MESSAGE_081, "obstacle_octant"),
                   "that is the obstacle's direction: the robot would drive into it")],
        hints=["Split the 12 bits into three slices of 4: chase, avoid, escape. The last bit "
               "of each slice is its flag.",
               "The trainer's priorities: escaping first (emergency bit, bit 11), then "
               "avoiding (too-close bit, bit 7), then chasing/approaching.",
               "The emergency bit is 1, so the robot escapes: read the lair's octant from "
               "bits 8-10."],
        solution_code="heading = 0b011  # bits 8-10: the lair's octant; the emergency wins",
        wrong_answers=["heading = 6", "heading = 4", "heading = 0", "heading = '011'", "heading = 1.5"],
        explanation="Bit 11 (emergency) is 1, so escaping has priority over avoiding (bit 7 "
                    "is 1 too) and chasing: head for the lair, octant 011 = 3 (north-west)."),
    ChoiceExercise(
        id="08.2", title="predict: an obstacle too close during an emergency",
        var="prediction",
        starter='prediction = ...  # "escaping", "avoiding", "chasing" or "approaching"',
        options=("escaping", "avoiding", "chasing", "approaching"), answer="escaping",
        feedback={"avoiding": "the obstacle is too close, but is there something the "
                              "trainer ranks higher?",
                  "chasing": "the object is visible, but two behaviours outrank chasing",
                  "approaching": "the robot approaches the goal only when nothing else "
                                 "applies and the object is out of sight"},
        hints=["List the trainer's priorities from the top (trainer.PRIORITY).",
               "Which flags are 1 in this situation: the emergency? too close?"],
        solution_code='prediction = "escaping"',
        wrong_answers=['prediction = "avoiding"', 'prediction = "chasing"',
                       'prediction = "approaching"'],
        explanation="The emergency is heard and escaping has priority 1, above avoiding (2). "
                    "The trainer's correct move heads for the lair even though an obstacle "
                    "is close; a robot that learns this can scrape along walls."),
    RuleExercise(
        id="08.3", title="the avoid LCS's rules", var="avoid_rules",
        starter="avoid_rules = [...]  # rules 'cccc:aaaa' on the avoid LCS's 4-bit input",
        target=_avoid_target, condition_lengths=(4,), max_rules=9,
        hints=["The input is the obstacle's octant (3 bits) then the too-close bit. The output "
               "is a heading (3 bits) then the active bit.",
               "When the last input bit is 0 the behaviour is inactive: one general rule "
               "'###0:0000' covers all eight such inputs.",
               "When it is 1, head directly away: octant k needs heading (k + 4) mod 8, e.g. "
               "'0001:1001' for an obstacle to the east. You need one rule per octant."],
        solution_code=("avoid_rules = ['###0:0000'] + [f'{k:03b}1:{(k + 4) % 8:03b}1' "
                       "for k in range(8)]"),
        wrong_answers=["avoid_rules = ['###0:0000'] + [f'{k:03b}1:{k:03b}1' for k in range(8)]",
                       "avoid_rules = ['####:0000']",
                       "avoid_rules = [f'{k:03b}1:{(k + 4) % 8:03b}1' for k in range(8)]",
                       "avoid_rules = ['###0:0000', '###1:0001']"],
        explanation="'###0:0000' is a default for the eight inactive inputs; eight specific "
                    "rules turn the robot away (octant + 4). Nine rules answer all 16 inputs; "
                    "the three lower LCSs need 27 between them of their 164 each."),
    ExplainExercise(
        id="08.4", title="what does a tolerance of one octant hide?", var="answer",
        starter=explain_starter("answer", "a few sentences"),
        statements=[
            ("A robot that always turns 45° too far scores about 0.5 on eq. (1).", False,
             "Every such move is within the tolerance, so it scores 1.0 (the last line of "
             "the cell above): eq. (1) cannot see the sloppiness."),
            ("A heading one octant (45°) off still brings the robot closer to its target, "
             "so the trainer counts it as right.", True,
             "That is why the trainer has a tolerance at all."),
            ("A robot always two octants (90°) off would also score well on eq. (1).", False,
             "Two octants is outside the tolerance: it scores 0, so the measure cannot be "
             "gamed that way."),
            ("A robot that is always one octant off scores 1.0 on eq. (1).", True,
             "The last line of the cell above."),
            ("The share of exact headings (or the mean heading error) shows that such a "
             "robot is sloppy.", True,
             "It is 0 exact headings for a robot always one octant off."),
        ],
        rubric=["a heading 45° off still brings the robot closer, so it counts as right",
                "a robot always one octant off scores 1.0 on eq. (1)",
                "the share of exact headings or the mean heading error shows the sloppiness "
                "(the catches may fall too, but they depend on much else)"],
        points=[(("45", "octant", "closer", "toward"),
                 "why does the trainer accept a heading that is not exactly right?"),
                (("1.0", "always", "consistently", "every move", "every step", "systematic",
                  "perfect", "full"),
                 "what would a robot that is *always* one octant off score on eq. (1)?"),
                (("exact", "heading error"),
                 "which other measure would show that such a robot is sloppy?")],
        min_words=20,
        hints=["At tolerance 1 the trainer counts a move as right when its heading is at most "
               "one octant (45°) off. Why is such a move still 'toward' the target?",
               "Imagine a robot that always turns 45° too far: what is its eq. (1)? What "
               "is its share of exact headings?"],
        solution_code=explain_source("answer", ["B", "D", "E"], (
            "A heading one octant (45°) off still brings the robot closer, so the trainer "
            "accepts it; but a robot that is always one octant off would score 1.0 on eq. "
            "(1). The share of exact headings and the mean heading error show what the "
            "tolerance hides.")),
        wrong_answers=[
            explain_source("answer", ["A", "B", "E"], "It scores about a half."),
            explain_source("answer", ["B", "C", "D", "E"], "Any turn scores well."),
            'answer = "it is fine"'],
        explanation="A move within 45° of the ideal heading still brings the robot closer, so "
                    "it counts as 'toward'; but a robot that is always one octant off would "
                    "score 1.0 on eq. (1) while never once moving straight at its target. "
                    "So the experiment reports, beside eq. (1), the share of exact headings "
                    "and the mean heading error, which show such a robot at once (0 exact "
                    "headings, an error of one octant on every move). The catches may fall "
                    "too, but they depend on much else (the world, the object's moves), so "
                    "they are a weak witness. A robot that is always two octants off scores "
                    "0: the measure cannot be gamed that way. This is why the kit's "
                    "experiment judges the exact heading (tolerance 0): there the sloppy "
                    "robot scores 0 on eq. (1) too."),
]
