"""Frame-rate benchmark: run the app headless while playing and count what it did.

    uv run python -m dhlcs_tui.bench [--size 120x40] [--fps 20] [--speed 1] [--seconds 3]
                                     [--no-cycle-view]

By default it measures at 120 x 40 with the cycle view open (the heaviest panel).

The timer drops late ticks, so "ticks/s" is the rate the machine sustains (it
cannot exceed --fps). "frames/s" counts the ticks whose new picture reached
the screen: after each tick the app asks, through the public
``App.call_after_refresh``, to be told when the screen has been refreshed,
and counts those calls (two ticks drawn by one refresh count once). "cpu ms/frame" is the process's CPU time per frame
(``time.process_time``): on a machine shared with others it is a steadier
guide than the rates, since 20 fps needs under 50 ms per frame. Prints numbers
only; no test depends on them.
"""

from __future__ import annotations

import argparse
import asyncio
import time

from .app import DhlcsApp
from .session import Session


class CountingApp(DhlcsApp):
    """The app, counting the screen refreshes that follow a tick."""

    frames = 0

    def on_tick(self) -> None:
        super().on_tick()
        self.call_after_refresh(self.count_frame, self.ticks)

    def count_frame(self, tick: int) -> None:
        """A refresh has shown tick ``tick``: a frame, unless a later tick was drawn
        in the same refresh (then that one's call counts it)."""
        if tick == self.ticks:
            self.frames += 1


async def measure(size: tuple[int, int], fps: int, speed: int, seconds: float,
                  cycle_view: bool = False) -> dict:
    """Play for ``seconds`` of wall-clock time; return ticks, frames and steps per second."""
    app = CountingApp(Session(), fps=fps, paused=True, speed=speed)
    async with app.run_test(size=size) as pilot:
        if cycle_view:
            await pilot.press("c")
        await pilot.pause()
        ticks, cycle = app.ticks, app.session.cycle
        app.frames = 0
        start, cpu = time.perf_counter(), time.process_time()
        app.action_toggle_play()
        await asyncio.sleep(seconds)
        app.action_toggle_play()
        elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
        frames = app.frames
        ticks, steps = app.ticks - ticks, app.session.cycle - cycle
    return {"ticks/s": ticks / elapsed, "frames/s": frames / elapsed, "steps/s": steps / elapsed,
            "cpu ms/frame": 1000 * cpu / max(1, frames)}


def main() -> None:
    p = argparse.ArgumentParser(prog="python -m dhlcs_tui.bench")
    p.add_argument("--size", default="120x40", help="terminal size COLSxROWS (default 120x40)")
    p.add_argument("--fps", type=int, default=20,
                   help="the frame rate asked of the app (default 20); the bench measures "
                        "what it reaches")
    p.add_argument("--speed", type=int, default=1, help="controller steps per frame (default 1)")
    p.add_argument("--seconds", type=float, default=3.0,
                   help="how long to measure (default 3)")
    p.add_argument("--no-cycle-view", dest="cycle_view", action="store_false",
                   help="measure the main panels (default: the cycle view open)")
    args = p.parse_args()
    width, height = map(int, args.size.split("x"))
    result = asyncio.run(measure((width, height), args.fps, args.speed, args.seconds,
                                 args.cycle_view))
    view = " cycle-view" if args.cycle_view else ""
    print(f"{width}x{height} fps={args.fps} speed={args.speed}{view}: "
          + "  ".join(f"{k} {v:.1f}" for k, v in result.items())
          + f"  (measured over {args.seconds:g} s on this machine, which may be shared and "
          "loaded: a lower bound, not a promise)")


if __name__ == "__main__":
    main()
