"""Widget for notebook 04: the chain A → B → C episode by episode
(:mod:`dhlcs_edu.teaching.lessons.bucket_brigade` computes and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons.bucket_brigade import (
    CHAIN,
    chain_history,
    render_chain,
    self_payment_run,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["bucket_brigade_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "CHAIN", "chain_history", "self_payment_run"]


def bucket_brigade_explorer(episodes: int = 30) -> widgets.VBox:
    """The chain A → B → C over the episodes: an ``episode`` slider with a Play button
    (``widgets.link``), the reward, C_bid and the bucket brigade on or off.

    Controls: ``episode``, ``episodes``, ``reward``, ``c_bid``, ``bucket_brigade``;
    ``box.play`` drives ``episode``.
    """
    style = dict(continuous_update=False, style={"description_width": "initial"})
    episode = widgets.IntSlider(value=episodes, min=0, max=episodes, description="episode",
                                **style)
    play = widgets.Play(value=episodes, min=0, max=episodes, interval=300)
    widgets.link((play, "value"), (episode, "value"))
    count = widgets.IntSlider(value=episodes, min=5, max=200, description="episodes", **style)

    def follow(change):
        episode.max = play.max = change["new"]

    count.observe(follow, names="value")
    controls = {
        "episode": episode, "episodes": count,
        "reward": widgets.FloatSlider(value=22.5, min=0, max=45, step=2.5,
                                      description="reward R", **style),
        "c_bid": widgets.FloatSlider(value=0.45, min=0.05, max=0.95, step=0.05,
                                     description="C_bid", **style),
        "bucket_brigade": widgets.Checkbox(value=True, description="bucket brigade",
                                           indent=False),
    }
    box = demo(controls, render_chain)
    box.children = (widgets.HBox([play, episode]), widgets.VBox(
        [c for c in controls.values() if c is not episode])) + box.children[1:]
    box.play = play
    return box
