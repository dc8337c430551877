"""Widgets for notebook 08: the robot world, the 12-bit message and the trainer.

The world, the detectors and the trainer do the work
(:func:`~dhlcs_edu.environments.robot.world.situations.situation`,
:func:`~dhlcs_edu.environments.robot.sensors.describe_message`,
:mod:`~dhlcs_edu.environments.robot.trainer`); the view lays them out.
"""

from __future__ import annotations

import dataclasses
import html
import math

import ipywidgets as widgets

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.sensors import COMPASS, describe_message, encode
from dhlcs_edu.environments.robot.world import World
from dhlcs_edu.environments.robot.world.situations import PLACEMENTS, situation
from dhlcs_edu.teaching.plots_robot import draw_world
from dhlcs_edu.teaching.widgets import demo


def text_table_html(header: list[str], rows: list[list[object]],
                    highlight: int | None = None) -> str:
    """A left-aligned table whose cells never wrap (rules, bit strings and sentences)."""
    def cell(tag: str, v: object) -> str:
        return (f'<{tag} style="padding:2px 6px; text-align:left; white-space:nowrap">'
                f"{html.escape(str(v))}</{tag}>")
    body = []
    for i, row in enumerate(rows):
        style = ' style="background:#dafbe1; font-weight:600"' if i == highlight else ""
        body.append(f"<tr{style}>" + "".join(cell("td", v) for v in row) + "</tr>")
    head = "".join(cell("th", h) for h in header)
    return (f'<div style="overflow-x:auto"><table style="border-collapse:collapse; '
            f'font-family:monospace"><tr>{head}</tr>{"".join(body)}</table></div>')


SLICE_COLOURS = ("#ddf4ff", "#fff8c5", "#ffebe9")
SLICE_NAMES = ("chase LCS (chasing / approaching)", "avoid LCS", "escape LCS")


def message_html(message: int) -> str:
    """The 12 bits in three coloured 4-bit slices, then one row per feature in words."""
    rows = describe_message(message)
    bits = format(message, "012b")
    spans = "".join(
        f'<span style="background:{SLICE_COLOURS[k // 4]}; padding:2px 3px; '
        f'font-size:1.3em">{b}</span>' for k, b in enumerate(bits))
    table = text_table_html(["bits", "read by", "value", "meaning"],
                       [[r["bits"], SLICE_NAMES[r["slice"]], r["value"], r["words"]]
                        for r in rows])
    return (f'<p style="font-family:monospace">message (bit 0 left): {spans}</p>{table}')


def trainer_html(world: World, drive: int) -> str:
    """What the trainer says about this moment, and how a move toward ``drive`` scores."""
    p = world.percept()
    move, behaviour = trainer.correct_move(p)
    heading = move >> 1
    off = trainer.octant_difference(drive, heading)
    verdict = ("right (exact)" if off == 0 else
               f"wrong: {off} octant{'s' * (off > 1)} off (the experiment judges the exact "
               f"heading; at the trainer's looser tolerance of {trainer.HEADING_TOLERANCE}, "
               "one octant off would count)" if off <= trainer.HEADING_TOLERANCE else
               f"wrong: {off} octants off")
    rows = []
    for b in trainer.PRIORITY:
        value, care = trainer.behaviour_target(b, p)
        target = (f"{format(value, '04b')}: head {COMPASS[value >> 1]}, active"
                  if care == trainer.ALL else "###0: not active (only the last bit is checked)")
        rows.append([b, "yes" if trainer.is_active(b, p) else "no", target])
    return (f"<p><b>Behaviour in control:</b> {trainer.activity(p)} "
            f"({html.escape(trainer.reason(p))}).<br>"
            f"<b>Trainer's correct move:</b> {format(move, '04b')} = heading {heading} "
            f"({COMPASS[heading]}), move.<br>"
            f"<b>A move toward {drive} ({COMPASS[drive]})</b> would be {verdict}.</p>"
            + text_table_html(["LCS", "active?", "its target output"], rows))


def render_world(robot_x: float, robot_y: float, object_x: float, object_y: float,
                 drive: int) -> tuple[str, object]:
    """The view of :func:`world_explorer`."""
    world = situation((robot_x, robot_y), (object_x, object_y))
    p = world.percept()
    message = encode(p)
    snap = world.snapshot()
    snap = dataclasses.replace(snap, robot=(*snap.robot[:2], drive * math.pi / 4,
                                            snap.robot[3]))
    correct = trainer.correct_move(p)[0] >> 1
    fig = draw_world(snap, {"trainer's correct move": correct, "your move": drive},
                     title=f"robot at ({robot_x:g}, {robot_y:g})")
    distances = (f"<p>distances: object {p.object_distance:.1f}, goal {p.goal_distance:.1f},"
                 f" lair {p.lair_distance:.1f}, nearest obstacle gap "
                 f"{p.obstacle_distance:.1f}</p>")
    return message_html(message) + distances + trainer_html(world, drive), fig


def on_grid(xy: tuple[float, float], valid) -> tuple[float, float]:
    """``xy`` on the sliders' 0.5 grid: the nearest grid point for which ``valid(point)``
    does not raise ValueError (a robot driven against an obstacle stops touching it, and
    plain rounding could put it inside: the explorer would then refuse every move)."""
    x, y = xy
    candidates = sorted(((math.floor(x * 2) + i) / 2, (math.floor(y * 2) + j) / 2)
                        for i in (-1, 0, 1, 2) for j in (-1, 0, 1, 2))
    candidates.sort(key=lambda p: (p[0] - x) ** 2 + (p[1] - y) ** 2)
    for point in candidates:
        try:
            valid(point)
        except ValueError:
            continue
        return point
    return round(x * 2) / 2, round(y * 2) / 2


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
            heading = trainer.correct_move(world.percept())[0] >> 1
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
