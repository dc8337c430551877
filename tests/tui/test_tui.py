"""dhlcs-tui: keys on a paused app, the world widget, layout at many sizes, the CLI.

Every app test starts paused and drives the app with key presses; nothing waits
on the clock. The wheel test lives in test_tui_wheel.py.
"""

from __future__ import annotations

import random
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from dhlcs_tui.app import MIN_HEIGHT, MIN_WIDTH, DhlcsApp, main
from dhlcs_tui.cli import FRAME_HEIGHT, FRAME_WIDTH
from dhlcs_tui.help_screen import HelpScreen
from dhlcs_tui.session import SPEEDS
from dhlcs_tui.widgets import HierarchyPanel, PerformancePlot, RuleTable, StatusBar, WorldView
from dhlcs_tui.widgets.performance_plot import LABEL_WIDTH
from dhlcs_tui.widgets.rule_table import rule_rows
from dhlcs_tui.widgets.world_view import unseen_object, with_heading_arrow
from rich.text import Text
from textual.widgets import Static

from dhlcs_edu.environments.robot.world import render_ascii
from dhlcs_edu.experiments.robot import RobotExperiment

from .helpers import RecordingTimer, paused_app, screen_text, svg_text


# -- layers -----------------------------------------------------------------------
def test_library_does_not_import_textual():
    code = ("import sys, dhlcs_edu.environments.robot.hierarchy, dhlcs_edu.experiments.robot, dhlcs_edu.environments.robot.world;"
            "print('textual' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


# -- keys on a paused app ---------------------------------------------------------
async def test_step_keys_advance_one_cycle_each():
    app = paused_app()
    async with app.run_test() as pilot:
        assert app.session.cycle == 0
        await pilot.press("n")
        assert app.session.cycle == 1
        await pilot.press("right", "n")
        assert app.session.cycle == 3
        assert not app.playing


async def test_space_toggles_play_and_the_timer():
    app = paused_app()
    async with app.run_test() as pilot:
        app.timer = RecordingTimer()   # no clock in this test: we call the tick ourselves
        await pilot.press("space")
        assert app.playing and app.timer.calls == ["resume"]
        await pilot.press("space")
        assert not app.playing and app.timer.calls == ["resume", "pause"]


async def test_each_tick_does_a_fixed_number_of_steps():
    app = paused_app()
    async with app.run_test() as pilot:
        app.timer = RecordingTimer()
        await pilot.press("plus", "plus")          # speed 5 steps per tick
        app.on_tick()
        app.on_tick()
        assert app.ticks == 2 and app.session.cycle == 2 * app.speed == 10


async def test_speed_keys_walk_the_speed_table_and_stop_at_the_ends():
    app = paused_app()
    async with app.run_test() as pilot:
        assert app.speed == SPEEDS[0]
        await pilot.press("plus")
        assert app.speed == SPEEDS[1]
        await pilot.press(*["plus"] * 10)
        assert app.speed == SPEEDS[-1]
        await pilot.press(*["minus"] * 10)
        assert app.speed == SPEEDS[0]


async def test_tick_does_speed_steps():
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("plus", "plus")  # 5 steps per tick
        app.on_tick()
        await pilot.pause()
        assert app.session.cycle == SPEEDS[2]


async def test_number_keys_select_an_lcs():
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("n")
        for key, name in zip("12345", app.session.node_names, strict=True):
            await pilot.press(key)
            assert app.session.node_names[app.selected] == name
            title = str(app.query_one("#rules-box").border_title)
            assert name in title
        assert app.selected == 4
        assert app.session.cycle == 1  # selecting does not step


async def test_a_cycles_the_approach_and_restarts_with_the_same_seed():
    app = paused_app(seed=7)
    async with app.run_test() as pilot:
        await pilot.press("n", "n")
        await pilot.press("a")
        assert app.session.approach == "A"
        assert app.session.cycle == 0 and app.session.seed == 7
        systems = app.session.controller.systems.values()
        assert {cs.params.approach for cs in systems} == {"A"}


async def test_r_resets_to_cycle_zero_and_the_same_world():
    app = paused_app(seed=3)
    async with app.run_test() as pilot:
        first = app.session.snapshot
        await pilot.press("n", "n", "n", "r")
        assert app.session.cycle == 0
        assert app.session.snapshot == first


async def test_q_quits():
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("q")
        assert not app.is_running
    assert app.return_code == 0


async def test_question_mark_opens_help_and_escape_closes_it():
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("question_mark")
        assert isinstance(app.screen, HelpScreen)
        text = str(app.screen.query_one("#help-text", Static).content)
        for panel in ("World", "Hierarchy", "Rules", "Performance", "Status"):
            assert panel in text
        await pilot.press("n")  # the help page is modal: the app's keys wait
        assert app.session.cycle == 0 and isinstance(app.screen, HelpScreen)
        await pilot.press("escape")
        assert not isinstance(app.screen, HelpScreen)
        await pilot.press("question_mark", "question_mark")  # ? closes it too
        assert not isinstance(app.screen, HelpScreen)


async def test_s_saves_an_svg_screenshot(tmp_path):
    app = paused_app(screenshot_dir=tmp_path / "shots")
    async with app.run_test() as pilot:
        await pilot.press("n", "s")
        notice = app.events.notice
    svgs = list((tmp_path / "shots").glob("*.svg"))
    assert len(svgs) == 1 and "<svg" in svgs[0].read_text()
    assert notice == f"saved {svgs[0]}"


async def test_s_saves_into_out_screenshots_by_default(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("s")
    assert len(list((tmp_path / "out" / "screenshots").glob("*.svg"))) == 1
    assert not list(tmp_path.glob("*.svg"))


# -- same trajectory as the library ---------------------------------------------
@pytest.mark.parametrize("approach, seed", [("baseline", 0), ("C", 5), ("E-intended", 2)])
async def test_app_run_equals_library_run(approach, seed):
    app = paused_app(approach, seed)
    async with app.run_test() as pilot:
        await pilot.press(*["n"] * 7)
        await pilot.press("plus", "plus")
        for _ in range(4):
            app.on_tick()  # 4 ticks of 5 steps
        await pilot.pause()
        shown = app.query_one(WorldView).snapshot
    controller = RobotExperiment().controller(approach, seed)
    for _ in range(27):
        record = controller.step()
    assert app.session.cycle == 27
    assert shown == record.snapshot
    assert shown.robot == record.snapshot.robot and shown.object == record.snapshot.object
    assert app.session.controller.performance.proportion == record.performance


# -- the world widget -------------------------------------------------------------
async def test_world_widget_lines_are_the_library_picture_and_only_changes_repaint():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()  # let the start-up resize redraw settle
        world = app.query_one(WorldView)
        width, height = world.size
        snap = app.session.snapshot
        before = unseen_object(with_heading_arrow(render_ascii(snap, width, height), snap), snap)
        assert [world.render_line(y).text for y in range(height)] == before
        await pilot.press("n")
        snap = app.session.snapshot
        after = unseen_object(with_heading_arrow(render_ascii(snap, width, height), snap), snap)
        assert [world.render_line(y).text for y in range(height)] == after
        changed = [y for y in range(height) if before[y] != after[y]]
        assert world.dirty_rows == changed and 0 < len(changed) < height
        assert world.render_line(height + 3).text == " " * width


async def test_emergency_is_unmistakable():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        gx, gy, _ = app.session.snapshot.goal
        app.session.controller.world.place_object(gx - 6, gy)
        app.show_state()
        await pilot.pause()
        assert app.session.snapshot.emergency
        assert app.query_one("#main").has_class("-emergency")
        assert "EMERGENCY" in str(app.query_one("#world-box").border_title)
        world = app.query_one(WorldView)
        assert "EMERGENCY" in world.render_line(0).text
        assert "." in "".join(world.lines)  # the hearing circle


async def test_rule_table_is_sorted_and_flags_pool_membership():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "n")
        name = app.session.node_names[0]
        cs = app.session.controller.systems[name]
        store = cs.store
        trace = app.session.record.traces[name]
        rows = rule_rows(app.session, name)
        assert len(rows) == store.n
        strengths = [float(text.split()[-2]) for text, _ in rows]
        assert strengths == sorted(strengths, reverse=True)
        for text, kind in rows:
            _, index, flags, *_, strength, sigma = text.split()
            i = int(index)
            assert (flags[0] == "d") == bool(store.has_hash[i]), text
            assert (flags[1] == "m") == bool(trace.matched_mask[i]), text
            assert (flags[2] == "p") == bool(trace.admitted_mask[i]), text
            assert float(sigma) == round(float(store.specificity[i]), 2), text
            assert float(strength) == round(float(store.strength[i]), 2), text
            assert ("▶" in text) == (kind == "fired") == (i == trace.winner), text
        kinds = [kind for _, kind in rows]
        assert kinds.count("fired") == 1
        assert kinds.count("admitted") + 1 == len(trace.admitted)
        table = app.query_one(RuleTable)
        fired = kinds.index("fired")
        table.scroll_to(y=fired, animate=False, immediate=True)
        await pilot.pause()
        assert "▶" in table.render_line(fired - table.scroll_offset.y).text
        shown = screen_text(table)
        assert [line.rstrip() for line in shown] == [
            text[:table.size.width].rstrip() for text, _ in
            rows[table.scroll_offset.y:table.scroll_offset.y + len(shown)]]


async def test_hierarchy_shows_levels_and_the_fired_rules():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n")
        text = app.query_one(HierarchyPanel).render().plain
        lines = text.splitlines()
        order = [next(i for i, ln in enumerate(lines) if f"] {name}" in ln)
                 for name in ("coordinator3", "coordinator2", "chase", "avoid", "escape")]
        assert order == sorted(order)  # top level first
        for name, trace in app.session.record.traces.items():
            if trace.winner >= 0:
                assert trace.winner_rule.replace(":", "→") in text, name
        assert "ACTION" in lines[0] and any("sensors: message" in ln for ln in lines)


# -- sizes ------------------------------------------------------------------------
@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
async def test_svg_screenshot_holds_every_panel(size, tmp_path):
    app = paused_app(screenshot_dir=tmp_path)
    async with app.run_test(size=size) as pilot:
        await pilot.press("n", "n", "s")
    (path,) = tmp_path.glob("*.svg")
    root = ET.parse(path).getroot()  # a well-formed SVG document
    assert root.tag.endswith("svg")
    text = "".join(root.itertext()).replace("\xa0", " ")
    for words in ("World", "Hierarchy", "[5] coordinator3", "[1] chase", "Rules of [1] chase",
                  "Perf", "eq.(1)", "PAUSED", "cycle 2", "approach baseline", "seed 0",
                  "Play", "Help", "Quit", "# wall", "caught 0 lost 0"):
        assert words in text, words


async def test_resize_tiny_and_huge_then_back():
    app = paused_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n")
        for size in [(1, 1), (20, 5), (MIN_WIDTH - 1, 30), (100, MIN_HEIGHT - 1)]:
            await pilot.resize_terminal(*size)
            await pilot.press("n")
            assert app.query_one("#too-small").display
            assert not app.query_one("#main").display
        for size in [(400, 150), (MIN_WIDTH, MIN_HEIGHT), (80, 24), (120, 40)]:
            await pilot.resize_terminal(*size)
            await pilot.press("n")
            assert not app.query_one("#too-small").display
            world = app.query_one(WorldView)
            assert len(world.lines) == world.size.height
        assert app.session.cycle == 9


async def test_a_burst_of_random_keys_does_not_crash():
    keys = ["n", "right", "plus", "minus", "1", "2", "3", "4", "5", "a", "r", "x", "left",
            "up", "down", "tab", "enter", "question_mark", "escape", "pageup", "home"]
    rng = random.Random(1)
    app = paused_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press(*[rng.choice(keys) for _ in range(60)])
        await pilot.resize_terminal(30, 10)
        await pilot.press(*[rng.choice(keys) for _ in range(20)])
        assert app.is_running


# -- command line -----------------------------------------------------------------
def script() -> str:
    return str(Path(sys.executable).with_name("dhlcs-tui"))


def test_frames_prints_ascii_frames():
    out = subprocess.run([script(), "--frames", "3", "--seed", "4", "--approach", "C"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    frames = out.stdout.split("\n\n")
    assert len(frames) == 3
    controller = RobotExperiment().controller("C", 4)
    for n, frame in enumerate(frames, start=1):
        record = controller.step()
        head, *picture = frame.strip("\n").split("\n")
        assert head.startswith(f"cycle {n} ") and "approach C" in head and "seed 4" in head
        assert picture == render_ascii(record.snapshot, FRAME_WIDTH, FRAME_HEIGHT)


def test_no_terminal_says_use_frames_and_exits_2():
    out = subprocess.run([script()], stdin=subprocess.DEVNULL, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2
    assert "--frames" in out.stderr and len(out.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("args, name", [
    (["--approach", "Z"], "approach"),
    (["--seed", "-1"], "seed"),
    (["--seed", "x"], "--seed"),
    (["--config", "no/such/file.toml"], "file.toml"),
    (["--fps", "0"], "--fps"),
    (["--speed", "3"], "--speed"),
    (["--frames", "0"], "--frames"),
    (["--bogus"], "--bogus"),
])
def test_bad_arguments_give_one_line_and_exit_2(args, name, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and name in err
    assert "Traceback" not in err and "usage" not in err


def test_config_file_is_used(tmp_path):
    config = tmp_path / "exp.toml"
    config.write_text('environment = "robot"\nvariants = ["D"]\nseeds = [11]\n')
    out = subprocess.run([script(), "--config", str(config), "--frames", "1"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "approach D" in out.stdout and "seed 11" in out.stdout


# -- plain pieces -----------------------------------------------------------------
def test_history_spans_the_whole_run_with_bounded_memory():
    from dhlcs_tui.session import History

    history = History(limit=8)
    for step in range(1, 101):
        history.record(step / 100, 0.5)
    assert len(history.samples) < 8 and history.stride == 16
    assert history.samples[-1][0] == 96 / 100  # the last multiple of the stride
    picked = history.resample(3)
    assert picked[0] == history.samples[0] and picked[-1] == history.samples[-1]


async def test_hierarchy_fits_its_box_at_80x24():
    app = paused_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n")
        box = app.query_one("#hierarchy-box")
        lines = app.query_one(HierarchyPanel).render().plain.splitlines()
        assert len(lines) <= box.content_size.height
        assert sum("] " in line for line in lines) == 5


# -- review fixes -------------------------------------------------------------------
@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
async def test_no_color_runs(size, monkeypatch):
    """NO_COLOR is read when the App is built; every panel must draw in monochrome."""
    monkeypatch.setenv("NO_COLOR", "1")
    app = paused_app()
    assert app.no_color
    async with app.run_test(size=size) as pilot:
        gx, gy, _ = app.session.snapshot.goal
        app.session.controller.world.place_object(gx - 6, gy)
        app.show_state()
        await pilot.pause()
        assert app.session.snapshot.emergency
        await pilot.press("n", "n", "4", "n")
        await pilot.resize_terminal(30, 10)
        await pilot.resize_terminal(*size)
        await pilot.press("n", "question_mark", "escape")
        assert app.is_running and app.session.cycle == 4


def test_a_crash_gives_a_nonzero_exit_status(monkeypatch, capsys):
    from dhlcs_tui import cli

    class Crashing(DhlcsApp):
        CSS_PATH = Path(cli.__file__).with_name("app.tcss")

        def on_mount(self) -> None:
            raise RuntimeError("boom")

        def run(self, **kwargs):
            return super().run(headless=True, size=(80, 24))

    monkeypatch.setattr(cli, "has_terminal", lambda: True)
    assert cli.run(["--paused"], Crashing) == 1
    captured = capsys.readouterr()
    assert "boom" in captured.err + captured.out


async def test_plot_resamples_after_too_small_and_back():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        app.advance(300)
        await pilot.pause()
        plot = app.query_one(PerformancePlot)
        assert len(plot.samples) == plot.size.width - LABEL_WIDTH
        await pilot.resize_terminal(30, 10)
        await pilot.pause()
        for size in [(120, 40), (200, 50), (80, 24)]:
            await pilot.resize_terminal(*size)
            await pilot.pause()
            assert plot.size.width > LABEL_WIDTH
            assert len(plot.samples) == plot.size.width - LABEL_WIDTH, size
            bars = screen_text(plot)[0][LABEL_WIDTH:]
            assert len(bars) == len(plot.samples)


@pytest.mark.parametrize("size", [(80, 24), (120, 40), (200, 60), (70, 22)])
async def test_emergency_does_not_resize_the_world_or_hide_titles(size):
    """Glitch: the banner covered the top border (World and Hierarchy titles) and was cut
    ("ESCAPE to") at 70 x 22; now the World title says it, in a form that fits."""
    app = paused_app(seed=3)
    async with app.run_test(size=size) as pilot:
        await pilot.pause()
        world = app.query_one(WorldView)
        before = world.size
        assert not app.session.snapshot.emergency
        gx, gy, _ = app.session.snapshot.goal
        app.session.controller.world.place_object(gx - 6, gy)
        app.show_state()
        await pilot.pause()
        assert app.session.snapshot.emergency
        text = svg_text(app.export_screenshot())
        assert "Hierarchy" in text and "EMERGENCY" in text
        title = str(app.query_one("#world-box").border_title)
        assert "EMERGENCY" in title and len(Text.from_markup(title)) <= world.size.width
        assert "ESCAPE to" not in text or "ESCAPE to the lair" in text
        assert world.size == before
        await pilot.press("r")
        assert not app.session.snapshot.emergency and world.size == before


async def test_compact_hierarchy_lines_fit_at_80x24():
    app = paused_app("C", 1)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press(*["n"] * 12)
        panel = app.query_one(HierarchyPanel)
        shown = screen_text(panel)
        assert not any("…" in line for line in shown)
        record = app.session.record
        for name, trace in record.traces.items():
            assert trace.winner >= 0
            head = next(i for i, line in enumerate(shown) if f"] {name} " in line)
            line = next(ln for ln in shown[head + 1:] if "▶" in ln)  # its pool line
            assert trace.winner_rule.replace(":", "→") in line, line
            assert f"→{trace.winner_strength:.2f}" in line, line  # S after the cycle
            assert f"b{trace.all_bids[trace.winner]:.2f}" in line, line


async def test_a_winner_the_ga_replaced_is_shown_as_replaced():
    app = paused_app("A", 2)  # at cycle 5000 the GA replaces escape's winner
    async with app.run_test(size=(120, 40)) as pilot:
        app.session.step(4999)
        await pilot.press("n", "3")
        trace = app.session.record.traces["escape"]
        store = app.session.controller.systems["escape"].store
        assert trace.winner in {birth.replaced for birth in trace.ga}
        assert store.strength[trace.winner] != trace.winner_strength  # a newborn now
        text = app.query_one(HierarchyPanel).render().plain
        line = next(line for line in text.splitlines() if trace.winner_rule.replace(":", "→")
                    in line)
        assert f"S {trace.winner_strength:.2f}" in line and "†GA" in line
        rows = rule_rows(app.session, "escape")
        assert "fired" not in [kind for _, kind in rows] and not any("▶" in t for t, _ in rows)
        born = {birth.replaced for birth in trace.ga}
        for text, kind in rows:  # newborns are marked, and did not take part in the cycle
            _, index, flags, mark, *_ = text.split()
            if int(index) in born:
                assert kind == "born" and mark == "+" and flags[1:] == "--", text
        title = app.query_one("#rules-title", Static)
        assert f"GA replaced ▶{trace.winner}" in str(title.content)
        await pilot.resize_terminal(80, 24)
        await pilot.pause()
        assert title.content.cell_len <= title.size.width


async def test_status_keeps_the_seed_at_80_columns_on_long_runs():
    app = paused_app("E-intended", seed=12345, speed=50)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n")
        app.session.controller.cycle = 1234567  # a long run, without running it
        app.show_state()
        await pilot.pause()
        (line,) = screen_text(app.query_one(StatusBar))
        assert "cycle 1234567" in line and "seed 12345" in line


async def test_small_print_fits_at_both_sizes():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "4")
        assert app.query_one("#legend").size.height == 1  # the key does not wrap at 120
        assert "n/→ Step" in svg_text(app.export_screenshot())
        await pilot.resize_terminal(80, 24)
        await pilot.pause()
        title = app.query_one("#rules-title", Static)
        assert title.content.cell_len <= title.size.width  # not cut, not wrapped
        assert "n/→ Step" in svg_text(app.export_screenshot())
