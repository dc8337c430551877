"""Hand-computed examples of every formula."""

import numpy as np
import pytest

from dhlcs_edu.engine import auction, clearinghouse, ga, taxes
from dhlcs_edu.engine.randomness import BLOCK, BlockStream
from dhlcs_edu.engine.store import store_from_rules


def test_paper_bid_is_c_bid_times_strength():
    coef = auction.bid_coefficient(np.array([0.0, 0.5, 1.0]), 0.45, 1.0, 0.0)
    assert auction.bids(coef, np.array([50.0, 50.0, 20.0])) == pytest.approx([22.5, 22.5, 9.0])


def test_specificity_weighted_bid():
    # Goldberg: 0.1 * (0.25 + 0.75 * 0.5) * 10 = 0.625
    coef = auction.bid_coefficient(np.array([0.5]), 0.1, 0.25, 0.75)
    assert auction.bids(coef, np.array([10.0]))[0] == pytest.approx(0.625)


def test_effective_bid_adds_scaled_noise():
    bid = np.array([1.0, 2.0])
    assert auction.effective_bids(bid, np.array([1.0, -2.0]), 0.5).tolist() == [1.5, 1.0]
    assert auction.effective_bids(bid, None, 0.5) is bid


def test_winner_is_highest_admitted_bid_and_ties_use_u():
    ebid = np.array([5.0, 9.0, 7.0, 9.0])
    admitted = np.array([True, False, True, True])
    assert auction.select_winner(ebid, admitted, 0.0) == 3
    tied = np.array([True, True, False, True])
    ebid = np.array([1.0, 1.0, 5.0, 1.0])
    assert [auction.select_winner(ebid, tied, u) for u in (0.0, 0.4, 0.99)] == [0, 1, 3]
    assert auction.select_winner(ebid, np.zeros(4, dtype=bool), 0.5) == -1


def test_batched_winner_selection_equals_single():
    rng = np.random.default_rng(0)
    ebid = rng.integers(0, 3, (50, 8)).astype(float)  # many ties
    admitted = rng.random((50, 8)) < 0.5
    u = rng.random(50)
    got = auction.select_winners(ebid, admitted, u)
    assert got.tolist() == [auction.select_winner(e, a, x) for e, a, x in zip(ebid, admitted, u,
                                                                             strict=True)]


def test_batched_winner_selection_without_ties_equals_single():
    """No ties (the path a noisy batch takes), negative bids and empty pools."""
    rng = np.random.default_rng(1)
    ebid = rng.normal(0, 1, (40, 12))
    admitted = rng.random((40, 12)) < 0.3
    admitted[[0, 7]] = False  # empty pools
    u = rng.random(40)
    got = auction.select_winners(ebid, admitted, u)
    assert got[0] == got[7] == -1
    assert got.tolist() == [auction.select_winner(e, a, x) for e, a, x in zip(ebid, admitted, u,
                                                                             strict=True)]


def test_paper_taxes():
    strength = np.array([100.0, 100.0, 100.0, 100.0])
    matched = np.array([True, True, True, False])
    admitted = np.array([True, True, False, False])  # rule 2 matched but was filtered out
    winner = np.array([True, False, False, False])
    rates = taxes.paper_rates(matched, admitted, winner, tax_bid=0.1, tax_life=0.01)
    assert rates.tolist() == [0.0, 0.1, 0.0, 0.01]
    paid = taxes.collect(strength, rates)
    assert paid.tolist() == [0.0, 10.0, 0.0, 1.0]
    assert strength.tolist() == [100.0, 90.0, 100.0, 99.0]


def test_goldberg_taxes():
    strength = np.array([100.0, 100.0, 100.0])
    matched = np.array([True, True, False])
    rates = taxes.goldberg_rates(matched, tax_bid=0.1, tax_life=0.01)
    assert rates == pytest.approx([0.11, 0.11, 0.01])
    taxes.collect(strength, rates)
    assert strength == pytest.approx([89.0, 89.0, 99.0])


def test_clearinghouse_with_and_without_bucket_brigade():
    s = np.array([50.0, 40.0])
    assert clearinghouse.clear(s, winner=0, payment=22.5, previous_winner=1,
                               bucket_brigade=True) == 1
    assert s.tolist() == [27.5, 62.5]
    s = np.array([50.0, 40.0])
    assert clearinghouse.clear(s, 0, 22.5, 1, bucket_brigade=False) == -1
    assert s.tolist() == [27.5, 40.0]
    s = np.array([50.0, 40.0])
    assert clearinghouse.clear(s, 0, 22.5, -1, bucket_brigade=True) == -1
    assert s.tolist() == [27.5, 40.0]


def test_reward_and_punishment():
    s = np.array([10.0])
    assert clearinghouse.reinforce(s, 0, True, 5.0, 3.0) == 5.0 and s[0] == 15.0
    assert clearinghouse.reinforce(s, 0, False, 5.0, 3.0) == -3.0 and s[0] == 12.0
    assert clearinghouse.reinforce(s, 0, False, 5.0, 0.0) == 0.0 and s[0] == 12.0
    assert clearinghouse.reinforce(s, 0, False, 5.0, 100.0) == -12.0 and s[0] == 0.0


def test_crossover_swaps_tails():
    a, b = np.array([0, 0, 0, 0]), np.array([1, 1, 2, 1])
    c, d = ga.crossover(a, b, 2)
    assert c.tolist() == [0, 0, 2, 1] and d.tolist() == [1, 1, 0, 0]
    c, d = ga.crossover(a, b, 0)
    assert c.tolist() == a.tolist() and d.tolist() == b.tolist()


def test_mutation_changes_condition_to_another_symbol_and_flips_action():
    genome = np.array([0, 1, 2, 0, 1])  # 3 condition symbols + 2 action bits
    out = ga.mutate(genome, 3, 1.0, np.random.default_rng(0))
    assert all(o != g for o, g in zip(out[:3], genome[:3], strict=True))
    assert set(out[:3].tolist()) <= {0, 1, 2}
    assert out[3:].tolist() == [1, 0]
    assert ga.mutate(genome, 3, 0.0, np.random.default_rng(0)).tolist() == genome.tolist()


def test_mutation_reaches_both_other_symbols():
    rng = np.random.default_rng(0)
    seen = {int(ga.mutate(np.array([2]), 1, 1.0, rng)[0]) for _ in range(50)}
    assert seen == {0, 1}


def test_roulette_follows_strength():
    rng = np.random.default_rng(0)
    picks = ga.roulette(np.array([0.0, 1.0, 3.0]), 4000, rng)
    counts = np.bincount(picks, minlength=3)
    assert counts[0] == 0
    assert 0.7 < counts[2] / 4000 < 0.8
    assert len(set(ga.roulette(np.zeros(3), 100, rng).tolist())) == 3  # all zero -> uniform


def test_crowding_replaces_most_similar_weak_rule():
    genomes = np.array([[0, 0, 0, 0], [1, 1, 1, 1], [0, 0, 0, 1]])
    strength = np.array([1.0, 1.0, 100.0])
    child = np.array([1, 1, 1, 0])
    # subpopulation = everyone, so each trial's worst is rule 0 (the first weakest)...
    victim = ga.crowding_victim(genomes, strength, child, 3, 50, np.random.default_rng(0))
    assert victim in (0, 1) and strength[victim] == 1.0


def test_run_ga_offspring_strength_is_parent_mean_and_size_is_fixed():
    store = store_from_rules(["000:0", "111:1", "0#1:1", "##1:0"], 10.0)
    original = [10.0, 30.0, 20.0, 40.0]
    store.strength[:] = original
    births = ga.run_ga(store, np.random.default_rng(3), p_select=0.5, p_crossover=1.0,
                       p_mutation=0.0, replacement="weakest")
    assert len(births) == 2 and store.n == 4  # 0.5 * 4 parents = one mate pair
    a, b = births[0].parents
    assert births[0].strength == births[1].strength == (original[a] + original[b]) / 2
    assert 1 <= births[0].site <= 3
    assert births[0].replaced == 0  # the weakest (strength 10) goes first
    assert store.strength[births[0].replaced] == births[0].strength
    assert np.isclose(store.specificity, [1 - t.split(":")[0].count("#") / 3
                                          for t in store.texts()]).all()


def test_ga_is_deterministic_under_a_fixed_rng():
    def once():
        store = store_from_rules(["000:0", "111:1", "0#1:1", "##1:0", "1#0:1", "#1#:0"], 10.0)
        ga.run_ga(store, np.random.default_rng(42), 1.0, 0.5, 0.3)
        return store.texts(), store.strength.tolist()
    assert once() == once()


def test_block_stream_reads_equal_the_block_bit_for_bit():
    """next() gives the block's numbers (plain Python numbers for one draw per cycle) and
    next_scaled(f) gives f times next()'s rows, bit for bit, across block boundaries and
    after a restored state."""
    def streams(kind, width=0):
        return (BlockStream(np.random.default_rng(5), kind, width=width, high=64),
                BlockStream(np.random.default_rng(5), kind, width=width, high=64))

    for kind in ("uniform", "integers"):
        plain, reference = streams(kind)
        for _ in range(BLOCK + 3):
            got = plain.next()
            assert type(got) in (int, float)
            reference.next()
            assert got == reference.block[reference.position - 1]
    noise, reference = streams("normal", width=5)
    for _ in range(BLOCK + 3):
        got = noise.next_scaled(0.3)
        reference.next()
        expected = 0.3 * reference.block[reference.position - 1]
        assert got.tobytes() == expected.tobytes() and noise.position == reference.position
    saved = noise.state()
    restored = BlockStream(np.random.default_rng(99), "normal", width=5)
    restored.rng.bit_generator.state = saved["block_state"]
    restored.set_state(saved)
    assert restored.next_scaled(0.3).tobytes() == noise.next_scaled(0.3).tobytes()
