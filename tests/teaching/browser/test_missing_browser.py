"""Without Chromium the browser tests skip locally (saying how to install it) and fail in CI.

`require_chromium` is what the `chromium_path` fixture, and so every browser test, calls first.
"""

import pytest

from .conftest import require_chromium


@pytest.fixture
def no_browser(monkeypatch):
    monkeypatch.setenv("DHLCS_CHROMIUM", "/nonexistent/chromium")


def test_missing_browser_is_a_skip_locally(no_browser, monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception) as skipped:
        require_chromium()
    assert "apt-get install -y --no-install-recommends chromium-headless-shell" in str(skipped.value)


@pytest.mark.parametrize("ci", ["true", "1"])
def test_missing_browser_is_a_failure_in_ci(no_browser, monkeypatch, ci):
    monkeypatch.setenv("CI", ci)
    with pytest.raises(pytest.fail.Exception) as failed:
        require_chromium()
    assert "CI=true and no Chromium found" in str(failed.value)
    assert "chromium-headless-shell" in str(failed.value)


def test_a_named_browser_is_used(monkeypatch, tmp_path):
    fake = tmp_path / "chromium"
    fake.write_text("#!/bin/sh\n")
    fake.chmod(0o755)
    monkeypatch.setenv("DHLCS_CHROMIUM", str(fake))
    assert require_chromium() == str(fake)
