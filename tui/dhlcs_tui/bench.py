"""Frame-rate benchmark: run the app headless while playing and count what it did.

    uv run python -m dhlcs_tui.bench [--size 120x40] [--fps 20] [--speed 1] [--seconds 3]

The timer drops late ticks, so "ticks/s" is the rate the machine sustains
(it cannot exceed --fps); "paints/s" counts screen updates the compositor
actually produced. Prints numbers only; no test depends on them.
"""

from __future__ import annotations

import argparse
import asyncio
import time

from textual._compositor import Compositor

from .app import DhlcsApp
from .session import Session


async def measure(size: tuple[int, int], fps: int, speed: int, seconds: float) -> dict:
    """Play for ``seconds`` of wall-clock time; return ticks, paints and steps per second."""
    paints = 0
    original = Compositor.render_update

    def counting(self, *args, **kwargs):
        nonlocal paints
        paints += 1
        return original(self, *args, **kwargs)

    Compositor.render_update = counting
    try:
        app = DhlcsApp(Session(), fps=fps, paused=True, speed=speed)
        async with app.run_test(size=size) as pilot:
            await pilot.pause()
            paints, ticks, cycle = 0, app.ticks, app.session.cycle
            start = time.perf_counter()
            app.action_toggle_play()
            await asyncio.sleep(seconds)
            app.action_toggle_play()
            elapsed = time.perf_counter() - start
            ticks, steps = app.ticks - ticks, app.session.cycle - cycle
    finally:
        Compositor.render_update = original
    return {"ticks/s": ticks / elapsed, "paints/s": paints / elapsed, "steps/s": steps / elapsed}


def main() -> None:
    p = argparse.ArgumentParser(prog="python -m dhlcs_tui.bench")
    p.add_argument("--size", default="120x40")
    p.add_argument("--fps", type=int, default=20)
    p.add_argument("--speed", type=int, default=1)
    p.add_argument("--seconds", type=float, default=3.0)
    args = p.parse_args()
    width, height = map(int, args.size.split("x"))
    result = asyncio.run(measure((width, height), args.fps, args.speed, args.seconds))
    print(f"{width}x{height} fps={args.fps} speed={args.speed}: "
          + "  ".join(f"{k} {v:.1f}" for k, v in result.items()))


if __name__ == "__main__":
    main()
