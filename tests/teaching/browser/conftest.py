"""Fixtures for the real-browser tests: a JupyterLab server and Debian's headless Chromium.

The server is a real `jupyter lab` on 127.0.0.1 (a free port, no token) serving a temporary
copy of `notebooks/` and of `tests/teaching/browser/fixtures/`, so autosave never writes into
the repo. Chromium is Debian's `chromium-headless-shell` (or `chromium`), driven by Playwright
through `executable_path`; Playwright's own browser download is never used. The server, the
browser and Playwright itself live for the duration of tests/teaching/browser only (package
scope).

Without a browser the tests are skipped locally and fail when `CI=true`.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import nbformat
import pytest
from playwright.sync_api import Browser, Page, sync_playwright

from ...paths import ROOT as REPO
from ..notebook_helpers import read, with_test_parameters
from .lab import ConsoleLog, shut_down_kernels

NOTEBOOKS = REPO / "notebooks"
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SCREENSHOTS = REPO / "out" / "browser"

# Where Debian puts the binaries (the /usr/bin names are wrappers or links to these).
CHROMIUM_CANDIDATES = (
    "/usr/lib/chromium/chromium-headless-shell",
    "/usr/bin/chromium-headless-shell",
    "/usr/lib/chromium/chromium",
)
INSTALL_HINT = (
    "install Debian's headless Chromium: "
    "sudo apt-get install -y --no-install-recommends chromium-headless-shell "
    "(or set DHLCS_CHROMIUM=/path/to/chromium)"
)
VIEWPORT = {"width": 1280, "height": 900}
CHROMIUM_ARGS = [
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def find_chromium() -> str | None:
    """The Chromium binary to use: $DHLCS_CHROMIUM if set, else Debian's install, else None."""
    chosen = os.environ.get("DHLCS_CHROMIUM")
    candidates = (chosen,) if chosen else CHROMIUM_CANDIDATES
    for path in candidates:
        if path and os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    return None


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def require_chromium() -> str:
    """The Chromium binary; without one, skip (saying how to install it), or fail in CI."""
    path = find_chromium()
    if path is None:
        message = f"no Chromium found ({', '.join(CHROMIUM_CANDIDATES)}); {INSTALL_HINT}"
        if in_ci():
            pytest.fail(f"CI=true and {message}", pytrace=False)
        pytest.skip(message)
    return path


@pytest.fixture(scope="package")
def chromium_path() -> str:
    return require_chromium()


# Playwright lives only while tests/teaching/browser runs (package scope), not for the whole
# session: its sync API keeps an asyncio loop marked as running, and later tests that start
# their own loop (Textual's run_test, pytest-asyncio) would fail with "cannot be called from a
# running event loop". That is why these fixtures are ours and not pytest-playwright's
# (session-wide).
@pytest.fixture(scope="package")
def browser(chromium_path) -> Iterator[Browser]:
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item, call):
    report = yield
    setattr(item, f"report_{report.when}", report)
    return report


@pytest.fixture
def page(browser, request) -> Iterator[Page]:
    """A fresh browser context and page per test; on failure a screenshot of it in
    out/browser/FAILED-<test>.png."""
    context = browser.new_context(viewport=VIEWPORT)
    page = context.new_page()
    yield page
    report = getattr(request.node, "report_call", None)
    if report is not None and report.failed:
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        name = re.sub(r"[^\w.-]+", "_", request.node.name)
        page.screenshot(path=str(SCREENSHOTS / f"FAILED-{name}.png"))
    context.close()


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


LAB_SETTINGS = {
    # No news and no update checks: nothing leaves the machine.
    "apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False},
    # Keep every cell in the DOM, so the checks see cells scrolled out of view too.
    "notebook-extension/tracker": {"windowingMode": "none"},
}


def write_lab_settings(settings_dir: Path) -> None:
    for name, values in LAB_SETTINGS.items():
        path = settings_dir / "@jupyterlab" / f"{name}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))


def wait_for_server(url: str, proc: subprocess.Popen, log: Path, timeout: float = 90.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"jupyter lab exited with {proc.returncode}:\n{log.read_text()}")
        try:
            with urllib.request.urlopen(f"{url}api/status", timeout=2) as response:
                if response.status == 200:
                    return
        except OSError:
            time.sleep(0.25)
    raise RuntimeError(f"jupyter lab did not answer at {url} within {timeout:.0f} s:\n{log.read_text()}")


@pytest.fixture(scope="package")
def lab_server(chromium_path) -> Iterator[str]:
    """A JupyterLab server on a temporary copy of the notebooks; yields its base URL."""
    with tempfile.TemporaryDirectory(prefix="dhlcs-browser-") as tmp:
        tmp_path = Path(tmp)
        root = tmp_path / "root"
        if NOTEBOOKS.is_dir():
            shutil.copytree(NOTEBOOKS, root / "notebooks", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
            # The sizes the notebook marks "# tests: X" in its parameters cell, as in the
            # headless notebook tests: the browser tests check the front end, not long runs.
            for path in NOTEBOOKS.glob("*.ipynb"):
                nbformat.write(with_test_parameters(read(path)), root / "notebooks" / path.name)
        shutil.copytree(FIXTURES, root / "fixtures")
        settings = tmp_path / "user-settings"
        write_lab_settings(settings)
        port = free_port()
        env = {
            **os.environ,
            "JUPYTER_CONFIG_DIR": str(tmp_path / "config"),
            "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"),
            "IPYTHONDIR": str(tmp_path / "ipython"),
        }
        env.pop("MPLBACKEND", None)  # the kernel picks its inline backend, as for a student
        log = tmp_path / "jupyter.log"
        command = [
            sys.executable, "-m", "jupyterlab",
            "--no-browser", "--allow-root",
            "--ip=127.0.0.1", f"--port={port}", "--ServerApp.port_retries=0",
            "--IdentityProvider.token=", "--ServerApp.password=",
            f"--ServerApp.root_dir={root}",
            f"--LabApp.user_settings_dir={settings}",
            f"--LabApp.workspaces_dir={tmp_path / 'workspaces'}",
            "--LabApp.news_url=None",
            "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
            "--LabApp.extension_manager=readonly",
        ]
        with log.open("w") as log_file:
            proc = subprocess.Popen(command, cwd=root, env=env, stdout=log_file, stderr=subprocess.STDOUT)
        url = f"http://127.0.0.1:{port}/"
        try:
            wait_for_server(url, proc, log)
            yield url
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


@pytest.fixture
def console(page, lab_server) -> ConsoleLog:
    """Console errors, page errors and any request that tries to leave 127.0.0.1."""
    log = ConsoleLog.attach(page, lab_server)
    yield log
    shut_down_kernels(page, lab_server)


@pytest.fixture(scope="package")
def screenshot_dir() -> Path:
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    return SCREENSHOTS
