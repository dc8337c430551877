"""Lesson of notebook 04: credit passed back along a chain of rules, and the
self-payment oddity of the bucket brigade.

The chain: every episode the environment sends the messages 00, 01, 10, 11. No rule
matches 00 (the episode's start: no winner, so the next winner pays nobody); the rules
A = ``01:1``, B = ``10:1`` and C = ``11:1`` each match one message and win it; only C's
move is rewarded. Under the bucket brigade B pays A and C pays B, so C's reward flows
back to A over the episodes. Everything is the engine's ``ClassifierSystem.step``.
"""

from __future__ import annotations

import numpy as np

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.teaching.lessons import error_html, table_html
from dhlcs_edu.teaching.plots import lines

CHAIN = {"A": "01:1", "B": "10:1", "C": "11:1"}
EPISODE = ("00", "01", "10", "11")
"""One episode's messages; only the last move (C's) is rewarded."""
MAX_EPISODES = 1000


def chain_params(reward: float = 22.5, c_bid: float = 0.45, initial_strength: float = 10.0,
                 bucket_brigade: bool = True) -> Params:
    """The chain's parameters: no taxes (so only bids and the reward move strength),
    no GA."""
    return Params(reward=reward, c_bid=c_bid, initial_strength=initial_strength,
                  bucket_brigade=bucket_brigade, tax_bid=0.0, tax_life=0.0, ga_period=0)


def chain_history(episodes: int = 30, params: Params | None = None) -> np.ndarray:
    """Strengths of A, B, C after 0, 1, ..., ``episodes`` episodes: shape (episodes + 1, 3)."""
    if not isinstance(episodes, int) or not 1 <= episodes <= MAX_EPISODES:
        raise ValueError(f"episodes = {episodes!r}: must be an integer in 1..{MAX_EPISODES}")
    cs = ClassifierSystem(params or chain_params(), rules=list(CHAIN.values()), seed=0)
    cs.record = False
    out = np.empty((episodes + 1, len(CHAIN)))
    out[0] = cs.store.strength
    for e in range(1, episodes + 1):
        for message in EPISODE:
            cs.step(message, judge=message == "11")
        out[e] = cs.store.strength
    return out


def render_chain(episode: int, episodes: int, reward: float, c_bid: float,
                 bucket_brigade: bool) -> tuple[str, object] | str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.bucket_brigade.bucket_brigade_explorer`."""
    try:
        history = chain_history(episodes, chain_params(reward, c_bid, 10.0, bucket_brigade))
    except ValueError as err:
        return error_html(str(err).splitlines()[0])
    episode = min(episode, episodes)
    rows = [[name, rule, f"{history[episode, k]:.3f}"] for k, (name, rule)
            in enumerate(CHAIN.items())]
    fig = lines({f"{n} ({r})": history[:, k] for k, (n, r) in enumerate(CHAIN.items())},
                title=f"bucket brigade {'on' if bucket_brigade else 'off'}: "
                      f"R = {reward:g}, C_bid = {c_bid:g}", xlabel="episode")
    fig.axes[0].axvline(episode, color="#57606a", lw=1)
    return (f"<p>after episode {episode} of {episodes}:</p>"
            + table_html(["rule", "text", "strength"], rows), fig)


def self_payment_run(cycles: int = 500, scheme: str = "paper") -> dict[str, np.ndarray]:
    """The oddity (course_notes/04_gaps_and_choices.md, section 4.3): two rules,
    ``#:1`` (strength 50) and ``0:0`` (strength 10). The message is always 0 and the
    right action is 0, but ``#:1`` outbids ``0:0`` every cycle and is always wrong.
    Under the bucket brigade it pays its bid to the previous winner: from the second
    cycle on, itself. Returns both strengths per cycle."""
    params = Params(tax_scheme=scheme, ga_period=0, bucket_brigade=True)
    cs = ClassifierSystem(params, rules=["#:1", "0:0"], seed=0)
    cs.store.strength[:] = [50.0, 10.0]
    cs.record = False
    out = np.empty((cycles + 1, 2))
    out[0] = cs.store.strength
    for t in range(1, cycles + 1):
        cs.step("0", judge=lambda action: action == 0)
        out[t] = cs.store.strength
    return {"#:1 (always wrong)": out[:, 0], "0:0 (would be right, never wins)": out[:, 1]}
