import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.engine.rules import match, parse_rule, parse_rules
from dhlcs_edu.engine.store import random_store, store_from_rules
from dhlcs_edu.errors import RuleSyntaxError
from dhlcs_edu.experiments import naive


def test_parse_simple_and_two_condition_rules():
    r = parse_rule("###000:0")
    assert r.conditions == ("###000",) and r.action == "0"
    r2 = parse_rule("00;00:00")
    assert r2.conditions == ("00", "00") and str(r2) == "00;00:00"
    assert parse_rule("##;##→11").action == "11"
    assert parse_rule("0#->1").action == "1"


def test_specificity_is_fraction_of_non_hash():
    assert parse_rule("###000:0").specificity == 0.5
    assert parse_rule("######:1").specificity == 0.0
    assert parse_rule("00;0#:1").specificity == 0.75


@pytest.mark.parametrize("text, line, column", [
    ("###00x:0", 1, 6),
    ("###000:2", 1, 8),
    ("###000", 1, 1),
    ("###000:0 ###00:1", 1, 10),
    ("###000:0\n  ##2000:1", 2, 5),
    ("00;00:00 00;0:00", 1, 10),
    ("###000:0 ###000:01", 1, 17),
])
def test_bad_rules_name_line_and_column(text, line, column):
    with pytest.raises(RuleSyntaxError) as err:
        parse_rules(text)
    assert (err.value.line, err.value.column) == (line, column)
    assert f"line {line}, column {column}" in str(err.value)


def test_empty_rule_text_is_an_error():
    with pytest.raises(ValueError, match="no rules"):
        parse_rules("   \n ")


def test_store_roundtrips_rule_text():
    rules = ["00;00:00", "##;##:11", "01;1#:10"]
    store = store_from_rules(rules, 50)
    assert store.texts() == rules
    assert store.split == (2, 2)
    assert store.n == 3 and (store.strength == 50).all()


condition = st.text(alphabet="01#", min_size=6, max_size=6)


@given(st.lists(condition, min_size=1, max_size=30), st.integers(0, 63))
def test_vectorised_matching_equals_naive_string_matching(conditions, message):
    store = store_from_rules([c + ":0" for c in conditions], 1.0)
    got = match(store.care, store.value, message)
    text = format(message, "06b")
    expected = [naive.matches(c, text) for c in conditions]
    assert got.tolist() == expected


@given(st.integers(0, 2**32 - 1), st.floats(0, 1))
def test_random_store_hash_probability_extremes(seed, p):
    rng = np.random.default_rng(seed)
    store = random_store(20, (4,), 2, p, 50.0, rng)
    if p == 0:
        assert not store.has_hash.any()
    if p == 1:
        assert store.has_hash.all() and (store.specificity == 0).all()
    assert store.symbols.shape == (20, 4) and store.actions.shape == (20, 2)
