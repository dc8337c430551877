"""The simulated world of the paper (section V), on pymunk, with no UI imports.

State flows one way: :class:`World` is stepped with an action, reports a
:class:`Percept` for the classifier systems and a :class:`Snapshot` for any
viewer; :func:`render_ascii` turns a snapshot into text.
"""

from .geometry import octant
from .layout import Layout, Zone, default_layout_path, load_layout
from .records import EVENT_CAUGHT, EVENT_GOAL, EVENT_NONE, Percept, Snapshot
from .render import LEGEND, render_ascii
from .world import World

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
    "octant",
    "render_ascii",
]
