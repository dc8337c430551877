"""Exercises of notebooks/09_distributed_controller.ipynb: coordinators, references,
architectures, and reading learning curves honestly."""

from __future__ import annotations

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.wiring import OUTPUT_BITS, WIRINGS
from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    RuleExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)

SPECIFICITY_BIDS = {"bid_b1": 0.25, "bid_b2": 0.75}
"""Exercise 09.1's auction: specificity-weighted bids (notebook 02), so an exception
outbids its default at equal strength."""


def _coordinator2_target(bits: str) -> str:
    """Pass the chase input (action 0000) unless the avoid input's active bit is 1
    (then pass avoid: 0001)."""
    return "0001" if bits[7] == "1" else "0000"


def random_policy_expectation(tolerance: int = trainer.HEADING_TOLERANCE) -> float:
    """The share of the 16 possible 4-bit outputs the trainer judges right for a
    correct move: what a random policy scores on eq. (1) in expectation."""
    correct = trainer.move_code(0)
    outputs = range(2 ** OUTPUT_BITS)
    return sum(trainer.is_right(o, (correct, trainer.ALL), tolerance) for o in outputs) / 16


def _message_counts() -> list[int]:
    """Distinct inputs of the monolithic LCS and of one lower LCS (chase)."""
    def width(node):
        return sum(int(s.split(":")[2]) - int(s.split(":")[1]) for s in node.inputs)
    mono = WIRINGS["monolithic"].top
    chase = WIRINGS["hierarchical"].nodes[0]
    return [2 ** width(mono), 2 ** width(chase)]


EXERCISES = [
    RuleExercise(
        id="09.1", title="a coordinator's default hierarchy", var="coordinator_rules",
        starter="coordinator_rules = [...]  # two rules 'cccc;cccc:aaaa' for coordinator2",
        target=_coordinator2_target, condition_lengths=(4, 4), max_rules=2, min_rules=2,
        params=SPECIFICITY_BIDS,
        hints=["The first condition reads the chase LCS's output, the second the avoid LCS's. "
               "Each output is a heading (3 bits) then the active bit.",
               "A general default passes the chase input: '####;####:0000'. Which single bit "
               "must an exception look at?",
               "The exception fixes only the avoid input's last bit: '####;###1:0001'. With "
               "specificity-weighted bids it outbids the default where both match."],
        solution_code="coordinator_rules = ['####;####:0000', '####;###1:0001']",
        wrong_answers=["coordinator_rules = ['####;####:0000', '###1;####:0001']",
                       "coordinator_rules = ['####;####:0001', '####;###1:0000']",
                       "coordinator_rules = ['####;####:0000']",
                       "coordinator_rules = ['####;###1:0001', '####;###1:0000']"],
        explanation="The default '####;####:0000' passes the lower-priority behaviour "
                    "(chasing); the exception '####;###1:0001' passes avoiding whenever it "
                    "is active. With σ-weighted bids the exception (σ = 1/8) outbids the "
                    "default (σ = 0) on the 128 of the 256 inputs where both match (avoid active). "
                    "A homomorphic pair "
                    "('####;###0:0000', '####;###1:0001') is also right, without overlap."),
    ChoiceExercise(
        id="09.2", title="predict: which architecture learns slowest?", var="prediction",
        starter='prediction = ...  # "hierarchical", "flat" or "monolithic"',
        options=("hierarchical", "flat", "monolithic"), answer="monolithic",
        feedback={"hierarchical": "the hierarchy splits the task into small ones; is it "
                                  "the one with the hardest task per LCS?",
                  "flat": "the flat coordinator chooses among three inputs, but each lower "
                          "LCS still learns on its own 4 bits; which LCS must learn the "
                          "whole task alone?"},
        hints=["Count the inputs each LCS must learn to answer, for each architecture.",
               "The monolithic LCS sees all 12 bits at once: 4096 possible messages for "
               "164 rules."],
        solution_code='prediction = "monolithic"',
        wrong_answers=['prediction = "hierarchical"', 'prediction = "flat"'],
        explanation="The monolithic LCS must map 4096 messages with 164 rules and gets one "
                    "reward signal for the whole task; the hierarchy's LCSs each learn a "
                    "16-input task (or a 2-way choice) with their own reward. Dorigo & "
                    "Colombetti found the same: structured controllers learn faster."),
    ValueExercise(
        id="09.3", title="the random policy's floor", var="floor",
        starter="floor = ...  # expected eq. (1) of a robot that outputs 4 random bits",
        expected=random_policy_expectation, digits=2,
        mistakes=[(lambda e: 3 / 8, "the output has a move bit too: a robot that stands "
                   "still is never right"),
                  (lambda e: 1 / 16, "that is the floor judged exactly (tolerance 0, the "
                   "experiment's); the question asks at tolerance one octant: the right heading "
                   "and its two neighbours count"),
                  (lambda e: 1 / 8, "count the headings within one octant, and the move bit")],
        hints=["A random output is one of 16 equally likely 4-bit values: 3 heading bits "
               "and a move bit.",
               "Right means: moving (last bit 1) and the heading within one octant of the "
               "correct one. How many of the 8 headings are within one octant?",
               "3 headings of 8, times the move bit's 1/2."],
        solution_code="floor = 3 / 8 * 1 / 2",
        wrong_answers=["floor = 3 / 8", "floor = 1 / 16", "floor = 0.5"],
        explanation="3 of the 8 headings lie within one octant (the right one and its two "
                    "neighbours) and the move bit is 1 half the time: 3/8 · 1/2 = 3/16. "
                    "A learning curve below it is worse than random."),
    ValueExercise(
        id="09.4", title="how many messages must each LCS learn?", var="message_counts",
        starter="message_counts = [..., ...]  # [monolithic LCS, one lower LCS]",
        expected=_message_counts, integer=True,
        mistakes=[(lambda e: [12, 4], "those are the numbers of input bits; an LCS that "
                   "reads n bits can receive 2**n messages"),
                  (lambda e: [2 ** 12, 3 * 2 ** 4], "that counts the three lower LCSs "
                   "together; the question asks for one of them"),
                  (lambda e: [2 * 12, 2 * 4], "2 * n is not 2 ** n: each extra bit doubles "
                   "the count")],
        hints=["An LCS that reads n bits can receive 2**n different messages.",
               "The monolithic LCS reads all 12 bits; a lower LCS reads its own 4."],
        solution_code="message_counts = [2 ** 12, 2 ** 4]",
        wrong_answers=["message_counts = [12, 4]", "message_counts = [4096, 48]",
                       "message_counts = 4096"],
        explanation="2**12 = 4096 messages for the monolithic LCS, 2**4 = 16 for a lower "
                    "LCS: with 164 rules each, the lower LCSs can hold a rule per input "
                    "ten times over, the monolithic LCS must generalise."),
    ExplainExercise(
        id="09.5", title="eq. (1) against the windowed curve", var="answer",
        starter=explain_starter("answer", "a few sentences"),
        statements=[
            ("The windowed curve is drawn so that the plot looks nicer.", False,
             "It measures something else: what the robot does now, over the last moves "
             "only."),
            ("Eq. (1) averages every move since the start.", True,
             "It is correct moves / all moves so far."),
            ("Eq. (1) and the windowed curve always end at the same value.", False,
             "They agree only if performance never changed; after learning the window is "
             "higher, because eq. (1) still remembers the early guessing."),
            ("Eq. (1) reacts faster than the windowed curve because it uses more moves.",
             False, "More moves make it slower: at step t one move changes it by about 1/t."),
            ("After a long good stretch, eq. (1) reacts slowly, so a later collapse shows "
             "late and faintly.", True,
             "After 20,000 moves, 1,000 wrong ones lower it by under 0.05."),
        ],
        rubric=["eq. (1) averages every move since the start",
                "so it reacts slowly: it can hide a collapse, and it keeps the early guessing",
                "the windowed curve averages only the last moves: it shows what the robot "
                "does now"],
        points=[(("since the start", "from the start", "cumulative", "all moves",
                  "from the beginning", "every move so far", "all the moves"),
                 "what does eq. (1) average over?"),
                (("window", "recent", "last"),
                 "which curve shows what the robot does now?"),
                (("slow", "lag", "hide", "hides", "late", "collapse", "decay", "drop"),
                 "what happens to eq. (1) when a robot that was good for a long time gets "
                 "worse?")],
        min_words=20,
        hints=["Eq. (1) after 20,000 steps averages 20,000 moves. How much does one bad "
               "stretch of 1,000 moves move it?",
               "The windowed curve averages only the last few hundred moves."],
        solution_code=explain_source("answer", ["B", "E"], (
            "Eq. (1) averages every move since the start, so after a long good stretch it "
            "reacts slowly and can hide a collapse; the windowed curve averages only the "
            "last moves and shows at once what the robot does now.")),
        wrong_answers=[
            explain_source("answer", ["A", "B"], "The windowed curve is drawn so that the "
                           "plot looks nicer."),
            explain_source("answer", ["C", "E"], "They end the same."),
            'answer = "they are the same"'],
        explanation="Eq. (1) averages every move since the start: after 20,000 good moves, "
                    "1,000 wrong ones lower it by under 0.05, so a collapse shows late and "
                    "faintly. The windowed curve averages only the last moves, so it shows "
                    "what the robot does now: learning, decay, a frozen robot."),
]
