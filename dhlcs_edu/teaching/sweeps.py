"""Seed sweeps in a notebook: :func:`dhlcs_edu.experiments.sweep.run_sweep` with a
progress bar, and a summary table of several sweeps side by side."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.experiment import Experiment, load_experiment
from dhlcs_edu.experiments.sweep import Sweep, run_sweep
from dhlcs_edu.teaching.lessons import table_html

EXPERIMENTS = Path(__file__).resolve().parents[2] / "experiments"
"""The kit's shipped experiment files (``experiments/`` at the repository root)."""


def shipped_experiment(name: str, **overrides) -> Experiment:
    """``experiments/NAME.toml`` of the kit, wherever the notebook runs from."""
    path = EXPERIMENTS / f"{name.removesuffix('.toml')}.toml"
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in EXPERIMENTS.glob("*.toml"))) or "none"
        raise ParameterError("name", name, f"must be a file of {EXPERIMENTS}: {known}")
    return load_experiment(path, overrides)


def sweep(exp: Experiment, seeds: int | Sequence[int], label: str = "seeds",
          steps: int | None = None, chunk: int = 4, **changes) -> Sweep:
    """``run_sweep`` with a tqdm progress bar (one tick per seed)."""
    from tqdm.auto import tqdm

    total = seeds if isinstance(seeds, int) else len(seeds)
    with tqdm(total=total, desc=label, unit="seed", leave=False) as bar:
        def progress(done: int, _total: int) -> None:
            bar.update(done - bar.n)
        return run_sweep(exp, seeds, steps=steps, chunk=chunk, progress=progress, **changes)


def summary_rows(sweeps: dict[str, Sweep], diversity: bool = False,
                 window: int | None = None) -> list[list[str]]:
    """One row per sweep: eq. (1) at the end (mean and 95% CI), the last-window mean,
    and (``diversity``) the mean number of distinct rules in the final stores."""
    rows = []
    for name, s in sweeps.items():
        last = s.windows(window)[:, -1].mean()
        row = [name, str(len(s.seeds)), f"{s.mean:.4f}", f"[{s.ci[0]:.4f}, {s.ci[1]:.4f}]",
               f"{last:.3f}"]
        if diversity:
            row.append(f"{s.distinct_rules().mean():.1f}")
        rows.append(row)
    return rows


def summary_table(sweeps: dict[str, Sweep], diversity: bool = False,
                  window: int | None = None) -> str:
    """:func:`summary_rows` as an HTML table."""
    window = window or next(iter(sweeps.values())).experiment.window
    header = ["run", "seeds", "eq. (1) at the end", "95% CI", f"last {window} moves"]
    if diversity:
        header.append("distinct rules")
    return table_html(header, summary_rows(sweeps, diversity, window))
