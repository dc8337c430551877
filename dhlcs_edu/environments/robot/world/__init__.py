"""The simulated world of the paper (section V), on pymunk, with no UI imports.

State flows one way: :class:`World` is stepped with an action, reports a
:class:`Percept` for the classifier systems and a :class:`Snapshot` for any
viewer; :func:`render_ascii` turns a snapshot into text.

>>> from dhlcs_edu.environments.robot.world import World, render_ascii
>>> world = World(seed=1)              # the default layout, layouts/default.toml
>>> world.step(heading=0, move=True)   # one control tick, driving east
>>> world.percept().goal_octant        # the goal lies east of the robot
0
>>> len(render_ascii(world.snapshot(), 120, 40))
40

Many worlds (a lockstep batch of robots) are sensed and stepped together by
:func:`percepts` and :func:`step_worlds`, with exactly the results of the single
calls.
"""

from dhlcs_edu.environments.robot.world.geometry import octant
from dhlcs_edu.environments.robot.world.layout import Layout, Zone, default_layout_path, load_layout
from dhlcs_edu.environments.robot.world.records import (
    EVENT_CAUGHT,
    EVENT_GOAL,
    EVENT_NONE,
    Percept,
    Snapshot,
)
from dhlcs_edu.environments.robot.world.render import LEGEND, render_ascii
from dhlcs_edu.environments.robot.world.world import World, move_of, percepts, step_worlds

__all__ = [
    "EVENT_CAUGHT",
    "EVENT_GOAL",
    "EVENT_NONE",
    "LEGEND",
    "Layout",
    "Percept",
    "Snapshot",
    "World",
    "Zone",
    "default_layout_path",
    "load_layout",
    "move_of",
    "octant",
    "percepts",
    "render_ascii",
    "step_worlds",
]
