"""Widgets for notebook 05: the roulette wheel and one GA event, pair by pair
(:mod:`dhlcs_edu.teaching.lessons.ga` runs the engine's GA and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.engine import ga
from dhlcs_edu.teaching.lessons.ga import (
    GA_RULES,
    GA_STRENGTHS,
    ga_event,
    mate_pairs,
    render_ga_step,
    render_roulette,
    selection_probabilities,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["roulette_explorer", "ga_step_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "GA_RULES", "GA_STRENGTHS", "ga_event", "selection_probabilities"]


def roulette_explorer(strengths: tuple[float, ...] = (10, 5, 3, 1, 1), draws: int = 100,
                      seed: int = 0) -> widgets.VBox:
    """Type strengths, choose the number of spins and the seed; see the selection
    probabilities and what the engine's roulette actually drew.

    Controls: ``strengths_text``, ``draws``, ``seed``.
    """
    style = {"description_width": "initial"}
    controls = {
        "strengths_text": widgets.Text(value=" ".join(f"{v:g}" for v in strengths),
                                       description="strengths S", style=style),
        "draws": widgets.IntSlider(value=draws, min=1, max=2000, step=1, description="spins",
                                   continuous_update=False),
        "seed": widgets.IntSlider(value=seed, min=0, max=50, description="seed",
                                  continuous_update=False),
    }
    return demo(controls, render_roulette)


def ga_step_explorer(rules: tuple[str, ...] = GA_RULES,
                     strengths: tuple[float, ...] = GA_STRENGTHS, seed: int = 0,
                     p_select: float = 0.4, p_crossover: float = 1.0,
                     p_mutation: float = 0.05, replacement: str = "crowding"
                     ) -> widgets.VBox:
    """One GA event of the engine on a small store, one mate pair at a time: the
    parents and their offspring side by side, the crossover site, the mutated
    positions, the crowding candidates and whom each child replaces.

    Controls: ``rules_text``, ``strengths_text``, ``seed``, ``pair`` (and a
    ``next pair`` button that advances it), ``p_select``, ``p_crossover``,
    ``p_mutation``, ``replacement``.
    """
    slider = dict(continuous_update=False, style={"description_width": "initial"})
    controls = {
        "rules_text": widgets.Textarea(value=" ".join(rules), description="rules", rows=2,
                                       layout=widgets.Layout(width="560px")),
        "strengths_text": widgets.Text(value=" ".join(f"{s:g}" for s in strengths),
                                       description="strengths",
                                       layout=widgets.Layout(width="560px")),
        "seed": widgets.IntSlider(value=seed, min=0, max=99, description="seed", **slider),
        "pair": widgets.IntSlider(value=1, min=1, max=10, description="pair", **slider),
        "next": widgets.Button(description="next pair", icon="step-forward"),
        "p_select": widgets.FloatSlider(value=p_select, min=0.0, max=1.0, step=0.1,
                                        description="p_select", **slider),
        "p_crossover": widgets.FloatSlider(value=p_crossover, min=0.0, max=1.0, step=0.1,
                                           description="p_crossover", **slider),
        "p_mutation": widgets.FloatSlider(value=p_mutation, min=0.0, max=0.5, step=0.01,
                                          description="p_mutation", **slider),
        "replacement": widgets.Dropdown(options=list(ga.REPLACEMENTS), value=replacement,
                                        description="replacement"),
    }

    def advance(_):
        pair = controls["pair"]
        pair.value = pair.value + 1 if pair.value < pair.max else pair.min

    def render(**values):
        n_pairs = mate_pairs(values["p_select"], len(values["rules_text"].split()))
        controls["pair"].max = max(1, n_pairs)
        return render_ga_step(**values)

    controls["next"].on_click(advance)
    return demo(controls, render)
