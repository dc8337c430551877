"""Write an SVG screenshot of a paused, seeded run after some key presses.

    uv run python -m dhlcs_tui.screenshot docs/dhlcs-tui.svg [--size 120x40]
        [--approach C] [--seed 1] [--keys n*12,4] [--theme dark|light]

``--keys`` is a comma-separated list of Textual key names; ``KEY*N`` repeats a
key. The README's picture is made with the defaults; the same arguments always
give the same picture.
"""

from __future__ import annotations

import argparse
import asyncio
from pathlib import Path

from .app import DhlcsApp
from .session import Session


def keys(text: str) -> list[str]:
    """``"n*3,c"`` -> ``["n", "n", "n", "c"]``."""
    out: list[str] = []
    for item in filter(None, text.split(",")):
        key, _, count = item.partition("*")
        out += [key] * (int(count) if count else 1)
    return out


async def shoot(path: Path, size: tuple[int, int], approach: str, seed: int, presses: list[str],
                theme: str) -> None:
    app = DhlcsApp(Session(approach=approach, seed=seed), paused=True, theme=theme)
    async with app.run_test(size=size) as pilot:
        await pilot.press(*presses)
        await pilot.pause()
        path.write_text(app.export_screenshot(title="dhlcs-tui"))


def main() -> None:
    p = argparse.ArgumentParser(prog="python -m dhlcs_tui.screenshot")
    p.add_argument("path", type=Path)
    p.add_argument("--size", default="120x40")
    p.add_argument("--approach", default="C")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--keys", default="n*12,4")
    p.add_argument("--theme", choices=("dark", "light"), default="dark")
    args = p.parse_args()
    width, height = map(int, args.size.split("x"))
    asyncio.run(shoot(args.path, (width, height), args.approach, args.seed, keys(args.keys),
                      args.theme))
    print(f"wrote {args.path}")


if __name__ == "__main__":
    main()
