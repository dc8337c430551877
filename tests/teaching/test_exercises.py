"""Every registered exercise, through the package (no notebook): the starter is
"not attempted", the reference solution "correct" (an answer in words: "for review",
never "correct"), every typical wrong answer "incorrect" with a one-line message that
does not give the answer away."""

from __future__ import annotations

import re

import pytest

from dhlcs_edu.teaching.exercises import (
    ChoiceExercise,
    ExplainExercise,
    FunctionExercise,
    RuleExercise,
    UnknownExercise,
    ValueExercise,
    all_exercises,
    bind,
    exercise,
)
from dhlcs_edu.teaching.exercises.core import Result, is_stub

EXERCISES = all_exercises()
IDS = [e.id for e in EXERCISES]


def answer_words(ex) -> list[str]:
    """Strings that would give ``ex``'s answer away if a message contained them."""
    ns: dict = {}
    exec(ex.solution_code, ns)
    value = ns[ex.var]
    if isinstance(ex, ValueExercise):
        v = ex.expected()
        values = v if isinstance(v, list | tuple) else [v]
        out = []
        for x in values:
            out += [f"{float(x):g}", f"{float(x):.2f}", f"{float(x):.3f}"]
        return [w for w in out if w not in ("0", "1", "0.00", "1.00", "0.000", "1.000")]
    if isinstance(ex, RuleExercise):
        rules = [value] if isinstance(value, str) else list(value)
        return [r.split(":")[0] for r in rules if "#" in r] + list(rules)
    if isinstance(ex, ChoiceExercise):
        return [str(ex.answer)]
    if isinstance(ex, FunctionExercise):
        return [ex.solution_code.strip().splitlines()[-1].strip()]
    if isinstance(ex, ExplainExercise):
        return [ex.explanation.strip()[:60]]
    return []


def test_enough_exercises_and_every_kind():
    assert len(EXERCISES) >= 15
    kinds = {e.kind for e in EXERCISES}
    assert kinds >= {"value", "rule", "choice", "function", "explain"}, kinds


def test_every_notebook_from_01_has_two_exercises():
    numbers = {e.id[:2] for e in EXERCISES}
    for number in numbers - {"00"}:
        assert sum(e.id.startswith(number + ".") for e in EXERCISES) >= 2, number


@pytest.mark.parametrize("ex", EXERCISES, ids=IDS)
def test_starter_is_not_attempted(ex):
    assert ex.starter, "every exercise needs a starter (the answer cell's source)"
    assert ex.check_source(ex.starter).status == "not attempted"
    assert ex.evaluate({}).status == "not attempted"


@pytest.mark.parametrize("ex", EXERCISES, ids=IDS)
def test_solution_is_correct(ex):
    result = ex.check_source(ex.solution_code)
    assert result.status == ("for review" if ex.kind == "explain" else "correct"), result


@pytest.mark.parametrize("ex", EXERCISES, ids=IDS)
def test_wrong_answers_are_incorrect_without_the_answer(ex):
    assert len(ex.wrong_answers) >= 2, "give at least two typical wrong answers"
    words = answer_words(ex)
    for source in ex.wrong_answers:
        result = ex.check_source(source)
        assert result.status == "incorrect", (source, result)
        assert result.message and "\n" not in result.message
        assert "Traceback" not in result.message
        message = result.message.split(" is not one of the options ")[0]  # lists them all
        for word in words:
            assert word not in message, (source, result.message, word)


@pytest.mark.parametrize("ex", EXERCISES, ids=IDS)
def test_hints_and_solution(ex, capsys):
    assert len(ex.hints) >= 2
    ex.hint()
    ex.hint(2)
    ex.hint(99)
    ex.hint(0)
    out = capsys.readouterr().out
    assert f"Hint 1/{len(ex.hints)}" in out and "use 1.." in out
    ex.solution()
    assert ex.id in capsys.readouterr().out


def test_lookup_by_id_and_unknown_ids():
    assert exercise("01.1").id == "01.1"
    assert exercise(" 01.1 ").id == "01.1"
    with pytest.raises(UnknownExercise, match="known: 00.1"):
        exercise("99.9")


def test_check_reads_the_bound_namespace():
    ns = {"sigma": ...}
    bind(ns)
    assert exercise("01.4").check().status == "not attempted"
    ns["sigma"] = 4 / 6
    assert exercise("01.4").check().status == "correct"
    ns["sigma"] = 0.6
    assert exercise("01.4").check().status == "incorrect"
    assert exercise("01.4").check(4 / 6).status == "correct"  # an explicit value wins


def test_a_student_function_that_raises_or_loops_over_wrong_types_is_one_line():
    ex = exercise("01.3")
    for source in ("def matches(c, m):\n    raise RuntimeError('oops')\n",
                   "def matches(c, m):\n    return int(c) > 1\n",
                   "matches = 3", "matches = None", "1/0"):
        result = ex.check_source(source)
        assert result.status in ("incorrect", "not attempted"), result
        assert "\n" not in result.message


def test_an_endless_loop_in_a_student_function_is_stopped(monkeypatch):
    from dhlcs_edu.teaching.exercises import core

    monkeypatch.setattr(core, "CALL_SECONDS", 0.2)
    result = exercise("01.3").check_source("def matches(c, m):\n    while True:\n        pass\n")
    assert result.status == "incorrect"
    assert "did not finish within 0.2 s" in result.message and "endless loop" in result.message
    assert exercise("01.3").check_source(exercise("01.3").solution_code).status == "correct"


def test_bad_rule_symbols_and_lengths_are_explained():
    ex = exercise("01.2")
    assert "invalid condition symbol 'x'" in ex.check("1x#0").message
    assert "wrong length" in ex.check("1#0").message
    assert "matches too much" in ex.check("####").message
    assert "expected a rule" in ex.check(["1##0", 3]).message


def test_value_checks_name_the_kind_of_mistake():
    ex = ValueExercise(id="99.1", title="t", var="x", hints=["a", "b"], solution_code="x = 18",
                       wrong_answers=[], expected=lambda: 18.0,
                       mistakes=[(lambda e: e / 0.45, "you forgot C_bid")])
    assert ex.check(18.0).status == "correct"
    assert ex.check(40.0).message == "you forgot C_bid"
    assert "factor of 10" in ex.check(180).message
    assert "factor of 100" in ex.check(0.18).message
    assert "wrong sign" in ex.check(-18).message
    assert "expected a number, got a str" in ex.check("18").message
    assert "a bool" in ex.check(True).message
    assert "finite" in ex.check(float("nan")).message


def test_stub_detection():
    def stub(a):
        """doc"""
        ...

    def passing(a):
        pass

    def constant(a):
        return "yes"

    def real(a):
        return a

    assert is_stub(stub) and is_stub(passing)
    assert not is_stub(constant) and not is_stub(real)


def test_results_show_as_one_line():
    r = Result("01.1", "incorrect", "too large")
    assert str(r) == "[01.1] Not yet: too large"
    assert re.search(r"too large", r._repr_html_())


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

ANYTHING = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=12)
    | st.sampled_from(["1#0", "##;##:11", "1x", "0:0", "...", "coin flip"]),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=3), inner,
                                                                  max_size=3),
    max_leaves=8)


@settings(max_examples=25, deadline=None)
@given(value=ANYTHING)
@pytest.mark.parametrize("ex", EXERCISES, ids=IDS)
def test_any_value_gets_one_line_never_an_exception(ex, value):
    result = ex.evaluate({ex.var: value})
    assert result.status in ("correct", "incorrect", "not attempted", "for review")
    if ex.kind == "explain":
        assert result.status != "correct"
    assert "\n" not in result.message and "Traceback" not in result.message
    assert "bug in dhlcs-edu" not in result.message, result.message


# -- answers in words: never "correct", the statements judged exactly ------------------------
EXPLAIN = [e for e in EXERCISES if isinstance(e, ExplainExercise)]
EXPLAIN_IDS = [e.id for e in EXPLAIN]

ISSUE_SENTENCES = {
    "01.6": "The general rule always wins on 00;00 because it has the larger bid there",
    "03.6": "Tax_life should be large so that exceptions die quickly",
    "04.6": "My own cat sat on the keyboard, syntax error",
    "05.5": "Crowding replaces the strongest similar rule",
    "07.6": "As printed, E divides the mean specificity by nclassifier = 164, so only all-# "
            "rules pass; A's fraction is 1, so every matching rule passes and A is the "
            "baseline. The intended readings are a typesetting slip kept apart by the kit.",
    "09.5": "The windowed curve is drawn so that the plot looks nicer",
    "10.4": "the luck of the seed does not cancel, it adds up",
}


def test_every_explain_exercise_has_statements_with_wrong_ones_and_a_rubric():
    assert len(EXPLAIN) == 10
    for ex in EXPLAIN:
        truths = [truth for _, truth, _ in ex.statements]
        assert len(truths) >= 4 and any(truths) and not all(truths), ex.id
        assert len(ex.rubric) >= 2, ex.id
        assert all(why.strip() for _, _, why in ex.statements), ex.id


@pytest.mark.parametrize("ex", EXPLAIN, ids=EXPLAIN_IDS)
def test_no_text_is_ever_correct(ex):
    """The issue's wrong sentences, a bare list of the hint keywords, the model answer:
    with the right statements "for review", with no statements or wrong ones "incorrect"."""
    keywords = " ".join(w for accepted, _ in ex.points for w in accepted)
    texts = [ISSUE_SENTENCES.get(ex.id, "it is fine"), keywords, ex.explanation]
    for text in texts:
        right = ex.check({"true": ex.true_letters, "why": text})
        assert right.status == "for review", right
        assert "Correct" not in str(right) and "\n" not in right.message
        assert ex.check(text).status == "incorrect"  # the statements are missing
        wrong = [chr(65 + i) for i, (_, truth, _) in enumerate(ex.statements) if not truth]
        assert ex.check({"true": ex.true_letters + wrong[:1], "why": text}).status == \
            "incorrect"


@pytest.mark.parametrize("ex", EXPLAIN, ids=EXPLAIN_IDS)
def test_each_statement_is_judged_exactly(ex):
    """Flip each statement of the right set: "incorrect", naming a statement; other
    spellings of the right letters are accepted."""
    right = ex.true_letters
    for i in range(len(ex.statements)):
        letter = chr(65 + i)
        flipped = [x for x in right if x != letter] if letter in right else right + [letter]
        result = ex.check({"true": flipped, "why": "some text of my own"})
        assert result.status == "incorrect", (letter, result)
        assert f"statement {letter}" in result.message
    for spelling in (" ".join(right).lower(), "".join(right), tuple(right), set(right)):
        assert ex.check({"true": spelling, "why": "my own words"}).status == "for review"
    assert ex.check({"true": right, "why": "..."}).status == "incorrect"
    assert "now explain" in ex.check({"true": right, "why": "..."}).message
    assert ex.check({"true": ["Z"], "why": "x"}).message.startswith("'Z' under 'true'")


def test_keywords_give_hints_never_verdicts():
    ex = exercise("04.6")
    result = ex.check({"true": ex.true_letters, "why": "It pays its bid to itself."})
    assert result.status == "for review"
    assert "you have not mentioned: what does a repeated winner pay" in result.message
    assert "syntax" in ex.check({"true": ex.true_letters, "why": "syntax"}).message


@pytest.mark.parametrize("ex", EXPLAIN, ids=EXPLAIN_IDS)
def test_solution_shows_model_answer_rubric_and_statements(ex):
    text = ex.solution_text()
    assert ex.explanation.strip() in text and "[ ]" in text
    assert all(point in text for point in ex.rubric)
    assert str(ex.true_letters) in text


def test_for_review_is_its_own_status_everywhere():
    from dhlcs_edu.teaching.checking import STATUSES, ExerciseRow, NotebookReport, table
    from dhlcs_edu.teaching.exercises import FOR_REVIEW, OUTCOMES

    assert FOR_REVIEW == "for review" and FOR_REVIEW in OUTCOMES and FOR_REVIEW in STATUSES
    r = Result("07.6", FOR_REVIEW, "compare")
    assert str(r) == "[07.6] For review: compare" and not r.correct
    from pathlib import Path
    text = table([NotebookReport(Path("07_x.ipynb"), [ExerciseRow("07.6", FOR_REVIEW, "t")])])
    assert "0 correct" in text and "1 for review" in text


@settings(max_examples=60, deadline=None)
@given(text=st.text(max_size=200), letters=st.lists(st.sampled_from("ABCDEF"), max_size=6))
def test_explain_never_correct_for_any_text(text, letters):
    for ex in EXPLAIN:
        status = ex.evaluate({ex.var: {"true": letters, "why": text}}).status
        assert status != "correct"
        valid = set(letters) <= set("ABCDEFGH"[:len(ex.statements)])
        if valid and set(letters) == set(ex.true_letters) and text.strip() not in ("", "..."):
            assert status == "for review"


# -- numbers: the stated precision, judged as stated -------------------------------------------
VALUES = [e for e in EXERCISES if isinstance(e, ValueExercise)]
VALUE_IDS = [e.id for e in VALUES]


def _references(ex) -> list[float]:
    v = ex.expected()
    return [float(x) for x in (v if isinstance(v, list | tuple) else [v])]


def _as_answer(ex, values: list[float]):
    v = ex.expected()
    return values if isinstance(v, list | tuple) else values[0]


@pytest.mark.parametrize("ex", VALUES, ids=VALUE_IDS)
def test_every_value_exercise_states_its_precision(ex):
    assert ex.precision_text() in ex.starter
    assert ("exact" in ex.precision_text()) == ex.integer


@pytest.mark.parametrize("ex", VALUES, ids=VALUE_IDS)
def test_no_typical_mistake_passes_at_the_stated_precision(ex):
    for wrong, message in ex.mistakes:
        try:
            value = wrong(ex.expected())
        except (ArithmeticError, TypeError, ValueError):
            continue
        assert ex.check(value).status == "incorrect", (value, message)


@settings(max_examples=40, deadline=None)
@given(u=st.floats(-0.49, 0.49), k=st.integers(0, 7), out=st.floats(0.52, 4.0),
       side=st.sampled_from([-1, 1]))
@pytest.mark.parametrize("ex", VALUES, ids=VALUE_IDS)
def test_within_the_stated_precision_accepted_outside_rejected(ex, u, k, out, side):
    """Round the reference to the stated precision, move within half a unit of the last
    place: "correct"; move one element further than half a unit: not correct."""
    refs = _references(ex)
    if ex.integer:
        assert ex.check(_as_answer(ex, [int(r) for r in refs])).status == "correct"
        off = [int(r) for r in refs]
        off[k % len(off)] += side * max(1, int(out))
        assert ex.check(_as_answer(ex, off)).status == "incorrect"
        return
    inside, outside = [], list(refs)
    for r in refs:
        places = ex.places(r)
        inside.append(round(r, places) + u * 10.0 ** -places)
    assert ex.check(_as_answer(ex, inside)).status == "correct", inside
    i = k % len(refs)
    places = ex.places(refs[i])
    outside[i] = round(refs[i], places) + side * out * 10.0 ** -places
    assert ex.check(_as_answer(ex, outside)).status == "incorrect", outside


@pytest.mark.parametrize(("exercise_id", "answer"), [
    ("01.4", 0.67), ("01.4", 0.667), ("05.3", 0.91), ("05.3", 0.908), ("09.3", 0.19),
    ("09.3", 0.1875), ("10.3", [0.008, -0.001, 0.017]), ("10.3", [0.0078, -0.0013, 0.0169]),
    ("02.5", 0.86), ("07.4", 0.53), ("00.1", 0.45), ("09.4", [4096, 16])])
def test_right_answers_at_the_stated_precision_are_correct(exercise_id, answer):
    assert exercise(exercise_id).check(answer).status == "correct"


@pytest.mark.parametrize(("exercise_id", "answer", "words"), [
    ("09.4", [4097, 16], "off by one"), ("09.4", [16, 4096], "swapped?"),
    ("09.4", [12, 4], "input bits"), ("01.4", 0.7, "close: give more digits"),
    ("05.3", 0.9, "close: give more digits"), ("09.3", 0.18, "round (do not cut off)"),
    ("05.3", 0.904, "first-order"), ("10.3", [0.008, 0.001, 0.014], "z = 1.96"),
    ("10.3", [0.008, 0.001, 0.017], "wrong sign"), ("02.3", [5.625, 22.5], "swapped?"),
    ("10.3", [0.008, -0.022, 0.038], "unpaired")])
def test_close_swapped_and_typical_wrong_values_get_their_message(exercise_id, answer, words):
    result = exercise(exercise_id).check(answer)
    assert result.status == "incorrect" and words in result.message, result
    assert "too large" not in result.message and "too small" not in result.message


# -- ties: judged and shown as ties, never decided by a hidden seed ----------------------------
RULES = [e for e in EXERCISES if isinstance(e, RuleExercise)]


@pytest.mark.parametrize("ex", RULES, ids=[e.id for e in RULES])
def test_rule_sets_are_judged_the_same_in_every_order(ex):
    import random

    ns: dict = {}
    exec(ex.solution_code, ns)
    rules = ns[ex.var]
    if isinstance(rules, str):
        return
    for k in range(4):
        shuffled = list(rules)
        random.Random(k).shuffle(shuffled)
        assert ex.check(shuffled).status == "correct", shuffled
    for source in ex.wrong_answers:
        ns = {}
        try:
            exec(source, ns)
        except Exception:
            continue
        wrong = ns.get(ex.var)
        if isinstance(wrong, list) and all(isinstance(r, str) for r in wrong):
            assert ex.check(list(reversed(wrong))).status == "incorrect", wrong


def test_08_3_a_plain_bid_tie_is_a_tie_whichever_rule_comes_first():
    ex = exercise("08.3")
    exceptions = [f"{k:03b}1:{(k + 4) % 8:03b}1" for k in range(8)]
    for rules in (["####:0000"] + exceptions, exceptions + ["####:0000"]):
        result = ex.check(rules)
        assert result.status == "incorrect" and "a tie on 8 of the 16 messages" in result.message
        assert "50%" in result.message


def test_rule_shares_split_a_tie_and_the_explorer_says_tie():
    from dhlcs_edu.engine.params import Params
    from dhlcs_edu.teaching.lessons.matching import (
        FIG2_QUASI,
        SPECIFICITY_BIDS,
        answer_shares,
        coverage,
        render_rule_set,
        rule_shares,
    )

    plain = Params(ga_period=0)
    assert rule_shares(FIG2_QUASI, ["00", "00"], plain) == {0: 0.5, 1: 0.5}
    assert answer_shares(FIG2_QUASI, ["00", "00"], plain) == {"00": 0.5, "11": 0.5}
    assert rule_shares(FIG2_QUASI, ["00", "00"], Params(ga_period=0, **SPECIFICITY_BIDS)) == \
        {0: 1.0}
    assert rule_shares(["00;00:00"], ["01", "00"], plain) == {}
    assert coverage(FIG2_QUASI, False)[0][0] == "tie 00 50% | 11 50%"
    for order in (FIG2_QUASI, FIG2_QUASI[::-1]):
        view = render_rule_set("\n".join(order), "00", "00", False)
        assert "a tie" in view and "winner: rule" not in view
    assert "winner: rule 0" in render_rule_set("\n".join(FIG2_QUASI), "00", "00", True)
    with pytest.raises(ValueError, match="bid_noise"):
        rule_shares(FIG2_QUASI, ["00", "00"], Params(ga_period=0, bid_noise=0.1))


# -- messages that describe the error rightly ---------------------------------------------
def test_messages_name_the_real_mistake():
    ex = exercise("01.2")
    assert "matches the wrong messages" in ex.check("0##1").message  # not "too much"
    assert ex.check("1##0 ").status == "correct"                       # a stray space
    assert ":0" not in ex.check("1x#0").message
    assert "without ':'" in ex.check("1##0:1").message
    assert "has only 2 hints" in exercise("01.6").hint_text(3)
    assert "next cell" not in exercise("02.2").check("coin flip").message


@pytest.mark.parametrize("ex", RULES, ids=[e.id for e in RULES])
def test_flipping_any_bit_of_a_reference_rule_set_is_not_correct(ex):
    """Every 0/1 of every reference rule matters: flipped, the set is judged wrong."""
    ns: dict = {}
    exec(ex.solution_code, ns)
    value = ns[ex.var]
    rules = [value] if isinstance(value, str) else list(value)
    for i, rule in enumerate(rules):
        for k, symbol in enumerate(rule):
            if symbol not in "01":
                continue
            flipped = rule[:k] + ("1" if symbol == "0" else "0") + rule[k + 1:]
            answer = flipped if isinstance(value, str) else rules[:i] + [flipped] + rules[i + 1:]
            assert ex.check(answer).status == "incorrect", answer


def test_an_absolute_tolerance_is_stated_and_judged_as_stated():
    ex = ValueExercise(id="99.2", title="t", var="x", hints=["a", "b"], solution_code="x = 1",
                       wrong_answers=[], starter="x = ...  # p", expected=lambda: 0.8556,
                       tolerance=0.005)
    assert ex.starter.endswith("(within ±0.005)")
    assert ex.check(0.86).status == ex.check(0.851).status == "correct"
    assert "close" in ex.check(0.85).message and ex.check(0.8).message == "too small"


@pytest.mark.parametrize("exercise_id", ["07.2", "10.2"])
def test_typical_wrong_thresholds_get_a_specific_message(exercise_id):
    """Each shipped wrong function (except a missing return) is named for what it gets
    wrong, computed after the student's function ran; a right one is still right."""
    import numpy as np

    from dhlcs_edu.teaching.exercises import exercise

    ex = exercise(exercise_id)
    for source in ex.wrong_answers:
        namespace = {"np": np}
        exec(source, namespace)
        result = ex.evaluate({ex.var: namespace[ex.var]})
        assert result.status == "incorrect"
        if "return" in source:
            assert "which is not right: " in result.message, source
    namespace = {"np": np}
    exec(ex.solution_code, namespace)
    assert ex.evaluate({ex.var: namespace[ex.var]}).status == "correct"
