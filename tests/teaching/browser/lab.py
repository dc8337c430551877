"""Driving JupyterLab in Chromium the way a student does, and reading what the student sees.

Everything here goes through the page: menus are clicked, sliders get key presses and drags,
and the checks read the rendered DOM (never the kernel), so a widget that works in Python but
not in the browser is caught.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

from playwright.sync_api import ConsoleMessage, Locator, Page, Route, expect

OPEN_TIMEOUT_MS = 60_000  # opening a notebook and starting its kernel, on a loaded machine
RUN_TIMEOUT_MS = 120_000  # running all cells of one notebook
CHANGE_TIMEOUT_MS = 20_000  # a widget callback's round trip to the kernel

# Text that JupyterLab shows instead of a widget when the front end cannot render it.
WIDGET_FAILURES = ("Error displaying widget", "Loading widget...", "Failed to load model class")
# A widget's Python repr (IntSlider(value=3), interactive(children=(...)), VBox(children=...)):
# what a student sees when the widget front end is missing.
WIDGET_REPR = re.compile(
    r"\b[A-Za-z]\w*\((?:children|value|description|options|index|layout|style|min|max)="
)

# Everything a notebook, a widget or JupyterLab logs as an error fails the test, except
# messages matching these patterns. None is needed today; an entry needs a reason beside it.
IGNORED_CONSOLE: tuple[re.Pattern[str], ...] = ()


@dataclass
class ConsoleLog:
    """Errors the page reported: console.error, uncaught exceptions, requests off the machine."""

    base_url: str
    errors: list[str] = field(default_factory=list)
    external_requests: list[str] = field(default_factory=list)

    @classmethod
    def attach(cls, page: Page, base_url: str) -> ConsoleLog:
        log = cls(base_url)
        page.on("console", log._on_console)
        page.on("pageerror", lambda error: log.errors.append(f"uncaught: {error}"))
        page.context.route(lambda url: not url.startswith(base_url), log._block)
        return log

    def _on_console(self, message: ConsoleMessage) -> None:
        if message.type != "error":
            return
        location = message.location.get("url", "") if message.location else ""
        text = f"{message.text} ({location})" if location else message.text
        if not any(pattern.search(text) for pattern in IGNORED_CONSOLE):
            self.errors.append(text)

    def _block(self, route: Route) -> None:
        self.external_requests.append(route.request.url)
        route.abort()

    def problems(self) -> list[str]:
        return [f"console error: {e}" for e in self.errors] + [
            f"request off the machine: {url}" for url in self.external_requests
        ]


def shut_down_kernels(page: Page, base_url: str) -> None:
    """Stop every kernel the server runs, so kernels from earlier tests do not pile up.

    Goes through the browser's own session (its cookies and XSRF token), as JupyterLab does.
    """
    xsrf = next((c["value"] for c in page.context.cookies() if c["name"] == "_xsrf"), "")
    api = page.context.request
    for kernel in api.get(f"{base_url}api/kernels").json():
        response = api.delete(f"{base_url}api/kernels/{kernel['id']}", headers={"X-XSRFToken": xsrf})
        assert response.ok, f"could not shut down kernel {kernel['id']}: {response.status}"


def notebook_panel(page: Page) -> Locator:
    """The notebook the student is looking at (JupyterLab keeps hidden tabs in the DOM)."""
    return page.locator(".jp-NotebookPanel:visible")


def kernel_status(page: Page) -> Locator:
    return notebook_panel(page).locator(".jp-Notebook-ExecutionIndicator")


@dataclass
class Notebook:
    """An open notebook: its panel, and for each code cell whether it has code to run."""

    page: Page
    panel: Locator
    runnable: list[bool]


def code_cells_to_run(local_file: Path) -> list[bool]:
    """For each code cell of the .ipynb file, whether it has code (JupyterLab skips empty ones)."""
    cells = json.loads(local_file.read_text(encoding="utf-8"))["cells"]
    return ["".join(c["source"]).strip() != "" for c in cells if c["cell_type"] == "code"]


# The student's view of the kernel: the status bar says "Python 3 (ipykernel) | Idle" once the
# kernel is connected (before that it says "No Kernel | Initializing", while the toolbar's
# indicator already claims "idle"), and nothing is queued: no cell shows [*].
KERNEL_READY_JS = """([runnable]) => {
    const panel = [...document.querySelectorAll('.jp-NotebookPanel')]
        .find(p => p.offsetParent !== null);
    if (!panel) return false;
    const bar = document.querySelector('#jp-main-statusbar')?.innerText ?? '';
    if (!/Python[^\\n|]*\\| Idle/.test(bar)) return false;
    if (panel.querySelector('.jp-Notebook-ExecutionIndicator')?.dataset.status !== 'idle') return false;
    const cells = [...panel.querySelectorAll('.jp-CodeCell')];
    if (cells.length !== runnable.length) return false;
    return !cells.some(c => (c.querySelector('.jp-InputPrompt')?.textContent ?? '').includes('*'));
}"""

# After Run All Cells: the kernel is ready again and every cell with code has an execution
# count, unless a cell failed (JupyterLab then does not run the cells after it).
RUN_DONE_JS = """([runnable]) => {
    if (!(""" + KERNEL_READY_JS + """)([runnable])) return false;
    const panel = [...document.querySelectorAll('.jp-NotebookPanel')]
        .find(p => p.offsetParent !== null);
    const cells = [...panel.querySelectorAll('.jp-CodeCell')];
    if (panel.querySelector('[data-mime-type="application/vnd.jupyter.stderr"]')) return true;
    return cells.every((c, i) => !runnable[i]
        || /\\[\\d+\\]/.test(c.querySelector('.jp-InputPrompt')?.textContent ?? ''));
}"""


def open_notebook(page: Page, base_url: str, path: str, local_file: Path) -> Notebook:
    """Open `path` (relative to the server root; `local_file` is the same notebook on disk)
    with a fresh workspace, and wait until all its cells are shown and the kernel is idle."""
    runnable = code_cells_to_run(local_file)
    page.goto(f"{base_url}lab/tree/{path}?reset", timeout=OPEN_TIMEOUT_MS)
    panel = notebook_panel(page)
    panel.locator(".jp-Notebook").wait_for(timeout=OPEN_TIMEOUT_MS)
    page.wait_for_function(KERNEL_READY_JS, arg=[runnable], timeout=OPEN_TIMEOUT_MS, polling=100)
    # More room for the notebook: hide the file browser (clicking its open tab closes it).
    if page.locator("#jp-left-stack:visible").count():
        page.locator(".jp-SideBar.jp-mod-left .lm-TabBar-tab.lm-mod-current").click()
        expect(page.locator("#jp-left-stack")).to_be_hidden()
    return Notebook(page, panel, runnable)


def run_all_cells(notebook: Notebook) -> None:
    """Run → Run All Cells, then wait until every cell ran (or one failed) and the kernel is idle."""
    page = notebook.page
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
    page.wait_for_function(RUN_DONE_JS, arg=[notebook.runnable], timeout=RUN_TIMEOUT_MS, polling=250)
    # Let the widget views that the last messages created finish rendering.
    expect(notebook.panel.get_by_text("Loading widget...")).to_have_count(0)


def wait_until_idle(notebook: Notebook) -> None:
    """Wait until the kernel has handled every widget event (its replies, such as a
    redrawn plot, are then on their way) and the browser has painted them."""
    notebook.page.wait_for_function(
        KERNEL_READY_JS, arg=[notebook.runnable], timeout=RUN_TIMEOUT_MS, polling=100
    )
    notebook.page.evaluate(
        "() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))"
    )


def output_problems(notebook: Notebook) -> list[str]:
    """What a student would see as broken: tracebacks and stderr, cells that did not run,
    widgets that did not render (an error message or the widget's text repr instead)."""
    return notebook.panel.evaluate(
        """(panel, [failures, reprSource, runnable]) => {
            const repr = new RegExp(reprSource);
            const problems = [];
            const cells = [...panel.querySelectorAll('.jp-CodeCell')];
            if (cells.length !== runnable.length) {
                problems.push(`${cells.length} code cells on screen, ${runnable.length} in the file`);
            }
            cells.forEach((cell, i) => {
                const where = `code cell ${i + 1}`;
                const prompt = cell.querySelector('.jp-InputPrompt')?.textContent ?? '';
                if (runnable[i] && !/\\[\\d+\\]/.test(prompt)) {
                    problems.push(`${where} did not run (prompt ${prompt.trim()})`);
                }
                for (const out of cell.querySelectorAll('.jp-OutputArea-output')) {
                    const mime = out.dataset.mimeType ?? '';
                    const text = out.innerText.trim();
                    const tail = text.split('\\n').slice(-3).join(' | ').slice(0, 300);
                    if (mime === 'application/vnd.jupyter.stderr') {
                        const kind = /Traceback|Error|Exception/.test(text) ? 'an error' : 'stderr';
                        problems.push(`${where} shows ${kind}: ${tail}`);
                    } else if (mime === 'text/plain' || mime === 'application/vnd.jupyter.stdout') {
                        if (repr.test(text)) problems.push(`${where} shows a widget as text: ${tail}`);
                    }
                    for (const f of failures) {
                        if (text.includes(f)) problems.push(`${where} shows "${f}": ${tail}`);
                    }
                }
            });
            return [...new Set(problems)];
        }""",
        [list(WIDGET_FAILURES), WIDGET_REPR.pattern, notebook.runnable],
    )


def widget_count(notebook: Notebook) -> int:
    """How many widget views JupyterLab rendered as outputs."""
    return notebook.panel.locator(".jp-OutputArea-output > .jupyter-widgets").count()


# Finding things as a student does: the cell by its code, controls by their labels.


def output_of(panel: Locator, code: str) -> Locator:
    """The output area of the code cell whose source contains `code`."""
    cell = panel.locator(".jp-CodeCell").filter(
        has=panel.page.locator(".jp-InputArea", has_text=code)
    )
    expect(cell).to_have_count(1)
    return cell.locator(".jp-Cell-outputArea")


def highlighted_row(scope: Locator) -> Locator:
    """The table row a widget view highlights (e.g. the auction's winner)."""
    return scope.locator("tr[style*='background']")


def table_row(scope: Locator, first_cell: str) -> Locator:
    """The table row whose first cell reads `first_cell` (e.g. a rule's index or an LCS's
    name); check its cells with `expect(row.locator("td")).to_have_text([...])`."""
    first = scope.page.locator("td:first-child", has_text=re.compile(f"^\\s*{re.escape(first_cell)}\\s*$"))
    return scope.locator("tr").filter(has=first)


def plot_source(scope: Locator) -> str:
    """The src of the (first visible) plot image of a widget view; it changes on a redraw."""
    image = scope.locator("img.widget-image:visible").first
    expect(image).to_have_attribute("src", re.compile(r"^blob:"))
    return image.get_attribute("src") or ""


def expect_redrawn(scope: Locator, old_source: str) -> None:
    image = scope.locator("img.widget-image:visible").first
    expect(image).not_to_have_attribute("src", old_source, timeout=CHANGE_TIMEOUT_MS)


def type_into(field: Locator, text: str) -> None:
    """Click a text box, select what is there and type `text` key by key."""
    field.click()
    field.press("ControlOrMeta+a")
    field.press_sequentially(text)


def slider(panel: Locator, description: str) -> Locator:
    return panel.locator(".widget-slider").filter(
        has=panel.page.locator(".widget-label", has_text=re.compile(f"^{re.escape(description)}$"))
    )


def slider_readout(control: Locator) -> Locator:
    return control.locator(".widget-readout")


def press_slider(control: Locator, key: str, times: int = 1) -> None:
    """Click a slider's handle (it takes the focus) and press a key, like ArrowRight."""
    handle = control.locator(".noUi-handle")
    handle.click()
    expect(handle).to_be_focused()
    for _ in range(times):
        handle.press(key)


def drag_slider(control: Locator, fraction: float) -> None:
    """Drag a slider's handle with the mouse to `fraction` (0..1) of the track; a fraction
    below 0 or above 1 drags past the end, where the handle stops at the minimum or maximum
    (the sure way to reach them on a long range, where one pixel is many steps)."""
    page = control.page
    control.scroll_into_view_if_needed()
    handle = control.locator(".noUi-handle").bounding_box()
    track = control.locator(".noUi-base").bounding_box()
    assert handle and track, "slider is not on screen"
    page.mouse.move(handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2)
    page.mouse.down()
    target_x = track["x"] + fraction * track["width"]
    page.mouse.move(target_x, handle["y"] + handle["height"] / 2, steps=8)
    page.mouse.up()


def button(panel: Locator, label: str) -> Locator:
    return panel.locator("button.jupyter-button", has_text=re.compile(f"^\\s*{re.escape(label)}\\s*$"))


def play_button(scope: Locator) -> Locator:
    """The ▶ button of the Play control in `scope` (it shows ⏸ while playing)."""
    return scope.locator(".widget-play button").first


def screenshot(page: Page, path: Path, focus: Locator | None = None) -> Path:
    """Save what is on screen (scrolled to `focus` if given) as a PNG."""
    if focus is not None:
        focus.evaluate("element => element.scrollIntoView({block: 'center'})")
    page.mouse.move(0, 0)  # no hover highlight in the picture
    page.screenshot(path=str(path))
    return path
