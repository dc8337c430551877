"""Without Chromium the browser tests skip locally (saying how to install it) and fail in CI."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def run_harness_without_browser(ci: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "DHLCS_CHROMIUM": "/nonexistent/chromium", "CI": ci}
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider",
         str(HERE / "test_harness.py")],
        cwd=HERE.parents[1], env=env, capture_output=True, text=True, timeout=120,
    )


@pytest.mark.timeout(150)
def test_missing_browser_is_a_skip_locally():
    result = run_harness_without_browser(ci="")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "2 skipped" in result.stdout
    assert "apt-get install -y --no-install-recommends chromium-headless-shell" in result.stdout


@pytest.mark.timeout(150)
def test_missing_browser_is_a_failure_in_ci():
    result = run_harness_without_browser(ci="true")
    assert result.returncode != 0
    assert "CI=true and no Chromium found" in result.stdout
    assert "skipped" not in result.stdout
