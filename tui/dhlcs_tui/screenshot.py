"""Write an SVG screenshot of a paused, seeded run after some key presses.

    uv run python -m dhlcs_tui.screenshot docs/dhlcs-tui.svg [--size 120x40]
        [--approach C] [--seed 1] [--keys n*12,4] [--theme dark|light]

    uv run python -m dhlcs_tui.screenshot --readme     # every picture in README's TUI section

``--keys`` is a comma-separated list of Textual key names; ``KEY*N`` repeats a
key. The same arguments always give the same picture; :data:`README_PICTURES`
holds the arguments of README's pictures (tests/tui/test_tui_lecture.py fails when a
committed picture is not what these arguments make now).
"""

from __future__ import annotations

import argparse
import asyncio
from pathlib import Path

from .app import DhlcsApp
from .session import Session

README_PICTURES = {
    "docs/dhlcs-tui.svg": {},
    "docs/dhlcs-tui-cycle.svg": {"keys": "n*12,c,full_stop*5"},
}
"""README's TUI pictures and the options (beyond the defaults) that make each."""
DEFAULTS = {"size": "120x40", "approach": "C", "seed": 1, "keys": "n*12,4", "theme": "dark"}


def make(path: Path, **options) -> None:
    """Write the picture ``options`` describe (missing options: :data:`DEFAULTS`)."""
    o = {**DEFAULTS, **options}
    width, height = map(int, str(o["size"]).split("x"))
    asyncio.run(shoot(Path(path), (width, height), o["approach"], int(o["seed"]),
                      keys(o["keys"]), o["theme"]))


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
    p.add_argument("path", type=Path, nargs="?")
    p.add_argument("--readme", action="store_true",
                   help="write every picture of README's TUI section (docs/dhlcs-tui*.svg)")
    p.add_argument("--size", default=DEFAULTS["size"])
    p.add_argument("--approach", default=DEFAULTS["approach"])
    p.add_argument("--seed", type=int, default=DEFAULTS["seed"])
    p.add_argument("--keys", default=DEFAULTS["keys"])
    p.add_argument("--theme", choices=("dark", "light"), default=DEFAULTS["theme"])
    args = p.parse_args()
    if args.readme:
        for path, options in README_PICTURES.items():
            make(Path(path), **options)
            print(f"wrote {path}")
        return
    if args.path is None:
        p.error("give a path, or --readme")
    make(args.path, size=args.size, approach=args.approach, seed=args.seed, keys=args.keys,
         theme=args.theme)
    print(f"wrote {args.path}")


if __name__ == "__main__":
    main()
