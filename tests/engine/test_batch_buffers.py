"""The batch forms of the auction and the taxes against simple references: the winner
selection against the single run's, row by row; the tax rates against the schemes'
definitions (np.where over the masks); and the batch steps with buffers (``out``)
against the same steps without."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dhlcs_edu.engine import auction, cycle, taxes
from dhlcs_edu.engine.params import Params

shapes = st.tuples(st.integers(1, 9), st.integers(1, 9))
rates = st.floats(0.0, 1.0, allow_nan=False)


def _case(seed: int, shape: tuple[int, int], levels: int, p_admit: float):
    rng = np.random.default_rng(seed)
    # few bid levels: many ties; negative, zero and positive bids; some empty pools
    ebid = rng.integers(-levels, levels + 1, shape) / 2.0 if levels else rng.normal(0, 1, shape)
    admitted = rng.random(shape) < p_admit
    return ebid, admitted, rng.random(shape[0])


@settings(max_examples=300, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shape=shapes, levels=st.sampled_from([0, 1, 2, 5]),
       p_admit=st.sampled_from([0.0, 0.2, 0.5, 1.0]), buffered=st.booleans())
def test_batch_winners_equal_single_winners(seed, shape, levels, p_admit, buffered):
    ebid, admitted, u = _case(seed, shape, levels, p_admit)
    work = np.full(shape, np.nan) if buffered else None  # any contents
    got = auction.select_winners(ebid, admitted, u, work)
    assert got.tolist() == [auction.select_winner(e, a, x)
                            for e, a, x in zip(ebid, admitted, u, strict=True)]


def test_batch_winners_refuse_a_scratch_that_is_not_contiguous():
    ebid, admitted, u = _case(0, (4, 6), 2, 0.5)
    with pytest.raises(ValueError, match="work"):
        auction.select_winners(ebid, admitted, u, np.empty((6, 4)).T)


@settings(max_examples=300, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shape=shapes, tax_bid=rates, tax_life=rates,
       with_winner=st.booleans(), buffered=st.booleans())
def test_paper_rates_are_the_definition(seed, shape, tax_bid, tax_life, with_winner, buffered):
    rng = np.random.default_rng(seed)
    matched, admitted = rng.random(shape) < 0.5, rng.random(shape) < 0.5  # any masks
    winner = rng.random(shape) < 0.2 if with_winner else None
    taxed = admitted if winner is None else admitted & ~winner
    expected = np.where(matched, np.where(taxed, tax_bid, 0.0), tax_life)
    out = (np.full(shape, np.nan), np.full(shape, np.nan)) if buffered else (None, None)
    got = taxes.paper_rates(matched, admitted, winner, tax_bid, tax_life, *out)
    assert got.dtype == expected.dtype and got.tobytes() == expected.tobytes()


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shape=shapes, tax_bid=rates, tax_life=rates,
       buffered=st.booleans())
def test_goldberg_rates_are_the_definition(seed, shape, tax_bid, tax_life, buffered):
    matched = np.random.default_rng(seed).random(shape) < 0.5
    expected = np.where(matched, tax_life + tax_bid, tax_life)
    got = taxes.goldberg_rates(matched, tax_bid, tax_life,
                               np.full(shape, np.nan) if buffered else None)
    assert got.dtype == expected.dtype and got.tobytes() == expected.tobytes()


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shape=shapes, noisy=st.booleans(),
       scheme=st.sampled_from(["paper", "goldberg"]))
def test_batch_steps_with_buffers_equal_the_steps_without(seed, shape, noisy, scheme):
    rng = np.random.default_rng(seed)
    strength = np.round(rng.random(shape) * 4) * 10  # equal strengths: ties
    coefficient = rng.choice([0.1, 0.2], shape)
    admitted = rng.random(shape) < 0.5
    matched = admitted | (rng.random(shape) < 0.3)
    noise = rng.standard_normal(shape) if noisy else None
    u = rng.random(shape[0])

    def run(buffered: bool):
        s = strength.copy()
        buffers = [np.full(shape, np.nan) for _ in range(6)] if buffered else [None] * 6
        auction_out = tuple(buffers[:3]) if buffered else None
        a = cycle.auction_batch(coefficient, s, admitted, noise, 0.5, u, auction_out)
        r = cycle.tax_rates(matched, admitted, Params(tax_scheme=scheme), buffers[3],
                            buffers[4])
        t = cycle.taxation_batch(s, r, a.winners, scheme,
                                 (r, buffers[5]) if buffered else None)
        return a, t, s

    (a0, t0, s0), (a1, t1, s1) = run(False), run(True)
    assert a0.winners.of_run.tolist() == a1.winners.of_run.tolist()
    for x, y in ((a0.bids, a1.bids), (a0.effective_bids, a1.effective_bids),
                 (t0.rates, t1.rates), (t0.amounts, t1.amounts), (s0, s1)):
        assert x.tobytes() == y.tobytes()

