"""Lesson of notebook 01: ternary conditions, matching and specificity σ, and what
a rule set answers (Fig. 2).

All matching is done by the engine (:mod:`dhlcs_edu.engine.rules`,
:class:`~dhlcs_edu.engine.classifier_system.ClassifierSystem`); these
functions only ask it and lay the answer out. The exercises judge a student's
rule set with :func:`rule_shares`.
"""

from __future__ import annotations

import html

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.rules import encode_conditions, match, parse_rule, parse_rules
from dhlcs_edu.engine.store import store_from_rules
from dhlcs_edu.errors import RuleSyntaxError
from dhlcs_edu.teaching.lessons import error_html, table_html

FIG2_HOMOMORPHIC = ["00;00:00", "01;01:11", "10;10:11", "11;11:11"]
"""The paper's Fig. 2, non-hierarchical (homomorphic) set."""
FIG2_QUASI = ["00;00:00", "##;##:11"]
"""The paper's Fig. 2, hierarchical (quasi-homomorphic) set (the paper prints * for #)."""
SPECIFICITY_BIDS = {"bid_b1": 0.25, "bid_b2": 0.75}
"""Goldberg's specificity-weighted bid on σ (notebook 02 explains it)."""


def condition_matches(condition: str, message: str) -> bool:
    """Does the ternary ``condition`` match the bit string ``message``? (the engine's
    ``rules.match`` on a one-rule store). Raises ValueError for bad input."""
    rule = parse_rule(condition + ":0") if ":" not in condition else parse_rule(condition)
    if set(message) - {"0", "1"} or not message:
        raise ValueError(f"message = {message!r}: must be a non-empty string of 0 and 1")
    if len(message) != len(rule.condition):
        raise ValueError(f"message = {message!r}: has {len(message)} bits, the condition "
                         f"{rule.condition!r} has {len(rule.condition)} symbols")
    store = store_from_rules([rule], 1.0)
    return bool(match(store.care, store.value, int(message, 2))[0])


def _position_rows(condition: str, message: str) -> list[list[str]]:
    rows = []
    for i, (c, m) in enumerate(zip(condition, message, strict=True)):
        verdict = "any bit" if c == "#" else ("same" if c == m else "DIFFERENT")
        rows.append([str(i), c, m, verdict])
    return rows


def render_matching(condition: str, message: str) -> str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.matching.matching_explorer`:
    position by position, then the verdict."""
    try:
        rule = parse_rule(condition.strip() + ":0")
    except RuleSyntaxError as err:
        return error_html(f"condition {condition!r}: {err.reason}")
    cond = rule.condition
    if len(cond) != len(message):
        return error_html(f"the condition has {len(cond)} symbols but the message has "
                          f"{len(message)} bits: make them the same length")
    store = store_from_rules([rule], 1.0)
    care, value = encode_conditions(store.symbols)
    ok = bool(match(care, value, int(message, 2))[0])
    sigma = rule.specificity
    verdict = ("<b style='color:#1a7f37'>matches</b>" if ok
               else "<b style='color:#cf222e'>does not match</b>")
    n_specified = len(cond) - cond.count("#")
    return (table_html(["position", "condition", "message", "check"],
                       _position_rows(cond, message))
            + f"<p>condition <code>{html.escape(cond)}</code> {verdict} message "
              f"<code>{message}</code>. Specificity σ = {n_specified}/{len(cond)} = "
              f"{sigma:.3f}; it matches {2 ** cond.count('#')} of the {2 ** len(cond)} "
              f"possible messages.</p>")


def rule_shares(rules: list[str], messages, params: Params) -> dict[int, float]:
    """Rule index -> the share of the auctions it would win on ``messages``, for a fresh
    classifier system with ``rules`` (steps 1-4 of the engine's cycle); {} when no rule
    enters the matching pool. The highest bid wins; ``k`` rules tied at it each win
    1/k, since the engine breaks a tie with a seeded uniform draw, so no seed decides
    here. Exact only without bid noise (``bid_noise`` = 0; otherwise ValueError)."""
    if params.bid_noise > 0:
        raise ValueError(f"bid_noise = {params.bid_noise}: rule_shares needs 0 (with noise "
                         "every pool member can win; use auction.win_probabilities)")
    cs = ClassifierSystem(params, rules=rules, seed=0)
    cs.detectors(messages)
    cs.match()
    pool = cs.admission().pool
    if len(pool) == 0:
        return {}
    bids = cs.auction().bids
    best = max(float(bids[i]) for i in pool)
    tied = [int(i) for i in pool if float(bids[i]) == best]
    return {i: 1 / len(tied) for i in tied}


def answer_shares(rules: list[str], messages, params: Params) -> dict[str, float]:
    """Action (a bit string) -> the share of auctions whose winner takes it on
    ``messages`` (see :func:`rule_shares`); {} when nothing matches."""
    parsed = [parse_rule(r) for r in rules]
    shares: dict[str, float] = {}
    for i, share in rule_shares(rules, messages, params).items():
        action = parsed[i].action
        shares[action] = shares.get(action, 0.0) + share
    return shares


def system_answer(rules: list[str], messages, params: Params) -> str | None:
    """The action a fresh classifier system with ``rules`` takes on ``messages``: the
    auction's winner's (None when nothing matches), or ``"tie"`` when rules with
    different actions tie at the highest bid (no seed decides a tie here)."""
    shares = answer_shares(rules, messages, params)
    if not shares:
        return None
    return next(iter(shares)) if len(shares) == 1 else "tie"


def coverage(rules: list[str], bid_weights: bool = True) -> list[list[str]]:
    """For a two-condition rule set over 2-bit messages: the answer of the system
    (the auction's winner's action, "-" when nothing matches, or "11|00" when rules
    with different actions tie: each would win that share) for each pair of
    messages, as a 4 x 4 grid (rows: message 1, columns: message 2)."""
    params = Params(ga_period=0, **(SPECIFICITY_BIDS if bid_weights else {}))
    pairs = ("00", "01", "10", "11")
    return [[_cell(answer_shares(rules, [a, b], params)) for b in pairs] for a in pairs]


def _cell(shares: dict[str, float]) -> str:
    if not shares:
        return "-"
    if len(shares) == 1:
        return next(iter(shares))
    return "tie " + " | ".join(f"{a} {s:.0%}" for a, s in shares.items())


def render_rule_set(rules_text: str, message1: str, message2: str,
                    specificity_bids: bool = True) -> str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.matching.rule_set_explorer`."""
    try:
        rules = [str(r) for r in parse_rules(rules_text)]
    except RuleSyntaxError as err:
        return error_html(str(err))
    lengths = tuple(map(len, parse_rule(rules[0]).conditions))
    if lengths != (2, 2):
        return error_html(f"these rules have conditions of lengths {lengths}; this explorer "
                          "needs two 2-bit conditions such as 00;00:00")
    params = Params(ga_period=0, **(SPECIFICITY_BIDS if specificity_bids else {}))
    cs = ClassifierSystem(params, rules=rules, seed=0)
    trace = cs.step([message1, message2])
    matched = set(trace.matched.tolist())
    bids = dict(zip(trace.admitted.tolist(), trace.bids.tolist(), strict=True))
    shares = rule_shares(rules, [message1, message2], params)
    rows = [[i, r, f"{parse_rule(r).specificity:.2f}", "yes" if i in matched else "no",
             f"{bids[i]:.2f}" if i in bids else "",
             f"{shares[i]:.0%}" if i in shares else ""] for i, r in enumerate(rules)]
    winner = next(iter(shares)) if len(shares) == 1 else None
    if winner is not None:
        answer = (f"winner: rule {winner} <code>{html.escape(rules[winner])}</code>, "
                  f"action <b>{parse_rule(rules[winner]).action}</b>")
    elif shares:
        answer = ("<b>a tie</b>: rules " + ", ".join(str(i) for i in shares)
                  + " bid the same, so each wins "
                  + f"{next(iter(shares.values())):.0%} of the auctions (the engine draws "
                  "lots); the action is " + " or ".join(
                      sorted({f"<b>{parse_rule(rules[i]).action}</b>" for i in shares})))
    else:
        answer = "no rule matches"
    grid = coverage(rules, specificity_bids)
    grid_rows = [[m1] + row for m1, row in zip(("00", "01", "10", "11"), grid, strict=True)]
    return (f"<p>message list: <code>{message1};{message2}</code></p>"
            + table_html(["rule", "text", "σ", "matches", "bid", "wins"], rows,
                         highlight=winner)
            + f"<p>{answer}</p><p>The system's answer for every message pair "
              "(rows: message 1, columns: message 2; - = nothing matches; a tie shows "
              "each action's share):</p>"
            + table_html(["m1 \\ m2", "00", "01", "10", "11"], grid_rows))
