"""Widget for notebook 08: place the robot and the object, drive a tick, hear the
trainer (:mod:`dhlcs_edu.teaching.lessons.robot_world` computes and renders the view).
"""

from __future__ import annotations

import ipywidgets as widgets

from dhlcs_edu.environments.robot.sensors import COMPASS
from dhlcs_edu.environments.robot.world import World
from dhlcs_edu.environments.robot.world.situations import PLACEMENTS, situation
from dhlcs_edu.teaching.lessons import text_table_html
from dhlcs_edu.teaching.lessons.robot_world import (
    message_html,
    on_grid,
    render_world,
    trainer_heading,
)
from dhlcs_edu.teaching.widgets import demo

__all__ = ["world_explorer",
           # re-exported: notebooks copied before the lessons split import them from here
           "message_html", "text_table_html"]


def world_explorer(name: str = "chasing") -> widgets.VBox:
    """Sliders for the robot's and the object's positions and the heading you would
    drive; buttons that drive one tick (your heading, or the trainer's). Shows the
    world, the 12-bit message in words and what the trainer says.

    Controls: ``robot_x``, ``robot_y``, ``object_x``, ``object_y``, ``drive``; plus
    ``box.situation`` (a dropdown of named situations), ``box.move`` and
    ``box.follow`` (buttons).
    """
    start = PLACEMENTS[name]
    slider = dict(continuous_update=False, step=0.5, style={"description_width": "initial"})
    controls = {
        "robot_x": widgets.FloatSlider(value=start["robot"][0], min=2, max=98,
                                       description="robot x", **slider),
        "robot_y": widgets.FloatSlider(value=start["robot"][1], min=2, max=58,
                                       description="robot y", **slider),
        "object_x": widgets.FloatSlider(value=start["object"][0], min=0, max=100,
                                        description="object x", **slider),
        "object_y": widgets.FloatSlider(value=start["object"][1], min=0, max=60,
                                        description="object y", **slider),
        "drive": widgets.Dropdown(options=[(f"{k} {COMPASS[k]}", k) for k in range(8)],
                                  value=0, description="your move"),
    }
    box = demo(controls, render_world)
    chooser = widgets.Dropdown(options=list(PLACEMENTS), value=name, description="situation")
    wide = widgets.Layout(width="auto")
    move = widgets.Button(description="drive one tick", icon="play", layout=wide)
    follow = widgets.Button(description="follow the trainer", icon="forward", layout=wide)

    def set_positions(world: World) -> None:
        rx, ry = on_grid(world.robot_position, lambda xy: situation(xy))
        ox, oy = on_grid(world.object_position,
                         lambda xy: situation((rx, ry), xy))
        values = {"robot_x": rx, "robot_y": ry, "object_x": ox, "object_y": oy}
        for key, value in values.items():
            controls[key].unobserve(box.refresh, names="value")
            controls[key].value = value
            controls[key].observe(box.refresh, names="value")
        box.refresh()

    def current() -> World | None:
        v = {k: w.value for k, w in controls.items()}
        try:
            return situation((v["robot_x"], v["robot_y"]), (v["object_x"], v["object_y"]))
        except ValueError:
            return None  # the view already says why

    def drive(heading: int) -> None:
        world = current()
        if world is not None:
            world.step(heading, True)
            set_positions(world)

    def on_follow(_=None) -> None:
        world = current()
        if world is not None:
            heading = trainer_heading(world)
            controls["drive"].unobserve(box.refresh, names="value")
            controls["drive"].value = heading
            controls["drive"].observe(box.refresh, names="value")
            drive(heading)

    def on_situation(change) -> None:
        named = PLACEMENTS[change["new"]]
        set_positions(situation(named["robot"], named["object"]))

    move.on_click(lambda _: drive(controls["drive"].value))
    follow.on_click(on_follow)
    chooser.observe(on_situation, names="value")
    box.children = (widgets.HBox([chooser, move, follow]), *box.children)
    box.situation, box.move, box.follow = chooser, move, follow
    return box
