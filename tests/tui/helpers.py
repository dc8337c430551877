"""Helpers of the dhlcs-tui tests: a paused app, what a widget or a screenshot shows, a
timer that never ticks. Every app test starts paused and is driven by key presses;
nothing waits on the clock."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from dhlcs_tui.app import DhlcsApp
from dhlcs_tui.session import Session
from textual.geometry import Region

SVG = "{http://www.w3.org/2000/svg}"


def paused_app(approach: str = "baseline", seed: int = 0, experiment=None, **kwargs) -> DhlcsApp:
    """The app on a fresh session of ``experiment`` (the default one if None), paused."""
    return DhlcsApp(Session(experiment, approach=approach, seed=seed), paused=True, **kwargs)


def screen_text(widget) -> list[str]:
    """What ``widget`` shows on screen, row by row (the compositor's own rendering)."""
    return [strip.text for strip in widget.render_lines(Region(0, 0, *widget.size))]


def svg_lines(svg: str) -> list[str]:
    """The rows of an SVG screenshot, top to bottom (parsing it checks it is well-formed)."""
    rows: dict[float, list[tuple[float, str]]] = {}
    for text in ET.fromstring(svg).iter(f"{SVG}text"):
        y, x = float(text.get("y", 0)), float(text.get("x", 0))
        rows.setdefault(y, []).append((x, "".join(text.itertext()).replace("\xa0", " ")))
    return ["".join(part for _, part in sorted(parts)) for _, parts in sorted(rows.items())]


def svg_text(svg: str) -> str:
    """The characters of an SVG screenshot, one line a row."""
    return "\n".join(svg_lines(svg))


class RecordingTimer:
    """Stands in for the app's Textual timer: records pause/resume, never ticks."""

    def __init__(self):
        self.calls = []

    def pause(self):
        self.calls.append("pause")

    def resume(self):
        self.calls.append("resume")

    def stop(self):
        self.calls.append("stop")


def view_text(app) -> str:
    """The cycle view's text, one line a row."""
    from dhlcs_tui.widgets import CycleView

    return "\n".join(line.plain for line in app.query_one(CycleView).lines())
