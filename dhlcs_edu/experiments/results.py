"""Read back what ``dhlcs run`` wrote for a robot experiment (``performance.csv``),
so a notebook can show the full run without re-running it.

``performance.csv`` has one row per (variant, seed, sampled cycle) with the columns
``variant, seed, cycle, performance`` (eq. (1)) and ``windowed`` (the windowed curve;
files from older versions call it ``moving_window``), and more. References
(random, perfect, wrong) are rows like any variant.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Curves:
    """One variant's curves: ``cycles`` (k,), ``seeds`` (n,), ``performance`` and
    ``windowed`` of shape (n, k)."""

    cycles: np.ndarray
    seeds: tuple[int, ...]
    performance: np.ndarray
    windowed: np.ndarray


def read_curves(path: str | Path) -> dict[str, Curves]:
    """The curves of every variant and reference in a ``performance.csv``, in file order.
    A missing file raises ``FileNotFoundError``; a file without the needed columns a
    ``ValueError`` naming them."""
    path = Path(path)
    rows: dict[str, dict[int, list[tuple[int, float, float]]]] = {}
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        fields = reader.fieldnames or []
        window = "windowed" if "windowed" in fields else "moving_window"
        missing = [c for c in ("variant", "seed", "cycle", "performance", window)
                   if c not in fields]
        if missing:
            raise ValueError(f"{path}: not a robot experiment's performance.csv (missing "
                             f"columns: {', '.join(missing)})")
        for r in reader:
            rows.setdefault(r["variant"], {}).setdefault(int(r["seed"]), []).append(
                (int(r["cycle"]), float(r["performance"]), float(r[window])))
    out = {}
    for variant, by_seed in rows.items():
        seeds = tuple(by_seed)
        table = [sorted(by_seed[s]) for s in seeds]
        k = min(len(t) for t in table)
        cycles = np.array([c for c, _, _ in table[0][:k]])
        perf = np.array([[p for _, p, _ in t[:k]] for t in table])
        win = np.array([[w for _, _, w in t[:k]] for t in table])
        out[variant] = Curves(cycles, seeds, perf, win)
    return out
