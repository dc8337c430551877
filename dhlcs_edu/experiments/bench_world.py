"""Time the world's hot path: ``python -m dhlcs_edu.experiments.bench_world``.

Prints microseconds per control step, per step plus percept, per snapshot,
and milliseconds per 120 x 40 ASCII frame. A benchmark prints numbers; the
tests never depend on them.
"""

from __future__ import annotations

import timeit

import numpy as np

from dhlcs_edu.environments.robot.world.render import render_ascii
from dhlcs_edu.environments.robot.world.world import World


def _best_of(function, number: int, repeat: int = 3) -> float:
    """Seconds per call, best of ``repeat`` runs of ``number`` calls."""
    return min(timeit.repeat(function, number=number, repeat=repeat)) / number


def measure(ticks: int = 20_000, seed: int = 0) -> dict[str, float]:
    """Mean cost of the world's operations on the default layout, in microseconds."""
    world = World(seed=seed)
    headings = [int(h) for h in np.random.default_rng(seed).integers(0, 8, 1024)]
    state = {"i": 0}

    def step() -> None:
        state["i"] += 1
        world.step(headings[state["i"] & 1023], True)

    def step_and_percept() -> None:
        step()
        world.percept()

    snapshot = world.snapshot()
    return {
        "step_us": _best_of(step, ticks) * 1e6,
        "step_and_percept_us": _best_of(step_and_percept, ticks) * 1e6,
        "snapshot_us": _best_of(world.snapshot, ticks // 10) * 1e6,
        "render_120x40_us": _best_of(lambda: render_ascii(snapshot, 120, 40), 200) * 1e6,
    }


def main() -> None:
    """Print the measurements and one frame."""
    for name, value in measure().items():
        print(f"{name:>22}: {value:9.2f}")
    print("\n".join(render_ascii(World(seed=0).snapshot(), 120, 40)))


if __name__ == "__main__":
    main()
