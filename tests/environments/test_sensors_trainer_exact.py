"""The written-out encoder and the memoised correct move are their definitions."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.sensors import (
    DEFAULT_ENCODING,
    FEATURES,
    encode,
    encode_all,
    encode_features,
    encoder,
)
from dhlcs_edu.environments.robot.world import Percept
from dhlcs_edu.errors import ParameterError

percepts = st.builds(
    Percept, object_octant=st.integers(0, 7), object_distance=st.floats(0, 200),
    object_visible=st.booleans(), goal_octant=st.integers(0, 7),
    goal_distance=st.floats(0, 200), nearest_obstacle_octant=st.integers(0, 7),
    obstacle_distance=st.floats(0, 200), too_close=st.booleans(),
    lair_octant=st.integers(0, 7), lair_distance=st.floats(0, 200),
    emergency=st.booleans())
encodings = st.lists(st.lists(st.sampled_from(sorted(FEATURES)), min_size=1, max_size=3)
                     .map(tuple), min_size=1, max_size=4).map(tuple)


@given(percepts)
def test_the_default_message_is_feature_by_feature(p):
    message = encode(p)
    assert type(message) is int
    assert message == encode_features(p, DEFAULT_ENCODING)
    assert message == encode(p, [list(g) for g in DEFAULT_ENCODING])  # equal, not identical


@given(percepts, encodings)
def test_any_encoding_is_feature_by_feature(p, encoding):
    assert encode(p, encoding) == encoder(encoding)(p) == encode_features(p, encoding)


@given(st.lists(percepts, max_size=12), st.sampled_from([DEFAULT_ENCODING, (("lair_octant",),)]))
def test_encode_all_is_encode_of_each(ps, encoding):
    got = encode_all(ps, encoding)
    assert got.dtype == np.int64
    assert got.tolist() == [encode(p, encoding) for p in ps]


def test_an_unknown_feature_is_named():
    with pytest.raises(ParameterError, match="no_such_bit"):
        encoder((("no_such_bit",),))


@given(percepts)
def test_correct_move_is_the_behaviour_in_control(p):
    behaviour = trainer.in_control(trainer.PRIORITY, p)
    expected = trainer.move_code(trainer.heading(behaviour, p)), behaviour
    assert trainer.correct_move(p) == expected
    assert trainer.correct_move(p) == expected  # the memo answers the same


@given(percepts)
def test_situation_holds_the_target_octant(p):
    from dhlcs_edu.environments.robot.sensors import target_octant

    assert trainer.situation(p) == (p.emergency, p.too_close, p.lair_octant,
                                    p.nearest_obstacle_octant, target_octant(p))
