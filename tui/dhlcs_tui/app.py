"""dhlcs-tui: watch the paper's five-LCS controller drive the robot, step by step.

One :class:`DhlcsApp` holds a :class:`~dhlcs_tui.session.Session` and a timer.
Every tick does a fixed amount of simulated work (``speed`` controller steps),
then hands the new records down to the panels. Tests drive a paused app with
key presses; nothing here depends on wall-clock time except the timer's pace.
"""

from __future__ import annotations

import time
from collections import deque
from pathlib import Path

from textual import events
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.screen import Screen
from textual.widgets import Footer, Static

from .cycle_report import PHASES
from .help_screen import HelpScreen
from .session import SPEEDS, Session
from .situation_screen import SituationScreen
from .themes import DARK_THEME, LIGHT_THEME, register_themes
from .widgets import (
    CycleView,
    EventLine,
    HierarchyPanel,
    PerformancePlot,
    RuleTable,
    StatusBar,
    WorldView,
)
from .widgets.rule_table import FLAG_KEY, HEADER, summary
from .widgets.world_view import legend_text
from .words import APPROACH_FORMULA

MIN_WIDTH, MIN_HEIGHT = 60, 20
"""Below this the panels cannot be drawn; the app says so instead."""
SCREENSHOT_DIR = Path("out", "screenshots")
"""Where ``s`` saves SVGs by default (relative to the working directory; out/ is ignored)."""
TOO_SMALL_TEXT = (f"Terminal too small.\nNeeds {MIN_WIDTH} x {MIN_HEIGHT}.\n"
                  "Paused until it is larger.\nq quits.")
"""Short lines, so the message does not wrap even at 30 columns."""
LAST_PHASE = len(PHASES) - 1
TICK_SAMPLES = 20
"""Ticks over which the status line measures the frame rate."""
FLASH = 20
"""Cycles the World frame shows a catch (green) or a loss (red) after it happened."""


class MainScreen(Screen):
    """The app's default screen; it tells the app about terminal resizes."""

    def on_resize(self, event: events.Resize) -> None:
        self.app.screen_resized()


class DhlcsApp(App[None]):
    """The terminal demo: world, hierarchy, rules, performance, events, status and keys."""

    CSS_PATH = "app.tcss"
    TITLE = "dhlcs-tui"
    ENABLE_COMMAND_PALETTE = False  # every shown key must fit the footer at 60 columns
    HORIZONTAL_BREAKPOINTS = [(0, "-too-narrow"), (MIN_WIDTH, "-cramped"), (80, "-narrow"),
                              (110, "-wide"), (160, "-huge")]
    VERTICAL_BREAKPOINTS = [(0, "-too-short"), (MIN_HEIGHT, "-short"), (32, "-tall"),
                            (50, "-very-tall")]
    BINDINGS = [
        Binding("space", "play", "Play"),
        Binding("space", "pause", "Pause"),
        Binding("n,right", "single_step", "Step", key_display="n/→"),
        Binding("c", "cycle_view", "Cycle"),
        Binding("p", "situations", "Situation"),
        Binding("question_mark", "help", "Help", key_display="?"),
        Binding("q", "quit", "Quit"),
        Binding("ctrl+c", "quit", show=False, priority=True),
        Binding("escape", "close_cycle_view", show=False),
        Binding("x", "exact", "Exact", show=False),
        Binding("plus,equals_sign", "faster", "Fast", show=False),
        Binding("minus", "slower", "Slow", show=False),
        *(Binding(str(k), f"select_lcs({k - 1})", show=False) for k in range(1, 6)),
        Binding("a", "next_approach", "Approach", show=False),
        Binding("r", "reset", "Reset", show=False),
        Binding("s", "save_svg", "SVG", show=False),
        Binding("t", "toggle_theme", "Theme", show=False),
        Binding("full_stop", "phase(1)", "Next phase", show=False),
        Binding("comma", "phase(-1)", "Previous phase", show=False),
        Binding("up", "move(-1)", show=False),
        Binding("down", "move(1)", show=False),
        Binding("pageup", "move(-10)", show=False),
        Binding("pagedown", "move(10)", show=False),
        Binding("home", "move(-100000)", show=False),
        Binding("end", "move(100000)", show=False),
        Binding("f", "jump_fired", "Fired rule", show=False),
        Binding("o", "sort", "Sort", show=False),
        Binding("m", "filter", "Filter", show=False),
    ]

    def __init__(self, session: Session | None = None, *, fps: int = 20, paused: bool = False,
                 speed: int = 1, screenshot_dir: str | Path = SCREENSHOT_DIR,
                 theme: str = "dark") -> None:
        super().__init__()
        register_themes(self)
        self.theme = LIGHT_THEME if theme == "light" else DARK_THEME
        self.session = session or Session()
        self.fps = fps
        self.playing = not paused
        self.speed_index = SPEEDS.index(speed)
        self.selected = 0
        self.screenshot_dir = Path(screenshot_dir)
        self.ticks = 0
        self.cycle_open = False
        self.phase = LAST_PHASE
        self.replaying = False
        """The cycle view is being walked phase by phase (else it shows a whole cycle)."""
        self.too_small = False
        self.tick_times: deque[float] = deque(maxlen=TICK_SAMPLES)
        """Wall-clock times of the last ticks, for the measured frame rate on screen."""

    @property
    def speed(self) -> int:
        """Controller steps per timer tick."""
        return SPEEDS[self.speed_index]

    def compose(self) -> ComposeResult:
        """The panels; app.tcss places them. Every tick updates the widgets kept
        here as attributes, so :meth:`show_state` does no DOM queries."""
        self.world = WorldView(id="world")
        self.legend = Static(legend_text(), id="legend")
        self.hierarchy = HierarchyPanel(self.session, id="hierarchy")
        self.rules_title = Static(id="rules-title")
        self.rules_header = Static(HEADER, id="rules-header")
        self.rules = RuleTable(id="rules")
        self.plot = PerformancePlot(id="performance")
        self.cycle_view = CycleView(self.session, id="cycle")
        self.events = EventLine(id="events")
        self.status = StatusBar(id="status")
        with Vertical(id="main") as self.main:
            with Horizontal(id="top") as self.top:
                with Vertical(id="world-box") as self.world_box:
                    yield self.world
                    yield self.legend
                with VerticalScroll(id="hierarchy-box") as self.hierarchy_box:
                    yield self.hierarchy
            with Horizontal(id="bottom") as self.bottom:
                with Vertical(id="rules-box") as self.rules_box:
                    yield self.rules_title
                    yield self.rules_header
                    yield self.rules
                yield self.plot
            with VerticalScroll(id="cycle-box") as self.cycle_box:
                yield self.cycle_view
            yield self.events
            yield self.status
        yield Static(TOO_SMALL_TEXT, id="too-small")
        yield Footer(compact=True)

    def on_mount(self) -> None:
        """Titles, the first picture, and the (possibly paused) animation timer."""
        self.hierarchy_box.border_title = "Hierarchy (top level first)"
        self.plot.border_title = "Performance"
        self.cycle_box.border_title = "Cycle"
        self.rules_box.border_subtitle = FLAG_KEY
        self.timer = self.set_interval(1 / self.fps, self.on_tick, pause=True)
        self._sync_timer()
        self.mounted = True
        self.apply_theme()
        self.show_state()

    def get_default_screen(self) -> Screen:
        return MainScreen(id="_default")

    def screen_resized(self) -> None:
        """Redraw every panel once the new layout is in place; pause while too small."""
        width, height = self.size
        too_small = width < MIN_WIDTH or height < MIN_HEIGHT
        if too_small != self.too_small:
            self.too_small = too_small
            self._sync_timer()
            self.refresh_bindings()
        self.hierarchy.refresh(layout=True)
        self.call_after_refresh(self.show_state)
        self.call_after_refresh(self.show_legend)

    def show_legend(self) -> None:
        """The world's key, wrapped between its items to the box's width."""
        self.legend_unseen = not self.session.snapshot.object_visible
        self.legend.update(legend_text(self, self.legend.size.width, self.legend_unseen))

    def _sync_timer(self) -> None:
        """The timer runs only while playing and the panels can be seen."""
        if not hasattr(self, "timer"):  # a resize before on_mount: on_mount decides
            return
        if self.playing and not self.too_small:
            self.timer.resume()
        else:
            self.timer.pause()
        self.tick_times.clear()

    # -- the simulation ---------------------------------------------------------
    def on_tick(self) -> None:
        """One timer tick: a fixed number of steps, then one redraw."""
        self.ticks += 1
        self.tick_times.append(time.monotonic())
        self.advance(self.speed)

    @property
    def measured_fps(self) -> float | None:
        """Ticks per second over the last ticks while playing (None: not measured)."""
        times = self.tick_times
        if not self.playing or len(times) < TICK_SAMPLES // 2 or times[-1] <= times[0]:
            return None
        return (len(times) - 1) / (times[-1] - times[0])

    def advance(self, steps: int) -> None:
        """Step the controller and show the result (every phase of the new cycle)."""
        self.session.step(steps)
        self.phase = LAST_PHASE
        self.replaying = False
        self.show_state()

    def show_state(self) -> None:
        """Hand the latest records down to every panel (attributes down)."""
        session = self.session
        name = session.node_names[self.selected]
        snap = session.snapshot
        with self.batch_update():
            self.main.set_class(self.judged_emergency(), "-emergency")
            self.main.set_class(self.cycle_open, "-cycle")
            flash = max(FLASH, self.speed)  # a fast tick must not skip the flash
            recent = {e.kind for e in session.events if session.cycle - e.cycle < flash}
            self.world_box.set_class("caught" in recent, "-caught")
            self.world_box.set_class("goal" in recent, "-lost")
            self.world_box.border_title = self.world_title(snap)
            self.world_box.border_subtitle = self.counters(snap)
            self.events.show(session, self.speed)
            self.status.show(session, self.playing, self.speed, self.fps, self.measured_fps)
            if self.cycle_open:
                self.cycle_box.border_title = f"Cycle of [{self.selected + 1}] {name}"
                self.cycle_view.show(session, self.selected, self.phase, self.replaying)
                return
            self.world.show(snap)
            if getattr(self, "legend_unseen", None) != (not snap.object_visible):
                self.show_legend()
            self.hierarchy.show(session, self.selected)
            self.rules_box.border_title = f"Rules of [{self.selected + 1}] {name}"
            self.rules_title.update(summary(session, name, self.rules, self.rules_title.size.width), layout=False)
            self.rules.show(session, name)
            self.plot.show(session.history, session.controller.performance.window,
                           session.floor, session.previous)

    def judged_emergency(self) -> bool:
        """The emergency the trainer judged the last move by (the hierarchy's step)."""
        record = self.session.record
        return record.percept.emergency if record is not None else \
            self.session.snapshot.emergency

    def world_title(self, snap) -> str:
        """"World", or the emergency in words short enough for the box. The banner
        follows the state the trainer judged the last move by, as the hierarchy does;
        an emergency first heard after the move is told as such."""
        width = (self.world_box.size.width or self.size.width // 2) - 4
        if not self.judged_emergency():
            if snap.emergency:
                for text in ("World · emergency heard after this move: next, escape",
                             "World · emergency heard now", "World · heard"):
                    if len(text) <= width:
                        return text
            return "World"
        for text in ("World · EMERGENCY: the robot should ESCAPE to the lair L",
                     "World · EMERGENCY: escape to L", "EMERGENCY→L", "EMERG"):
            if len(text) <= width:
                return f"[b reverse]{text}[/]"
        return "!"

    def counters(self, snap) -> str:
        return f"episode {snap.episode}: caught {snap.catches} · lost {snap.goals_reached}"

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Space reads "Play" while paused and "Pause" while playing: of its two
        bindings only the one that applies is active (and shown). While the terminal
        is too small the run waits, and neither is offered."""
        if action == "play":
            return not self.playing and not self.too_small
        if action == "pause":
            return self.playing and not self.too_small
        return True

    # -- actions (one per key) --------------------------------------------------
    def say(self, text: str) -> None:
        """A notice on the event line (one at a time: nothing stacks over the panels)."""
        self.events.notice = text
        self.events.show(self.session, self.speed)

    def action_play(self) -> None:
        """Space while paused."""
        self.action_toggle_play()

    def action_pause(self) -> None:
        """Space while playing."""
        self.action_toggle_play()

    def action_toggle_play(self) -> None:
        """Space: start or stop the animation."""
        self.playing = not self.playing
        self._sync_timer()
        self.refresh_bindings()
        self.show_state()

    def action_single_step(self) -> None:
        """n / right arrow: exactly one controller step."""
        self.advance(1)

    def action_faster(self) -> None:
        """+: more steps per tick."""
        self.speed_index = min(len(SPEEDS) - 1, self.speed_index + 1)
        self.show_state()

    def action_slower(self) -> None:
        """-: fewer steps per tick."""
        self.speed_index = max(0, self.speed_index - 1)
        self.show_state()

    def action_select_lcs(self, index: int) -> None:
        """1-5: show LCS number ``index + 1`` (bottom-up) in the rule table."""
        if index < len(self.session.node_names):
            self.selected = index
            self.rules.home()
            self.cycle_box.scroll_home(animate=False)
            self.show_state()

    def action_next_approach(self) -> None:
        """a: the next approach, restarted from cycle 0 with the same seed."""
        self.session.next_approach()
        self.rules.home()
        self.phase = LAST_PHASE
        self.show_state()
        name = self.session.approach
        self.say(f"approach {name}: {APPROACH_FORMULA.get(name, '')} "
                 f"(restarted, seed {self.session.seed})")

    def action_reset(self) -> None:
        """r: start the run again from cycle 0."""
        self.session.reset()
        self.rules.home()
        self.phase = LAST_PHASE
        self.show_state()

    def action_save_svg(self) -> None:
        """s: save an SVG screenshot in the screenshot directory (made if missing)."""
        try:
            self.screenshot_dir.mkdir(parents=True, exist_ok=True)
            path = self.save_screenshot(path=str(self.screenshot_dir))
        except OSError as err:
            self.say(f"could not save the screenshot: {err}")
            return
        self.say(f"saved {path}")

    def pause_run(self) -> None:
        """Stop the animation (if it plays) and say so in the footer."""
        if self.playing:
            self.playing = False
            self._sync_timer()
            self.refresh_bindings()

    def action_help(self) -> None:
        """?: the help screen; the run waits behind it."""
        if not isinstance(self.screen, HelpScreen):
            self.pause_run()
            self.show_state()
            self.push_screen(HelpScreen())

    def action_cycle_view(self) -> None:
        """c: open or close the cycle view of the selected LCS (it opens on the whole cycle)."""
        self.cycle_open = not self.cycle_open
        self.phase = LAST_PHASE
        self.replaying = False
        self.show_state()
        self.call_after_refresh(self.show_state)  # titles sized by the new layout

    def action_close_cycle_view(self) -> None:
        """Escape: close the cycle view."""
        if self.cycle_open:
            self.action_cycle_view()

    def action_exact(self) -> None:
        """x: the cycle view's full-precision column (strength before and after)."""
        self.cycle_view.exact = not self.cycle_view.exact
        self.say("cycle view: full-precision strengths " +
                 ("shown" if self.cycle_view.exact else "hidden"))
        self.show_state()

    def action_phase(self, delta: int) -> None:
        """. and ,: replay the last cycle phase by phase. The whole cycle (as ``c``
        opens it) replays from phase 1; past the last phase of a replay, one step
        and its phase 1; before any cycle, one step."""
        if self.session.record is None:
            self.session.step(1)
            self.cycle_open, self.phase, self.replaying = True, 0, True
            self.say("no cycle yet: stepped one cycle, phase 1")
        elif not self.cycle_open:
            self.cycle_open = True
            self.phase = 0 if delta > 0 else LAST_PHASE
            self.replaying = delta > 0
        elif delta > 0 and self.phase == LAST_PHASE and not self.replaying:
            self.phase, self.replaying = 0, True
        elif delta > 0 and self.phase == LAST_PHASE:
            self.session.step(1)
            self.phase = 0
        else:
            self.phase = max(0, min(LAST_PHASE, self.phase + delta))
            self.replaying = True
        self.show_state()

    def action_toggle_theme(self) -> None:
        """t: the light (projector) theme, or back to the dark one."""
        self.theme = DARK_THEME if self.theme == LIGHT_THEME else LIGHT_THEME

    def watch_theme(self, theme: str) -> None:
        """The panels' own colours follow the theme."""
        if getattr(self, "mounted", False):
            self.apply_theme()

    def apply_theme(self) -> None:
        self.show_legend()
        self.world.restyle()
        self.rules.restyle()
        self.show_state()

    def action_situations(self) -> None:
        """p: the menu of prepared situations."""
        if not isinstance(self.screen, SituationScreen):
            self.push_screen(SituationScreen(), self.prepare)

    def prepare(self, name: str | None) -> None:
        """Restart the world in situation ``name`` (None: the menu was closed)."""
        if name is None:
            return
        try:
            situation = self.session.prepare(name)
        except ValueError as err:
            self.say(str(err))
            return
        self.pause_run()  # a situation is there to be looked at: space plays on
        self.phase = LAST_PHASE
        self.show_state()
        self.say(f"paused in: {situation.title}")

    def action_move(self, rows: int) -> None:
        """↑ ↓ PgUp PgDn Home End: move in the rule table (or scroll the cycle view)."""
        if self.cycle_open:
            self.cycle_box.scroll_to(y=self.cycle_box.scroll_y + rows, animate=False)
            return
        self.rules.move_cursor(rows)
        self.rules_title.update(summary(self.session, self.session.node_names[self.selected],
                                        self.rules, self.rules_title.size.width), layout=False)

    def action_jump_fired(self) -> None:
        """f: put the cursor on the rule that fired."""
        if not self.rules.jump_to_fired():
            self.say("no rule fired in the last cycle of this LCS")

    def action_sort(self) -> None:
        """o: sort the rules by strength, σ or id."""
        self.rules.next_sort()
        self.show_state()

    def action_filter(self) -> None:
        """m: all rules, the matched ones, or the matching pool only."""
        self.rules.next_filter()
        self.show_state()


def main(argv: list[str] | None = None) -> int:
    """The ``dhlcs-tui`` console script."""
    from .cli import run

    return run(argv, DhlcsApp)
