"""The parameters of one classifier system, named after the paper's symbols.

Every field says where its default comes from. Where the paper gives no
value, the docstring says so, what we use and why; ``course_notes`` explains
the same choices at more length.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from dhlcs_edu.engine.approaches import APPROACHES, X
from dhlcs_edu.engine.ga import REPLACEMENTS
from dhlcs_edu.engine.taxes import SCHEMES
from dhlcs_edu.errors import ParameterError, check_choice, check_int, check_probability

EMPTY_POOL = ("no_winner", "all_matched")
MAX_RULES = 1_000_000


@dataclass(frozen=True)
class Params:
    """Parameters of a :class:`~dhlcs_edu.engine.classifier_system.ClassifierSystem`."""

    n_rules: int = 164
    """nclassifier, the fixed size of the classifier store; paper: 164. Allowed:
    1..1,000,000 (a practical bound, so a typo cannot exhaust the memory)."""
    initial_strength: float = 50.0
    """Initial strength of every rule; paper: 50."""
    p_hash: float = 0.5
    """Probability that a random initial condition position is '#'. The paper gives
    no value; we use 0.5, Goldberg's SCS ``pgeneral``, so random rules start half general."""
    c_bid: float = 0.45
    """C_bid, the bid coefficient; paper: 0.45. Allowed: (0, 1]."""
    bid_b1: float = 1.0
    """b1 of the specificity-weighted bid C_bid·(b1 + b2·σ)·strength. The paper's bid
    is C_bid·strength, i.e. b1 = 1, b2 = 0."""
    bid_b2: float = 0.0
    """b2, the weight of σ (a fraction in [0, 1]) in the bid; paper: 0 (no weighting).
    Goldberg's 0.125 per specified position on 6 bits is 0.75 on σ."""
    bid_noise: float = 0.0
    """Standard deviation of the Gaussian noise on the effective bid (Goldberg's
    ``bidsigma``). The paper gives none; we use 0 so the auction is the paper's."""
    tax_scheme: str = "paper"
    """"paper": Tax_bid on the pool except the winner, Tax_life on non-matching rules;
    "goldberg": Tax_life on all, Tax_bid on all matching rules (SCS)."""
    tax_bid: float = 0.01
    """Tax_bid, a fraction of strength. The paper gives no value; we use 0.01,
    Goldberg's SCS ``bidtax``, small next to C_bid so bidding, not taxing, decides."""
    tax_life: float = 0.001
    """Tax_life, a fraction of strength. The paper gives no value; we use 0.001: a rule
    that never matches halves its strength in about 700 cycles (ln 2 / 0.001), so
    useless rules fade between GA events while rarely-needed exceptions survive."""
    bucket_brigade: bool = True
    """Pass the winner's payment to the previous cycle's winner (the paper's BBA)."""
    reward: float = 22.5
    """Reward paid to a winner whose move is correct. The paper gives no value; we use
    22.5 = C_bid × initial strength, so a rule that always wins and is always right
    keeps its initial strength of 50 (payment and reward break even)."""
    punishment: float = 0.0
    """Amount taken from a winner whose move is wrong. The paper mentions "penalties"
    but gives no value; we use 0 (reward only) as Goldberg's SCS does."""
    ga_period: int = 1000
    """Cycles between GA events; 0 turns the GA off. The paper gives no value; with
    p_select = 0.5 each event replaces half the store, so we run it rarely enough
    (about six times the store size) for strengths to settle in between."""
    p_select: float = 0.5
    """Proportion of the store selected as parents at each GA event; paper: 0.5."""
    p_crossover: float = 0.5
    """Probability of single-point crossover per mate pair; paper: 0.5."""
    p_mutation: float = 0.008
    """Probability of mutation per position; paper: 0.008."""
    replacement: str = "crowding"
    """"crowding" (De Jong, as Goldberg's SCS) or "weakest". The paper does not say;
    we use crowding because it keeps the niches a default hierarchy needs."""
    crowding_factor: int = 3
    """Crowding trials per offspring; Goldberg's SCS: 3."""
    crowding_subpop: int = 3
    """Size of each crowding subpopulation (worst of it is a candidate); SCS: 3."""
    approach: str = "baseline"
    """Matching-pool approach: "baseline", "A"–"E" as printed, or an "-intended" reading."""
    x: float = X
    """X of approaches C and D; paper: 1.25."""
    empty_pool: str = "no_winner"
    """What happens when nothing is admitted. The paper does not say. "no_winner"
    (default): no auction, no payment, no action, and the move counts as wrong: this
    shows each approach as printed. "all_matched": fall back to every matching rule."""
    covering: bool = False
    """Covering: when the matching pool is empty after admission, replace the weakest
    rule by a new one that matches the message (see :mod:`dhlcs_edu.engine.covering`).
    The paper gives no covering; we use False so the cycle is the paper's. Covering comes
    from Wilson's ZCS/XCS and Robertson & Riolo's create operator: without it an input no
    rule matches gets no winner and nothing is learned from it."""
    p_cover_hash: float = 0.33
    """Probability that a covered rule's condition position is '#' rather than the
    message's bit. The paper gives no value (it has no covering); we use 0.33, Wilson's
    P_# in ZCS and XCS, so a new rule generalises a little beyond the one message."""
    cover_below: float = 0.0
    """φ of Wilson's ZCS: covering also fires when the pool's total strength is below φ
    times the store's mean strength (a pool of rules that have all lost their strength
    by being wrong). The paper gives no value; we use 0 (only an empty pool is covered).
    ZCS uses 0.5. Allowed: [0, 1]."""

    def __post_init__(self) -> None:
        validate(self)

    def replace(self, **changes) -> Params:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


PARAM_NAMES = tuple(f.name for f in dataclasses.fields(Params))


def _check_number(name: str, value, lo: float, hi: float = math.inf, lo_open: bool = False,
                  allowed: str = "") -> None:
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise ParameterError(name, value, f"must be a number, not {type(value).__name__}"
                             + (f" ({allowed})" if allowed else ""))
    ok = math.isfinite(value) and (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        raise ParameterError(name, value, allowed)


def _check_int(name: str, value, lo: int) -> None:
    check_int(name, value, lo)


def validate(p: Params) -> None:
    """Raise :class:`ParameterError` naming the first bad parameter."""
    _check_int("n_rules", p.n_rules, 1)
    if p.n_rules > MAX_RULES:
        raise ParameterError("n_rules", p.n_rules, f"must be an integer in 1..{MAX_RULES:,}")
    _check_number("initial_strength", p.initial_strength, 0, lo_open=True,
                  allowed="must be a finite number > 0")
    for name in ("p_hash", "p_select", "p_crossover", "p_mutation"):
        check_probability(name, getattr(p, name))
    _check_number("c_bid", p.c_bid, 0, 1, lo_open=True, allowed="C_bid must lie in (0, 1]")
    for name in ("bid_b1", "bid_b2", "bid_noise", "reward", "punishment"):
        _check_number(name, getattr(p, name), 0, allowed="must be a finite number >= 0")
    if p.c_bid * (p.bid_b1 + p.bid_b2) > 1:
        raise ParameterError("bid_b1 + bid_b2", p.bid_b1 + p.bid_b2,
                             f"C_bid·(b1 + b2) must be <= 1 so no bid exceeds its strength "
                             f"(C_bid = {p.c_bid})")
    if p.bid_b1 + p.bid_b2 == 0:
        raise ParameterError("bid_b1 + bid_b2", 0, "at least one of b1, b2 must be > 0")
    for name in ("tax_bid", "tax_life"):
        _check_number(name, getattr(p, name), 0, 1, allowed="a tax rate must lie in [0, 1]")
    check_choice("tax_scheme", p.tax_scheme, SCHEMES)
    if p.tax_scheme == "goldberg":
        # the winner pays both taxes and then its (pre-tax) bid
        total = p.c_bid * (p.bid_b1 + p.bid_b2) + p.tax_bid + p.tax_life
        if total > 1:
            raise ParameterError("c_bid·(b1 + b2) + tax_bid + tax_life", round(total, 6),
                                 "must be <= 1 under the goldberg scheme, or a winner's "
                                 "strength could go negative")
    if not isinstance(p.bucket_brigade, bool):
        raise ParameterError("bucket_brigade", p.bucket_brigade, "must be true or false")
    _check_int("ga_period", p.ga_period, 0)
    check_choice("replacement", p.replacement, REPLACEMENTS)
    _check_int("crowding_factor", p.crowding_factor, 1)
    _check_int("crowding_subpop", p.crowding_subpop, 1)
    check_choice("approach", p.approach, list(APPROACHES))
    _check_number("x", p.x, 0, lo_open=True, allowed="X must be a finite number > 0")
    check_choice("empty_pool", p.empty_pool, EMPTY_POOL)
    if not isinstance(p.covering, bool):
        raise ParameterError("covering", p.covering, "must be true or false")
    check_probability("p_cover_hash", p.p_cover_hash)
    _check_number("cover_below", p.cover_below, 0, 1, allowed="φ must lie in [0, 1]")
