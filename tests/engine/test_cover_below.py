"""Two small engine additions of issue 8: ZCS's φ (``cover_below``) and a per-cycle
reward amount (the robot's graded reward)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import covering
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.errors import ParameterError


def weak_pool(phi):
    cs = ClassifierSystem(Params(ga_period=0, covering=True, cover_below=phi),
                          rules=["1#:1", "#1:1", "00:0", "00:1"], seed=0)
    cs.store.strength[:] = [1.0, 1.0, 50.0, 50.0]   # pool for "11": total 2, mean 25.5
    return cs


def test_a_pool_below_phi_times_the_mean_strength_is_covered():
    trace = weak_pool(0.2).step("11")   # 2 < 0.2 * 25.5
    assert trace.cover is not None and trace.cover.replaced in (0, 1)
    assert trace.cover.rule.split(":")[0] in ("11", "1#", "#1", "##")


@pytest.mark.parametrize("phi", [0.0, 0.05])
def test_a_pool_above_phi_or_phi_zero_is_not(phi):
    assert weak_pool(phi).step("11").cover is None   # 2 >= 0.05 * 25.5


def test_cover_below_is_validated():
    with pytest.raises(ParameterError, match="cover_below = 1.5"):
        Params(cover_below=1.5)


def test_finish_pays_the_reward_it_is_given():
    cs = ClassifierSystem(Params(ga_period=0), rules=["##:1"], seed=0)
    cs.decide("10")
    before = float(cs.store.strength[0])
    trace = cs.finish(True, reward=7.5)
    assert trace.reward == 7.5
    assert cs.store.strength[0] == pytest.approx(before + 7.5)
    cs.decide("10")
    assert cs.finish(True).reward == Params().reward   # default: params.reward


@settings(max_examples=300, deadline=None)
@given(strength=st.lists(st.one_of(st.floats(-5, 200), st.sampled_from([0.0, -0.0, 1e-300])),
                         min_size=1, max_size=40),
       phi=st.sampled_from([0.05, 0.2, 0.5, 1.0]), data=st.data())
def test_needed_agrees_with_the_plain_formula(strength, phi, data):
    """The shortcut in covering.needed (a pool member alone holding φ·mean) gives the
    plain formula's answer, negative strengths and ties at the limit included."""
    s = np.array(strength)
    pool = np.array(sorted(data.draw(st.sets(st.integers(0, len(s) - 1), min_size=1))))
    plain = float(np.add.reduce(s[pool])) * len(s) < phi * float(np.add.reduce(s))
    assert covering.needed(pool, s, phi) == plain
