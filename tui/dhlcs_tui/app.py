"""dhlcs-tui: watch the paper's five-LCS controller drive the robot, step by step.

One :class:`DhlcsApp` holds a :class:`~dhlcs_tui.session.Session` and a timer.
Every tick does a fixed amount of simulated work (``speed`` controller steps),
then hands the new records down to the panels. Tests drive a paused app with
key presses; nothing here depends on wall-clock time except the timer's pace.
"""

from __future__ import annotations

from pathlib import Path

from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.widgets import Footer, Static

from .help_screen import HelpScreen
from .session import SPEEDS, Session
from .widgets import HierarchyPanel, PerformancePlot, RuleTable, StatusBar, WorldView
from .widgets.rule_table import HEADER, summary
from .widgets.world_view import LEGEND_TEXT

MIN_WIDTH, MIN_HEIGHT = 60, 20
"""Below this the panels cannot be drawn; the app says so instead."""
SCREENSHOT_DIR = Path("out", "screenshots")
"""Where ``s`` saves SVGs by default (relative to the working directory; out/ is ignored)."""
EMERGENCY_TEXT = "!! EMERGENCY: the object is near the goal; the robot should ESCAPE to L !!"


class DhlcsApp(App[None]):
    """The terminal demo: world, hierarchy, rules, performance, status and keys."""

    CSS_PATH = "app.tcss"
    TITLE = "dhlcs-tui"
    ENABLE_COMMAND_PALETTE = False  # every key must fit the footer at 80 columns
    HORIZONTAL_BREAKPOINTS = [(0, "-too-narrow"), (MIN_WIDTH, "-narrow"), (110, "-wide"),
                              (160, "-huge")]
    VERTICAL_BREAKPOINTS = [(0, "-too-short"), (MIN_HEIGHT, "-short"), (32, "-tall"),
                            (50, "-very-tall")]
    BINDINGS = [
        Binding("space", "toggle_play", "Play"),
        Binding("n,right", "single_step", "Step", key_display="n/→"),
        Binding("plus,equals_sign", "faster", "Fast", key_display="+"),
        Binding("minus", "slower", "Slow", key_display="-"),
        Binding("1", "select_lcs(0)", "LCS", key_display="1-5"),
        *(Binding(str(k), f"select_lcs({k - 1})", show=False) for k in range(2, 6)),
        Binding("a", "next_approach", "Approach"),
        Binding("r", "reset", "Reset"),
        Binding("s", "save_svg", "SVG"),
        Binding("question_mark", "help", "Help", key_display="?"),
        Binding("q", "quit", "Quit"),
    ]

    def __init__(self, session: Session | None = None, *, fps: int = 20, paused: bool = False,
                 speed: int = 1, screenshot_dir: str | Path = SCREENSHOT_DIR) -> None:
        super().__init__()
        self.session = session or Session()
        self.fps = fps
        self.playing = not paused
        self.speed_index = SPEEDS.index(speed)
        self.selected = 0
        self.screenshot_dir = Path(screenshot_dir)
        self.ticks = 0

    @property
    def speed(self) -> int:
        """Controller steps per timer tick."""
        return SPEEDS[self.speed_index]

    def compose(self) -> ComposeResult:
        """The panels; app.tcss places them. Every tick updates the widgets kept
        here as attributes, so :meth:`show_state` does no DOM queries."""
        self.world = WorldView(id="world")
        self.hierarchy = HierarchyPanel(self.session, id="hierarchy")
        self.rules_title = Static(id="rules-title")
        self.rules = RuleTable(id="rules")
        self.plot = PerformancePlot(id="performance")
        self.status = StatusBar(id="status")
        with Vertical(id="main") as self.main:
            yield Static(EMERGENCY_TEXT, id="emergency")
            with Horizontal(id="top"):
                with Vertical(id="world-box") as self.world_box:
                    yield self.world
                    yield Static(LEGEND_TEXT, id="legend")
                with VerticalScroll(id="hierarchy-box"):
                    yield self.hierarchy
            with Horizontal(id="bottom"):
                with Vertical(id="rules-box") as self.rules_box:
                    yield self.rules_title
                    yield Static(HEADER, id="rules-header")
                    yield self.rules
                yield self.plot
            yield self.status
        yield Static(f"Terminal too small: dhlcs-tui needs at least {MIN_WIDTH} x {MIN_HEIGHT}."
                     "\nEnlarge the window, or press q to quit.", id="too-small")
        yield Footer(compact=True)

    def on_mount(self) -> None:
        """Titles, the first picture, and the (possibly paused) animation timer."""
        titles = {"#world-box": "World", "#hierarchy-box": "Hierarchy (top level first)",
                  "#rules-box": "Rules", "#performance": "Performance"}
        for selector, title in titles.items():
            self.query_one(selector).border_title = title
        self.timer = self.set_interval(1 / self.fps, self.on_tick, pause=not self.playing)
        self.show_state()

    def on_resize(self) -> None:
        """Redraw every panel once the new layout is in place (the panel's lines
        depend on its width; the world and the plot follow their own resize)."""
        self.hierarchy.refresh(layout=True)
        self.call_after_refresh(self.show_state)

    # -- the simulation ---------------------------------------------------------
    def on_tick(self) -> None:
        """One timer tick: a fixed number of steps, then one redraw."""
        self.ticks += 1
        self.advance(self.speed)

    def advance(self, steps: int) -> None:
        """Step the controller and show the result."""
        self.session.step(steps)
        self.show_state()

    def show_state(self) -> None:
        """Hand the latest records down to every panel (attributes down)."""
        session = self.session
        name = session.node_names[self.selected]
        snap = session.snapshot
        with self.batch_update():
            self.world.show(snap)
            self.world_box.border_subtitle = (
                f"episode {snap.episode}: caught {snap.catches}, goal {snap.goals_reached}")
            self.hierarchy.show(session, self.selected)
            self.rules_box.border_title = f"Rules of [{self.selected + 1}] {name}"
            self.rules_title.update(summary(session, name), layout=False)
            self.rules.show(session, name)
            self.plot.show(session.history, session.controller.performance.window)
            self.status.show(session, self.playing, self.speed, self.fps)
            self.main.set_class(snap.emergency, "-emergency")

    # -- actions (one per key) --------------------------------------------------
    def action_toggle_play(self) -> None:
        """Space: start or stop the animation."""
        self.playing = not self.playing
        self.timer.resume() if self.playing else self.timer.pause()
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
            self.rules.scroll_home(animate=False)
            self.show_state()

    def action_next_approach(self) -> None:
        """a: the next approach, restarted from cycle 0 with the same seed."""
        self.session.next_approach()
        self.show_state()
        self.notify(f"approach {self.session.approach} (restarted, seed {self.session.seed})")

    def action_reset(self) -> None:
        """r: start the run again from cycle 0."""
        self.session.reset()
        self.show_state()

    def action_save_svg(self) -> None:
        """s: save an SVG screenshot in the screenshot directory (made if missing)."""
        try:
            self.screenshot_dir.mkdir(parents=True, exist_ok=True)
            path = self.save_screenshot(path=str(self.screenshot_dir))
        except OSError as err:
            self.notify(f"could not save the screenshot: {err}", severity="error")
            return
        self.notify(f"saved {path}")

    def action_help(self) -> None:
        """?: the help screen."""
        if not isinstance(self.screen, HelpScreen):
            self.push_screen(HelpScreen())


def main(argv: list[str] | None = None) -> int:
    """The ``dhlcs-tui`` console script."""
    from .cli import run

    return run(argv, DhlcsApp)
