"""dhlcs-tui, lecture-ready (issue 19): each glitch an instructor met, as a test.

Every app test starts paused and is driven by key presses; nothing waits on the
clock. The arithmetic of the cycle view is checked against the engine's
records over many cycles, covering and GA events included.
"""

from __future__ import annotations

import re

import pytest
from dhlcs_tui.app import DhlcsApp
from dhlcs_tui.cycle_report import PHASES, cycle_report
from dhlcs_tui.help_screen import HelpScreen
from dhlcs_tui.session import History, Session
from dhlcs_tui.widgets import CycleView, HierarchyPanel, PerformancePlot
from dhlcs_tui.widgets.cycle_view import cycle_lines
from dhlcs_tui.widgets.performance_plot import FLOOR_MARK, LABEL_WIDTH, floor_row, split_rows
from hypothesis import given
from hypothesis import strategies as st

from dhlcs_edu.experiments.robot import RobotExperiment, load_robot_experiment

from ..paths import ROOT
from .helpers import paused_app, screen_text, svg_lines, view_text

LECTURE = ROOT / "experiments" / "lecture_bucket_brigade.toml"
SIZES = [(120, 40), (100, 30), (80, 24)]


def table_rows(text: str) -> list[str]:
    """The rows of the cycle view's table (they carry "→" between two strengths)."""
    return [ln for ln in text.splitlines() if re.match(r"^[▶ ] +\d+ ", ln) and " → " in ln]


# -- glitch 1: σ after covering ---------------------------------------------------------
async def test_sigma_after_covering_is_the_new_rules():
    app = paused_app("A", RobotExperiment().seeds[0])
    async with app.run_test(size=(120, 40)) as pilot:
        seen = 0
        for _ in range(40):
            await pilot.press("n")
            for name in app.session.node_names:
                report = cycle_report(app.session, name)
                for row in report.rows:
                    if row.covered:
                        seen += 1
                        condition = row.rule.split(":")[0].replace(";", "")
                        assert row.sigma == pytest.approx(
                            (len(condition) - condition.count("#")) / len(condition))
            if seen >= 3:
                break
        assert seen, "no covering happened: pick another seed"


# -- glitch 2: world and trainer describe the same step --------------------------------
async def test_world_banner_and_trainer_line_describe_the_same_step():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("p", "2")  # the emergency situation
        both = 0
        for _ in range(12):
            await pilot.press("n")
            title = str(app.query_one("#world-box").border_title)
            action = screen_text(app.query_one(HierarchyPanel))[0]
            judged = app.session.record.percept.emergency
            assert ("EMERGENCY" in title) == judged, (title, action)
            assert ("ESCAPING" in action) == judged, (title, action)
            both += judged
        assert both


# -- glitch 3: S and bid together -------------------------------------------------------
async def test_hierarchy_bid_is_c_bid_times_the_strength_shown_before():
    app = paused_app("C", 1)
    c_bid = app.session.controller.params.c_bid
    async with app.run_test(size=(120, 40)) as pilot:
        for _ in range(8):
            await pilot.press("n")
            lines = screen_text(app.query_one(HierarchyPanel))
            pools = [ln for ln in lines if "▶" in ln and "bid" in ln]
            assert pools
            for ln in pools:
                m = re.search(r"S (\d+(?:\.\d+)?) bid (\d+(?:\.\d+)?) → S ([\d.]+)", ln)
                assert m, ln
                before, bid = float(m[1]), float(m[2])
                decimals = len(m[1].split(".")[1]) if "." in m[1] else 0
                shown = 0.5 * 10.0 ** -decimals  # S as rounded on screen
                assert abs(bid - c_bid * before) <= 0.51 + c_bid * shown, ln
                if before < 100 and bid < 100:
                    assert abs(bid - c_bid * before) <= 0.006 + c_bid * shown, ln


# -- glitch 4: the random floor over the bars -------------------------------------------
async def test_random_floor_is_visible_over_full_bars():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n")
        plot = app.query_one(PerformancePlot)
        full = History()  # a run that was right at every step: full bars in every column
        for _ in range(plot.size.width - LABEL_WIDTH):
            full.record(1.0, 1.0)
        plot.show(full, plot.window, plot.floor)
        await pilot.pause()
        assert plot.samples == [(1.0, 1.0)] * (plot.size.width - LABEL_WIDTH)
        lines = [plot.render_line(y).text for y in range(plot.size.height)]
        top, bottom = split_rows(plot.size.height)
        row = floor_row(plot.floor, top)
        assert lines[row][LABEL_WIDTH:].count(FLOOR_MARK) >= plot.size.width - LABEL_WIDTH - 1


# -- glitch 5: a prepared situation pauses and keeps the counters -----------------------
async def test_prepared_situation_pauses_and_keeps_caught_and_lost():
    app = DhlcsApp(Session(approach="C", seed=1), paused=False)
    async with app.run_test(size=(120, 40)) as pilot:
        world = app.session.controller.world
        world.catches, world.goals_reached = 3, 2
        await pilot.press("p", "2")
        await pilot.pause()
        assert not app.playing
        snap = app.session.snapshot
        assert (snap.catches, snap.goals_reached) == (3, 2)
        assert "caught 3" in str(app.query_one("#world-box").border_subtitle)
        assert "paused" in app.events.text.plain


# -- glitch 6: the paid rule on top; rounding that adds up ------------------------------
def lecture_experiment():
    return load_robot_experiment(LECTURE)


async def test_bucket_brigade_payee_is_pinned_at_the_top():
    app = paused_app("C", 1, experiment=lecture_experiment())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "n", "n", "c")
        found = False
        for _ in range(20):
            report = cycle_report(app.session, app.session.node_names[0])
            if report.payee >= 0:
                rows = table_rows(view_text(app))
                assert re.match(rf"^[▶ ] +{report.payee} ", rows[0]), rows[:3]
                found = True
                break
            await pilot.press("n")
        assert found


def cents(text: str) -> int:
    return round(float(text.replace("+", "")) * 100)


async def test_displayed_numbers_add_up():
    app = paused_app("C", 1, experiment=lecture_experiment())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("c")
        for _ in range(30):
            await pilot.press("n")
            for number in (1, 2):
                await pilot.press(str(number))
                for row in table_rows(view_text(app)):
                    nums = re.findall(r"[+-]?\d+\.\d\d", row.split("→", 1)[1])
                    tax, bucket, reward, before, after = nums[-5:]
                    assert cents(before) - cents(tax) + cents(bucket) + cents(reward) \
                        == cents(after), row


# -- glitch 7: Escape, ? and the footer -------------------------------------------------
async def test_escape_closes_the_cycle_view():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "c")
        assert app.cycle_open
        await pilot.press("escape")
        assert not app.cycle_open


async def test_help_pauses_and_the_footer_tells_the_truth():
    app = DhlcsApp(Session(), paused=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("question_mark")
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen) and not app.playing
        footer = svg_lines(app.export_screenshot())[-1]
        assert "Pause" not in footer


async def test_too_small_footer_does_not_offer_pause():
    app = DhlcsApp(Session(), paused=False)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.resize_terminal(50, 15)
        await pilot.pause()
        await pilot.pause()
        footer = svg_lines(app.export_screenshot())[-1]
        assert "Pause" not in footer, footer


# -- glitch 8: phases ---------------------------------------------------------------------
async def test_phases_are_numbered_one_to_eight_and_c_then_dot_replays():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("full_stop")  # at cycle 0: one step, then phase 1 of it
        assert app.session.cycle == 1 and app.phase == 0
        await pilot.press("c", "n", "c")  # close, step, open: the whole cycle
        assert app.session.cycle == 2 and app.phase == len(PHASES) - 1
        text = view_text(app)
        numbers = [int(m) for m in re.findall(r"^(\d) [A-Za-z]", text, re.M)]
        assert numbers == sorted(numbers) and set(numbers) == set(range(1, 9)), numbers
        await pilot.press("full_stop")  # replays the same cycle from phase 1
        assert app.session.cycle == 2 and app.phase == 0


async def test_phase_one_does_not_put_the_winner_first():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n", "n", "n", "n", "c", "full_stop")
        assert app.phase == 0
        report = cycle_report(app.session, app.session.node_names[0])
        rows = table_rows(view_text(app))
        ids = [int(r[1:6]) for r in rows]
        assert ids == sorted(ids)
        assert report.winner in ids


# -- glitch 9: nothing cut; words ---------------------------------------------------------
@pytest.mark.parametrize("size", SIZES)
async def test_no_cut_labels(size):
    app = paused_app("C", 1)
    async with app.run_test(size=size) as pilot:
        await pilot.press(*["n"] * 12, "m", "m", "o", "c", "c")
        await pilot.pause()
        text = "\n".join(svg_lines(app.export_screenshot()))
        assert "…" not in text, text
        assert "random floor" in text
        assert "drove" in text
        assert "o object" in text or "○ unseen" in text
        assert "fps" not in text or "fps set" in text or "measured" in text
        formula = "σ < Mean#(σ) · X"
        assert formula in text


def test_one_word_per_move():
    from dhlcs_tui.words import describe_output

    assert describe_output("1010") == "SW stay"
    assert describe_output("1011") == "SW move"


def test_world_shows_one_arrow_per_heading():
    """Glitch: ``\\`` meant both north-west and south-east."""
    import dataclasses
    import math

    from dhlcs_tui.widgets.world_view import HEADING_ARROWS, with_heading_arrow

    from dhlcs_edu.environments.robot.world import render_ascii

    snap = Session().snapshot
    glyphs = set()
    for octant in range(8):
        x, y, _, r = snap.robot
        turned = dataclasses.replace(snap, robot=(x, y, math.radians(45 * octant), r))
        text = "".join(with_heading_arrow(render_ascii(turned, 60, 20), turned))
        shown = [a for a in HEADING_ARROWS if a in text]
        assert shown == [HEADING_ARROWS[octant]]
        glyphs.add(shown[0])
    assert len(glyphs) == 8


# -- glitch 10: out of sight, and the coordinator's trainer choice ----------------------
async def test_out_of_sight_says_how_far_and_emergency_choice_is_explained():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("p", "4", "n")
        world = "".join(screen_text(app.query_one("#world")))
        visible = app.session.snapshot.object_visible
        assert ("○" in world) == (not visible) and ("o" in world) == visible
        text = "\n".join(screen_text(app.query_one(HierarchyPanel)))
        if not app.session.record.percept.object_visible:
            assert "sight range" in text or "blocks the view" in text, text
        await pilot.press("p", "2", "n")
        text = "\n".join(screen_text(app.query_one(HierarchyPanel)))
        assert "(trainer: chase)" not in text


# -- 2. the arithmetic against the engine over many cycles ------------------------------
@pytest.mark.parametrize("approach, seed, steps, events", [
    ("A", 0, 60, {"cover", "ga", "bucket"}), ("C", 1, 60, {"ga", "bucket"})])
async def test_cycle_view_arithmetic_matches_the_engine(approach, seed, steps, events):
    """Every displayed row: before − tax + bucket + reward = after in cents, and each
    number within rounding of the engine's record; covering and GA events included."""
    experiment = lecture_experiment()
    app = paused_app(approach, seed, experiment=experiment)
    kinds = set()
    async with app.run_test(size=(120, 40)) as pilot:
        session = app.session
        session.controller.params  # noqa: B018
        for step in range(steps):
            if step == steps // 2:  # jump to just before a GA event
                session.step(session.ga_in - 1)
            await pilot.press("n")
            for index, name in enumerate(session.node_names):
                report = cycle_report(session, name)
                cs = session.controller.systems[name]
                lines = cycle_lines(session, index, len(PHASES) - 1, {k: "" for k in (
                    "muted", "good", "bad", "ga", "fired", "payee", "admitted", "matched",
                    "other")}, exact=True)
                rows = {int(r[1:6]): r for r in table_rows("\n".join(t.plain for t in lines))}
                for row in report.rows:
                    line = rows[row.index]
                    shown = re.findall(r"[+-]?\d+\.\d+", line.split("→", 1)[1])
                    if row.covered:
                        kinds.add("cover")
                    if row.replaced:
                        kinds.add("ga")
                    if row.received:
                        kinds.add("bucket")
                    exact_before, exact_after = float(shown[-2]), float(shown[-1])
                    assert exact_before == pytest.approx(row.before, abs=1e-6)
                    if not row.replaced:
                        assert exact_after == pytest.approx(float(cs.store.strength[row.index]),
                                                            abs=1e-6)
                    tax, bucket, reward, before, after = map(cents, shown[-7:-2])
                    assert before - tax + bucket + reward == after, line
                    assert abs(before / 100 - row.before) <= 0.005 + 1e-9
                    if row.bid is not None:
                        assert row.bid == pytest.approx(cs.params.c_bid * row.before)
    assert events <= kinds, kinds


async def test_x_shows_the_exact_column_without_cutting_at_80x24():
    app = paused_app("C", 1, experiment=lecture_experiment())
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n", "n", "c", "x")
        await pilot.pause()
        view = app.query_one(CycleView)
        text = view_text(app)
        rows = table_rows(text)
        assert rows and all(re.search(r"\d+\.\d{6} → \d+\.\d{6}$", r) for r in rows), rows
        assert not any("…" in line for line in screen_text(view))
        await pilot.press("x")
        assert not re.search(r"\.\d{6}", view_text(app))


# -- Ctrl-C ---------------------------------------------------------------------------
async def test_ctrl_c_quits_cleanly():
    app = paused_app()
    async with app.run_test() as pilot:
        await pilot.press("ctrl+c")
        await pilot.pause()
    assert app.return_code in (0, None)


def test_ctrl_c_outside_the_app_is_one_line_and_130(monkeypatch, capsys):
    from dhlcs_tui import cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "make_session", interrupted)
    assert cli.run(["--frames", "1"], DhlcsApp) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err


# -- the instructor's asks ------------------------------------------------------------
def test_lecture_configuration_turns_the_bucket_brigade_on_and_loads_in_the_cli():
    from dhlcs_tui import cli

    experiment = lecture_experiment()
    controller = experiment.controller(experiment.variants[0], experiment.seeds[0])
    assert controller.params.bucket_brigade and controller.params.covering
    args = cli.parser().parse_args(["--config", str(LECTURE)])
    session = cli.make_session(args)
    assert session.controller.params.bucket_brigade


async def test_reward_is_spelled_out_and_ga_parents_shown():
    app = paused_app("C", 1, experiment=lecture_experiment())
    async with app.run_test(size=(120, 40)) as pilot:
        session = app.session
        spelled = False
        for _ in range(40):
            await pilot.press("n")
            report = cycle_report(session, session.node_names[0])
            if report.correct and report.reward > 0:
                await pilot.press("c")
                text = view_text(app)
                assert f"22.5 × {report.reward / 22.5:g} = +{report.reward:.2f}" in text
                assert "grades: 1 exact, 0.5 1 off" in text
                spelled = True
                await pilot.press("c")
                break
        assert spelled
        session.step(session.ga_in - 1)
        await pilot.press("n", "c")
        text = view_text(app)
        report = cycle_report(session, session.node_names[0])
        birth = report.births[0]
        assert (f"parents {birth.parents[0]}×{birth.parents[1]}" in text
                and f"over {birth.replaced}," in text)


async def test_matched_but_not_admitted_pay_no_tax_and_it_is_said():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        for _ in range(30):
            await pilot.press("n")
            report = cycle_report(app.session, app.session.node_names[0])
            left_out = [r for r in report.rows if r.matched and not r.admitted]
            if left_out:
                assert all(r.tax == 0 for r in left_out)
                await pilot.press("c")
                assert "matched but not admitted: no tax" in view_text(app)
                return
        pytest.fail("no matched rule was left out of the pool")


async def test_switching_approach_keeps_the_previous_curve():
    app = paused_app("C", 1)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press(*["n"] * 30)
        old = [s for s in app.session.history.samples]
        await pilot.press("a", *["n"] * 10)
        await pilot.pause()
        plot = app.query_one(PerformancePlot)
        assert app.session.previous[0] == "C" and app.session.previous[1].samples == old
        assert "• C" in str(plot.border_title)
        lines = [plot.render_line(y).text for y in range(plot.size.height)]
        assert any("•" in line for line in lines)


async def test_a_loss_is_explained():
    app = paused_app()
    async with app.run_test(size=(120, 40)) as pilot:
        gx, gy, _ = app.session.snapshot.goal
        app.session.controller.world.place_object(gx - 0.5, gy)
        await pilot.press("n")
        assert "reached the goal first" in app.events.text.plain


async def test_move_marked_exact_or_octants_off_from_the_records():
    app = paused_app("C", 1)
    seen = set()
    async with app.run_test(size=(120, 40)) as pilot:
        for _ in range(40):
            await pilot.press("n")
            record = app.session.record
            panel = "\n".join(screen_text(app.query_one(HierarchyPanel)))
            action = next((ln for ln in panel.splitlines() if "heading:" in ln), "")
            error = record.heading_error
            if record.action is None or error < 0:
                assert not action, panel
                continue
            words = "exact" if error == 0 else (
                "1 octant off" if error == 1 else f"{error} octants off")
            assert words in action, action
            seen.add(words)
    assert len(seen) >= 2, seen


# -- README's pictures ------------------------------------------------------------------
@pytest.mark.parametrize("path", ["docs/dhlcs-tui.svg", "docs/dhlcs-tui-cycle.svg"])
def test_readme_pictures_are_what_the_shipped_command_makes_now(path, tmp_path):
    """Fails when a README picture is stale: regenerate them with
    ``uv run python -m dhlcs_tui.screenshot --readme``."""
    from dhlcs_tui.screenshot import README_PICTURES, make

    shown = (ROOT / "README.md").read_text() + "".join(  # docs/*.md link relative to docs/
        doc.read_text().replace("](", "](docs/") for doc in (ROOT / "docs").glob("*.md"))
    assert path in README_PICTURES and f"({path})" in shown
    fresh = tmp_path / "fresh.svg"
    make(fresh, **README_PICTURES[path])
    committed = svg_lines((ROOT / path).read_text())
    assert svg_lines(fresh.read_text()) == committed, (
        f"{path} is stale: run `uv run python -m dhlcs_tui.screenshot --readme`")


async def test_fps_label_says_setting_unless_measured():
    app = paused_app(fps=20)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("n")
        assert "20 fps set" in app.status.text.plain
        app.playing = True
        app.timer.pause()  # no real ticks: feed the measured clock by hand
        app.tick_times.extend(0.1 * i for i in range(20))  # 10 ticks per second
        app.show_state()
        assert "10 fps measured (set 20)" in app.status.text.plain


@pytest.mark.parametrize("size", SIZES)
async def test_cycle_view_lines_are_not_cut(size):
    app = paused_app("C", 1, experiment=lecture_experiment())
    async with app.run_test(size=size) as pilot:
        await pilot.press("c")
        for _ in range(12):
            await pilot.press("n")
            for number in "12345":
                await pilot.press(number)
                await pilot.pause()
                shown = screen_text(app.query_one(CycleView))
                assert not any("…" in line for line in shown), [ln for ln in shown if "…" in ln]


# -- rounding, against a simple reference ----------------------------------------------
money = st.floats(min_value=0, max_value=500, allow_nan=False, allow_infinity=False)


@given(before=money, tax=money, paid=money, received=money,
       reward=st.floats(min_value=-50, max_value=50, allow_nan=False))
def test_shown_numbers_add_up_and_stay_within_a_cent(before, tax, paid, received, reward):
    from dhlcs_tui.cycle_report import Row
    from dhlcs_tui.widgets.cycle_view import shown_numbers

    after = before - tax - paid + received + reward
    row = Row(index=0, rule="####:0000", sigma=0.0, matched=True, admitted=True, bid=None,
              effective_bid=None, tax=tax, paid=paid, received=received, reward=reward,
              before=before, after=after, winner=False, replaced=False)
    t, bucket, r, b, a = (round(v * 100) for v in shown_numbers(row))
    assert b - t + bucket + r == a
    assert abs(t / 100 - tax) <= 0.01 + 1e-9
    assert abs(bucket / 100 - (received - paid)) <= 0.01 + 1e-9
    assert abs(r / 100 - reward) <= 0.01 + 1e-9
    assert abs(b / 100 - before) <= 0.005 + 1e-9 and abs(a / 100 - after) <= 0.005 + 1e-9


@pytest.mark.parametrize("size", SIZES)
async def test_nothing_cut_over_a_lecture_run(size):
    """Long approach names, strengths in the hundreds (bucket brigade), every LCS,
    the cycle view opened now and then: no "…" anywhere on screen."""
    app = paused_app("E-intended", 2, experiment=lecture_experiment())
    async with app.run_test(size=size) as pilot:
        app.session.step(app.session.ga_in - 13)  # a GA event on step 13
        for step in range(25):
            await pilot.press("n", str(step % 5 + 1))
            if step % 6 == 5:
                await pilot.press("c")
            await pilot.pause()
            cut = [ln for ln in svg_lines(app.export_screenshot()) if "…" in ln]
            assert not cut, cut
            if app.cycle_open:
                await pilot.press("c")


def test_a_selectors_auction_line_names_the_input_the_record_says_it_passed_up():
    """The cycle view reads a selector coordinator's choice from ``StepRecord.chosen``:
    over many steps its words name that input, and only a selector's do."""
    from dhlcs_tui.widgets.cycle_view import action_words

    session = Session(approach="A", seed=3)
    seen = set()
    for _ in range(60):
        session.step()
        for name in session.node_names:
            report = cycle_report(session, name)
            words = action_words(session, report)
            if name in session.record.chosen and report.action is not None:
                assert words == f"selector: passes up {session.record.chosen[name]}"
                seen.add(session.record.chosen[name])
            else:
                assert not words.startswith("selector")
    assert seen, "no selector coordinator passed anything up in 60 steps"


def test_the_auction_sentence_and_the_table_show_the_same_strength():
    """Glitch: at cycle 3 (seed 0) the winner's S was 49.005; the sentence said
    "0.45·49.01" over a table row saying "49.00"."""
    styles = {k: "" for k in ("muted", "good", "bad", "ga", "fired", "payee", "admitted",
                              "matched", "other")}
    session = Session()
    for _ in range(12):
        session.step()
        for index in range(len(session.node_names)):
            text = "\n".join(t.plain for t in cycle_lines(session, index, len(PHASES) - 1,
                                                           styles))
            said = re.search(r"C_bid·S = [\d.]+·([\d.]+) =", text)
            if said is None:  # no winner
                continue
            winner = next(r for r in table_rows(text) if r.startswith("▶"))
            assert winner.split("→")[-2].split()[-1] == said.group(1), (said.group(0), winner)
