"""The dhlcs-tui console script from a freshly built wheel in a fresh venv.

Slow-ish (build + install from the uv cache: about 5 s with a warm cache); set
DHLCS_SKIP_WHEEL=1 to skip it. Needs `uv` on PATH and PyPI (or a warm cache).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from ..paths import ROOT

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(os.environ.get("DHLCS_SKIP_WHEEL") == "1", reason="DHLCS_SKIP_WHEEL=1"),
    pytest.mark.skipif(shutil.which("uv") is None, reason="needs uv"),
]


def run(*args: str, cwd: Path = ROOT, env: dict | None = None) -> subprocess.CompletedProcess:
    out = subprocess.run(list(args), cwd=cwd, capture_output=True, text=True, timeout=300,
                         env=env)
    assert out.returncode == 0, out.stderr[-2000:]
    return out


def test_installed_wheel_runs_dhlcs_tui(tmp_path):
    dist, venv = tmp_path / "dist", tmp_path / "venv"
    run("uv", "build", "--wheel", "--out-dir", str(dist))
    (wheel,) = dist.glob("*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "dhlcs_tui/app.tcss" in names and "dhlcs_tui/app.py" in names
    env = {k: v for k, v in os.environ.items() if k != "VIRTUAL_ENV"}
    run("uv", "venv", "--python", sys.executable, str(venv), cwd=tmp_path, env=env)
    python = venv / "bin" / "python"
    run("uv", "pip", "install", "--python", str(python), str(wheel), cwd=tmp_path, env=env)
    out = run(str(venv / "bin" / "dhlcs-tui"), "--frames", "1", cwd=tmp_path, env=env)
    lines = out.stdout.splitlines()
    assert lines[0].startswith("cycle 1 ") and lines[1] == "#" * 80
    # The packaged stylesheet parses: build the app's CSS in the installed copy.
    code = ("import asyncio; from dhlcs_tui.app import DhlcsApp\n"
            "async def go():\n"
            "    app = DhlcsApp(paused=True)\n"
            "    async with app.run_test() as pilot:\n"
            "        await pilot.press('n'); assert app.session.cycle == 1\n"
            "asyncio.run(go()); print('ok')")
    assert run(str(python), "-c", code, cwd=tmp_path, env=env).stdout.strip() == "ok"
