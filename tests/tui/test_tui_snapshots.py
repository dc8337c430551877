"""SVG snapshot tests of dhlcs-tui (pytest-textual-snapshot).

A paused app with a fixed seed, stepped by key presses, so the picture depends
on nothing but the code. After an intended change of the layout, review the
new pictures and refresh them with ``uv run pytest tests/tui/test_tui_snapshots.py
--snapshot-update``.
"""

from __future__ import annotations

import pytest
from dhlcs_tui.app import DhlcsApp
from dhlcs_tui.session import Session


def app(approach: str = "baseline", seed: int = 1, theme: str = "dark") -> DhlcsApp:
    return DhlcsApp(Session(approach=approach, seed=seed), paused=True, theme=theme)


def test_start_80x24(snap_compare):
    assert snap_compare(app(), terminal_size=(80, 24))


def test_after_steps_120x40(snap_compare):
    assert snap_compare(app("C", 1), press=["n"] * 12 + ["4"], terminal_size=(120, 40))


def test_help_screen_80x24(snap_compare):
    assert snap_compare(app(), press=["question_mark"], terminal_size=(80, 24))


def test_too_small(snap_compare):
    assert snap_compare(app(), terminal_size=(50, 15))


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
def test_cycle_view(snap_compare, size):
    assert snap_compare(app("C", 1), press=["n"] * 12 + ["5", "c"], terminal_size=size)


def test_cycle_view_mid_phase_120x40(snap_compare):
    assert snap_compare(app("C", 1), press=["n"] * 12 + ["c", "full_stop"] + ["full_stop"] * 4,
                        terminal_size=(120, 40))


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
def test_light_theme(snap_compare, size):
    assert snap_compare(app("C", 1, theme="light"), press=["n"] * 12, terminal_size=size)


def test_situation_menu_120x40(snap_compare):
    assert snap_compare(app(), press=["p"], terminal_size=(120, 40))
