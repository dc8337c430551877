"""Lesson of notebook 05: the genetic algorithm, one mate pair at a time.

Every draw is the engine's own (:mod:`dhlcs_edu.engine.ga`): the roulette is
``ga.roulette``, a GA event is ``ga.run_ga`` with ``matings=`` recording each
pair (:class:`~dhlcs_edu.engine.ga.Mating`). These functions only lay it out.
"""

from __future__ import annotations

import html

import numpy as np

from dhlcs_edu.engine import ga
from dhlcs_edu.engine.rules import parse_rules
from dhlcs_edu.engine.store import store_from_rules
from dhlcs_edu.errors import RuleSyntaxError
from dhlcs_edu.teaching.lessons import error_html, table_html
from dhlcs_edu.teaching.plots import PALETTE, new_figure

GA_RULES = ("###000:0", "##0#01:0", "#0##10:0", "0###11:0", "######:1",
            "0###11:1", "######:0", "1#1#1#:1", "##11##:0", "010101:1")
"""A 10-rule 6-multiplexer store: Goldberg's default hierarchy, its two monkey
wrenches and three other rules."""
GA_STRENGTHS = (13.8, 13.8, 13.8, 13.8, 22.8, 0.5, 1.0, 4.0, 2.0, 6.0)
"""Strengths near those the weighted-bid hierarchy reaches (course note 02, 2.3)."""


def selection_probabilities(strength) -> np.ndarray:
    """Roulette wheel: P(rule i is drawn) = S_i / ΣS (uniform if every S is 0)."""
    s = np.asarray(strength, dtype=float)
    return s / s.sum() if s.sum() > 0 else np.full(len(s), 1 / len(s))


def roulette_counts(strength, draws: int, seed: int = 0) -> np.ndarray:
    """How often each rule is drawn in ``draws`` spins of the engine's roulette."""
    picks = ga.roulette(np.asarray(strength, dtype=float), draws, np.random.default_rng(seed))
    return np.bincount(picks, minlength=len(strength))


def _strengths(text: str, n: int | None = None) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise ValueError(f"strengths {text!r}: give numbers separated by spaces") from None
    if not values:
        raise ValueError("give at least one strength")
    if any(v < 0 or not np.isfinite(v) for v in values):
        raise ValueError("a strength must be a finite number >= 0")
    if n is not None and len(values) != n:
        raise ValueError(f"{n} rules but {len(values)} strengths: give one strength per rule")
    return values


def render_roulette(strengths_text: str, draws: int, seed: int) -> tuple[str, object] | str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.ga.roulette_explorer`."""
    try:
        s = _strengths(strengths_text)
    except ValueError as err:
        return error_html(str(err))
    p = selection_probabilities(s)
    counts = roulette_counts(s, draws, seed)
    rows = [[i, f"{v:g}", f"{q:.3f}", f"{q * draws:.1f}", int(c)]
            for i, (v, q, c) in enumerate(zip(s, p, counts, strict=True))]
    fig, ax = new_figure()
    x = np.arange(len(s))
    ax.bar(x - 0.2, p, width=0.4, color=PALETTE[0], label="S_i / ΣS")
    ax.bar(x + 0.2, counts / draws, width=0.4, color=PALETTE[1],
           label=f"drawn, {draws} spins")
    ax.set_xticks(x, [str(i) for i in x])
    ax.set_xlabel("rule")
    ax.set_ylabel("share of the draws")
    ax.set_title("roulette-wheel selection on strength")
    ax.legend(fontsize=8)
    return (f"<p>ΣS = {sum(s):g}. Each spin draws rule i with probability S_i / ΣS "
            f"(<code>ga.roulette</code>, seed {seed}).</p>"
            + table_html(["rule", "S", "P(drawn)", "expected", "drawn"], rows), fig)


def genome_html(genome: np.ndarray, n_condition: int, site: int = 0,
                changed: np.ndarray | None = None, colour_from: int | None = None) -> str:
    """A genome as monospace rule text: a ``|`` at the crossover site, mutated
    positions in bold red, the part after the site in blue when ``colour_from``."""
    text = ga.genome_text(genome, n_condition).replace(":", "")
    out = []
    for i, ch in enumerate(text):
        if i == n_condition:
            out.append(":")
        if site and i == site:
            out.append('<span style="color:#57606a">|</span>')
        style = ""
        if colour_from is not None and site and i >= site:
            style = "color:#0969da;"
        if changed is not None and changed[i]:
            style = "color:#cf222e; font-weight:700; text-decoration:underline;"
        out.append(f'<span style="{style}">{html.escape(ch)}</span>' if style else ch)
    return f'<code style="font-size:110%">{"".join(out)}</code>'


def ga_event(rules, strength, seed: int, p_select: float, p_crossover: float,
             p_mutation: float, replacement: str = "crowding", crowding_factor: int = 3,
             crowding_subpop: int = 3):
    """One GA event of the engine on a store of ``rules`` with ``strength``:
    returns ``(store before, store after, matings)``."""
    store = store_from_rules(list(rules), 1.0)
    store.strength[:] = strength
    before = store.copy()
    matings: list[ga.Mating] = []
    ga.run_ga(store, np.random.default_rng(seed), p_select, p_crossover, p_mutation,
              replacement, crowding_factor, crowding_subpop, matings=matings)
    return before, store, matings


def mate_pairs(p_select: float, n_rules: int) -> int:
    """How many mate pairs a GA event forms: round(p_select · n) // 2 (``ga.run_ga``)."""
    return int(round(p_select * n_rules)) // 2


def render_ga_step(rules_text: str, strengths_text: str, seed: int, pair: int,
                   p_select: float, p_crossover: float, p_mutation: float,
                   replacement: str) -> str:
    """The view of :func:`~dhlcs_edu.teaching.widgets.ga.ga_step_explorer`:
    pair ``pair`` of one GA event."""
    try:
        rules = [str(r) for r in parse_rules(rules_text)]
    except RuleSyntaxError as err:
        return error_html(str(err))
    if len(parse_rules(rules[0])[0].conditions) != 1:
        return error_html("use one-condition rules here, such as ###000:0")
    try:
        strength = _strengths(strengths_text, len(rules))
    except ValueError as err:
        return error_html(str(err))
    before, _, matings = ga_event(rules, strength, seed, p_select, p_crossover,
                                      p_mutation, replacement)
    if not matings:
        return error_html(f"p_select = {p_select:g} selects round({p_select:g}·{len(rules)}) "
                          f"// 2 = 0 pairs: raise p_select")
    k = min(max(pair, 1), len(matings)) - 1
    m = matings[k]
    n_cond = before.condition_length
    width = n_cond + before.action_length
    parents = []
    for who, (index, genome) in enumerate(zip(m.parents, m.parent_genomes, strict=True)):
        parents.append(f"<tr><td>parent {who + 1}</td><td>rule {index}, S = "
                       f"{before.strength[index]:.3g}</td><td>"
                       f"{genome_html(genome, n_cond, m.site, colour_from=who)}</td></tr>")
    children = []
    for who in range(2):
        changed = m.children[who] != m.crossed[who]
        cands = ", ".join(f"{i} (sim {s})" for i, s in m.candidates[who]) or "the weakest rule"
        children.append(
            f"<tr><td>child {who + 1}</td><td>after crossover "
            f"{genome_html(m.crossed[who], n_cond, m.site, colour_from=who)}</td><td>after "
            f"mutation {genome_html(m.children[who], n_cond, changed=changed)} "
            f"({int(changed.sum())} mutated)</td><td>candidates: {cands} &rarr; replaces "
            f"<b>rule {m.replaced[who]}</b></td></tr>")
    site = (f"crossover at site {m.site} (after position {m.site - 1}; the tails swap)"
            if m.site else "no crossover this time (the children are copies)")
    now = {}
    for mm in matings[:k + 1]:
        for victim, child in zip(mm.replaced, mm.children, strict=True):
            now[victim] = f"{ga.genome_text(child, n_cond)} (S = {mm.strength:.3g})"
    rows = [[i, before.rule_text(i), f"{before.strength[i]:.3g}", now.get(i, "")]
            for i in range(before.n)]
    return (f"<p>GA event with seed {seed}: {len(matings)} mate pair(s) of {width}-symbol "
            f"genomes (condition + action). Pair <b>{k + 1}</b> of {len(matings)}: "
            f"{site}; the children get S = {m.strength:.3g}, the parents' mean.</p>"
            f'<table style="font-family:monospace">{"".join(parents)}</table>'
            f'<table style="font-family:monospace">{"".join(children)}</table>'
            "<p>The store before the event, and what replaced each rule by the end of "
            "this pair (a later pair may replace an earlier child):</p>"
            + table_html(["rule", "before", "S", "now"], rows))
