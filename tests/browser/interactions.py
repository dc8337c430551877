"""Per-notebook interactions: operate a control as a person would, expect the output to follow.

Each function gets the page and the notebook panel after Run All Cells, operates one or more
widgets (key presses or drags on a slider, clicks, Play) and asserts on what is visible. It
returns the element to centre in the notebook's screenshot.
"""

from __future__ import annotations

from collections.abc import Callable

from playwright.sync_api import Locator, Page

Interaction = Callable[[Page, Locator], Locator | None]

INTERACTIONS: dict[str, Interaction] = {}


def interaction(name: str) -> Callable[[Interaction], Interaction]:
    def register(function: Interaction) -> Interaction:
        INTERACTIONS[name] = function
        return function

    return register
