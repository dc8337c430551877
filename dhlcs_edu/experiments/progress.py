"""Progress, time estimates, memory checks and interrupts of long command-line runs.

A run reports its work in units (cycles, or cycles x seeds) to a :class:`Progress`,
which draws a tqdm bar with an ETA and, once a short timing shows that the whole
run would take longer than :data:`ESTIMATE_ABOVE` seconds, prints one line with the
estimate (also when the bar is hidden). :func:`check_memory` refuses, before any
work, a run whose results would not fit in the memory available. A Ctrl-C becomes
:class:`Interrupted`, which carries how much was done; the command line prints it
as one line and exits with status 130.
"""

from __future__ import annotations

import math
import os
import sys
import time

from dhlcs_edu.errors import ParameterError

ESTIMATE_ABOVE = 180.0
"""Seconds: a run whose estimated duration exceeds this gets a one-line estimate."""
MEMORY_SHARE = 0.8
"""A run may plan to use this share of the memory available when it starts."""
TIMING = 2.0
"""Seconds of a run's own work after which its duration is estimated: measured from the
first unit done, not from the start, since starting (worker processes, the lockstep
tables) is not the rate at which the rest goes."""


class Interrupted(KeyboardInterrupt):
    """A Ctrl-C during a run: ``done`` of ``total`` ``unit`` were finished and
    ``written`` says what, if anything, is on disk (``"nothing written"``)."""

    def __init__(self, done: int, total: int, unit: str, written: str = "nothing written"):
        self.done, self.total, self.unit, self.written = done, total, unit, written
        super().__init__(self.line())

    def line(self) -> str:
        return f"interrupted after {self.done:,} of {self.total:,} {self.unit}; {self.written}"


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 2 * 3600:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:,.0f} days"


class Progress:
    """``total`` units of work; :meth:`advance` adds done units. Draws a bar (when
    ``bar`` and stderr is a terminal) and prints the estimate line at most once (unless
    not ``estimate``), on stderr, also when the bar is hidden."""

    def __init__(self, total: int, unit: str, desc: str, bar: bool = True,
                 prog: str = "dhlcs", estimate: bool = True):
        from tqdm import tqdm

        self.total, self.done, self.prog = total, 0, prog
        self.start = time.monotonic()
        self.first: tuple[float, int] | None = None  # (time, units) of the first advance
        self.estimated = not estimate
        self.bar = tqdm(total=total, unit=unit, desc=desc, unit_scale=True, smoothing=0.1,
                        disable=None if bar else True, dynamic_ncols=True)

    def advance(self, units: int) -> None:
        if units <= 0:
            return
        self.done += units
        self.bar.update(units)
        self._maybe_estimate()

    def note(self, text: str) -> None:
        """Text after the bar, e.g. ``'12/120 runs'``."""
        self.bar.set_postfix_str(text, refresh=False)

    def _maybe_estimate(self) -> None:
        now = time.monotonic()
        if self.first is None:
            self.first = (now, self.done)
        since, units = self.first
        if (self.estimated or now - since < TIMING or self.done <= units
                or self.done >= self.total):
            return
        self.estimated = True
        rate = (self.done - units) / (now - since) if now > since else math.inf
        whole = now - self.start + (self.total - self.done) / rate
        if whole > ESTIMATE_ABOVE:
            self.bar.write(f"{self.prog}: this run will take about {_duration(whole)} "
                           f"(from the rate of {_duration(now - since)} of its work); "
                           "Ctrl-C stops it", file=sys.stderr)

    def close(self) -> None:
        self.bar.close()


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (Linux: MemAvailable), or None."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def _size(n: float) -> str:
    for unit in ("bytes", "KB", "MB", "GB", "TB", "PB"):
        if n < 1000 or unit == "PB":
            return f"{n:,.0f} {unit}" if unit == "bytes" else f"{n:,.1f} {unit}"
        n /= 1000
    raise AssertionError  # pragma: no cover


def check_memory(name: str, value: int, per_unit: float, units_per_value: float,
                 available: int | None = None) -> None:
    """Refuse (ParameterError naming ``name``) when ``value`` of it needs more memory
    than is available: ``per_unit`` bytes for each of ``value * units_per_value``
    units (e.g. bytes per cycle and seed, for ``steps`` with ``units_per_value`` seeds)."""
    available = available_memory() if available is None else available
    if available is None:
        return
    need = per_unit * units_per_value * value
    budget = MEMORY_SHARE * available
    if need > budget:
        most = int(budget // (per_unit * units_per_value))
        raise ParameterError(name, value, f"needs about {_size(need)} of memory for its "
                             f"results and {_size(available)} is available (a run may use "
                             f"{MEMORY_SHARE:.0%} of it); at most about {most:,} {name} fit")
