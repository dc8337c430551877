"""Lesson of notebook 08: the robot world, the 12-bit message and the trainer.

The world, the detectors and the trainer do the work
(:func:`~dhlcs_edu.environments.robot.world.situations.situation`,
:func:`~dhlcs_edu.environments.robot.sensors.describe_message`,
:mod:`~dhlcs_edu.environments.robot.trainer`); the view lays them out.
"""

from __future__ import annotations

import dataclasses
import html
import math

from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.sensors import COMPASS, describe_message, encode
from dhlcs_edu.environments.robot.world import World
from dhlcs_edu.environments.robot.world.situations import situation
from dhlcs_edu.teaching.lessons import text_table_html
from dhlcs_edu.teaching.plots_robot import draw_world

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


def trainer_heading(world: World) -> int:
    """The heading octant (0..7) of the trainer's correct move in ``world`` now."""
    return trainer.correct_move(world.percept())[0] >> 1


def render_world(robot_x: float, robot_y: float, object_x: float, object_y: float,
                 drive: int) -> tuple[str, object]:
    """The view of :func:`~dhlcs_edu.teaching.widgets.robot_world.world_explorer`."""
    world = situation((robot_x, robot_y), (object_x, object_y))
    p = world.percept()
    message = encode(p)
    snap = world.snapshot()
    snap = dataclasses.replace(snap, robot=(*snap.robot[:2], drive * math.pi / 4,
                                            snap.robot[3]))
    correct = trainer_heading(world)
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
