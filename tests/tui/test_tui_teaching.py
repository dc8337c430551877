"""dhlcs-tui as a teaching instrument (issue 11): the cycle view, the rule table's keys,
behaviours explained, learning you can watch, prepared situations, the light theme,
and a regression test for each glitch of the issue.

Every app test starts paused and drives the app with key presses; nothing waits on
the clock.
"""

from __future__ import annotations

import os
import pty
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from dhlcs_tui import bench
from dhlcs_tui.app import TOO_SMALL_TEXT, DhlcsApp
from dhlcs_tui.cycle_report import PHASES, cycle_report
from dhlcs_tui.help_screen import HelpScreen
from dhlcs_tui.session import Session, random_policy_floor
from dhlcs_tui.situation_screen import SituationScreen
from dhlcs_tui.themes import DARK_THEME, LIGHT_THEME
from dhlcs_tui.widgets import CycleView, HierarchyPanel, PerformancePlot, RuleTable
from dhlcs_tui.widgets.performance_plot import FLOOR_MARK
from dhlcs_tui.words import APPROACH_FORMULA

from dhlcs_edu.engine.approaches import APPROACHES
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.references import run_reference
from dhlcs_edu.environments.robot.world.situations import SITUATIONS

from .helpers import RecordingTimer, paused_app, screen_text, svg_lines, svg_text, view_text


# -- 1. the cycle view --------------------------------------------------------------
async def test_c_opens_the_cycle_view_with_every_pool_member():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "n", "n", "c")
        assert app.cycle_open and app.query_one("#cycle-box").display
        assert not app.query_one("#top").display
        text = view_text(app)
        trace = app.session.record.traces["chase"]
        assert "target " in text and "object visible" in text  # the message in words
        assert f"{len(trace.matched)} of 164 rules match" in text
        assert f"{len(trace.admitted)} of the {len(trace.matched)} matched enter" in text
        assert APPROACH_FORMULA["C"] in text
        for i in trace.admitted:
            row = next(ln for ln in text.splitlines() if ln[2:5].strip() == str(i)
                       and "yes" in ln)
            assert f"{trace.all_bids[i]:.2f}" in row
            # the tax column is rounded so the row adds up: within a cent of the tax
            tax = float(row.split("yes")[1].split()[1])
            assert abs(tax - trace.taxes[i]) <= 0.01 + 1e-9, row
        assert f"▶{trace.winner}" in text
        await pilot.press("c")
        assert not app.cycle_open and app.query_one("#top").display


async def test_cycle_report_numbers_are_the_engines():
    """before − tax − paid + received + reward is the strength the store holds after."""
    app = paused_app("E-intended", 4)
    async with app.run_test() as pilot:
        await pilot.press(*["n"] * 30)
        for name in app.session.node_names:
            report = cycle_report(app.session, name)
            cs = app.session.controller.systems[name]
            trace = app.session.record.traces[name]
            assert (report.winner, report.action) == (trace.winner, trace.action)
            approach = APPROACHES["E-intended"]
            assert report.threshold == pytest.approx(approach.threshold(
                cs.store.specificity, cs.store.has_hash, cs.params.x))
            assert {r.index for r in report.rows if r.matched} == set(trace.matched.tolist())
            assert {r.index for r in report.rows if r.admitted} == set(trace.admitted.tolist())
            for row in report.rows:
                computed = row.before - row.tax - row.paid + row.received + row.reward
                assert computed == pytest.approx(float(cs.store.strength[row.index]))
                assert row.after == pytest.approx(computed)
            assert report.life_taxed == 164 - len(trace.matched)


async def test_phases_replay_the_cycle_and_step_past_the_last():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "c")
        assert app.phase == len(PHASES) - 1
        await pilot.press("full_stop")  # the whole cycle as c opens it: replay from phase 1
        assert app.session.cycle == 1 and app.phase == 0
        await pilot.press(*["full_stop"] * 7)
        assert app.session.cycle == 1 and app.phase == 7
        await pilot.press("full_stop")  # past the last phase: one more step, phase 1
        assert app.session.cycle == 2 and app.phase == 0
        view = app.query_one(CycleView)
        text = "\n".join(line.plain for line in view.lines())
        assert "phase 1/8: detectors" in text and "4 auction" not in text
        assert "▶" not in text  # the winner is not told before the auction
        await pilot.press(*["full_stop"] * 3)
        text = "\n".join(line.plain for line in view.lines())
        assert app.phase == 3 and "4 auction" in text and "5 taxation" not in text
        await pilot.press("comma")
        assert app.phase == 2 and app.session.cycle == 2  # going back never steps
        await pilot.press(*["full_stop"] * 5)
        text = "\n".join(line.plain for line in view.lines())
        assert app.phase == 7 and "8 advance" in text and "7 reinforcement" in text
        await pilot.press("n")
        assert app.session.cycle == 3 and app.phase == 7


async def test_cycle_view_follows_the_selected_lcs_and_tells_a_ga_event():
    app = paused_app("A", 2)
    async with app.run_test(size=(120, 40)) as pilot:
        app.session.step(4999)
        await pilot.press("n", "c")
        text = view_text(app)
        assert "8 advance" in text and "offspring replaced" in text and "†GA" in text
        assert "parents" in text
        await pilot.press("5")
        assert "coordinator3" in str(app.query_one("#cycle-box").border_title)


async def test_cycle_view_fits_80_columns():
    app = paused_app("D", 3)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n", "n", "5", "c")
        await pilot.pause()
        for line in screen_text(app.query_one(CycleView)):
            assert "…" not in line, line


# -- 2. which behaviour runs, and why -------------------------------------------------
async def test_hierarchy_says_who_is_in_control_and_why():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("p", "2")  # the emergency
        await pilot.press("n")
        text = app.query_one(HierarchyPanel).render().plain
        assert "ESCAPING" in text and "emergency is heard" in text
        assert "(exact)" in text  # the heading tolerance of the default: 0
        assert "its heading: 1 octant off" in text
        record = app.session.record
        for name, chosen in getattr(record, "chosen", {}).items():
            assert f"passed up: {chosen or 'nothing'}" in text, name
        await pilot.press("p", "3", "n")  # object in sight: chasing, not approaching
        text = app.query_one(HierarchyPanel).render().plain
        assert "CHASING" in text and "APPROACHING" not in text
        await pilot.press("p", "4", "n")
        text = app.query_one(HierarchyPanel).render().plain
        assert "APPROACHING" in text and "out of sight" in text


async def test_selected_lcs_input_bits_in_words():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "2")
        text = app.query_one(HierarchyPanel).render().plain
        assert "= obstacle " in text and "too close: " in text
        await pilot.press("3")
        text = app.query_one(HierarchyPanel).render().plain
        assert "= lair " in text and "emergency: " in text


# -- 3. learning you can watch --------------------------------------------------------
def test_random_floor_is_computed_and_matches_a_measured_random_policy():
    assert random_policy_floor(1) == 0.5 * 3 / 8
    assert random_policy_floor(0) == 1 / 16 and random_policy_floor(4) == 0.5
    session = Session(seed=5)
    n = 4000  # the robot experiment's own random reference, on the same layout
    share = run_reference("random", 5, n, session.controller.world.layout,
                          session.controller.tolerance)["final"].mean()
    sd = (0.1875 * 0.8125 / n) ** 0.5
    assert abs(share - session.floor) < 4 * sd


async def test_plot_has_axes_and_the_floor_and_uses_every_row():
    """Glitch: the bottom row was blank at 120 x 40, and 80 x 24 left ~12 columns of bars."""
    for size, min_bars in (((120, 40), 40), ((80, 24), 20)):
        app = paused_app()
        async with app.run_test(size=size) as pilot:
            app.advance(200)
            await pilot.pause()
            plot = app.query_one(PerformancePlot)
            rows = [plot.render_line(y).text for y in range(plot.content_size.height)]
            assert rows[-1].strip(), size  # the last row holds the window's 0 mark
            assert rows[0][7:9] == "1┤" and rows[-1][7:9] == "0┤"
            assert any(FLOOR_MARK in row for row in rows)
            assert len(plot.samples) >= min_bars
            assert "floor 0.06" in str(plot.border_title)  # 1/16: judged exactly


async def test_ga_events_and_catches_between_pictures_are_announced():
    """Glitch: at speed > 1 a GA event or a catch inside a tick never showed."""
    app = paused_app("A", 2, speed=50)
    async with app.run_test(size=(120, 40)) as pilot:
        app.timer = RecordingTimer()
        app.session.step(4990)
        app.on_tick()  # steps 4991..5040: the GA at 5000 is not the last step
        await pilot.pause()
        ga = [e for e in app.session.events if e.kind == "ga"]
        assert [e.cycle for e in ga] == [5000]
        assert "GA event" in app.events.text.plain and "c5000" in app.events.text.plain
        world = app.session.controller.world
        x, y = world.robot_position
        world.place_object(x + 3.0, y)
        app.on_tick()
        assert any(e.kind == "caught" for e in app.session.events)
        assert "CAUGHT" in app.events.text.plain
        assert app.query_one("#world-box").has_class("-caught")  # the frame flashes


async def test_ga_countdown_counts_down():
    app = paused_app()
    async with app.run_test() as pilot:
        period = app.session.ga_period
        assert f"next GA in {period}" in app.events.text.plain
        await pilot.press("n", "n")
        assert f"next GA in {period - 2}" in app.events.text.plain


# -- 4. the rule table ----------------------------------------------------------------
async def test_rule_table_cursor_keys_and_jump_to_fired():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "down", "down", "down")
        table = app.query_one(RuleTable)
        assert table.cursor == 2
        await pilot.press("pagedown")
        assert table.cursor == 12
        shown = screen_text(table)
        assert table.scroll_offset.y <= 12 < table.scroll_offset.y + len(shown)
        await pilot.press("end")
        assert table.cursor == 163 and table.scroll_offset.y > 0
        await pilot.press("home")
        assert table.cursor == 0 and table.scroll_offset.y == 0
        app.session.controller.systems["chase"].store.strength[:] = np.linspace(1, 99, 164)
        await pilot.press("n", "f")  # the fired rule is now somewhere in the middle
        fired = app.session.record.traces["chase"].winner
        assert table.cursor_rule == fired
        row = table.cursor
        top = table.scroll_offset.y
        assert top <= row < top + table.size.height
        assert "▶" in table.render_line(row - top).text


async def test_rule_table_sorts_and_filters():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n")
        table = app.query_one(RuleTable)
        trace = app.session.record.traces["chase"]
        await pilot.press("o")
        assert table.sort == "σ"
        sigmas = [float(table.rows[i][0].split()[-1]) for i in range(len(table.rows))]
        assert sigmas == sorted(sigmas, reverse=True)
        await pilot.press("o")
        ids = [int(table.rows[i][0].split()[1]) for i in range(len(table.rows))]
        assert ids == list(range(164))
        await pilot.press("m")
        assert len(table.rows) == len(trace.matched)
        await pilot.press("m")
        assert len(table.rows) == len(trace.admitted)
        assert "pool only" in str(app.rules_title.content)
        await pilot.press("m", "o")
        assert len(table.rows) == 164 and table.sort == "strength"


async def test_rule_table_scroll_resets_on_r_and_a():
    """Glitch: the table kept its scroll position across r and a."""
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "end")
        table = app.query_one(RuleTable)
        assert table.scroll_offset.y > 0
        await pilot.press("r")
        assert table.scroll_offset.y == 0 and table.cursor is None
        await pilot.press("n", "end", "a")
        assert table.scroll_offset.y == 0 and table.cursor is None


# -- 5. small screens -----------------------------------------------------------------
async def test_80x24_keeps_legend_counters_and_explains_flags():
    app = paused_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n")
        lines = svg_lines(app.export_screenshot())
        text = "\n".join(lines)
        assert "# wall" in text and "@→ robot" in text and "caught 0 lost 0" in text
        assert "dmp" in text
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n")
        assert "d default" in str(app.query_one("#rules-box").border_subtitle)


@pytest.mark.parametrize("size", [(60, 20), (70, 22), (80, 24), (120, 40)])
async def test_nothing_is_cut(size):
    """Glitch: at 60 x 20 the escape LCS, the strength column and half the footer were cut;
    approach A then n at 120 x 40 cut the action line."""
    app = paused_app("A", 0)
    async with app.run_test(size=size) as pilot:
        await pilot.press("n")
        await pilot.pause()
        hierarchy = screen_text(app.query_one(HierarchyPanel))
        assert not any("…" in line for line in hierarchy), hierarchy
        assert any("] escape" in line for line in hierarchy)
        rows = screen_text(app.query_one(RuleTable))
        assert rows[0].rstrip()[-4:].replace(".", "").isdigit()  # σ, the last column, shows
        footer = svg_lines(app.export_screenshot())[-1]
        assert "q Quit" in footer and "? Help" in footer


# -- 6. words -------------------------------------------------------------------------
async def test_approach_formula_and_meaning_are_shown():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("a")
        assert app.session.approach == "A"
        assert APPROACH_FORMULA["A"] in app.events.notice
        await pilot.press("n")
        text = app.query_one(HierarchyPanel).render().plain
        assert f"pool approach A: {APPROACH_FORMULA['A']}" in text
        await pilot.press("question_mark")
        help_text = str(app.screen.query_one("#help-text").content)
        for name in APPROACHES:
            assert f"{name}: {APPROACH_FORMULA[name]}" in help_text


async def test_the_object_reaching_the_goal_reads_as_a_loss():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        gx, gy, _ = app.session.snapshot.goal
        app.session.controller.world.place_object(gx - 0.5, gy)
        await pilot.press("n")
        assert app.session.snapshot.goals_reached == 1
        assert "lost 1" in app.events.text.plain and "LOST" in app.events.text.plain
        assert "lost 1" in str(app.query_one("#world-box").border_subtitle)
        assert "goal 1" not in str(app.query_one("#world-box").border_subtitle)


# -- 7. prepared situations -----------------------------------------------------------
@pytest.mark.parametrize("key, name", [(str(i), n) for i, n in enumerate(SITUATIONS, 1)])
async def test_p_restarts_the_world_in_a_situation_with_the_same_rules(key, name):
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press(*["n"] * 5)
        strengths = {k: cs.store.strength.copy() for k, cs in
                     app.session.controller.systems.items()}
        await pilot.press("p")
        assert isinstance(app.screen, SituationScreen)
        await pilot.press(key)
        assert not isinstance(app.screen, SituationScreen)
        assert app.session.situation == name and app.session.cycle == 5
        for k, cs in app.session.controller.systems.items():
            assert np.array_equal(cs.store.strength, strengths[k])
        percept = app.session.controller.world.percept()
        behaviour = trainer.correct_move(percept)[1]
        assert behaviour == {"obstacle": "avoid", "emergency": "escape"}.get(name, "chase")
        assert SITUATIONS[name].title in app.events.notice
        await pilot.press("n")
        assert app.session.cycle == 6


async def test_p_escape_closes_the_menu_without_change():
    app = paused_app()
    async with app.run_test() as pilot:
        before = app.session.snapshot
        await pilot.press("p", "escape")
        assert not isinstance(app.screen, SituationScreen) and app.session.snapshot == before


# -- 8. the light theme ---------------------------------------------------------------
async def test_t_switches_to_the_projector_theme_and_back():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "t")
        assert app.theme == LIGHT_THEME and not app.current_theme.dark
        table = app.query_one(RuleTable)
        first = next(iter(table.render_line(0)))  # the row's first segment
        assert first.style.color.name == "green4" or \
            first.style.bgcolor is not None  # light palette (pool or fired)
        await pilot.press("t")
        assert app.theme == DARK_THEME


def test_theme_flag(monkeypatch):
    from dhlcs_tui import cli

    seen = {}

    class Fake:
        def __init__(self, session, **kwargs):
            seen.update(kwargs)
            self.return_code = 0

        def run(self):
            pass

    monkeypatch.setattr(cli, "has_terminal", lambda: True)
    assert cli.run(["--theme", "light"], Fake) == 0 and seen["theme"] == "light"
    assert cli.run(["--theme", "pink"], Fake) == 2


# -- glitches -------------------------------------------------------------------------
async def test_no_toasts_stack_over_the_panels():
    """Glitch: toasts stacked over the panels (s five times, or a repeatedly)."""
    app = DhlcsApp(Session(), paused=True, screenshot_dir="/tmp/tt")
    calls = []
    app.notify = lambda *args, **kwargs: calls.append(args)
    async with app.run_test(size=(80, 24), notifications=True) as pilot:
        await pilot.press(*["s"] * 5, "a", "a", "a")
        await pilot.pause()
        assert calls == [] and not list(app.screen.query("Toast"))  # by its type name
        assert app.events.notice.startswith("approach C")  # baseline → A → B → C
        assert app.events.size.height == 1


async def test_a_notification_shows_as_a_toast_the_query_finds():
    """The query of the test above finds a toast when there is one."""
    app = paused_app()
    async with app.run_test(size=(80, 24), notifications=True) as pilot:
        app.notify("hello")
        for _ in range(20):
            await pilot.pause()
            if list(app.screen.query("Toast")):
                break
        assert list(app.screen.query("Toast"))


async def test_footer_says_pause_while_playing():
    """Glitch: the footer always said "space Play"."""
    app = paused_app()
    async with app.run_test(size=(80, 24)) as pilot:
        app.timer = RecordingTimer()
        def footer() -> str:
            return svg_lines(app.export_screenshot())[-1]

        for _ in range(50):  # a loaded machine may paint the footer a few frames late
            await pilot.pause()
            if "space" in footer():
                break
        assert "space Play" in footer() and "Pause" not in footer()
        await pilot.press("space")
        await pilot.pause()
        assert app.playing and "space Pause" in footer() and "Play" not in footer()
        await pilot.press("space")
        await pilot.pause()
        assert not app.playing and "space Play" in footer()


async def test_too_small_pauses_the_simulation_and_does_not_wrap():
    """Glitch: "Terminal too small" kept the simulation running; at 50 columns it wrapped."""
    app = DhlcsApp(Session(), paused=False)
    async with app.run_test(size=(80, 24)) as pilot:
        app.timer = RecordingTimer()
        await pilot.resize_terminal(50, 15)
        await pilot.pause()
        assert app.timer.calls[-1] == "pause"
        shown = [line.strip() for line in svg_lines(app.export_screenshot())]
        for line in TOO_SMALL_TEXT.splitlines():
            assert line in shown  # each on one row: nothing wraps
        await pilot.resize_terminal(80, 24)
        await pilot.pause()
        assert app.timer.calls[-1] == "resume" and app.playing


async def test_q_in_help_quits():
    """Glitch: q in the help screen closed the help although the help says "q quit"."""
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("question_mark")
        assert isinstance(app.screen, HelpScreen)
        await pilot.press("q")
        assert not app.is_running


def test_redirected_stderr_is_refused_with_one_line():
    """Glitch: `dhlcs-tui 2>log` showed a blank screen (the check looked at stdin/stdout)."""
    script = str(Path(sys.executable).with_name("dhlcs-tui"))
    master, slave = pty.openpty()
    log = Path("/tmp/tt/stderr.log")
    log.parent.mkdir(exist_ok=True)
    with log.open("w") as err:
        out = subprocess.run([script, "--paused"], stdin=slave, stdout=slave, stderr=err,
                             timeout=60)
    os.close(slave)
    shown = os.read(master, 4096).decode()
    os.close(master)
    assert out.returncode == 2
    assert "stderr is not a terminal" in log.read_text()
    assert "stderr is not a terminal" in shown  # the user sees why, on the terminal
    assert len(log.read_text().strip().splitlines()) == 1


def test_bench_measures_through_public_api():
    """Glitch: bench.py patched Textual's private _compositor."""
    source = Path(bench.__file__).read_text()
    assert "_compositor" not in source and "textual._" not in source
    assert "call_after_refresh" in source


def test_screenshot_command_keys_and_output(tmp_path):
    from dhlcs_tui.screenshot import keys, shoot

    assert keys("n*3,c,full_stop*2") == ["n", "n", "n", "c", "full_stop", "full_stop"]
    import asyncio

    path = tmp_path / "shot.svg"
    asyncio.run(shoot(path, (80, 24), "C", 1, keys("n*2,c"), "light"))
    assert "cycle 2" in svg_text(path.read_text()) and "Cycle of [1] chase" in svg_text(
        path.read_text())

