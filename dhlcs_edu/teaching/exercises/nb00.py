"""Exercises of notebooks/00_start_here.ipynb: one practice exercise to learn the mechanics."""

from __future__ import annotations

from dhlcs_edu.engine.params import Params
from dhlcs_edu.teaching.exercises.core import ValueExercise

EXERCISES = [
    ValueExercise(
        id="00.1", title="practice: the paper's bid coefficient", var="c_bid",
        starter="c_bid = ...  # the paper's C_bid, from section V",
        expected=lambda: Params().c_bid, digits=2,
        mistakes=[(lambda e: 50, "that is the initial strength; C_bid is the bid "
                   "coefficient next to it"),
                  (lambda e: 164, "that is the number of rules per classifier system")],
        hints=["Section V of the paper lists the initial strength and C_bid in one place; "
               "the kit quotes those values in course_notes/01_classifier_system.md, under "
               "'The symbols'.",
               "It is a fraction between 0 and 1: a rule of strength 50 bids 22.5 (notebook "
               "02), so C_bid = 22.5 / 50."],
        solution_code="c_bid = 0.45",
        wrong_answers=["c_bid = 50", "c_bid = 45", "c_bid = '0.45'"],
        explanation="Section V: \"The classifier bid coefficient C_bid is 0.45.\" (quoted in "
                    "course_notes/01_classifier_system.md, 'The symbols'; the paper's full "
                    "reference is in course_notes/bibliography.md)"),
]
