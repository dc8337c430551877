"""Covering's cheaper calls give exactly what the plain ones give: the same random numbers
with the generator left in the same state, the same rule, record and store."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import covering
from dhlcs_edu.engine.approaches import APPROACHES, BUILT_IN
from dhlcs_edu.engine.randomness import coin_flips, permutation_list
from dhlcs_edu.engine.rules import HASH, bits_to_str, symbols_to_str
from dhlcs_edu.engine.store import random_store


def _pair(seed: int, before: list[int]) -> tuple[np.random.Generator, np.random.Generator]:
    """Two generators in one state: after the draws ``before`` (an int8 fill of that
    length, or a scalar 32-bit draw for 0), which leave the buffered half of a 64-bit
    output in either state."""
    pair = np.random.default_rng(seed), np.random.default_rng(seed)
    for rng in pair:
        for n in before:
            if n == 0:
                rng.integers(0, 1 << 32, dtype=np.uint32)
            else:
                rng.integers(0, 2, size=n, dtype=np.int8)
    return pair


def _same_state(a: np.random.Generator, b: np.random.Generator) -> None:
    assert a.bit_generator.state == b.bit_generator.state
    assert a.integers(0, 1 << 32, size=3, dtype=np.uint32).tolist() == \
        b.integers(0, 1 << 32, size=3, dtype=np.uint32).tolist()
    assert a.random(2).tolist() == b.random(2).tolist()


@settings(max_examples=300, deadline=None)
@given(seed=st.integers(0, 2 ** 32), before=st.lists(st.integers(0, 9), max_size=4),
       n=st.integers(0, 40))
def test_coin_flips_are_numpys_int8_draws(seed, before, n):
    mine, numpys = _pair(seed, before)
    assert coin_flips(mine, n) == numpys.integers(0, 2, size=n, dtype=np.int8).tolist()
    _same_state(mine, numpys)


def test_coin_flips_refuse_a_negative_count_as_numpy_does():
    with pytest.raises(ValueError):
        coin_flips(np.random.default_rng(0), -1)


@settings(max_examples=300, deadline=None)
@given(seed=st.integers(0, 2 ** 32), before=st.lists(st.integers(0, 9), max_size=4),
       n=st.integers(0, 70))
def test_permutation_list_is_numpys_permutation(seed, before, n):
    mine, numpys = _pair(seed, before)
    assert permutation_list(mine, n) == numpys.permutation(n).tolist()
    _same_state(mine, numpys)


def _plain_cover(store, message, approach, x, p_cover_hash, rng):
    """Covering as first written: numpy's own draws, the σ arrays changed and the
    approach asked at every step, the whole store refreshed."""
    length = store.condition_length
    hashes = rng.random(length) < p_cover_hash
    bits = (message >> np.arange(length - 1, -1, -1)) & 1
    codes = np.where(hashes, HASH, bits).astype(np.int8)
    action = rng.integers(0, 2, size=store.action_length, dtype=np.int8)
    strength = float(store.strength.mean())
    victim = int(store.strength.argmin())
    order = rng.permutation(length)
    strengths = store.strength.copy()
    strengths[victim] = strength
    generalised = 0
    while True:
        spec, has_hash = store.specificity.copy(), store.has_hash.copy()
        specified = [k for k in order if codes[k] != HASH]
        spec[victim] = len(specified) / length
        has_hash[victim] = len(specified) < length
        ok, threshold = covering.admits(approach, spec, has_hash, x, victim, strengths)
        if ok or not specified:
            break
        codes[specified[0]] = HASH
        generalised += 1
    if not ok:
        return None, generalised, threshold
    store.symbols[victim], store.actions[victim] = codes, action
    store.strength[victim] = strength
    store.refresh()
    condition, parts = symbols_to_str(codes), []
    for n in store.split:
        parts.append(condition[:n])
        condition = condition[n:]
    action = bits_to_str(int(store.action_code[victim]), store.action_length)
    return victim, generalised, threshold, ";".join(parts) + ":" + action


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


APPROACH_NAMES = [*BUILT_IN, "copy of C", "copy of E", "dynamic"]


def _approach(name: str):
    if name in APPROACHES:
        return APPROACHES[name]
    if name == "dynamic":  # a student's admission function, reading the strengths
        return dataclasses.replace(APPROACHES["A"], name="dynamic", admission=lambda spec, h,
                                   matched, strength: spec <= strength / strength.max())
    return dataclasses.replace(APPROACHES[name[-1]], name=name)  # not remembered: asked


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 10_000), split=st.sampled_from([(4,), (4, 4), (3, 5), (1,)]),
       actions=st.integers(1, 9), p_hash=st.floats(0, 1), p_cover=st.sampled_from(
           [0.0, 0.33, 1.0]), name=st.sampled_from(APPROACH_NAMES), covers=st.integers(1, 6),
       before=st.lists(st.integers(0, 9), max_size=3))
def test_cover_is_the_plain_cover(seed, split, actions, p_hash, p_cover, name, covers,
                                  before):
    """Several covers in a row on one store (the memo filled as they go), each against
    the plain covering on a copy: the same record, store, σ histogram and stream."""
    rng = np.random.default_rng(seed)
    store = random_store(int(rng.integers(1, 30)), split, actions, p_hash, 50.0, rng)
    store.strength[:] = rng.random(store.n) * 100
    approach = _approach(name)
    mine, plain = _pair(seed + 1, before)
    for _ in range(covers):
        message = int(rng.integers(0, 1 << store.condition_length))
        other = store.copy()
        record = covering.cover(store, message, approach, 1.25, p_cover, mine)
        expected = _plain_cover(other, message, approach, 1.25, p_cover, plain)
        _same_state(*_pair_states(mine, plain))
        assert record.generalised == expected[1] and _same(record.threshold, expected[2])
        if expected[0] is None:
            assert record.replaced == -1 and record.rule is None and "refuses" in record.reason
            continue
        assert record.replaced == expected[0]
        assert record.strength == other.strength[expected[0]]
        assert record.rule == expected[3] == str(other.rule(expected[0]))
        assert store.rule_text(expected[0]) == expected[3]  # remembered or not
        for field in ("symbols", "actions", "strength", "care", "value", "action_code",
                      "specificity", "has_hash", "histogram"):
            a, b = getattr(store, field), getattr(other, field)
            assert np.array_equal(a, b) and np.asarray(a).dtype == np.asarray(b).dtype, field
        store.strength[int(rng.integers(store.n))] -= 10.0  # another weakest next time


def _pair_states(a: np.random.Generator, b: np.random.Generator):
    """Copies of two generators (checking them draws from them)."""
    copies = []
    for rng in (a, b):
        copy = np.random.default_rng()
        copy.bit_generator.state = rng.bit_generator.state
        copies.append(copy)
    return copies


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), lengths=st.sampled_from([(4,), (4, 4), (3, 5, 4)]),
       rows=st.lists(st.integers(0, 19), min_size=1, max_size=8))
def test_the_store_keeps_its_sigma_histogram(seed, lengths, rows):
    """One-row refreshes keep the σ histogram of a whole refresh (and of
    :func:`covering.histogram`), and leave the old arrays as they were."""
    rng = np.random.default_rng(seed)
    store = random_store(20, lengths, 3, 0.4, 50.0, rng)
    for row in rows:
        before = store.specificity
        copy = before.copy()
        store.symbols[row] = rng.integers(0, HASH + 1, size=store.condition_length)
        store.refresh(row)
        assert np.array_equal(before, copy)  # a record holding the old σ keeps it
        other = store.copy()
        assert store.histogram == other.histogram == covering.histogram(
            store.specificity, store.condition_length)
